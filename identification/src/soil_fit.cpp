// Soil calibration from falling-weight PPV (see soil_fit.hpp for the model, the fit and its
// diagnostics).
#include "railvib/identification/soil_fit.hpp"
#include "railvib/common/timing.hpp"

#include "gradient_probe.hpp"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/halfspace/surface_response.hpp"

namespace railvib::identification {

namespace {

using Clock = std::chrono::steady_clock;

using namespace detail;  // NOLINT(google-build-using-namespace): the model's input rules

/// The initial search: the thickness grid spans start × 2^(k/kThicknessSteps), |k| <=
/// kThicknessSteps (a factor 2 each way in steps of 2^(1/5) = 15 %: the basin of the truth is
/// about ±10 % wide in h₁, measured); the modulus of the halfspace start × 2^(k/2), |k| <= 2;
/// short Levenberg–Marquardt runs of kSearchIterations from the kSearchRefinements best grid points
/// that are not grid neighbours of each other (from the level-fitted start without a grid).
constexpr int kThicknessSteps = 5;
constexpr std::size_t kSearchRefinements = 4;
constexpr int kSearchIterations = 4;
/// The ends of the search fitted to convergence besides the best: those within this factor of
/// its Σ r² (the h₁–E₂ valley holds more than one basin, and four short runs do not rank them).
constexpr double kRivalCostFactor = 3.0;
/// A rival that starts within this distance (max norm in x = ln p: 2 % in every parameter) of the
/// end of a fit already made is that fit's basin; it is not fitted again.
constexpr double kSamePointLn = 0.02;

/// The secant covariance: central-difference steps of kSecantStepSigmas σ_j (the half-width of the
/// reported ±2σ interval), at most kMaxSecantStep (25 % in a parameter).
constexpr double kSecantStepSigmas = 2.0;
constexpr double kMaxSecantStep = 0.25;
/// The profile of the cost (profile_intervals): probes per side, Gauss–Newton steps of the other
/// parameters per probe, the largest growth of the probe's distance from one probe to the next,
/// and the fall of Σ r² below the minimum, as a fraction of the interval's threshold, that counts
/// as a better minimum (and restarts the fit from there, at most kProfileRestarts times).
constexpr int kProfileProbes = 3;
constexpr int kProfileIterations = 3;
constexpr double kProfileGrowth = 2.0;
constexpr double kBetterMinimumFraction = 0.05;
constexpr int kProfileRestarts = 2;
/// The rise of Σ r² that bounds the reported interval, in units of σ² (s² when σ is estimated):
/// Δχ² = 4, the ±2σ interval of one parameter in the linear case.
constexpr double kProfileDeltaChiSquare = 4.0;

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

/// The regularised upper incomplete gamma function Q(a, x) = Γ(a, x)/Γ(a) (series below
/// x < a + 1, Lentz's continued fraction above; Numerical Recipes §6.2), for a χ² tail
/// probability Q(dof/2, χ²/2).
double upper_incomplete_gamma(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
  constexpr double kEps = 1e-15;
  if (x < a + 1.0) {
    double ap = a, term = 1.0 / a, sum = term;
    for (int n = 0; n < 1000 && std::abs(term) > std::abs(sum) * kEps; ++n) {
      ap += 1.0;
      term *= x / ap;
      sum += term;
    }
    return std::max(0.0, 1.0 - sum * std::exp(log_prefactor));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return std::exp(log_prefactor) * h;
}

/// The value of a parameter in the profile [SI].
double parameter_value(const std::vector<SoilLayer>& profile, SoilParameter p) {
  switch (p) {
    case SoilParameter::top_youngs_modulus:
      return profile.front().youngs_modulus_pa;
    case SoilParameter::top_thickness:
      return profile.front().thickness_m;
    case SoilParameter::halfspace_youngs_modulus:
      return profile.back().youngs_modulus_pa;
    case SoilParameter::damping_factor:
      return 1.0;  // relative to the start profile, whose ratios it scales
    case SoilParameter::top_damping_ratio:
      return profile.front().damping_ratio;
    case SoilParameter::halfspace_damping_ratio:
      return profile.back().damping_ratio;
    default:
      throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(p)));
  }
}

/// Sets a parameter in `profile`, a copy of the start profile (the damping factor scales its
/// ratios).
void set_parameter(std::vector<SoilLayer>& profile, SoilParameter p, double value) {
  switch (p) {
    case SoilParameter::top_youngs_modulus:
      profile.front().youngs_modulus_pa = value;
      return;
    case SoilParameter::top_thickness:
      profile.front().thickness_m = value;
      return;
    case SoilParameter::halfspace_youngs_modulus:
      profile.back().youngs_modulus_pa = value;
      return;
    case SoilParameter::damping_factor:
      for (SoilLayer& s : profile) s.damping_ratio *= value;
      return;
    case SoilParameter::top_damping_ratio:
      profile.front().damping_ratio = value;
      return;
    case SoilParameter::halfspace_damping_ratio:
      profile.back().damping_ratio = value;
      return;
    default:
      throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(p)));
  }
}

/// The bounds of a parameter [SI]; a damping factor's keep every layer's ratio of the start
/// profile within the ratio bounds (the layers with β = 0 stay at 0).
std::pair<double, double> parameter_bounds(const SoilFitOptions& o, SoilParameter p,
                                           const std::vector<SoilLayer>& start) {
  switch (p) {
    case SoilParameter::top_youngs_modulus:
    case SoilParameter::halfspace_youngs_modulus:
      return {o.min_youngs_modulus_pa, o.max_youngs_modulus_pa};
    case SoilParameter::top_thickness:
      return {o.min_thickness_m, o.max_thickness_m};
    case SoilParameter::damping_factor: {
      double lo = 0.0, hi = INFINITY;
      for (const SoilLayer& s : start) {
        if (!(s.damping_ratio > 0.0)) continue;
        lo = std::max(lo, o.min_damping_ratio / s.damping_ratio);
        hi = std::min(hi, o.max_damping_ratio / s.damping_ratio);
      }
      return {lo, hi};
    }
    case SoilParameter::top_damping_ratio:
    case SoilParameter::halfspace_damping_ratio:
      return {o.min_damping_ratio, o.max_damping_ratio};
    default:
      throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(p)));
  }
}

/// Residuals r_i = (ln PPV_model,i − ln PPV_meas,i)/σ of x = ln p, one per observation (row; each
/// forward evaluation gives every row, whatever its component), with the Jacobian by central
/// differences of step h in x: ∂r_i/∂x_j ≈ (r_i(x + h e_j) − r_i(x − h e_j)) / 2h (at h = 1e-2:
/// truncation 0.45 % of max |J|, the model's jumps of ≤ 3e-5 give ≤ 1.5e-3; soil_fit.hpp). The
/// last point and the last point with a Jacobian are cached: Ceres evaluates an accepted step
/// again with the Jacobian, and the covariance and the result evaluate the solution once more.
class PpvResiduals final : public ceres::CostFunction {
 public:
  PpvResiduals(std::vector<SoilLayer> start, const FallingWeightLoad& load,
               std::vector<PpvObservation> observations, const std::vector<double>& ppv_m_per_s,
               const SoilFitOptions& options)
      : profile_(std::move(start)),
        load_(load),
        observations_(std::move(observations)),
        parameters_(options.parameters),
        model_(options.model),
        scale_(options.noise_sigma_ln > 0.0 ? 1.0 / options.noise_sigma_ln : 1.0),
        steps_(options.parameters.size(), options.derivative_step_ln) {
    for (double v : ppv_m_per_s) log_measured_.push_back(std::log(v));
    RAILVIB_VERIFY(model_.band_limit_hz > 0.0, "the fit's model needs its band fixed");
    set_num_residuals(static_cast<int>(observations_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(parameters_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t n = parameters_.size(), m = observations_.size();
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters[0], static_cast<Eigen::Index>(n));
    try {
      const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
      const auto same = [&](const Eigen::VectorXd& y) { return y.size() == x.size() && y == x; };
      const Eigen::VectorXd* r = nullptr;
      if (same(jacobian_x_)) {
        r = &jacobian_residuals_;
      } else {
        if (!same(last_x_)) {
          last_residuals_ = residuals_at(x);
          last_x_ = x;
        }
        r = &last_residuals_;
        if (want_jacobian) {
          jacobian_.resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
          for (std::size_t j = 0; j < n; ++j) {
            Eigen::VectorXd plus = x, minus = x;
            plus[static_cast<Eigen::Index>(j)] += steps_[j];
            minus[static_cast<Eigen::Index>(j)] -= steps_[j];
            jacobian_.col(static_cast<Eigen::Index>(j)) =
                one_sided_ ? Eigen::VectorXd((residuals_at(plus) - last_residuals_) / steps_[j])
                           : Eigen::VectorXd((residuals_at(plus) - residuals_at(minus)) / (2.0 * steps_[j]));
          }
          jacobian_x_ = x;
          jacobian_residuals_ = last_residuals_;
          r = &jacobian_residuals_;
        }
      }
      for (std::size_t i = 0; i < m; ++i) residuals[i] = (*r)[static_cast<Eigen::Index>(i)];
      if (want_jacobian) {
        for (std::size_t i = 0; i < m; ++i) {
          for (std::size_t j = 0; j < n; ++j) {
            jacobians[0][i * n + j] = jacobian_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
          }
        }
      }
      return true;
    } catch (const std::exception& e) {
      last_failure_ = e.what();
      return false;
    }
  }

  /// The profile at x.
  [[nodiscard]] std::vector<SoilLayer> profile_at(const Eigen::VectorXd& x) const {
    std::vector<SoilLayer> p = profile_;
    for (std::size_t j = 0; j < parameters_.size(); ++j) {
      set_parameter(p, parameters_[j], std::exp(x[static_cast<Eigen::Index>(j)]));
    }
    return p;
  }

  [[nodiscard]] int evaluations() const { return evaluations_; }
  [[nodiscard]] double evaluation_time_s() const { return evaluation_time_s_; }
  [[nodiscard]] const std::string& last_failure() const { return last_failure_; }
  [[nodiscard]] const std::vector<SoilParameter>& parameters() const { return parameters_; }
  [[nodiscard]] const std::vector<SoilLayer>& start_profile() const { return profile_; }
  /// The band of the model [Hz]; a raise forgets the cached points.
  [[nodiscard]] double band_limit_hz() const { return model_.band_limit_hz; }
  void set_band_limit_hz(double band_limit_hz) {
    model_.band_limit_hz = band_limit_hz;
    last_x_.resize(0);
    jacobian_x_.resize(0);
  }

  /// Sets the central-difference step of each x_j (forgets the cached Jacobian).
  void set_steps(std::vector<double> steps) {
    if (steps == steps_) return;
    steps_ = std::move(steps);
    jacobian_x_.resize(0);
  }

  /// One-sided differences (r(x + h e_j) − r(x))/h, n + 1 evaluations for a Jacobian instead of
  /// 2n + 1, at a truncation error of O(h) (the initial search's short runs); false: central.
  void set_one_sided(bool one_sided) {
    one_sided_ = one_sided;
    jacobian_x_.resize(0);
  }

  /// r(x) by one forward evaluation (no cache).
  [[nodiscard]] Eigen::VectorXd residuals_at(const Eigen::VectorXd& x) const {
    const auto start = Clock::now();
    const std::vector<double> ppv = falling_weight_ppv(profile_at(x), load_, observations_, model_);
    evaluation_time_s_ += seconds_since(start);
    ++evaluations_;
    Eigen::VectorXd r(static_cast<Eigen::Index>(ppv.size()));
    for (std::size_t i = 0; i < ppv.size(); ++i) {
      if (!positive_finite(ppv[i])) {
        throw NumericalError(fmt::format("model PPV ({}) at {} m is {} m/s",
                                         ppv_component_code(observations_[i].component),
                                         observations_[i].distance_m, ppv[i]));
      }
      r[static_cast<Eigen::Index>(i)] = scale_ * (std::log(ppv[i]) - log_measured_[i]);
    }
    return r;
  }

 private:
  std::vector<SoilLayer> profile_;
  FallingWeightLoad load_;
  std::vector<PpvObservation> observations_;
  std::vector<double> log_measured_;
  std::vector<SoilParameter> parameters_;
  PpvModelOptions model_;
  double scale_ = 1.0;
  std::vector<double> steps_;  ///< central-difference step of each x_j
  bool one_sided_ = false;
  // Cache and statistics (Ceres calls Evaluate from one thread: num_threads = 1): the last point
  // evaluated and the last point with a Jacobian.
  mutable Eigen::VectorXd last_x_, last_residuals_;
  mutable Eigen::VectorXd jacobian_x_, jacobian_residuals_;
  mutable Eigen::MatrixXd jacobian_;
  mutable int evaluations_ = 0;
  mutable double evaluation_time_s_ = 0.0;
  mutable std::string last_failure_;
};

/// The bounds of x = ln p of each unknown of `f` (SoilFitOptions' bounds in SI units).
struct LogBounds {
  LogBounds(const PpvResiduals& f, const SoilFitOptions& options) {
    for (const SoilParameter p : f.parameters()) {
      const auto [lo, hi] = parameter_bounds(options, p, f.start_profile());
      lower.push_back(std::log(lo));
      upper.push_back(std::log(hi));
    }
  }
  /// x_j clamped to its bounds, for every j.
  void clamp(Eigen::VectorXd& x) const {
    for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = clamp(j, x[j]);
  }
  [[nodiscard]] double clamp(Eigen::Index j, double xj) const {
    return std::clamp(xj, lower[static_cast<std::size_t>(j)], upper[static_cast<std::size_t>(j)]);
  }
  /// The distance from x_j to its bound below (side < 0) or above.
  [[nodiscard]] double room(const Eigen::VectorXd& x, Eigen::Index j, double side) const {
    return side < 0 ? x[j] - lower[static_cast<std::size_t>(j)] : upper[static_cast<std::size_t>(j)] - x[j];
  }
  std::vector<double> lower, upper;
};

/// A bounded Levenberg–Marquardt problem on x = ln p over the (not owned) residuals.
struct LmProblem {
  LmProblem(PpvResiduals& f, std::vector<double>& x, const SoilFitOptions& options) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(problem_options);
    problem->AddResidualBlock(&f, nullptr, x.data());
    const LogBounds bounds(f, options);
    for (std::size_t j = 0; j < x.size(); ++j) {
      problem->SetParameterLowerBound(x.data(), static_cast<int>(j), bounds.lower[j]);
      problem->SetParameterUpperBound(x.data(), static_cast<int>(j), bounds.upper[j]);
    }
  }
  std::unique_ptr<ceres::Problem> problem;
};

ceres::Solver::Options solver_options(const SoilFitOptions& options, int max_iterations) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  // No projected line search after a step that hits a bound: it asks for the Jacobian at every
  // trial point (2n + 1 forward evaluations each); ParameterBlock::Plus clamps to the bounds.
  solver.max_num_line_search_step_size_iterations = 0;
  solver.num_threads = 1;  // the forward model is threaded (OpenMP over frequencies)
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  std::string invalid;
  if (!solver.IsValid(&invalid)) throw InvalidInput("fit_soil: Ceres options: " + invalid);
  return solver;
}

/// One end of the initial search: a point and its Σ r².
struct SearchEnd {
  Eigen::VectorXd x;
  double cost = 0.0;
};

/// The initial guesses of fit_soil from the start x with residuals r0 (see soil_fit.hpp,
/// "Initial guess"): the ends of the short Levenberg–Marquardt runs, the best first (the start
/// itself when none improved on it); `log` gets one line per stage.
std::vector<SearchEnd> searched_start(PpvResiduals& f, const Eigen::VectorXd& x, const Eigen::VectorXd& r0,
                                      const SoilFitOptions& options, std::string& log) {
  const std::vector<SoilParameter>& p = f.parameters();
  const auto level = std::find(p.begin(), p.end(), SoilParameter::top_youngs_modulus);
  const bool has_level = level != p.end();
  const auto l = static_cast<Eigen::Index>(level - p.begin());
  const LogBounds bounds(f, options);
  const auto clamp_to_bounds = [&](Eigen::VectorXd& y) { bounds.clamp(y); };
  // 1. The level. The modulus of the top layer moves every residual nearly alike: its sensitivity
  //    J_E (central differences of ±kLevelStep at the start) serves for every linearised
  //    correction Δ = −J_E·r / J_E·J_E (clamped to ±ln 2). Two Gauss–Newton steps on it alone.
  constexpr double kLevelStep = 0.05, kMaxShift = std::numbers::ln2;
  Eigen::VectorXd level_jacobian = Eigen::VectorXd::Zero(r0.size());
  Eigen::VectorXd centre = x;
  double centre_cost = r0.squaredNorm();
  // A point where the model fails (a NumericalError of the wavenumber integration at an extreme
  // profile) is left out of the search.
  const auto residuals_or_none = [&](const Eigen::VectorXd& y) -> std::optional<Eigen::VectorXd> {
    try {
      return f.residuals_at(y);
    } catch (const NumericalError&) {
      return std::nullopt;
    }
  };
  if (has_level) {
    Eigen::VectorXd plus = x, minus = x;
    plus[l] += kLevelStep;
    minus[l] -= kLevelStep;
    const auto r_plus = residuals_or_none(plus), r_minus = residuals_or_none(minus);
    if (r_plus && r_minus) level_jacobian = (*r_plus - *r_minus) / (2.0 * kLevelStep);
  }
  const bool level_usable = has_level && level_jacobian.squaredNorm() > 0.0;
  const auto level_shift = [&](const Eigen::VectorXd& r) {
    return level_usable
               ? std::clamp(-level_jacobian.dot(r) / level_jacobian.squaredNorm(), -kMaxShift, kMaxShift)
               : 0.0;
  };
  if (level_usable) {
    Eigen::VectorXd r = r0;
    for (int step = 0; step < 2; ++step) {
      Eigen::VectorXd y = centre;
      y[l] += level_shift(r);
      clamp_to_bounds(y);
      const auto ry = residuals_or_none(y);
      if (ry && ry->squaredNorm() < centre_cost) {
        centre_cost = ry->squaredNorm();
        centre = y;
        r = *ry;
      }
    }
  }
  log += fmt::format("level: Σr² {:.4g} -> {:.4g}; ", r0.squaredNorm(), centre_cost);
  // 2. The grid: factors of the start values of the other parameters (the level corrected
  //    linearly at each point).
  std::vector<std::pair<Eigen::Index, std::vector<double>>> axes;
  for (std::size_t j = 0; j < p.size(); ++j) {
    std::vector<double> factors;
    switch (p[j]) {
      case SoilParameter::top_youngs_modulus:
        break;
      case SoilParameter::top_thickness:
        for (int k = -kThicknessSteps; k <= kThicknessSteps; ++k) {
          factors.push_back(std::exp2(static_cast<double>(k) / kThicknessSteps));
        }
        break;
      case SoilParameter::halfspace_youngs_modulus:
        for (int k = -2; k <= 2; ++k) factors.push_back(std::exp2(k / 2.0));
        break;
      case SoilParameter::damping_factor:
      case SoilParameter::top_damping_ratio:
      case SoilParameter::halfspace_damping_ratio:
        factors = {0.5, 1.0, 2.0};
        break;
      default:
        throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(p[j])));
    }
    if (!factors.empty()) axes.emplace_back(static_cast<Eigen::Index>(j), factors);
  }
  struct Candidate {
    double cost;
    Eigen::VectorXd x;
    std::vector<std::size_t> index;
  };
  std::vector<Candidate> candidates;
  if (!axes.empty()) {
    std::vector<std::size_t> index(axes.size(), 0);
    while (true) {
      Eigen::VectorXd y = centre;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        y[axes[a].first] = x[axes[a].first] + std::log(axes[a].second[index[a]]);
      }
      clamp_to_bounds(y);
      if (const auto r = residuals_or_none(y)) {
        const double shift = level_shift(*r);
        Candidate c{(*r + shift * level_jacobian).squaredNorm(), y, index};
        if (level_usable) c.x[l] += shift;
        clamp_to_bounds(c.x);
        candidates.push_back(std::move(c));
      }
      std::size_t a = 0;
      while (a < axes.size() && ++index[a] == axes[a].second.size()) index[a++] = 0;
      if (a == axes.size()) break;
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    if (!candidates.empty()) {
      log += fmt::format("grid of {} points: best Σr² {:.4g} (linearised level); ", candidates.size(),
                         candidates.front().cost);
    }
  }
  // 3. Short Levenberg–Marquardt runs from the best grid points that are not neighbours of one
  //    already taken (their basins are likely the same); the best end is the guess.
  std::vector<const Candidate*> chosen;
  for (const Candidate& c : candidates) {
    if (chosen.size() == kSearchRefinements) break;
    const bool neighbour = std::any_of(chosen.begin(), chosen.end(), [&](const Candidate* o) {
      for (std::size_t a = 0; a < c.index.size(); ++a) {
        if (c.index[a] > o->index[a] + 1 || o->index[a] > c.index[a] + 1) return false;
      }
      return true;
    });
    if (!neighbour) chosen.push_back(&c);
  }
  std::vector<Eigen::VectorXd> starts;
  for (const Candidate* c : chosen) starts.push_back(c->x);
  if (starts.empty()) starts.push_back(centre);
  std::vector<SearchEnd> ends;
  const ceres::Solver::Options solver = solver_options(options, kSearchIterations);
  f.set_one_sided(true);  // a short run needs only the direction
  for (const Eigen::VectorXd& s : starts) {
    std::vector<double> y(s.data(), s.data() + s.size());
    LmProblem problem(f, y, options);
    ceres::Solver::Summary summary;
    ceres::Solve(solver, problem.problem.get(), &summary);
    const double cost = 2.0 * summary.final_cost;
    log += fmt::format("LM({}) from Σr² {:.4g} to {:.4g}; ", kSearchIterations, 2.0 * summary.initial_cost,
                       cost);
    if (summary.termination_type != ceres::FAILURE && cost < centre_cost) {
      ends.push_back(
          {Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())), cost});
    }
  }
  f.set_one_sided(false);
  std::sort(ends.begin(), ends.end(), [](const SearchEnd& a, const SearchEnd& b) { return a.cost < b.cost; });
  if (ends.empty()) ends.push_back({centre, centre_cost});
  return ends;
}

/// The profile of the cost beyond the covariance's ±2σ interval (soil_fit.hpp, "Profile").
struct ProfileOutcome {
  std::vector<double> lower, upper;  ///< half-widths in ln p_j of the profile's interval
  std::optional<SearchEnd> better;   ///< a point of lower Σ r² than the minimum, if one was met
};

/// One side of the profile of x_j (see profile_intervals): the half-width at which S_j − S_min
/// reaches `threshold` (at least `floor`, the covariance's 2σ_j or the distance to the bound), or
/// a point below the minimum in `better`.
double profile_side(PpvResiduals& f, const Eigen::VectorXd& x_hat, double cost_hat, Eigen::Index j,
                    double side, const Eigen::MatrixXd& covariance,
                    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& others_solve,
                    const std::vector<Eigen::Index>& others, double threshold, const LogBounds& bounds,
                    std::optional<SearchEnd>& better) {
  const double room = bounds.room(x_hat, j, side);
  const double floor = std::min(2.0 * std::sqrt(std::max(0.0, covariance(j, j))), room);
  const double q_limit = std::sqrt(threshold);
  double t = floor, half = t;
  double t_before = 0.0, q_before = 0.0;  // the probe before and its √ΔS
  for (int probe = 0; probe < kProfileProbes && t > 0.0; ++probe) {
    Eigen::VectorXd y = x_hat + side * t * covariance.col(j) / covariance(j, j);
    y[j] = x_hat[j] + side * t;
    bounds.clamp(y);
    Eigen::VectorXd r;
    try {
      r = f.residuals_at(y);
      for (int it = 0; it < kProfileIterations && !others.empty(); ++it) {  // Gauss–Newton on the others
        const Eigen::VectorXd step = others_solve.solve(-r);
        Eigen::VectorXd z = y;
        for (std::size_t k = 0; k < others.size(); ++k)
          z[others[k]] = bounds.clamp(others[k], z[others[k]] + step[static_cast<Eigen::Index>(k)]);
        const Eigen::VectorXd rz = f.residuals_at(z);
        if (!(rz.squaredNorm() < r.squaredNorm())) break;
        y = z;
        r = rz;
      }
    } catch (const NumericalError&) {
      if (r.size() == 0) break;  // no value at the probe; otherwise keep the last step's
    }
    const double rise = r.squaredNorm() - cost_hat;
    if (rise < -kBetterMinimumFraction * threshold) {
      better = SearchEnd{y, r.squaredNorm()};
      return floor;
    }
    const double q = std::sqrt(std::max(0.0, rise));
    if (rise >= threshold) {  // √ΔS linear between the probes
      half = t_before + (t - t_before) * (q_limit - q_before) / (q - q_before);
      break;
    }
    half = std::min(rise > 0.0 ? std::min(t * q_limit / q, kProfileGrowth * t) : kProfileGrowth * t, room);
    if (half >= room) break;
    t_before = t;
    q_before = q;
    t = half;
  }
  return std::max(half, floor);
}

/// Probes the profile S_j(t) = min over the other x of Σ r² at x_j = x̂_j ± t from t = 2σ_j out:
/// the others start at their conditional shift t C_kj / C_jj and take kProfileIterations
/// Gauss–Newton steps with `jacobian` (one evaluation each, kept while Σ r² falls); while
/// S_j − S_min stays below `threshold` (Δχ² = 4 in the units of σ²) the next probe goes to the
/// quadratic extrapolation t √(threshold/ΔS), at most kProfileGrowth t. The half-width is the
/// last extrapolation, at least 2σ_j, at most the distance to the bound. Stops at the first point
/// below the minimum (ProfileOutcome::better; the sides not probed keep the covariance's 2σ_j).
ProfileOutcome profile_intervals(PpvResiduals& f, const Eigen::VectorXd& x_hat, double cost_hat,
                                 const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& covariance,
                                 double threshold, const SoilFitOptions& options) {
  const auto n = x_hat.size();
  const LogBounds bounds(f, options);
  ProfileOutcome out;
  for (Eigen::Index j = 0; j < n; ++j) {  // the covariance's interval until a probe says more
    const double two_sigma = 2.0 * std::sqrt(std::max(0.0, covariance(j, j)));
    out.lower.push_back(std::min(two_sigma, bounds.room(x_hat, j, -1.0)));
    out.upper.push_back(std::min(two_sigma, bounds.room(x_hat, j, 1.0)));
  }
  for (Eigen::Index j = 0; j < n && !out.better; ++j) {
    std::vector<Eigen::Index> others;
    for (Eigen::Index k = 0; k < n; ++k)
      if (k != j) others.push_back(k);
    Eigen::MatrixXd jn(jacobian.rows(), static_cast<Eigen::Index>(others.size()));
    for (std::size_t k = 0; k < others.size(); ++k)
      jn.col(static_cast<Eigen::Index>(k)) = jacobian.col(others[k]);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> others_solve(jn);
    for (const double side : {-1.0, 1.0}) {
      const double half = profile_side(f, x_hat, cost_hat, j, side, covariance, others_solve, others,
                                       threshold, bounds, out.better);
      if (out.better) break;
      (side < 0 ? out.lower : out.upper)[static_cast<std::size_t>(j)] = half;
    }
  }
  return out;
}

/// Every rule of fit_soil's inputs (all violations, one per line).
std::string fit_violations(const std::vector<SoilLayer>& start, const FallingWeightLoad& load,
                           const std::vector<PpvObservation>& observations,
                           const std::vector<double>& ppv_m_per_s, const SoilFitOptions& options,
                           RowNames names) {
  std::string out = options.validate() + profile_violations(start) + load_violations(load) +
                    observation_violations(observations, names);
  if (observations.size() != ppv_m_per_s.size()) {
    out += names == RowNames::distances
               ? fmt::format("distances_m has {} values but ppv_m_per_s has {}: one PPV per distance\n",
                             observations.size(), ppv_m_per_s.size())
               : fmt::format("observations has {} rows but ppv_m_per_s has {}: one PPV per observation\n",
                             observations.size(), ppv_m_per_s.size());
  }
  for (std::size_t i = 0; i < ppv_m_per_s.size(); ++i) {
    if (!positive_finite(ppv_m_per_s[i])) {
      out += fmt::format(
          "ppv_m_per_s[{}] = {}: every PPV must be a finite number > 0 m/s (its logarithm is fitted)\n", i,
          ppv_m_per_s[i]);
    }
  }
  const std::size_t n = options.parameters.size(), m = observations.size();
  if (options.noise_sigma_ln > 0.0 && m < n) {
    out += fmt::format(
        "too few points: {} PPV values for {} parameters: need at least as many PPV values as parameters\n",
        m, n);
  } else if (!(options.noise_sigma_ln > 0.0) && m <= n) {
    out += fmt::format(
        "too few points: {} PPV values for {} parameters: need more PPV values than parameters to estimate "
        "the noise (or give SoilFitOptions::noise_sigma_ln)\n",
        m, n);
  }
  if (!start.empty() && start.size() < 2) {
    for (SoilParameter p : options.parameters) {
      if (p == SoilParameter::top_thickness || p == SoilParameter::halfspace_youngs_modulus) {
        out += fmt::format(
            "SoilFitOptions::parameters has {} but the start profile is a homogeneous halfspace: it "
            "needs a top layer over the halfspace\n",
            parameter_name(p));
      }
    }
  }
  if (!start.empty() && profile_violations(start).empty()) {
    for (SoilParameter p : options.parameters) {
      const double v = parameter_value(start, p);
      const auto [lo, hi] = parameter_bounds(options, p, start);
      if (!(v >= lo && v <= hi)) {
        out += fmt::format("start value of {} = {}: outside the bounds [{}, {}] of SoilFitOptions\n",
                           parameter_name(p), v, lo, hi);
      }
    }
  }
  return out;
}

}  // namespace

std::string parameter_name(SoilParameter parameter) {
  switch (parameter) {
    case SoilParameter::top_youngs_modulus:
      return "top_youngs_modulus_pa";
    case SoilParameter::top_thickness:
      return "top_thickness_m";
    case SoilParameter::halfspace_youngs_modulus:
      return "halfspace_youngs_modulus_pa";
    case SoilParameter::damping_factor:
      return "damping_factor";
    case SoilParameter::top_damping_ratio:
      return "top_damping_ratio";
    case SoilParameter::halfspace_damping_ratio:
      return "halfspace_damping_ratio";
    default:
      throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(parameter)));
  }
}

std::string SoilFitOptions::validate() const {
  std::string out = model_option_violations(model);
  if (parameters.empty()) out += "SoilFitOptions::parameters: empty: name at least one parameter to fit\n";
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (parameters[i] == parameters[j]) {
        out += fmt::format("SoilFitOptions::parameters: {} appears twice: each parameter at most once\n",
                           parameter_name(parameters[i]));
      }
    }
  }
  const bool factor =
      std::find(parameters.begin(), parameters.end(), SoilParameter::damping_factor) != parameters.end();
  const bool per_layer = std::any_of(parameters.begin(), parameters.end(), [](SoilParameter p) {
    return p == SoilParameter::top_damping_ratio || p == SoilParameter::halfspace_damping_ratio;
  });
  if (factor && per_layer) {
    out +=
        "SoilFitOptions::parameters: damping_factor with a layer's damping ratio: fit one factor on every "
        "layer or the layers' ratios, not both\n";
  }
  if (!(noise_sigma_ln >= 0.0 && std::isfinite(noise_sigma_ln))) {
    out += fmt::format("SoilFitOptions::noise_sigma_ln = {}: must be >= 0 (0: unknown)\n", noise_sigma_ln);
  }
  const auto bounds = [&](const char* name, double lo, double hi, double upper_limit) {
    if (!(lo > 0.0 && lo < hi && hi <= upper_limit)) {
      out += fmt::format("SoilFitOptions::{} bounds [{}, {}]: need 0 < min < max <= {}\n", name, lo, hi,
                         upper_limit);
    }
  };
  const double inf = std::numeric_limits<double>::max();
  bounds("youngs_modulus_pa", min_youngs_modulus_pa, max_youngs_modulus_pa, inf);
  bounds("thickness_m", min_thickness_m, max_thickness_m, inf);
  bounds("damping_ratio", min_damping_ratio, max_damping_ratio, 0.5);
  if (!(derivative_step_ln >= 1e-5 && derivative_step_ln <= 0.1)) {
    out +=
        fmt::format("SoilFitOptions::derivative_step_ln = {}: must be in [1e-5, 0.1]\n", derivative_step_ln);
  }
  if (max_iterations < 1)
    out += fmt::format("SoilFitOptions::max_iterations = {}: must be >= 1\n", max_iterations);
  if (!(function_tolerance > 0.0 && parameter_tolerance > 0.0 && gradient_tolerance > 0.0)) {
    out += fmt::format("SoilFitOptions tolerances (function {}, parameter {}, gradient {}): must be > 0\n",
                       function_tolerance, parameter_tolerance, gradient_tolerance);
  }
  if (!(max_correlation > 0.0 && max_correlation < 1.0)) {
    out += fmt::format("SoilFitOptions::max_correlation = {}: must be in (0, 1)\n", max_correlation);
  }
  if (!(max_relative_sigma > 0.0)) {
    out += fmt::format("SoilFitOptions::max_relative_sigma = {}: must be > 0\n", max_relative_sigma);
  }
  if (!(min_reciprocal_condition > 0.0 && min_reciprocal_condition < 1.0)) {
    out += fmt::format("SoilFitOptions::min_reciprocal_condition = {}: must be in (0, 1)\n",
                       min_reciprocal_condition);
  }
  if (!(poor_fit_p_value > 0.0 && poor_fit_p_value < 1.0)) {
    out += fmt::format("SoilFitOptions::poor_fit_p_value = {}: must be in (0, 1)\n", poor_fit_p_value);
  }
  if (!(max_rms_residual_ln > 0.0)) {
    out += fmt::format("SoilFitOptions::max_rms_residual_ln = {}: must be > 0\n", max_rms_residual_ln);
  }
  return out;
}

std::string SoilFitResult::brief_report() const {
  std::ostringstream out;
  for (std::size_t j = 0; j < names.size(); ++j) {
    out << fmt::format("  {:<28} {:12.5g} (start {:.5g})", names[j], value[j], initial[j]);
    out << fmt::format(" ± {:.3g} ({:.1f} %)", standard_deviation[j], 100.0 * log_standard_deviation[j]);
    if (j < profile_lower_ln.size()) {
      out << fmt::format("; profile at Δχ² = 4: {:.5g} to {:.5g}", value[j] * std::exp(-profile_lower_ln[j]),
                         value[j] * std::exp(profile_upper_ln[j]));
    }
    out << (identifiable[j] ? "\n" : "  NOT IDENTIFIABLE\n");
  }
  if (!identifiability_message.empty()) out << "  " << identifiability_message << "\n";
  out << fmt::format(
      "  RMS residual {:.4f} (ln) = {:.2f} dB; cost {:.4g} (start {:.4g}); s² {:.4g}; 1/cond {:.3g}\n",
      rms_residual_ln, rms_residual_db, cost, initial_cost, noise_variance_scale, reciprocal_condition);
  // The RMS of each component when the rows mix them (in the order of their first row).
  std::vector<PpvComponent> components;
  for (const PpvObservation& o : observations) {
    if (std::find(components.begin(), components.end(), o.component) == components.end())
      components.push_back(o.component);
  }
  if (components.size() > 1 && residual_ln.size() == observations.size()) {
    out << "  RMS residual by component:";
    for (PpvComponent c : components) {
      double sum = 0.0;
      int count = 0;
      for (std::size_t i = 0; i < observations.size(); ++i) {
        if (observations[i].component != c) continue;
        sum += residual_ln[i] * residual_ln[i];
        ++count;
      }
      out << fmt::format(" {} {:.4f} ({} rows)", ppv_component_code(c), std::sqrt(sum / count), count);
    }
    out << "\n";
  }
  out << fmt::format(
      "  {} iterations, {} forward evaluations ({} in the initial search, {} in the profile) of {:.3f} s, "
      "{:.2f} s in all; Ceres: {}\n",
      iterations, forward_evaluations, search_evaluations, profile_evaluations, forward_evaluation_s,
      wall_time_s, ceres_message);
  if (poor_fit) out << "  POOR FIT: " << poor_fit_reason << "\n";
  return out.str();
}

SoilFitResult fit_soil(const std::vector<SoilLayer>& start, const FallingWeightLoad& load,
                       const std::vector<double>& distances_m, const std::vector<double>& ppv_m_per_s,
                       const SoilFitOptions& options) {
  const std::vector<PpvObservation> observations = ppv_observations(distances_m, options.model.component);
  throw_if(fit_violations(start, load, observations, ppv_m_per_s, options, RowNames::distances), "fit_soil");
  return fit_soil(start, load, observations, ppv_m_per_s, options);
}

namespace {

/// fit_soil's phase 1, the model's band for the whole fit: fixed by the options, or the one it
/// converges at for the start profile (recorded in `result`).
SoilFitOptions options_at_band(const std::vector<SoilLayer>& start, const FallingWeightLoad& load,
                               const std::vector<PpvObservation>& observations, const SoilFitOptions& options,
                               SoilFitResult& result) {
  SoilFitOptions fit_options = options;
  result.record_band_hz = record_band_hz(load, options.model);
  result.band_automatic = !(options.model.band_limit_hz > 0.0);
  if (result.band_automatic) {
    const PpvBand band = falling_weight_band(start, load, observations, options.model);
    fit_options.model.band_limit_hz = band.band_limit_hz;
    result.band_converged = band.converged;
    for (const PpvBandStep& step : band.sequence) result.band_sequence_hz.push_back(step.band_limit_hz);
  }
  result.band_limit_hz = fit_options.model.band_limit_hz;
  return fit_options;
}

/// Phase 3: the best end of the search to convergence, then its rivals (within kRivalCostFactor of
/// its Σ r², not at the end of a fit already made); the lowest final cost wins, into x.
ceres::Solver::Summary converge_ends(PpvResiduals& residuals, const std::vector<SearchEnd>& ends,
                                     const SoilFitOptions& options, const ceres::Solver::Options& solver,
                                     std::vector<double>& x, std::string& log) {
  ceres::Solver::Summary summary;
  double best_cost = INFINITY;
  std::vector<Eigen::VectorXd> finals;  // the ends of the fits so far
  for (const SearchEnd& end : ends) {
    if (end.cost > kRivalCostFactor * ends.front().cost) break;
    const bool reached = std::any_of(finals.begin(), finals.end(), [&](const Eigen::VectorXd& e) {
      return (e - end.x).lpNorm<Eigen::Infinity>() < kSamePointLn;
    });
    if (reached) {
      log += fmt::format("rival from Σr² {:.4g} at the end of a fit; ", end.cost);
      continue;
    }
    std::vector<double> y(end.x.data(), end.x.data() + end.x.size());
    LmProblem trial(residuals, y, options);
    ceres::Solver::Summary s;
    ceres::Solve(solver, trial.problem.get(), &s);
    if (s.termination_type == ceres::FAILURE) {  // no evaluation at the start: final_cost is not a cost
      log += fmt::format("fit from Σr² {:.4g} failed: {}; ", end.cost, s.message);
      continue;
    }
    if (&end != &ends.front())
      log += fmt::format("rival from Σr² {:.4g} to {:.4g}; ", end.cost, 2.0 * s.final_cost);
    finals.push_back(Eigen::Map<const Eigen::VectorXd>(y.data(), end.x.size()));
    if (s.final_cost < best_cost) {
      best_cost = s.final_cost;
      x = y;
      summary = s;
    }
  }
  return summary;
}

/// Phase 4, the band at the fitted profile: one raise by 1.5 must move no PPV by the tolerance or
/// more, or the fit goes on once at the raised band from where it stopped.
void check_band_at_fit(PpvResiduals& residuals, const FallingWeightLoad& load,
                       const std::vector<PpvObservation>& observations, const SoilFitOptions& options,
                       const ceres::Solver::Options& solver, ceres::Problem& problem, std::vector<double>& x,
                       ceres::Solver::Summary& summary, SoilFitResult& result) {
  const double raised = 1.5 * result.band_limit_hz;
  if (!result.band_automatic || raised > result.record_band_hz * (1.0 + 1e-12)) return;
  const Eigen::VectorXd x_fitted =
      Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  const auto steps = falling_weight_ppv_at_bands(residuals.profile_at(x_fitted), load, observations,
                                                 {result.band_limit_hz, raised}, options.model);
  result.band_check_change = steps.back().largest_change;
  if (!(result.band_check_change < options.model.band_ppv_tolerance)) {
    result.band_raised = true;
    result.band_limit_hz = raised;
    residuals.set_band_limit_hz(raised);
    ceres::Solve(solver, &problem, &summary);
  }
}

/// Phase 5a: the solution x of `summary` in `result` (values, profile, residuals and their RMS;
/// the residuals are cached, no new forward evaluation). False when they cannot be evaluated.
bool record_solution(PpvResiduals& residuals, const std::vector<double>& x,
                     const ceres::Solver::Summary& summary, const std::vector<PpvObservation>& observations,
                     const std::vector<double>& ppv_m_per_s, double sigma, SoilFitResult& result) {
  const std::size_t m = observations.size();
  result.cost = summary.final_cost;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.ceres_message = summary.message;
  if (!residuals.last_failure().empty())
    result.ceres_message += " (last model failure: " + residuals.last_failure() + ")";
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.value.clear();
  for (double xj : x) result.value.push_back(std::exp(xj));
  result.profile =
      residuals.profile_at(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
  result.observations = observations;
  result.residual_ln.clear();
  result.model_ppv_m_per_s.clear();
  std::vector<double> r(m);
  const double* parameter_blocks[] = {x.data()};
  const bool evaluated = residuals.Evaluate(parameter_blocks, r.data(), nullptr);
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    result.residual_ln.push_back(sigma * r[i]);
    result.model_ppv_m_per_s.push_back(ppv_m_per_s[i] * std::exp(sigma * r[i]));
    sum_squares += result.residual_ln.back() * result.residual_ln.back();
  }
  result.rms_residual_ln = std::sqrt(sum_squares / static_cast<double>(m));
  result.rms_residual_db = 20.0 / std::numbers::ln10 * result.rms_residual_ln;
  return evaluated;
}

/// The covariance passes at the solution: `local` from the fit's Jacobian, `secant` from steps of
/// 2σ_j of the first (SoilFitOptions::secant_covariance); `jacobian` is the last pass's.
struct CovariancePasses {
  std::optional<Eigen::MatrixXd> local, secant;
  Eigen::MatrixXd jacobian;
  [[nodiscard]] const Eigen::MatrixXd& reported() const { return secant ? *secant : *local; }
};

/// Phase 5b: the covariance of x, (JᵀJ)⁻¹ from Ceres (dense SVD) times s² = noise_variance_scale;
/// result.reciprocal_condition is the smaller of both passes', local_log_standard_deviation the first's σ.
CovariancePasses covariance_passes(PpvResiduals& residuals, std::vector<double>& x, ceres::Problem& problem,
                                   const SoilFitOptions& options, SoilFitResult& result) {
  const std::size_t n = x.size(), m = result.observations.size();
  const auto ni = static_cast<Eigen::Index>(n);
  CovariancePasses passes;
  const double* parameter_blocks[] = {x.data()};
  const auto covariance_now = [&]() -> std::optional<Eigen::MatrixXd> {
    std::vector<double> jacobian_row_major(m * n), rr(m);
    double* jacobian_blocks[] = {jacobian_row_major.data()};
    if (!residuals.Evaluate(parameter_blocks, rr.data(), jacobian_blocks)) return std::nullopt;
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
        jacobian_row_major.data(), static_cast<Eigen::Index>(m), ni);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jac.transpose() * jac);
    const double largest = eigen.eigenvalues().maxCoeff();
    result.reciprocal_condition =
        largest > 0.0 ? std::max(0.0, eigen.eigenvalues().minCoeff()) / largest : 0.0;
    if (!(result.reciprocal_condition >= options.min_reciprocal_condition)) return std::nullopt;
    passes.jacobian = jac;
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.min_reciprocal_condition_number = options.min_reciprocal_condition;
    covariance_options.num_threads = 1;
    ceres::Covariance covariance(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
    if (!covariance.Compute(blocks, &problem)) return std::nullopt;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(ni, ni);
    covariance.GetCovarianceBlock(x.data(), x.data(), c.data());
    return Eigen::MatrixXd(c * result.noise_variance_scale);
  };
  residuals.set_steps(std::vector<double>(n, options.derivative_step_ln));
  result.local_log_standard_deviation.clear();
  passes.local = covariance_now();
  const double reciprocal_condition = result.reciprocal_condition;
  if (passes.local) {
    for (Eigen::Index j = 0; j < ni; ++j)
      result.local_log_standard_deviation.push_back(std::sqrt((*passes.local)(j, j)));
    if (options.secant_covariance) {
      std::vector<double> steps;
      for (double s : result.local_log_standard_deviation) {
        steps.push_back(std::clamp(kSecantStepSigmas * s, options.derivative_step_ln, kMaxSecantStep));
      }
      residuals.set_steps(steps);
      passes.secant = covariance_now();
    }
  }
  result.reciprocal_condition = std::min(reciprocal_condition, result.reciprocal_condition);
  return passes;
}

Eigen::MatrixXd correlation_of(const Eigen::MatrixXd& c) {
  Eigen::MatrixXd rho(c.rows(), c.cols());
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    for (Eigen::Index j = 0; j < c.cols(); ++j) rho(i, j) = c(i, j) / std::sqrt(c(i, i) * c(j, j));
  }
  return rho;
}

/// Phase 6: σ of each parameter (the larger of the reported covariance's and half the profile's
/// half-widths), the correlation, and the identifiability (see soil_fit.hpp).
void report_uncertainty(const CovariancePasses& passes, const ProfileOutcome& profile,
                        const std::vector<SoilLayer>& start, const std::vector<double>& x,
                        const SoilFitOptions& options, SoilFitResult& result) {
  const std::size_t n = x.size();
  const auto ni = static_cast<Eigen::Index>(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.standard_deviation.assign(n, nan);
  result.log_standard_deviation.assign(n, nan);
  result.correlation = Eigen::MatrixXd::Constant(ni, ni, nan);
  result.identifiable.assign(n, true);
  std::vector<std::string> reasons;
  if (!passes.local) {
    result.identifiable.assign(n, false);
    reasons.push_back(
        fmt::format("the covariance is rank-deficient or ill-conditioned (reciprocal condition number of JᵀJ "
                    "{:.3g}, minimum {:.3g}): the data do not determine every parameter; fit fewer",
                    result.reciprocal_condition, options.min_reciprocal_condition));
  } else {
    // Reported: the secant's covariance when there is one, widened to the profile. Judged: the
    // worse of both passes (a flat direction at the minimum is not made identifiable by a secant
    // clamped at 25 %).
    const Eigen::MatrixXd& c = passes.reported();
    result.correlation = correlation_of(c);
    for (std::size_t j = 0; j < n; ++j) {
      double s = std::sqrt(std::max(0.0, c(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j))));
      result.covariance_log_standard_deviation.push_back(s);
      if (profile.lower.size() == n) {
        result.profile_lower_ln.push_back(profile.lower[j]);
        result.profile_upper_ln.push_back(profile.upper[j]);
        s = std::max({s, 0.5 * profile.lower[j], 0.5 * profile.upper[j]});
      }
      result.log_standard_deviation[j] = s;
      result.standard_deviation[j] = result.value[j] * s;
    }
    const Eigen::MatrixXd local_correlation = correlation_of(*passes.local);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
        const double rho = std::abs(local_correlation(ii, jj)) > std::abs(result.correlation(ii, jj))
                               ? local_correlation(ii, jj)
                               : result.correlation(ii, jj);
        if (std::abs(rho) > options.max_correlation) {
          result.identifiable[i] = result.identifiable[j] = false;
          reasons.push_back(
              fmt::format("{} and {} are correlated at {:.3f} (|ρ| > {}): only a combination of them is "
                          "determined",
                          result.names[j], result.names[i], rho, options.max_correlation));
        }
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double s = std::max(result.log_standard_deviation[j], result.local_log_standard_deviation[j]);
      if (s > options.max_relative_sigma) {
        result.identifiable[j] = false;
        reasons.push_back(fmt::format("{}: σ/value = {:.0f} % > {:.0f} %", result.names[j], 100.0 * s,
                                      100.0 * options.max_relative_sigma));
      }
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto [lo, hi] = parameter_bounds(options, options.parameters[j], start);
    if (std::abs(x[j] - std::log(lo)) < 1e-6 || std::abs(x[j] - std::log(hi)) < 1e-6) {
      result.identifiable[j] = false;
      reasons.push_back(
          fmt::format("{} = {:.5g} ended at a bound [{:.3g}, {:.3g}]: the data push it out of the "
                      "admissible range",
                      result.names[j], result.value[j], lo, hi));
    }
  }
  for (const std::string& s : reasons) {
    result.identifiability_message += (result.identifiability_message.empty() ? "" : "; ") + s;
  }
  if (!result.identifiability_message.empty())
    result.identifiability_message = "not identifiable: " + result.identifiability_message;
}

/// Phase 7, the quality of the fit: Ceres' convergence, the χ² test (σ known) or the RMS residual.
void judge_fit(const SoilFitOptions& options, std::size_t n, SoilFitResult& result) {
  const std::size_t m = result.observations.size();
  const bool sigma_known = options.noise_sigma_ln > 0.0;
  std::vector<std::string> poor;
  if (!result.converged) poor.push_back("Ceres did not converge: " + result.ceres_message);
  if (sigma_known && m > n) {
    const double dof = static_cast<double>(m - n), chi2 = 2.0 * result.cost;
    const double p_value = upper_incomplete_gamma(0.5 * dof, 0.5 * chi2);
    if (p_value < options.poor_fit_p_value) {
      poor.push_back(
          fmt::format("χ² = {:.4g} for {} degrees of freedom with σ = {} (p = {:.2e} < {}): the residuals "
                      "are far larger than the noise",
                      chi2, m - n, options.noise_sigma_ln, p_value, options.poor_fit_p_value));
    }
  }
  if (!sigma_known && result.rms_residual_ln > options.max_rms_residual_ln) {
    poor.push_back(
        fmt::format("RMS residual of ln PPV {:.3f} ({:.2f} dB) > {}: the model does not explain the data",
                    result.rms_residual_ln, result.rms_residual_db, options.max_rms_residual_ln));
  }
  for (const std::string& s : poor)
    result.poor_fit_reason += (result.poor_fit_reason.empty() ? "" : "; ") + s;
  result.poor_fit = !poor.empty();
}

}  // namespace

SoilFitResult fit_soil(const std::vector<SoilLayer>& start, const FallingWeightLoad& load,
                       const std::vector<PpvObservation>& observations,
                       const std::vector<double>& ppv_m_per_s, const SoilFitOptions& options) {
  throw_if(fit_violations(start, load, observations, ppv_m_per_s, options, RowNames::observations),
           "fit_soil");
  const auto clock_start = Clock::now();
  const std::size_t n = options.parameters.size(), m = observations.size();
  const auto ni = static_cast<Eigen::Index>(n);
  SoilFitResult result;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    result.names.push_back(parameter_name(options.parameters[j]));
    result.initial.push_back(parameter_value(start, options.parameters[j]));
    x[j] = std::log(result.initial[j]);
  }
  // 1. The band.
  PpvResiduals residuals(start, load, observations, ppv_m_per_s,
                         options_at_band(start, load, observations, options, result));
  // 2. The initial search.
  const Eigen::VectorXd x_start = Eigen::Map<const Eigen::VectorXd>(x.data(), ni);
  const Eigen::VectorXd r_start = residuals.residuals_at(x_start);
  result.initial_cost = 0.5 * r_start.squaredNorm();
  std::vector<SearchEnd> ends = {{x_start, r_start.squaredNorm()}};
  if (options.initial_search) ends = searched_start(residuals, x_start, r_start, options, result.search_log);
  result.search_evaluations = residuals.evaluations();
  for (Eigen::Index j = 0; j < ni; ++j) result.searched.push_back(std::exp(ends.front().x[j]));
  // 3. Levenberg–Marquardt to convergence from the best end and its rivals.
  const ceres::Solver::Options solver = solver_options(options, options.max_iterations);
  ceres::Solver::Summary summary = converge_ends(residuals, ends, options, solver, x, result.search_log);
  // 4. The band at the fitted profile.
  LmProblem lm(residuals, x, options);
  check_band_at_fit(residuals, load, observations, options, solver, *lm.problem, x, summary, result);
  // 5. The solution, its covariance and the profile of its cost; a point of lower cost met on the
  //    profile restarts the fit from there (at most kProfileRestarts times).
  const bool sigma_known = options.noise_sigma_ln > 0.0;
  CovariancePasses passes;
  ProfileOutcome profile;
  for (int restart = 0;; ++restart) {
    const bool evaluated = record_solution(residuals, x, summary, observations, ppv_m_per_s,
                                           sigma_known ? options.noise_sigma_ln : 1.0, result);
    result.noise_variance_scale = sigma_known ? 1.0 : 2.0 * result.cost / static_cast<double>(m - n);
    passes = evaluated ? covariance_passes(residuals, x, *lm.problem, options, result) : CovariancePasses{};
    if (!passes.local) break;
    const int before_profile = residuals.evaluations();
    profile = profile_intervals(residuals, Eigen::Map<const Eigen::VectorXd>(x.data(), ni), 2.0 * result.cost,
                                passes.jacobian, passes.reported(),
                                kProfileDeltaChiSquare * result.noise_variance_scale, options);
    result.profile_evaluations += residuals.evaluations() - before_profile;
    if (profile.better && restart == kProfileRestarts) {
      result.search_log += fmt::format("profile: lower Σr² {:.4g} met after {} restarts, not refitted; ",
                                       profile.better->cost, restart);
    }
    if (!profile.better || restart == kProfileRestarts) break;
    std::vector<double> y(profile.better->x.data(), profile.better->x.data() + ni);
    residuals.set_steps(std::vector<double>(n, options.derivative_step_ln));  // the fit's, not the secant's
    LmProblem trial(residuals, y, options);
    ceres::Solver::Summary s;
    ceres::Solve(solver, trial.problem.get(), &s);
    result.search_log += fmt::format("profile: lower Σr² {:.4g} met, refitted to {:.4g}; ",
                                     profile.better->cost, 2.0 * s.final_cost);
    profile.better.reset();
    if (s.termination_type == ceres::FAILURE || !(s.final_cost < summary.final_cost)) break;
    std::copy(y.begin(), y.end(), x.begin());
    summary = s;
    result.profile_restarts = restart + 1;
  }
  // 6. σ, correlation, identifiability; 7. the quality of the fit.
  report_uncertainty(passes, profile, start, x, options, result);
  judge_fit(options, n, result);
  result.forward_evaluations = residuals.evaluations();
  result.forward_evaluation_s =
      result.forward_evaluations > 0 ? residuals.evaluation_time_s() / result.forward_evaluations : 0.0;
  result.wall_time_s = seconds_since(clock_start);
  return result;
}

SoilJacobianCheck check_soil_jacobian(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                                      const std::vector<double>& distances_m,
                                      const std::vector<double>& ppv_m_per_s, const SoilFitOptions& options,
                                      double relative_precision) {
  const std::vector<PpvObservation> observations = ppv_observations(distances_m, options.model.component);
  throw_if(fit_violations(profile, load, observations, ppv_m_per_s, options, RowNames::distances),
           "check_soil_jacobian");
  return check_soil_jacobian(profile, load, observations, ppv_m_per_s, options, relative_precision);
}

SoilJacobianCheck check_soil_jacobian(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                                      const std::vector<PpvObservation>& observations,
                                      const std::vector<double>& ppv_m_per_s, const SoilFitOptions& options,
                                      double relative_precision) {
  throw_if(fit_violations(profile, load, observations, ppv_m_per_s, options, RowNames::observations),
           "check_soil_jacobian");
  SoilFitOptions fixed = options;  // the band the fit would use at this profile
  if (!(fixed.model.band_limit_hz > 0.0))
    fixed.model.band_limit_hz = falling_weight_band(profile, load, observations, options.model).band_limit_hz;
  const PpvResiduals residuals(profile, load, observations, ppv_m_per_s, fixed);
  std::vector<double> x;
  for (SoilParameter p : options.parameters) x.push_back(std::log(parameter_value(profile, p)));
  // Ridders' extrapolation from steps of 0.1 % of |x| (x = ln p: 0.02 for a modulus, 1e-3 for
  // a thickness of 2.5 m) down by halves: the PPV is rugged on the scale of a few per cent, so
  // Ceres' default 1 % of |x| (20 % of a modulus) would probe it too coarsely; 5 extrapolations
  // keep the cost at about 2 × 5 evaluations per parameter.
  const detail::GradientProbe probe = detail::probe_gradient(residuals, x, 1e-3, 5, relative_precision);
  SoilJacobianCheck out;
  out.passed = probe.passed;
  out.jacobian = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      probe.jacobian.data(), probe.rows, probe.cols);
  out.numeric_jacobian =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          probe.numeric_jacobian.data(), probe.rows, probe.cols);
  out.max_relative_error = probe.max_relative_error;
  out.error_log = probe.error_log;
  return out;
}

}  // namespace railvib::identification
