// ceres::GradientChecker behind a boundary of plain vectors.
//
// GradientChecker::ProbeResults holds Eigen matrices that Debian's Ceres library allocates. Eigen's
// heap alignment follows the instruction set a translation unit is built for (16 bytes for
// generic x86-64, 64 with AVX-512), so a railvib unit built for the machine (RAILVIB_ARCH=native)
// must not free them: this unit is built for generic x86-64, like the library, and hands the
// results over as std::vector (identification/CMakeLists.txt sets its flags).
#pragma once

#include <ceres/cost_function.h>

#include <string>
#include <vector>

namespace railvib::identification::detail {

struct GradientProbe {
  int rows = 0, cols = 0;
  std::vector<double> jacobian;          ///< the cost function's, row-major rows × cols
  std::vector<double> numeric_jacobian;  ///< GradientChecker's (Ridders), row-major
  double max_relative_error = 0.0;
  bool passed = false;
  std::string error_log;  ///< when it did not pass
};

/// Probes `function` (one parameter block) at `x` with Ridders' differences from an initial step
/// of `ridders_relative_initial_step_size` × |x| and `max_ridders_extrapolations` halvings.
[[nodiscard]] GradientProbe probe_gradient(const ceres::CostFunction& function, const std::vector<double>& x,
                                           double ridders_relative_initial_step_size,
                                           int max_ridders_extrapolations, double relative_precision);

}  // namespace railvib::identification::detail
