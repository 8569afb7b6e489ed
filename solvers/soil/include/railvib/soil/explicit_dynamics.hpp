// Explicit central differences for M ü + C u̇ + K u = f with lumped M, the Lysmer–Kuhlemeyer
// dashpots of the truncation boundary in C (3 × 3 per boundary node) and K applied by
// ElasticOperator. Velocities live at half steps:
//   (M/Δt + C/2) v^{n+½} = (M/Δt − C/2) v^{n−½} + fⁿ − K uⁿ,   u^{n+1} = uⁿ + Δt v^{n+½},
// (reference/infinite-elements-and-boundaries.md §2.3: the 3 × 3 solve is per boundary node and
// the dashpot never limits stability). The discrete energy
//   Eⁿ = ½ (v^{n−½})ᵀ M v^{n+½} + ½ (uⁿ)ᵀ K uⁿ
// satisfies Eⁿ − E⁰ = Wⁿ − Dⁿ exactly (to rounding), with the input work and the dashpot loss
//   Wⁿ = Σ_{m<=n} Δt v̄ₘ·fₘ − ½Δt (f₀·v^{−½} + fₙ·v^{n+½}),
//   Dⁿ = Σ_{m<=n} Δt v̄ₘᵀ C v̄ₘ − ½Δt ((C v̄₀)·v^{−½} + (C v̄ₙ)·v^{n+½}),   v̄ₘ = (v^{m−½} + v^{m+½})/2
// (the end terms come from summing Eⁿ⁺¹ − Eⁿ = ½Δt v^{n+½}·(fₙ + fₙ₊₁ − C(v̄ₙ + v̄ₙ₊₁)) by parts).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/infinite_elements.hpp"
#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

/// Per boundary node, C_a = Σ_faces (A/4) ρ [c_P n nᵀ + c_S (I − n nᵀ)] (row-sum lumped face
/// dashpots; c_P, c_S of the layer behind each face).
struct Dashpots {
  std::vector<std::int32_t> nodes;
  std::vector<Eigen::Matrix3d> damping_n_s_per_m;
};

[[nodiscard]] Dashpots lysmer_dashpots(const Mesh& mesh, const std::vector<SoilLayer>& profile);

/// Rayleigh damping C = a M + b K with ζ(ω) = a/(2ω) + bω/2 fitted by least squares to a
/// constant ratio β on 32 log-spaced frequencies of [f₁, f₂] (the hysteretic β of a layer over
/// the analysed band); `worst_ratio` is the largest |ζ/β − 1| on that band.
struct RayleighCoefficients {
  double a_per_s = 0.0, b_s = 0.0, worst_ratio = 0.0;
};
[[nodiscard]] RayleighCoefficients rayleigh_for_damping_ratio(double beta, double f1_hz, double f2_hz);

/// The stability limit of central differences with the stiffness-proportional term lagged:
/// Δt <= (2/ω_max)(√(1 + ξ²) − ξ), ξ = b ω_max / 2 (Belytschko, Liu & Moran 2000, §6.2).
[[nodiscard]] double damped_time_step_limit_s(double undamped_limit_s, double b_max_s);

/// The stability limit 2/ω_max of central differences, ω_max² the largest eigenvalue of M⁻¹K
/// found by power iteration (a lower bound of ω_max² that converges from below: callers scale
/// the result by a safety factor < 1).
[[nodiscard]] double critical_time_step_s(const ElasticOperator& stiffness, int iterations = 200);

class CentralDifference {
 public:
  /// `dashpots` may be empty (a free or closed domain).
  CentralDifference(const ElasticOperator& stiffness, Dashpots dashpots, double time_step_s);

  /// Advances one step under the nodal forces fⁿ [N] (3 × nodes) at t_n.
  void step(const Eigen::VectorXd& force_n);

  [[nodiscard]] double time_s() const { return time_s_; }
  [[nodiscard]] double time_step_s() const { return dt_; }
  [[nodiscard]] long steps() const { return steps_; }
  /// uⁿ after the last step [m].
  [[nodiscard]] const Eigen::VectorXd& displacement() const { return u_; }
  /// v^{n+½}, the velocity of the last step [m/s].
  [[nodiscard]] const Eigen::VectorXd& velocity() const { return v_; }
  /// Rayleigh damping: a M per DOF (`mass_damping`, from ElasticOperator::layer_weighted_mass)
  /// treated like the dashpots (averaged over the step), and b K per layer lagged (K applied to
  /// uⁿ + b v^{n−½}). The time step must respect damped_time_step_limit_s. With it the energy Eⁿ
  /// is no longer tracked exactly (its strain part includes the damping force).
  void set_rayleigh_damping(const Eigen::VectorXd& mass_damping, std::vector<double> b_per_layer);

  /// DOFs held at zero (symmetry rollers): their velocity and displacement stay 0.
  void set_fixed_dofs(std::vector<Eigen::Index> dofs) {
    RAILVIB_VERIFY(!boundary_, "set the fixed DOFs before the implicit boundary stiffness");
    fixed_ = std::move(dofs);
  }

  /// The condensed infinite elements K_b of the truncation faces (infinite_elements.hpp),
  /// treated implicitly on the boundary nodes instead of inside K (which would cut the stable
  /// step by 2–4: the elements are stiff for short waves along the border). The boundary DOFs
  /// then solve, with M' = M/Δt + ½ a M + ½ C,
  ///   (M' + Δt K_b) v^{n+½} = (M/Δt − ½ a M − ½ C) v^{n−½} + fⁿ − K uⁿ − K_b uⁿ,
  /// i.e. K_b acts on u^{n+1} = uⁿ + Δt v^{n+½}: one sparse Cholesky factorisation (at the first
  /// step), one solve per step. For one DOF the recurrence m' u^{n+1} − (m' + m − Δt² k) uⁿ +
  /// m u^{n−1} = 0 (m' = m + Δt² k_b, k = k_i + k_b) has root product m/m' <= 1 and is stable for
  /// Δt² (k_i − k_b) < 4m: the boundary stiffness never lowers the explicit limit. Its static
  /// part is exact (at rest K u + K_b u = f); the Δt K_b term adds a dissipation that vanishes
  /// like (ωΔt)² at low frequency. Eⁿ then includes ½ uᵀK_b u but is no longer balanced exactly.
  /// Call after set_fixed_dofs and set_rayleigh_damping.
  void set_implicit_boundary_stiffness(const Mesh& mesh, const std::vector<FaceStiffness>& faces);

  /// Sets u⁰ and v^{−½} (before the first step).
  void set_state(const Eigen::VectorXd& displacement, const Eigen::VectorXd& velocity);

  /// Eⁿ, E⁰, W, D of the file comment [J] (Eⁿ of the last completed step).
  [[nodiscard]] double energy_j() const { return energy_; }
  [[nodiscard]] double initial_energy_j() const { return initial_energy_; }
  [[nodiscard]] double work_j() const { return work_; }
  [[nodiscard]] double dissipated_j() const { return dissipated_; }

 private:
  const ElasticOperator& k_;
  Dashpots dashpots_;
  std::vector<Eigen::Matrix3d> update_old_, update_force_;  ///< per dashpot node
  double dt_;
  double time_s_ = 0.0;
  long steps_ = 0;
  Eigen::VectorXd u_, v_, v_old_, f_int_, inverse_mass_;
  std::vector<Eigen::Index> fixed_;
  /// Implicit boundary (set_implicit_boundary_stiffness): its DOFs, K_b on them, the factor of
  /// the left-hand side and the per-DOF right-hand-side coefficient of v^{n−½} (plus −½ C).
  struct ImplicitBoundary;
  std::shared_ptr<ImplicitBoundary> boundary_;
  void update_implicit_boundary(const Eigen::VectorXd& force, double& strain);
  Eigen::VectorXd mass_damping_;                                 ///< a M per DOF (empty: none)
  std::vector<double> b_per_layer_;                              ///< b per layer (empty: none)
  Eigen::VectorXd update_interior_old_, update_interior_force_;  ///< per DOF with a M
  double energy_ = 0.0, work_ = 0.0, dissipated_ = 0.0, initial_scale_ = 0.0, initial_energy_ = 0.0;
  double work_sum_ = 0.0, dissipated_sum_ = 0.0, work_start_ = 0.0, dissipated_start_ = 0.0;
};

}  // namespace railvib::soil
