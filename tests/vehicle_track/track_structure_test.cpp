// Exactness checks of the track FE model: Hermite interpolation, mass, rigid-body modes.
#include <cmath>

#include "railvib/common/errors.hpp"
#include "railvib/vehicle_track/track_structure.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

using railvib::test::is_close;
// Sums of a few hundred terms of size ~1e8: rounding stays below 1e-12 relative.
constexpr double kRoundoff = 1e-12;

TEST(HermiteShape, InterpolatesCubicsExactly) {
  const double h = 0.15;
  auto f = [](double x) { return 0.3 - 1.2 * x + 2.5 * x * x - 4.0 * x * x * x; };
  auto df = [](double x) { return -1.2 + 5.0 * x - 12.0 * x * x; };
  const double x0 = 0.4;
  for (double xi : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    const auto n = hermite_shape(xi, h);
    const double w = n[0] * f(x0) + n[1] * df(x0) + n[2] * f(x0 + h) + n[3] * df(x0 + h);
    EXPECT_TRUE(is_close(w, f(x0 + xi * h), 1e-14, 1e-15)) << "xi " << xi;
  }
}

TEST(TrackStructure, MassOfARigidTranslationIsRailPlusSleepers) {
  TrackModel model;
  model.sleeper_count = 21;
  const TrackStructure track(model);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(track.dof_count());
  for (int j = 0; j < track.rail_node_count(); ++j) u[TrackStructure::rail_deflection_dof(j)] = 1.0;
  for (int k = 0; k < model.sleeper_count; ++k) u[track.sleeper_dof(k)] = 1.0;
  const double rail_length = (model.sleeper_count - 1) * model.sleeper_spacing_m;
  const double expected =
      model.rail_mass_per_length_kg_per_m * rail_length + model.sleeper_count * model.sleeper_mass_kg;
  EXPECT_TRUE(is_close(u.dot(track.mass() * u), expected, kRoundoff, 0.0));
}

TEST(TrackStructure, RigidTiltStrainsOnlyTheBallast) {
  // w = a + b x on rail and sleepers: no bending, no pad strain; energy Σ k_b (a + b x_k)².
  TrackModel model;
  model.sleeper_count = 15;
  const TrackStructure track(model);
  const double a = 1e-3, b = 2e-4;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(track.dof_count());
  for (int j = 0; j < track.rail_node_count(); ++j) {
    u[2 * j] = a + b * track.rail_node_x_m(j);
    u[2 * j + 1] = b;
  }
  double expected = 0.0;
  for (int k = 0; k < model.sleeper_count; ++k) {
    const double w = a + b * model.sleeper_x_m(k);
    u[track.sleeper_dof(k)] = w;
    expected += model.ballast_stiffness_n_per_m * w * w;
  }
  EXPECT_TRUE(is_close(u.dot(track.stiffness() * u), expected, 1e-10, 0.0));
  // Control: a curvature w = c x² must strain the rail and so break the identity.
  for (int j = 0; j < track.rail_node_count(); ++j) {
    const double x = track.rail_node_x_m(j);
    u[2 * j] += 1e-4 * x * x;
    u[2 * j + 1] += 2e-4 * x;
  }
  EXPECT_FALSE(is_close(u.dot(track.stiffness() * u), expected, 1e-3, 0.0));
}

TEST(TrackStructure, MatricesAreSymmetric) {
  const TrackStructure track(TrackModel{});
  for (const SparseMatrix* m : {&track.mass(), &track.damping(), &track.stiffness()}) {
    const SparseMatrix difference = *m - SparseMatrix(m->transpose());
    EXPECT_LE(difference.norm(), kRoundoff * m->norm());
  }
}

TEST(TrackStructure, LocatesPointsAndRejectsPointsOffTheRail) {
  const TrackStructure track(TrackModel{});
  const RailPoint p = track.locate(0.5 * track.element_length_m());
  EXPECT_EQ(p.element, track.rail_node_at_sleeper(50));  // the centre sleeper is at x = 0
  EXPECT_TRUE(is_close(p.xi, 0.5, 1e-12, 0.0));
  EXPECT_THROW((void)track.locate(track.rail_end_x_m() + 0.1), InvalidInput);
}

}  // namespace
}  // namespace railvib::vehicle_track
