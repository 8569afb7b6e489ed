// Time integration of the coupled system with SUNDIALS IDA (variable-order, variable-step BDF)
// in residual form, y = [q; v]:
//   F₁ = q̇ − v = 0
//   F₂ = M v̇ + C v + K q − f(q, t) = 0
// with the sparse Jacobian ∂F/∂y + c_j ∂F/∂ẏ = [[c_j I, −I], [K + K_c, C + c_j M]] solved by
// KLU. The run starts from static equilibrium, with the quasi-static velocities of the moving
// loads when asked (no start-up transient) and consistent accelerations M⁻¹(f − C v − K q).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "railvib/vehicle_track/coupled_system.hpp"
#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

struct IntegrationSummary {
  long steps = 0;
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  double last_step_s = 0.0;
  double max_step_s = 0.0;         ///< the largest internal step allowed outside the defect windows
  double defect_max_step_s = 0.0;  ///< … and within them
  double wall_time_s = 0.0;
  [[nodiscard]] std::string brief_report() const;
};

/// Called at t = 0 and at every output time with displacements, velocities, accelerations.
using OutputObserver = std::function<void(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                          const Eigen::VectorXd& a)>;

/// The largest internal step: small while a wheel crosses the defect (so that no step jumps
/// over it), larger elsewhere.
struct StepLimits {
  double default_s = 1e-3;                                  ///< outside the defect windows [s]
  double defect_s = 1e-3;                                   ///< inside them [s]
  std::vector<std::pair<double, double>> defect_windows_s;  ///< [t_begin, t_end] per wheel

  /// The limit for an output interval [t0, t1].
  [[nodiscard]] double limit_s(double t0, double t1) const;
};

/// Step limits for this system: with options.max_step_s > 0 that value everywhere (it also
/// caps the defect limit); otherwise min(1 ms, d/(20 V)) outside and the shortest defect feature
/// / (4 V) while a wheel is within one feature length of the defect.
[[nodiscard]] StepLimits step_limits(const CoupledSystem& system, const IntegrationOptions& options);

/// Integrates from t = 0 to options.duration_s. `initial_q`/`initial_v` override the static
/// start (used by the energy check). Throws NumericalError, saying what to change, when IDA fails.
IntegrationSummary integrate(const CoupledSystem& system, const IntegrationOptions& options,
                             const StepLimits& limits, const OutputObserver& observer,
                             const Eigen::VectorXd* initial_q = nullptr,
                             const Eigen::VectorXd* initial_v = nullptr);

}  // namespace railvib::vehicle_track
