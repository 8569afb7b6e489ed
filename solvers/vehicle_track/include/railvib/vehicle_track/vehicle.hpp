// Linear multibody model of one T2000 end bogie on the modelled rail.
//
// Degrees of freedom (z up, θ positive when the front end rises):
//   0 z_c  carbody bounce            M_c/2
//   1 z_b  bogie bounce              M_b/2
//   2 θ_b  bogie pitch               J_b/2
//   3 z_1  front wheel (with motor)  (m_1 + m_mot)/2
//   4 z_2  rear wheel                m_2/2
// Springs (halved for one rail): secondary k_2 between carbody and bogie centre; primary k_1
// between the bogie at ±L_b/2 and each wheel. Each spring between coordinates a·q and b·q adds
// k (a − b)(a − b)ᵀ to K (docs/theory.md §1).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

inline constexpr int kVehicleDofs = 5;
enum VehicleDof : int { kCarbody = 0, kBogie = 1, kPitch = 2, kFrontWheel = 3, kRearWheel = 4 };

struct VehicleMatrices {
  Eigen::Matrix<double, 5, 5> mass;
  Eigen::Matrix<double, 5, 5> damping;
  Eigen::Matrix<double, 5, 5> stiffness;
  Eigen::Matrix<double, 5, 1> gravity_force_n;  ///< −m g on each translational DOF [N]
};

/// Matrices of the half vehicle carried by the modelled rail.
[[nodiscard]] VehicleMatrices vehicle_matrices(const VehicleModel& vehicle);

/// Static wheel loads P_0 on the modelled rail [N], {front, rear}, from the statics of the
/// (statically determinate) bogie: P = ((M_c + M_b)/2 + m_axle (+ m_mot)) g / 2.
[[nodiscard]] std::array<double, 2> static_wheel_loads_n(const VehicleModel& vehicle);

/// Undamped natural frequencies [Hz], sorted, of the sprung vehicle with its wheels held by a
/// rigid rail (carbody bounce, bogie bounce, bogie pitch): the generalised eigenproblem
/// K φ = ω² M φ on DOFs 0–2.
[[nodiscard]] std::vector<double> vehicle_modes_hz(const VehicleModel& vehicle);

/// Undamped natural frequencies [Hz], sorted, of the whole vehicle with each wheel on a contact
/// spring k_H[w] to a rigid rail (adds the two wheel-hop modes).
[[nodiscard]] std::vector<double> vehicle_modes_on_contact_springs_hz(
    const VehicleModel& vehicle, const std::array<double, 2>& contact_stiffness_n_per_m);

}  // namespace railvib::vehicle_track
