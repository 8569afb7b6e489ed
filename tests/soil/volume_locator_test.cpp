// Buried receivers and volume snapshots: the trilinear weights of VolumeLocator reproduce linear
// fields, agree with SurfaceLocator on z = 0 and find nothing outside; write_volume_vtu writes the
// counts and values it is given.
#include <fmt/format.h>

#include <cmath>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "railvib/soil/surface.hpp"
#include "railvib/soil/volume_locator.hpp"
#include "railvib/soil/vtu_output.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

using railvib::test::is_close;

/// f(x) = 1.5 + 2 x − 3 y + 0.7 z: trilinear elements interpolate it exactly.
double linear_field(const Eigen::Vector3d& x) { return 1.5 + 2.0 * x.x() - 3.0 * x.y() + 0.7 * x.z(); }

double interpolated(const Mesh& mesh, const NodalWeights& w) {
  double f = 0.0;
  for (std::size_t a = 0; a < w.nodes.size(); ++a) {
    f += w.weights[a] * linear_field(mesh.nodes[static_cast<std::size_t>(w.nodes[a])]);
  }
  return f;
}

double weight_sum(const NodalWeights& w) {
  double s = 0.0;
  for (double v : w.weights) s += v;
  return s;
}

/// A graded two-layer box, 6 × 4 × 5 m, elements of 0.4 m in the core growing by 1.2.
Mesh graded_box(bool symmetric_x = false) {
  BoxMeshSpec spec;
  spec.half_length_m = 3.0;
  spec.half_width_m = 2.0;
  spec.depth_m = 5.0;
  spec.element_size_m = 0.4;
  spec.core_half_size_m = 1.0;
  spec.grading_ratio = 1.2;
  spec.symmetric_x = symmetric_x;
  return box_mesh(spec, test::paper_layered());
}

/// x(ξ) = Σ N_a(ξ) x_a in element e.
Eigen::Vector3d mapped_point(const Mesh& mesh, std::size_t e, const Eigen::Vector3d& xi) {
  static constexpr double kCorner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (std::size_t a = 0; a < 8; ++a) {
    const double n =
        0.125 * (1 + kCorner[a][0] * xi.x()) * (1 + kCorner[a][1] * xi.y()) * (1 + kCorner[a][2] * xi.z());
    x += n * mesh.nodes[static_cast<std::size_t>(mesh.elements[e][a])];
  }
  return x;
}

TEST(VolumeLocator, WeightsReproduceALinearFieldInAGradedMesh) {
  // 2000 random points of the box: Σ w_a = 1, every w_a in [0, 1] and Σ w_a f(x_a) = f(x) to
  // round-off (|f| ≲ 15, bound 1e-12 absolute).
  const Mesh mesh = graded_box();
  const VolumeLocator locator(mesh);
  std::mt19937 rng(20240531);
  std::uniform_real_distribution<double> ux(-3.0, 3.0), uy(-2.0, 2.0), uz(-5.0, 0.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d x(ux(rng), uy(rng), uz(rng));
    const auto w = locator.locate(x);
    ASSERT_TRUE(w.has_value()) << x.transpose();
    ASSERT_EQ(w->nodes.size(), 8u);
    EXPECT_TRUE(is_close(weight_sum(*w), 1.0, 0.0, 1e-14));
    for (double v : w->weights) {
      EXPECT_GE(v, -1e-12);
      EXPECT_LE(v, 1.0 + 1e-12);
    }
    EXPECT_TRUE(is_close(interpolated(mesh, *w), linear_field(x), 0.0, 1e-12)) << x.transpose();
  }
}

TEST(VolumeLocator, DistortedMeshFindsTheElementAndItsLocalCoordinates) {
  // Nodes moved by a smooth map (a few percent of the element size, the surface kept at z = 0):
  // the elements are general trilinear hexahedra. Points x(ξ) at random ξ of random elements are
  // found in that element at that ξ (1e-10), and the weights reproduce the linear field.
  Mesh mesh = graded_box();
  for (auto& p : mesh.nodes) {
    const Eigen::Vector3d q = p;
    p.x() += 0.04 * std::sin(1.3 * q.y()) * std::cos(0.9 * q.z());
    p.y() += 0.04 * std::sin(1.1 * q.x() + 0.5 * q.z());
    p.z() += 0.03 * q.z() / 5.0 * std::cos(0.7 * q.x()) * std::cos(0.8 * q.y());
  }
  const VolumeLocator locator(mesh);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> element(0, mesh.element_count() - 1);
  std::uniform_real_distribution<double> local(-0.99, 0.99);
  int found_in_own_element = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::size_t e = element(rng);
    const Eigen::Vector3d xi(local(rng), local(rng), local(rng));
    const Eigen::Vector3d x = mapped_point(mesh, e, xi);
    const auto point = locator.find(x);
    ASSERT_TRUE(point.has_value());
    if (static_cast<std::size_t>(point->element) == e) {
      ++found_in_own_element;
      EXPECT_LT((point->local - xi).cwiseAbs().maxCoeff(), 1e-10);
    }
    const auto w = locator.locate(x);
    ASSERT_TRUE(w.has_value());
    EXPECT_TRUE(is_close(weight_sum(*w), 1.0, 0.0, 1e-14));
    EXPECT_TRUE(is_close(interpolated(mesh, *w), linear_field(x), 0.0, 1e-11));
  }
  EXPECT_EQ(found_in_own_element, 1000);  // interior points of one element only
}

TEST(VolumeLocator, PointsOutsideTheMeshGiveNothing) {
  // Above the surface, beyond the sides and the bottom, and in the missing half of a half mesh.
  const Mesh mesh = graded_box();
  const VolumeLocator locator(mesh);
  EXPECT_FALSE(locator.locate({0.0, 0.0, 0.01}).has_value());
  EXPECT_FALSE(locator.locate({3.01, 0.0, -1.0}).has_value());
  EXPECT_FALSE(locator.locate({0.0, -2.01, -1.0}).has_value());
  EXPECT_FALSE(locator.locate({0.0, 0.0, -5.01}).has_value());
  EXPECT_TRUE(locator.locate({3.0, 2.0, -5.0}).has_value());  // a corner of the box is inside
  const Mesh half = graded_box(true);
  const VolumeLocator half_locator(half);
  EXPECT_FALSE(half_locator.locate({-0.5, 0.0, -1.0}).has_value());
  EXPECT_TRUE(half_locator.locate({0.5, 0.0, -1.0}).has_value());
  EXPECT_TRUE(half_locator.locate({0.0, 0.0, -1.0}).has_value());  // on the symmetry plane
}

TEST(VolumeLocator, PointsOnSharedFacesGetOneValidElement) {
  // Grid planes of the core (x = 0.4, y = 0, z = −0.8 are element faces, edges and a node).
  const Mesh mesh = graded_box();
  const VolumeLocator locator(mesh);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(0.4, 0.1, -0.3), Eigen::Vector3d(0.4, 0.0, -0.3), Eigen::Vector3d(0.4, 0.0, -0.8)}) {
    const auto w = locator.locate(x);
    ASSERT_TRUE(w.has_value()) << x.transpose();
    EXPECT_TRUE(is_close(weight_sum(*w), 1.0, 0.0, 1e-14));
    EXPECT_TRUE(is_close(interpolated(mesh, *w), linear_field(x), 0.0, 1e-12));
  }
}

TEST(VolumeLocator, AgreesWithSurfaceLocatorOnTheGroundSurface) {
  // At z = 0 the trilinear weights of the top nodes are the bilinear weights of the surface face
  // (1e-12) and the bottom nodes weigh nothing.
  const Mesh mesh = graded_box();
  const VolumeLocator volume(mesh);
  const SurfaceLocator surface(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-3.0, 3.0), uy(-2.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const double x = ux(rng), y = uy(rng);
    const auto in_volume = volume.locate({x, y, 0.0});
    const auto on_surface = surface.locate(x, y);
    ASSERT_TRUE(in_volume.has_value() && on_surface.has_value());
    std::map<std::int32_t, double> expected;
    for (std::size_t a = 0; a < 4; ++a) expected[on_surface->nodes[a]] += on_surface->weights[a];
    for (std::size_t a = 0; a < 8; ++a) {
      const auto it = expected.find(in_volume->nodes[a]);
      const double want = it == expected.end() ? 0.0 : it->second;
      EXPECT_TRUE(is_close(in_volume->weights[a], want, 0.0, 1e-12)) << "node " << in_volume->nodes[a];
    }
  }
}

TEST(VolumeVtu, CountsCellTypesAndValuesAsGiven) {
  // A 2 × 2 × 2 mesh of 0.5 m over two layers: 27 points, 8 hexahedra (type 12), the layer per
  // cell, u_y of node 5 = 5 · 0.001 + 1e-4 written back.
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = 0.5;
  spec.depth_m = 1.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 5.0;
  const Mesh mesh = box_mesh(spec, {test::layer(120e6, 0.3, 1600.0, 0.5), test::layer(704e6, 0.3, 3500.0)});
  const auto dofs = static_cast<Eigen::Index>(3 * mesh.node_count());
  Eigen::VectorXd u(dofs), v(dofs);
  for (Eigen::Index i = 0; i < dofs; ++i) {
    u[i] = 0.001 * static_cast<double>(i / 3) + 1e-4 * static_cast<double>(i % 3);
    v[i] = -u[i];
  }
  std::ostringstream out;
  write_volume_vtu(out, mesh, u, v, 0.125);
  const std::string text = out.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("NumberOfPoints=\"(\\d+)\" NumberOfCells=\"(\\d+)\"")));
  EXPECT_EQ(std::stoul(m[1].str()), 27u);
  EXPECT_EQ(std::stoul(m[2].str()), 8u);
  EXPECT_NE(text.find("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">\n        0.125\n"),
            std::string::npos);
  // The 6th line of the displacement array is node 5: 0.005, 0.0051, 0.0052.
  const auto block = text.find("Name=\"displacement_m\"");
  ASSERT_NE(block, std::string::npos);
  std::istringstream lines(text.substr(text.find('\n', block) + 1));
  std::string line;
  for (int i = 0; i < 6; ++i) std::getline(lines, line);
  std::istringstream values(line);
  double ux = 0.0, uy = 0.0, uz = 0.0;
  values >> ux >> uy >> uz;
  EXPECT_TRUE(is_close(uy, 0.0051, 1e-9, 0.0));
  EXPECT_TRUE(is_close(ux, 0.005, 1e-9, 0.0));
  // Cell types and layers: eight 12s; four cells in each layer.
  std::size_t hexahedra = 0, lower = 0;
  for (std::size_t at = text.find("          12\n"); at != std::string::npos;
       at = text.find("          12\n", at + 1))
    ++hexahedra;
  EXPECT_EQ(hexahedra, 8u);
  const auto layers = text.find("Name=\"layer\"");
  ASSERT_NE(layers, std::string::npos);
  std::istringstream layer_lines(text.substr(text.find('\n', layers) + 1));
  for (int i = 0; i < 8; ++i) {
    int layer = -1;
    layer_lines >> layer;
    lower += layer == 1 ? 1 : 0;
  }
  EXPECT_EQ(lower, 4u);
}

}  // namespace
}  // namespace railvib::soil
