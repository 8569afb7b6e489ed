// The assembled vehicle–track system in second-order form
//   M q̈ + C q̇ + K q = f_g + f_c(q, t) + f_e(t),
// q = [track DOFs | vehicle DOFs], with the contact forces of the moving wheels entering the rail
// through the Hermite shape functions at the contact points x_w(t) = x_w(0) + V t:
//   f_c = Σ_w F_w (e_wheel − N_w),   F_w = F(δ_w),   δ_w = N_w·q + h(x_w) − z_w.
// Also serves track-only runs (no vehicle) under prescribed point loads f_e (receptance checks).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "railvib/vehicle_track/contact.hpp"
#include "railvib/vehicle_track/model.hpp"
#include "railvib/vehicle_track/rail_profile.hpp"
#include "railvib/vehicle_track/track_structure.hpp"

namespace railvib::vehicle_track {

/// A prescribed vertical force on the rail at a fixed point, positive downward.
struct PointLoad {
  double x_m = 0.0;
  std::function<double(double)> force_n_of_time;  ///< F(t) [N]
};

/// The state of one wheel–rail contact.
struct ContactState {
  RailPoint point;
  double x_m = 0.0;
  double approach_m = 0.0;
  ContactForce force;
};

class CoupledSystem {
 public:
  /// The vehicle running on the track over the defect.
  explicit CoupledSystem(const TrackCase& track_case);
  /// The track alone under prescribed point loads.
  CoupledSystem(const TrackModel& track, std::vector<PointLoad> loads);

  [[nodiscard]] int dof_count() const { return dof_count_; }
  [[nodiscard]] bool has_vehicle() const { return has_vehicle_; }
  [[nodiscard]] int vehicle_dof(int local) const { return track_.dof_count() + local; }
  [[nodiscard]] const TrackStructure& track() const { return track_; }
  /// The vehicle (meaningful only when has_vehicle()).
  [[nodiscard]] const VehicleModel& vehicle() const { return vehicle_; }
  [[nodiscard]] const SparseMatrix& mass() const { return mass_; }
  [[nodiscard]] const SparseMatrix& damping() const { return damping_; }
  [[nodiscard]] const SparseMatrix& stiffness() const { return stiffness_; }
  [[nodiscard]] const std::array<double, 2>& static_wheel_loads_n() const { return static_loads_n_; }
  [[nodiscard]] const std::array<WheelRailContact, 2>& contact_laws() const { return *contacts_; }
  [[nodiscard]] const RailProfile& profile() const { return *profile_; }

  /// x of wheel w (0 front, 1 rear) at time t [m].
  [[nodiscard]] double wheel_x_m(int wheel, double t) const;
  [[nodiscard]] ContactState contact_state(int wheel, const Eigen::VectorXd& q, double t) const;

  /// External forces f_g + f_c(q, t) + f_e(t) [N].
  void external_forces(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                       Eigen::Ref<Eigen::VectorXd> f) const;

  /// Contact stiffness contributions to −∂f/∂q: calls add(row, col, value) for each entry.
  void for_each_contact_stiffness(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const std::function<void(int, int, double)>& add) const;
  /// Every (row, col) the contact stiffness may touch for t in [0, t_end] (the Jacobian pattern).
  void for_each_contact_pattern_entry(double t_end, const std::function<void(int, int)>& add) const;

  /// Static equilibrium K q = f_g + f_c(q, t) + f_e(t) with the loads where they are at t,
  /// by Newton's method. Throws NumericalError when it does not converge.
  [[nodiscard]] Eigen::VectorXd static_equilibrium(double t) const;

  /// Mechanical energy T + V [J]: kinetic, elastic, gravity and contact. Constant in an
  /// undamped run with V = 0 and no point loads (the conservation check).
  [[nodiscard]] double energy_j(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;

 private:
  void assemble(const VehicleModel* vehicle);

  TrackStructure track_;
  bool has_vehicle_ = false;
  VehicleModel vehicle_;
  std::optional<std::array<WheelRailContact, 2>> contacts_;
  std::optional<RailProfile> profile_;
  std::array<double, 2> static_loads_n_{0.0, 0.0};
  std::vector<PointLoad> loads_;
  std::vector<RailPoint> load_points_;
  int dof_count_ = 0;
  Eigen::VectorXd gravity_n_;
  SparseMatrix mass_, damping_, stiffness_;
};

}  // namespace railvib::vehicle_track
