// Finite-element model of the ballasted track (one rail):
//   Euler–Bernoulli rail, 2-node Hermite elements (w, θ = dw/dx per node), N_n per span,
//   consistent mass m_r h/420 [...] and stiffness EI/h³ [...] (docs/theory.md §2), rail damping
//   (2 ζ_r / ω_pp) times the rail stiffness;
//   at each sleeper: railpad (k_p, c_p) from the rail node to the sleeper mass m_s, ballast
//   (k_b, c_b) from the sleeper to a rigid base. The rail ends at the first and last sleeper
//   and is free there.
// Displacements are measured from the track's equilibrium under its own weight (so the track's
// self-weight never appears). DOF numbering: rail node j → w at 2j, θ at 2j+1; sleeper k → 2 N_r + k.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>

#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// A point of the rail and the Hermite interpolation of w there: w(x) = Σ shape[i] q[dofs[i]].
struct RailPoint {
  int element = 0;
  double xi = 0.0;  ///< local coordinate in [0, 1]
  std::array<int, 4> dofs{};
  std::array<double, 4> shape{};
};

/// Cubic Hermite shape functions of an element of length h at ξ ∈ [0, 1].
[[nodiscard]] std::array<double, 4> hermite_shape(double xi, double length_m);

class TrackStructure {
 public:
  explicit TrackStructure(const TrackModel& model);

  [[nodiscard]] const TrackModel& model() const { return model_; }
  [[nodiscard]] int dof_count() const { return 2 * rail_node_count_ + model_.sleeper_count; }
  [[nodiscard]] int rail_node_count() const { return rail_node_count_; }
  [[nodiscard]] int element_count() const { return rail_node_count_ - 1; }
  [[nodiscard]] double element_length_m() const { return element_length_m_; }
  [[nodiscard]] double rail_start_x_m() const { return model_.sleeper_x_m(0); }
  [[nodiscard]] double rail_end_x_m() const { return model_.sleeper_x_m(model_.sleeper_count - 1); }
  [[nodiscard]] double rail_node_x_m(int node) const { return rail_start_x_m() + node * element_length_m_; }
  [[nodiscard]] static int rail_deflection_dof(int node) { return 2 * node; }
  [[nodiscard]] int rail_node_at_sleeper(int sleeper) const { return sleeper * model_.elements_per_span; }
  [[nodiscard]] int sleeper_dof(int sleeper) const { return 2 * rail_node_count_ + sleeper; }

  /// The rail point at x; throws InvalidInput when x is off the rail.
  [[nodiscard]] RailPoint locate(double x_m) const;

  [[nodiscard]] const SparseMatrix& mass() const { return mass_; }
  [[nodiscard]] const SparseMatrix& damping() const { return damping_; }
  [[nodiscard]] const SparseMatrix& stiffness() const { return stiffness_; }

  /// Force of every sleeper on the soil, positive downward [N]:
  /// f_k = −n_rails (k_b q_k + c_b q̇_k), with q the sleeper displacement (z up).
  [[nodiscard]] Eigen::VectorXd sleeper_forces_n(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;

 private:
  TrackModel model_;
  int rail_node_count_ = 0;
  double element_length_m_ = 0.0;
  SparseMatrix mass_, damping_, stiffness_;
};

}  // namespace railvib::vehicle_track
