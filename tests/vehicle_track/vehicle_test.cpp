// The vehicle's undamped modes from the model's matrices against the hand-derived closed form
// (docs/theory.md §1), and its statics.
#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "railvib/vehicle_track/vehicle.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

using railvib::test::is_close;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Bounce modes with the wheels held: the roots ω² of
///   M_c M_b ω⁴ − (k_2 M_b + (k_2 + 2 k_1) M_c) ω² + 2 k_1 k_2 = 0.
std::array<double, 2> closed_form_bounce_hz(const VehicleModel& v) {
  const double mc = v.carbody_mass_kg, mb = v.bogie_mass_kg;
  const double k1 = v.primary_stiffness_n_per_m, k2 = v.secondary_stiffness_n_per_m;
  const double a = mc * mb;
  const double b = k2 * mb + (k2 + 2.0 * k1) * mc;
  const double c = 2.0 * k1 * k2;
  const double root = std::sqrt(b * b - 4.0 * a * c);
  return {std::sqrt((b - root) / (2.0 * a)) / kTwoPi, std::sqrt((b + root) / (2.0 * a)) / kTwoPi};
}

/// Pitch with the wheels held: J ω² = 2 k_1 (L/2)².
double closed_form_pitch_hz(const VehicleModel& v, double lever_arm_m) {
  return std::sqrt(2.0 * v.primary_stiffness_n_per_m * lever_arm_m * lever_arm_m /
                   v.bogie_pitch_inertia_kg_m2) /
         kTwoPi;
}

// The eigen-solution and the quadratic's roots differ only by rounding: 1e-10 relative.
constexpr double kEigenTolerance = 1e-10;

TEST(VehicleModes, MatchClosedFormForBounceAndPitch) {
  for (double k1 : {5e6, 1.343e7, 3e7}) {
    VehicleModel v;
    v.primary_stiffness_n_per_m = k1;
    const auto modes = vehicle_modes_hz(v);
    ASSERT_EQ(modes.size(), 3u);
    const auto bounce = closed_form_bounce_hz(v);
    const double pitch = closed_form_pitch_hz(v, 0.5 * v.wheelbase_m);
    std::vector<double> expected{bounce[0], bounce[1], pitch};
    std::sort(expected.begin(), expected.end());
    for (int i = 0; i < 3; ++i)
      EXPECT_TRUE(is_close(modes[i], expected[i], kEigenTolerance, 0.0)) << "mode " << i;
  }
}

TEST(VehicleModes, ShippedDatasetGivesReportedBounceAndPitch) {
  // K2009 reports 1.7 Hz (bounce) and 26.5 Hz (pitch); the issue asks for 1 %.
  const auto modes = vehicle_modes_hz(VehicleModel{});
  EXPECT_TRUE(is_close(modes.front(), 1.7, 0.01, 0.0));
  EXPECT_TRUE(is_close(modes.back(), 26.5, 0.01, 0.0));
}

TEST(VehicleModes, ControlWrongLeverArmIsDetected) {
  // A pitch formula with the whole wheelbase as lever arm (a factor 2 wrong) must not match.
  const VehicleModel v;
  const auto modes = vehicle_modes_hz(v);
  EXPECT_FALSE(is_close(modes.back(), closed_form_pitch_hz(v, v.wheelbase_m), 0.01, 0.0));
}

TEST(VehicleModes, ContactSpringsAddTwoWheelHopModes) {
  const VehicleModel v;
  const auto held = vehicle_modes_hz(v);
  const auto free = vehicle_modes_on_contact_springs_hz(v, {9e8, 9e8});
  ASSERT_EQ(free.size(), 5u);
  // Stiff contact springs barely move the sprung modes (< 1 %); the wheel-hop modes lie near
  // √(k_H / m_wheel) of each wheel on the half vehicle.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(is_close(free[i], held[i], 0.01, 0.0));
  const double rear_hop = std::sqrt(9e8 / (0.5 * v.rear_axle_mass_kg)) / kTwoPi;
  EXPECT_TRUE(is_close(free[4], rear_hop, 0.1, 0.0));
}

TEST(VehicleStatics, WheelLoadsBalanceTheWeightAndTheMatrices) {
  const VehicleModel v;
  const auto loads = static_wheel_loads_n(v);
  const double weight = v.gravity_m_per_s2 * (v.carbody_mass_kg + v.bogie_mass_kg + v.front_axle_mass_kg +
                                              v.rear_axle_mass_kg + v.motor_mass_kg);
  EXPECT_TRUE(is_close(2.0 * (loads[0] + loads[1]), weight, 1e-14, 0.0));
  // Independent check with the matrices: hold the wheels, solve the sprung part under gravity,
  // the wheel load is the primary spring force plus the wheel's weight.
  const VehicleMatrices m = vehicle_matrices(v);
  const Eigen::Vector3d q = m.stiffness.topLeftCorner<3, 3>().ldlt().solve(m.gravity_force_n.head<3>());
  Eigen::Matrix<double, 5, 1> full = Eigen::Matrix<double, 5, 1>::Zero();
  full.head<3>() = q;
  // Wheel equilibrium: rail reaction R − (K q)_w + f_g,w = 0.
  const Eigen::Matrix<double, 5, 1> elastic = m.stiffness * full;
  EXPECT_TRUE(is_close(elastic[kFrontWheel] - m.gravity_force_n[kFrontWheel], loads[0], 1e-10, 0.0));
  EXPECT_TRUE(is_close(elastic[kRearWheel] - m.gravity_force_n[kRearWheel], loads[1], 1e-10, 0.0));
}

TEST(VehicleMatrices, SymmetricWithRigidBodyModeInBounce) {
  const VehicleMatrices m = vehicle_matrices(VehicleModel{});
  EXPECT_TRUE(m.stiffness.isApprox(m.stiffness.transpose(), 0.0));
  Eigen::Matrix<double, 5, 1> heave;
  heave << 1, 1, 0, 1, 1;  // the whole vehicle moves up: no spring strains
  EXPECT_LT((m.stiffness * heave).norm(), 1e-9 * m.stiffness.norm());
}

}  // namespace
}  // namespace railvib::vehicle_track
