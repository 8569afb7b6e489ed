#include "railvib/vehicle_track/vehicle.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace railvib::vehicle_track {

namespace {

using Vector5 = Eigen::Matrix<double, 5, 1>;

/// Adds a spring (or dashpot) of coefficient k between the coordinates a·q and b·q.
void add_connection(Eigen::Matrix<double, 5, 5>& matrix, double k, const Vector5& relative) {
  // k (r_i r_j) entry by entry: the product r_i r_j is the same for (i, j) and (j, i), so the
  // matrix stays exactly symmetric however the compiler fuses the multiply and the add.
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) matrix(i, j) += k * (relative[i] * relative[j]);
  }
}

std::vector<double> frequencies_hz(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  std::vector<double> f;
  for (int i = 0; i < solver.eigenvalues().size(); ++i) {
    f.push_back(std::sqrt(std::max(0.0, solver.eigenvalues()[i])) / (2.0 * std::numbers::pi));
  }
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

VehicleMatrices vehicle_matrices(const VehicleModel& v) {
  constexpr double kShare = 0.5;  // the modelled rail carries half of the vehicle
  VehicleMatrices m;
  m.mass.setZero();
  m.mass.diagonal() << v.carbody_mass_kg, v.bogie_mass_kg, v.bogie_pitch_inertia_kg_m2,
      v.front_axle_mass_kg + v.motor_mass_kg, v.rear_axle_mass_kg;
  m.mass *= kShare;

  const double half_base = 0.5 * v.wheelbase_m;
  Vector5 secondary = Vector5::Zero();
  secondary[kCarbody] = 1.0;
  secondary[kBogie] = -1.0;
  Vector5 front = Vector5::Zero();  // elongation of the front primary spring: z_b + θ L/2 − z_1
  front[kBogie] = 1.0;
  front[kPitch] = half_base;
  front[kFrontWheel] = -1.0;
  Vector5 rear = Vector5::Zero();  // z_b − θ L/2 − z_2
  rear[kBogie] = 1.0;
  rear[kPitch] = -half_base;
  rear[kRearWheel] = -1.0;

  m.stiffness.setZero();
  add_connection(m.stiffness, kShare * v.secondary_stiffness_n_per_m, secondary);
  add_connection(m.stiffness, kShare * v.primary_stiffness_n_per_m, front);
  add_connection(m.stiffness, kShare * v.primary_stiffness_n_per_m, rear);
  m.damping.setZero();
  add_connection(m.damping, kShare * v.secondary_damping_n_s_per_m, secondary);
  add_connection(m.damping, kShare * v.primary_damping_n_s_per_m, front);
  add_connection(m.damping, kShare * v.primary_damping_n_s_per_m, rear);

  m.gravity_force_n = -v.gravity_m_per_s2 * m.mass.diagonal();
  m.gravity_force_n[kPitch] = 0.0;
  return m;
}

std::array<double, 2> static_wheel_loads_n(const VehicleModel& v) {
  const double sprung_per_axle = 0.5 * (v.carbody_mass_kg + v.bogie_mass_kg);
  const double g = v.gravity_m_per_s2;
  return {0.5 * g * (sprung_per_axle + v.front_axle_mass_kg + v.motor_mass_kg),
          0.5 * g * (sprung_per_axle + v.rear_axle_mass_kg)};
}

std::vector<double> vehicle_modes_hz(const VehicleModel& v) {
  const VehicleMatrices m = vehicle_matrices(v);
  return frequencies_hz(m.stiffness.topLeftCorner<3, 3>(), m.mass.topLeftCorner<3, 3>());
}

std::vector<double> vehicle_modes_on_contact_springs_hz(const VehicleModel& v,
                                                        const std::array<double, 2>& k_contact) {
  const VehicleMatrices m = vehicle_matrices(v);
  Eigen::MatrixXd k = m.stiffness;
  k(kFrontWheel, kFrontWheel) += k_contact[0];
  k(kRearWheel, kRearWheel) += k_contact[1];
  return frequencies_hz(k, m.mass);
}

}  // namespace railvib::vehicle_track
