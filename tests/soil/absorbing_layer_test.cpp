// The absorbing layer inside the FE border (absorbing_layer.hpp): its graded damping, and what it
// does on the fe-halfspace validation case's quick settings (40 ms Hann pulse of 10 kN on a 0.5 m
// disc, homogeneous soil, f_max 30 Hz, the 20 m half-sphere) over a record long enough for the
// border's echoes: after the direct waves have passed a receiver, the halfspace reference is
// nearly at rest and what the FE shows there is its border's echo.
#include "railvib/soil/absorbing_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "disc_reference.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/soil/fe_simulation.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

TEST(AbsorbingLayer, GradesTheDampingQuadraticallyFromTheInnerFaceToTheBorder) {
  // On a 4 m box (0.5 m elements, its border at x = ±4, y = ±4, z = −4) with a 2 m layer of
  // a_max = 50 1/s: a node at depth d < 2 m carries a_max (1 − d/2)² m per DOF, a deeper one 0.
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = spec.depth_m = 4.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 1e9;
  const auto profile = test::homogeneous();
  const Mesh mesh = box_mesh(spec, profile);
  const ElasticOperator k(mesh, elasticities(profile));
  auto depth = [](const Eigen::Vector3d& x) {
    return std::min({4.0 - std::abs(x.x()), 4.0 - std::abs(x.y()), 4.0 + x.z()});
  };
  const Eigen::VectorXd c = absorbing_layer_mass_damping(mesh, k, {2.0, 50.0}, depth);
  std::size_t inside = 0, layered = 0;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    const double d = depth(mesh.nodes[n]);
    const double expected = d < 2.0 ? 50.0 * (1.0 - d / 2.0) * (1.0 - d / 2.0) : 0.0;
    for (int a = 0; a < 3; ++a) {
      const auto dof = static_cast<Eigen::Index>(3 * n + static_cast<std::size_t>(a));
      EXPECT_NEAR(c[dof], expected * k.lumped_mass()[dof], 1e-12 * k.lumped_mass()[dof]) << "node " << n;
    }
    (d < 2.0 ? layered : inside) += 1;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_GT(layered, 0u);
  EXPECT_EQ(absorbing_layer_mass_damping(mesh, k, {0.0, 50.0}, depth).norm(), 0.0);
}

struct LateEcho {
  double fe = 0.0, reference = 0.0;  ///< rms over the late window / the reference's peak
};

/// The vertical velocity at `distance_m` of run_fe_soil with `options` against the halfspace
/// reference: the rms of FE − reference and of the reference after `late_s`, each over the
/// reference's peak.
std::vector<LateEcho> late_echoes(const FeSoilOptions& options, const std::vector<double>& distances_m,
                                  const std::vector<double>& late_s, double duration_s) {
  constexpr double kDtS = 2e-4, kPulseS = 0.04, kPeakN = 1e4, kRadiusM = 0.5;
  auto profile = test::homogeneous();
  profile[0].damping_ratio = 0.0002;
  std::vector<double> f;
  for (std::size_t i = 0; static_cast<double>(i) * kDtS <= duration_s + 1e-12; ++i) {
    const double t = static_cast<double>(i) * kDtS;
    f.push_back(t < kPulseS ? kPeakN * std::pow(std::sin(std::numbers::pi * t / kPulseS), 2) : 0.0);
  }
  const FeLoads loads = test::disc_loads(f, kDtS, kRadiusM);
  std::vector<Receiver> receivers;
  for (double r : distances_m) receivers.push_back({"r", 0.0, r, 0.0});
  const FeRunResult fe = run_fe_soil(profile, options, loads, receivers);
  const auto reference =
      test::disc_reference(profile, options, loads.forces_n.front(), kDtS, kRadiusM, receivers);
  std::vector<LateEcho> out;
  for (std::size_t j = 0; j < distances_m.size(); ++j) {
    const auto& a = fe.velocity_m_per_s[j][2];
    const auto& b = reference.velocity_m_per_s[j][2];
    double peak = 0.0, difference = 0.0, remaining = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      peak = std::max(peak, std::abs(b[i]));
      if (fe.time_s[i] < late_s[j]) continue;
      difference += (a[i] - b[i]) * (a[i] - b[i]);
      remaining += b[i] * b[i];
      ++count;
    }
    out.push_back({std::sqrt(difference / static_cast<double>(count)) / peak,
                   std::sqrt(remaining / static_cast<double>(count)) / peak});
  }
  return out;
}

TEST(AbsorbingLayer, CutsTheHalfSpheresEchoesAgainstTheHalfspace) {
  // 0.5 s at 2 m and 8 m; the direct waves have passed by 0.08 s and 0.10 s (Rayleigh wave at
  // 235 m/s plus the 40 ms pulse). Dashpots alone, then an 8 m layer (the outer 8 m of the 20 m
  // sphere: λ_R ≈ 16 m at 15 Hz) of a_max = 150 1/s, and, as the control, a 2 m layer of
  // 2000 1/s: overdamped, a contrast of its own, which reflects. Measured (rms of FE − reference
  // after the direct waves, over the reference's peak): 2 m 0.0359 → 0.0229 with the layer,
  // 8 m 0.0846 → 0.0341 (the reference's own tail is 0.022 and 0.030 there); the abrupt layer
  // 0.213 and 0.359. Bounds: the layer cuts the late error by at least 1.3 at 2 m and 2 at
  // 8 m (measured 1.57 and 2.48: the echo reaches 8 m sooner and stronger), the control raises it
  // at both.
  constexpr double kMinCut2m = 1.3, kMinCut8m = 2.0;
  FeSoilOptions dashpots;
  dashpots.fmax_hz = 30.0;
  FeSoilOptions layer = dashpots, abrupt = dashpots;
  layer.absorbing_layer_thickness_m = 8.0;
  layer.absorbing_layer_damping_per_s = 150.0;
  abrupt.absorbing_layer_thickness_m = 2.0;
  abrupt.absorbing_layer_damping_per_s = 2000.0;
  const std::vector<double> distances{2.0, 8.0}, late{0.08, 0.10};
  const double duration = 0.5;
  const auto plain = late_echoes(dashpots, distances, late, duration);
  const auto graded = late_echoes(layer, distances, late, duration);
  const auto contrast = late_echoes(abrupt, distances, late, duration);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    std::printf(
        "r = %.0f m, after %.2f s (rms / peak): reference %.4f; FE − reference: dashpots %.4f, 8 m layer "
        "%.4f, abrupt 2 m layer %.4f\n",
        distances[j], late[j], plain[j].reference, plain[j].fe, graded[j].fe, contrast[j].fe);
    EXPECT_GT(plain[j].fe / graded[j].fe, j == 0 ? kMinCut2m : kMinCut8m) << "r = " << distances[j];
    EXPECT_GT(contrast[j].fe, plain[j].fe) << "control, r = " << distances[j];
  }
}

TEST(AbsorbingLayer, AReceiverOrALoadInsideItIsRejected) {
  // The layer damps whatever lies in it: a receiver at 15 m of the 20 m sphere with an 8 m
  // layer, or a loaded footprint there, is an input error that names the key.
  FeSoilOptions o;
  o.fmax_hz = 20.0;  // a coarse mesh (1.6 m): the loads are checked after meshing
  o.absorbing_layer_thickness_m = 8.0;
  o.absorbing_layer_damping_per_s = 150.0;
  FeLoads loads;
  loads.from_rest = true;
  loads.dt_s = 1e-3;
  Footprint disc;
  disc.shape = Footprint::Shape::disc;
  disc.radius_m = 0.5;
  loads.footprints = {disc};
  loads.forces_n = {{0.0, 1.0, 0.0}};
  const auto profile = test::homogeneous();
  auto message_of = [&](const std::vector<Receiver>& receivers) {
    try {
      (void)run_fe_soil(profile, o, loads, receivers);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string receiver = message_of({{"far", 0.0, 15.0, 0.0}});
  EXPECT_NE(receiver.find("receiver 'far'"), std::string::npos) << receiver;
  EXPECT_NE(receiver.find("soil_fe.absorbing_layer_thickness_m = 8 m"), std::string::npos) << receiver;
  loads.footprints.front().centre_m = Eigen::Vector2d(15.0, 0.0);
  const std::string load = message_of({{"near", 0.0, 2.0, 0.0}});
  EXPECT_NE(load.find("load 0"), std::string::npos) << load;
  EXPECT_NE(load.find("soil_fe.absorbing_layer_thickness_m = 8 m"), std::string::npos) << load;
}

TEST(AbsorbingLayer, BorderDepthOfTheHalfSphereAndOfTheBoxWithAndWithoutItsSymmetryPlane) {
  // Closed forms: R − |x| on the half-sphere; on the box the nearest truncated face (x = ±L,
  // y = ±W or y = W with symmetric_y, z = −depth), never the ground surface nor the plane y = 0.
  FeSoilOptions sphere;
  sphere.radius_m = 20.0;
  EXPECT_DOUBLE_EQ(border_depth_m(sphere, Eigen::Vector3d(3.0, 4.0, 0.0)), 15.0);
  EXPECT_DOUBLE_EQ(border_depth_m(sphere, Eigen::Vector3d(0.0, 0.0, -12.0)), 8.0);
  FeSoilOptions box;
  box.geometry = FeSoilOptions::Geometry::box;
  box.half_length_m = 10.0;
  box.half_width_m = 6.0;
  box.depth_m = 8.0;
  box.symmetric_y = true;
  EXPECT_DOUBLE_EQ(border_depth_m(box, Eigen::Vector3d(0.0, 0.5, 0.0)), 5.5);   // y = W nearest
  EXPECT_DOUBLE_EQ(border_depth_m(box, Eigen::Vector3d(9.0, 1.0, -1.0)), 1.0);  // x = L
  EXPECT_DOUBLE_EQ(border_depth_m(box, Eigen::Vector3d(0.0, 1.0, -7.5)), 0.5);  // the bottom
  box.symmetric_y = false;
  EXPECT_DOUBLE_EQ(border_depth_m(box, Eigen::Vector3d(0.0, -5.0, 0.0)), 1.0);  // y = −W
}

TEST(AbsorbingLayer, TheBlockRejectsALayerOnAGmshFileAndAHalfSetLayer) {
  auto errors_of = [](const std::string& text) {
    CaseDocument d = CaseDocument::parse_string(text, "case.toml");
    CaseTable root = d.root();
    (void)read_soil_fe_block(root);
    return ::testing::PrintToString(d.errors());
  };
  const std::string file = errors_of(
      "[soil_fe]\ngeometry = \"file\"\nmesh_file = \"m.msh\"\nabsorbing_layer_thickness_m = 4\n"
      "absorbing_layer_damping_per_s = 100\n");
  EXPECT_NE(file.find("'soil_fe.absorbing_layer_thickness_m'"), std::string::npos) << file;
  EXPECT_NE(file.find("Gmsh file"), std::string::npos) << file;
  const std::string half = errors_of("[soil_fe]\nabsorbing_layer_thickness_m = 4\n");
  EXPECT_NE(half.find("'soil_fe.absorbing_layer_damping_per_s' = 0"), std::string::npos) << half;
  EXPECT_EQ(errors_of("[soil_fe]\nabsorbing_layer_thickness_m = 4\nabsorbing_layer_damping_per_s = 100\n"),
            ::testing::PrintToString(std::vector<std::string>{}));
}

}  // namespace
}  // namespace railvib::soil
