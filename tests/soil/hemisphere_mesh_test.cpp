// The half-sphere mesher: geometry (volume, spherical border, surface), exact layer interfaces
// through the shell, element quality and the rejected specifications.
#include "railvib/soil/hemisphere_mesh.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "railvib/common/errors.hpp"
#include "railvib/soil/hex8.hpp"
#include "railvib/soil/volume_locator.hpp"
#include "railvib/soil/vtu_output.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

double mesh_volume(const Mesh& mesh) {
  double v = 0.0;
  for (const auto& e : mesh.elements) {
    ElementCoordinates x;
    for (std::size_t a = 0; a < 8; ++a) x[a] = mesh.nodes[static_cast<std::size_t>(e[a])];
    v += hex8_volume(x);
  }
  return v;
}

TEST(HemisphereMesh, FillsTheHalfSphereWithItsBorderOnTheSphere) {
  HemisphereMeshSpec spec;
  spec.radius_m = 10.0;
  spec.element_size_m = 0.5;
  const Mesh mesh = hemisphere_mesh(spec, test::homogeneous());
  // Volume and border area: the faceted sphere is inscribed, so both fall short of the exact
  // (2/3)πR³ and 2πR² by O((a/R)²) with a the border face size (about 1.2 m here: < 1 %).
  const double volume = mesh_volume(mesh), exact_volume = 2.0 / 3.0 * std::numbers::pi * 1000.0;
  EXPECT_LT(volume, exact_volume);
  EXPECT_NEAR(volume / exact_volume, 1.0, 0.01);
  double area = 0.0;
  for (const BoundaryFace& f : mesh.absorbing_faces) {
    area += f.area_m2;
    for (auto n : f.nodes) EXPECT_NEAR(mesh.nodes[static_cast<std::size_t>(n)].norm(), 10.0, 1e-9);
    // Outward: along the radius through the face centre.
    const Eigen::Vector3d centre =
        0.25 *
        (mesh.nodes[static_cast<std::size_t>(f.nodes[0])] + mesh.nodes[static_cast<std::size_t>(f.nodes[2])] +
         mesh.nodes[static_cast<std::size_t>(f.nodes[1])] + mesh.nodes[static_cast<std::size_t>(f.nodes[3])]);
    EXPECT_GT(f.outward_normal.dot(centre.normalized()), 0.95);
  }
  EXPECT_NEAR(area / (2.0 * std::numbers::pi * 100.0), 1.0, 0.01);
  // The ground surface is the flat disc of radius R.
  double surface = 0.0;
  for (const auto& f : surface_faces(mesh)) {
    const Eigen::Vector3d a =
        mesh.nodes[static_cast<std::size_t>(f[2])] - mesh.nodes[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3d b =
        mesh.nodes[static_cast<std::size_t>(f[3])] - mesh.nodes[static_cast<std::size_t>(f[1])];
    surface += 0.5 * a.cross(b).norm();
  }
  EXPECT_NEAR(surface / (std::numbers::pi * 100.0), 1.0, 0.01);
  const MeshReport report = mesh_report(mesh, test::homogeneous(), 50.0);
  EXPECT_GT(report.worst_jacobian_ratio, 0.2);  // no inverted or collapsed element
  std::printf("R 10 m, h 0.5 m: %zu elements, %zu nodes, edges %.3f–%.3f m, worst Jacobian ratio %.3f\n",
              report.elements, report.nodes, report.smallest_edge_m, report.largest_edge_m,
              report.worst_jacobian_ratio);
}

TEST(HemisphereMesh, QuarterMeshIsAQuarterWithItsSymmetryPlanesFlat) {
  HemisphereMeshSpec spec;
  spec.radius_m = 10.0;
  spec.element_size_m = 0.5;
  spec.symmetric_x = spec.symmetric_y = true;
  const Mesh mesh = hemisphere_mesh(spec, test::homogeneous());
  EXPECT_NEAR(mesh_volume(mesh) / (std::numbers::pi / 6.0 * 1000.0), 1.0, 0.01);
  for (const auto& x : mesh.nodes) {
    EXPECT_GE(x.x(), 0.0);
    EXPECT_GE(x.y(), 0.0);
  }
  // Nodes on the symmetry planes are exactly on them (the rollers need x == 0, y == 0).
  std::size_t on_plane = 0;
  for (const auto& x : mesh.nodes) on_plane += x.y() == 0.0 ? 1 : 0;
  EXPECT_GT(on_plane, 100U);
  double area = 0.0;
  for (const BoundaryFace& f : mesh.absorbing_faces) area += f.area_m2;
  EXPECT_NEAR(area / (0.5 * std::numbers::pi * 100.0), 1.0, 0.01);
}

TEST(HemisphereMesh, BuriedPointsAreFoundInTheCurvedShellAndInterpolateLinearFields) {
  // Receivers in the shell's curved, sheared elements: 2000 random points of the half-sphere
  // (inside 0.97 R, where the faceted border cannot cut them off) are all found, with weights that
  // sum to 1 and reproduce a linear field to 1e-9 (the trilinear map reproduces linear fields).
  const auto profile = test::paper_layered();
  HemisphereMeshSpec spec;
  spec.radius_m = 12.0;
  spec.element_size_m = 0.6;
  spec.symmetric_y = true;
  const Mesh mesh = hemisphere_mesh(spec, profile);
  const VolumeLocator locator(mesh);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto field = [](const Eigen::Vector3d& x) { return 0.3 + 1.7 * x.x() - 0.4 * x.y() + 2.2 * x.z(); };
  int found = 0, tried = 0;
  while (tried < 2000) {
    const Eigen::Vector3d x(12.0 * unit(random), 12.0 * std::abs(unit(random)),
                            -12.0 * std::abs(unit(random)));
    if (x.norm() > 0.97 * 12.0) continue;
    ++tried;
    const auto w = locator.locate(x);
    if (!w) continue;
    ++found;
    double sum = 0.0, value = 0.0;
    for (std::size_t a = 0; a < w->nodes.size(); ++a) {
      sum += w->weights[a];
      value += w->weights[a] * field(mesh.nodes[static_cast<std::size_t>(w->nodes[a])]);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_NEAR(value, field(x), 1e-9);
  }
  EXPECT_EQ(found, tried);
  EXPECT_FALSE(locator.locate(Eigen::Vector3d(0.0, 0.0, -12.5)).has_value());  // below the sphere
}

TEST(HemisphereMesh, LayerInterfacesStayExactPlanesThroughTheShell) {
  const auto profile = test::paper_layered();  // interface at 2.5 m
  HemisphereMeshSpec spec;
  spec.radius_m = 20.0;
  spec.element_size_m = 0.5;
  spec.symmetric_y = true;
  const Mesh mesh = hemisphere_mesh(spec, profile);
  std::size_t shell_elements_at_interface = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    bool touches = false;
    for (auto n : mesh.elements[e]) {
      const double z = mesh.nodes[static_cast<std::size_t>(n)].z();
      if (mesh.element_layer[e] == 0) {
        EXPECT_GE(z, -2.5);
      } else {
        EXPECT_LE(z, -2.5);
      }
      touches = touches || z == -2.5;
    }
    const Eigen::Vector3d& x0 = mesh.nodes[static_cast<std::size_t>(mesh.elements[e][0])];
    if (touches && std::max(std::abs(x0.x()), x0.y()) > 8.0 + 1e-9) ++shell_elements_at_interface;
  }
  EXPECT_GT(shell_elements_at_interface, 100U);  // the shell really carries the interface
  // The interface plane reaches the sphere: some node at z = −2.5 lies on the border.
  bool reaches = false;
  for (const auto& x : mesh.nodes) reaches = reaches || (x.z() == -2.5 && std::abs(x.norm() - 20.0) < 1e-9);
  EXPECT_TRUE(reaches);
}

TEST(HemisphereMesh, PaperSizeMeshReport) {
  // The paper's half-sphere of 20 m over its layered site at 80 Hz, 8 elements per wavelength of
  // the top layer's shear wave (c_S = 170 m/s: 0.265 m) in the core.
  const auto profile = test::paper_layered();
  HemisphereMeshSpec spec;
  spec.radius_m = 20.0;
  spec.element_size_m = profile[0].shear_wave_speed_m_per_s() / (80.0 * 8.0);
  spec.symmetric_y = true;
  const Mesh mesh = hemisphere_mesh(spec, profile);
  const MeshReport r = mesh_report(mesh, profile, 80.0, 8.0);
  std::printf(
      "paper half-sphere: %zu elements, %zu nodes, %zu border faces, edges %.3f–%.3f m, worst "
      "Jacobian ratio %.3f, least elements per wavelength %.2f (%.2f within 8 m)\n",
      r.elements, r.nodes, r.absorbing_faces, r.smallest_edge_m, r.largest_edge_m, r.worst_jacobian_ratio,
      r.least_elements_per_wavelength, r.least_elements_per_wavelength_in_zone);
  EXPECT_GT(r.worst_jacobian_ratio, 0.2);
  // Within 8 m of the centre (the receivers' zone) the asked resolution holds: in the core
  // exactly, and in the shell below the core's 4.8 m depth, whose elements grow with depth in
  // the stiffer lower layer (c_S 278 m/s), to within 0.2 %.
  EXPECT_GE(r.least_elements_per_wavelength_in_zone, 7.98);
  EXPECT_LT(r.least_elements_per_wavelength, 8.0);
}

void expect_invalid(const HemisphereMeshSpec& spec, const std::vector<SoilLayer>& profile,
                    const std::string& field) {
  try {
    (void)hemisphere_mesh(spec, profile);
    ADD_FAILURE() << "no error naming " << field;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(HemisphereMesh, RejectsACoreThatDoesNotFitOrMissesTheInterfaces) {
  HemisphereMeshSpec spec;
  spec.radius_m = 10.0;
  spec.element_size_m = 0.5;
  spec.inner_box_half_size_m = 7.0;  // corner at 9.9 m from the centre > 0.9 R
  expect_invalid(spec, test::homogeneous(), "inner_box_half_size_m");
  spec.inner_box_half_size_m = 4.0;
  spec.inner_box_depth_m = 2.0;  // above the interface at 2.5 m
  expect_invalid(spec, test::paper_layered(), "inner_box_depth_m");
  spec.inner_box_depth_m = 4.0;
  EXPECT_NO_THROW(hemisphere_mesh(spec, test::paper_layered()));
}

}  // namespace
}  // namespace railvib::soil
