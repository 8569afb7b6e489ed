#include "gradient_probe.hpp"

#include <ceres/gradient_checker.h>

namespace railvib::identification::detail {

GradientProbe probe_gradient(const ceres::CostFunction& function, const std::vector<double>& x,
                             double ridders_relative_initial_step_size, int max_ridders_extrapolations,
                             double relative_precision) {
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = ridders_relative_initial_step_size;
  numeric.max_num_ridders_extrapolations = max_ridders_extrapolations;
  const ceres::GradientChecker checker(
      &function, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
  ceres::GradientChecker::ProbeResults probe;
  const double* blocks[] = {x.data()};
  GradientProbe out;
  out.passed = checker.Probe(blocks, relative_precision, &probe);
  const ceres::Matrix& analytic = probe.jacobians.at(0);
  const ceres::Matrix& numeric_jacobian = probe.numeric_jacobians.at(0);
  out.rows = static_cast<int>(analytic.rows());
  out.cols = static_cast<int>(analytic.cols());
  for (int i = 0; i < out.rows; ++i) {
    for (int j = 0; j < out.cols; ++j) {
      out.jacobian.push_back(analytic(i, j));
      out.numeric_jacobian.push_back(numeric_jacobian(i, j));
    }
  }
  out.max_relative_error = probe.maximum_relative_error;
  if (!out.passed) out.error_log = probe.error_log;
  return out;
}

}  // namespace railvib::identification::detail
