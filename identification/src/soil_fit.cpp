// Soil calibration from falling-weight PPV (see soil_fit.hpp for the model, the fit and its
// diagnostics).
#include "railvib/identification/soil_fit.hpp"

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

/// The disc is replaced by its point-load cubature only when every receiver is at least this many
/// plate radii away: there the point-load response, smooth over the disc on the scale of the
/// shortest wavelength and of r, is integrated by the degree-3 rule to ~(k a)⁴/400 (the
/// disc–cubature difference is measured in soil_fit_test.cpp: 2.5e-5 of the PPV).
constexpr double kCubatureMinimumDistanceRadii = 5.0;

/// The initial search: the thickness grid spans start × 2^(k/kThicknessSteps), |k| <=
/// kThicknessSteps (a factor 2 each way in steps of 2^(1/5) = 15 %: the basin of the truth is
/// about ±10 % wide in h₁, measured); the modulus of the halfspace start × 2^(k/2), |k| <= 2;
/// short Levenberg–Marquardt runs of kSearchIterations from the kSearchRefinements best grid points
/// that are not grid neighbours of each other (from the level-fitted start without a grid).
constexpr int kThicknessSteps = 5;
constexpr std::size_t kSearchRefinements = 2;
constexpr int kSearchIterations = 4;

/// The secant covariance: central-difference steps of kSecantStepSigmas σ_j (the half-width of the
/// reported ±2σ interval), at most kMaxSecantStep (25 % in a parameter).
constexpr double kSecantStepSigmas = 2.0;
constexpr double kMaxSecantStep = 0.25;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

/// The rules of a profile the forward model accepts, all violations joined.
std::string profile_violations(const std::vector<SoilLayer>& profile) {
  std::string out;
  if (profile.empty()) return "profile: no layer (the last layer is the halfspace)\n";
  for (std::size_t l = 0; l < profile.size(); ++l) {
    const SoilLayer& s = profile[l];
    const bool last = l + 1 == profile.size();
    if (!last && !positive_finite(s.thickness_m)) {
      out += fmt::format(
          "profile[{}].thickness_m = {}: a layer above the halfspace needs a finite thickness > 0 m\n", l,
          s.thickness_m);
    }
    if (!positive_finite(s.youngs_modulus_pa)) {
      out += fmt::format("profile[{}].youngs_modulus_pa = {}: must be > 0 Pa\n", l, s.youngs_modulus_pa);
    }
    if (!(s.poisson_ratio >= 0.0 && s.poisson_ratio < 0.5)) {
      out += fmt::format("profile[{}].poisson_ratio = {}: must be in [0, 0.5)\n", l, s.poisson_ratio);
    }
    if (!positive_finite(s.density_kg_per_m3)) {
      out += fmt::format("profile[{}].density_kg_per_m3 = {}: must be > 0 kg/m³\n", l, s.density_kg_per_m3);
    }
    if (!(s.damping_ratio >= 0.0 && s.damping_ratio < 0.5)) {
      out += fmt::format("profile[{}].damping_ratio = {}: must be in [0, 0.5)\n", l, s.damping_ratio);
    }
    if (last && !(s.damping_ratio > 0.0)) {
      out += fmt::format(
          "profile[{}].damping_ratio = {}: the halfspace needs damping > 0 (e.g. 0.02) for the wavenumber "
          "integration\n",
          l, s.damping_ratio);
    }
  }
  return out;
}

std::string load_violations(const FallingWeightLoad& load) {
  std::string out;
  if (!positive_finite(load.plate_radius_m)) {
    out += fmt::format("FallingWeightLoad::plate_radius_m = {}: must be > 0 m\n", load.plate_radius_m);
  }
  if (load.force_n.empty()) {
    if (!positive_finite(load.drop_mass_kg)) {
      out += fmt::format("FallingWeightLoad::drop_mass_kg = {}: must be > 0 kg\n", load.drop_mass_kg);
    }
    if (!positive_finite(load.drop_height_m)) {
      out += fmt::format("FallingWeightLoad::drop_height_m = {}: must be > 0 m\n", load.drop_height_m);
    }
    if (!positive_finite(load.contact_stiffness_n_per_m)) {
      out += fmt::format("FallingWeightLoad::contact_stiffness_n_per_m = {}: must be > 0 N/m\n",
                         load.contact_stiffness_n_per_m);
    }
    if (!positive_finite(load.gravity_m_per_s2)) {
      out +=
          fmt::format("FallingWeightLoad::gravity_m_per_s2 = {}: must be > 0 m/s²\n", load.gravity_m_per_s2);
    }
  } else {
    if (!positive_finite(load.dt_s)) {
      out += fmt::format(
          "FallingWeightLoad::dt_s = {}: a measured force history needs a sampling interval > 0 s\n",
          load.dt_s);
    }
    if (load.force_n.size() < 3) {
      out += fmt::format("FallingWeightLoad::force_n has {} samples: a force history needs at least 3\n",
                         load.force_n.size());
    }
    bool finite = true, nonzero = false;
    for (double f : load.force_n) {
      finite = finite && std::isfinite(f);
      nonzero = nonzero || f != 0.0;
    }
    if (!finite) out += "FallingWeightLoad::force_n: every sample must be finite\n";
    if (!nonzero) out += "FallingWeightLoad::force_n: the force history is zero everywhere\n";
  }
  return out;
}

/// How the rows were given, for the messages: as distances_m (one component) or as observations.
enum class RowNames { distances, observations };

std::string observation_violations(const std::vector<PpvObservation>& observations, RowNames names) {
  const bool as_distances = names == RowNames::distances;
  std::string out;
  if (observations.empty()) {
    out += as_distances ? "distances_m: empty: at least one distance is needed\n"
                        : "observations: empty: at least one PPV observation is needed\n";
  }
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const double d = observations[i].distance_m;
    if (!positive_finite(d)) {
      out +=
          fmt::format("{}[{}]{} = {}: every distance must be a finite number > 0 m\n",
                      as_distances ? "distances_m" : "observations", i, as_distances ? "" : ".distance_m", d);
    }
  }
  return out;
}

std::string model_option_violations(const PpvModelOptions& o) {
  std::string out;
  if (!(o.band_limit_hz >= 0.0 && std::isfinite(o.band_limit_hz))) {
    out +=
        fmt::format("PpvModelOptions::band_limit_hz = {}: must be >= 0 Hz (0: automatic)\n", o.band_limit_hz);
  }
  if (!(o.band_energy_fraction > 0.0 && o.band_energy_fraction <= 0.1)) {
    out += fmt::format("PpvModelOptions::band_energy_fraction = {}: must be in (0, 0.1]\n",
                       o.band_energy_fraction);
  }
  if (o.samples_per_pulse < 20) {
    out += fmt::format("PpvModelOptions::samples_per_pulse = {}: must be >= 20\n", o.samples_per_pulse);
  }
  return out;
}

void throw_if(const std::string& violations, const std::string& where) {
  if (!violations.empty()) {
    std::string text = violations;
    if (text.back() == '\n') text.pop_back();
    throw InvalidInput(where + ": " + text);
  }
}

/// The largest of the non-negative samples q, refined by the parabola through it and its two
/// neighbours (exact for a quadratic peak; q_max itself when the peak is at an end).
double refined_peak(const std::vector<double>& q) {
  const auto it = std::max_element(q.begin(), q.end());
  const auto i = static_cast<std::size_t>(it - q.begin());
  if (i == 0 || i + 1 >= q.size()) return *it;
  const double a = q[i - 1], b = q[i], c = q[i + 1];
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return b;
  return b - (c - a) * (c - a) / (8.0 * curvature);
}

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
    case SoilParameter::damping_ratio:
      return profile.back().damping_ratio;
    default:
      throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(p)));
  }
}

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
    case SoilParameter::damping_ratio:
      for (SoilLayer& s : profile) s.damping_ratio = value;
      return;
    default:
      throw NotImplemented("SoilParameter " + std::to_string(static_cast<int>(p)));
  }
}

std::pair<double, double> parameter_bounds(const SoilFitOptions& o, SoilParameter p) {
  switch (p) {
    case SoilParameter::top_youngs_modulus:
    case SoilParameter::halfspace_youngs_modulus:
      return {o.min_youngs_modulus_pa, o.max_youngs_modulus_pa};
    case SoilParameter::top_thickness:
      return {o.min_thickness_m, o.max_thickness_m};
    case SoilParameter::damping_ratio:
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
    if (model_.band_limit_hz == 0.0) model_.band_limit_hz = ppv_band_limit_hz(load_, model_);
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
                (residuals_at(plus) - residuals_at(minus)) / (2.0 * steps_[j]);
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

  /// Sets the central-difference step of each x_j (forgets the cached Jacobian).
  void set_steps(std::vector<double> steps) {
    steps_ = std::move(steps);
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
  // Cache and statistics (Ceres calls Evaluate from one thread: num_threads = 1): the last point
  // evaluated and the last point with a Jacobian.
  mutable Eigen::VectorXd last_x_, last_residuals_;
  mutable Eigen::VectorXd jacobian_x_, jacobian_residuals_;
  mutable Eigen::MatrixXd jacobian_;
  mutable int evaluations_ = 0;
  mutable double evaluation_time_s_ = 0.0;
  mutable std::string last_failure_;
};

/// A bounded Levenberg–Marquardt problem on x = ln p over the (not owned) residuals.
struct LmProblem {
  LmProblem(PpvResiduals& f, std::vector<double>& x, const SoilFitOptions& options) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(problem_options);
    problem->AddResidualBlock(&f, nullptr, x.data());
    for (std::size_t j = 0; j < x.size(); ++j) {
      const auto [lo, hi] = parameter_bounds(options, f.parameters()[j]);
      problem->SetParameterLowerBound(x.data(), static_cast<int>(j), std::log(lo));
      problem->SetParameterUpperBound(x.data(), static_cast<int>(j), std::log(hi));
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

/// The initial guess of fit_soil from the start x with residuals r0 (see soil_fit.hpp,
/// "Initial guess"). Returns the guess; `log` gets one line per stage.
Eigen::VectorXd searched_start(PpvResiduals& f, const Eigen::VectorXd& x, const Eigen::VectorXd& r0,
                               const SoilFitOptions& options, std::string& log) {
  const std::vector<SoilParameter>& p = f.parameters();
  const auto level = std::find(p.begin(), p.end(), SoilParameter::top_youngs_modulus);
  const bool has_level = level != p.end();
  const auto l = static_cast<Eigen::Index>(level - p.begin());
  const auto clamp_to_bounds = [&](Eigen::VectorXd& y) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      const auto [lo, hi] = parameter_bounds(options, p[j]);
      y[static_cast<Eigen::Index>(j)] =
          std::clamp(y[static_cast<Eigen::Index>(j)], std::log(lo), std::log(hi));
    }
  };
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
      case SoilParameter::damping_ratio:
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
  Eigen::VectorXd best = centre;
  double best_cost = centre_cost;
  const ceres::Solver::Options solver = solver_options(options, kSearchIterations);
  for (const Eigen::VectorXd& s : starts) {
    std::vector<double> y(s.data(), s.data() + s.size());
    LmProblem problem(f, y, options);
    ceres::Solver::Summary summary;
    ceres::Solve(solver, problem.problem.get(), &summary);
    const double cost = 2.0 * summary.final_cost;
    log += fmt::format("LM({}) from Σr² {:.4g} to {:.4g}; ", kSearchIterations, 2.0 * summary.initial_cost,
                       cost);
    if (summary.termination_type != ceres::FAILURE && cost < best_cost) {
      best_cost = cost;
      best = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
    }
  }
  return best;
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
      const auto [lo, hi] = parameter_bounds(options, p);
      if (p == SoilParameter::damping_ratio) {
        for (std::size_t l = 0; l < start.size(); ++l) {
          if (start[l].damping_ratio != v) {
            out += fmt::format(
                "start profile[{}].damping_ratio = {} differs from the halfspace's {}: the fitted damping "
                "ratio "
                "is one value for every layer\n",
                l, start[l].damping_ratio, v);
          }
        }
      }
      if (!(v >= lo && v <= hi)) {
        out += fmt::format("start value of {} = {}: outside the bounds [{}, {}] of SoilFitOptions\n",
                           parameter_name(p), v, lo, hi);
      }
    }
  }
  return out;
}

}  // namespace

double impact_speed_m_per_s(const FallingWeightLoad& load) {
  return std::sqrt(2.0 * load.gravity_m_per_s2 * load.drop_height_m);
}

double pulse_duration_s(const FallingWeightLoad& load) {
  return std::numbers::pi * std::sqrt(load.drop_mass_kg / load.contact_stiffness_n_per_m);
}

ForceHistory drop_force_history(const FallingWeightLoad& load, int samples_per_pulse) {
  throw_if(load_violations(load), "drop_force_history");
  if (samples_per_pulse < 2) {
    throw InvalidInput(
        fmt::format("drop_force_history: samples_per_pulse = {}: must be >= 2", samples_per_pulse));
  }
  if (!load.force_n.empty()) return {"measured", load.dt_s, load.force_n};
  const double omega = std::sqrt(load.contact_stiffness_n_per_m / load.drop_mass_kg);
  const double peak = load.drop_mass_kg * impact_speed_m_per_s(load) * omega;
  const double duration = std::numbers::pi / omega;
  ForceHistory f;
  f.source = "modelled drop";
  f.dt_s = duration / samples_per_pulse;
  for (int i = 0; i <= samples_per_pulse; ++i) {
    f.force_n.push_back(i == samples_per_pulse ? 0.0 : peak * std::sin(omega * i * f.dt_s));
  }
  return f;
}

PpvComponent ppv_component(char code) {
  switch (code) {
    case 'z':
    case 'Z':
      return PpvComponent::vertical;
    case 'x':
    case 'X':
      return PpvComponent::radial;
    case 'v':
    case 'V':
    case 's':
    case 'S':
      return PpvComponent::vector_sum;
    default:
      throw InvalidInput(
          fmt::format("PPV component '{}': must be 'z' (vertical), 'x' (radial, along the line of receivers) "
                      "or 'v' (vector "
                      "sum); 'y' is zero on the axis of the drop",
                      code));
  }
}

char ppv_component_code(PpvComponent component) {
  switch (component) {
    case PpvComponent::vertical:
      return 'z';
    case PpvComponent::radial:
      return 'x';
    case PpvComponent::vector_sum:
      return 'v';
    default:
      throw NotImplemented("PpvComponent " + std::to_string(static_cast<int>(component)));
  }
}

std::vector<PpvObservation> ppv_observations(const std::vector<double>& distances_m, PpvComponent component) {
  std::vector<PpvObservation> out;
  out.reserve(distances_m.size());
  for (double d : distances_m) out.push_back({d, component});
  return out;
}

double ppv_band_limit_hz(const FallingWeightLoad& load, const PpvModelOptions& options) {
  throw_if(load_violations(load) + model_option_violations(options), "ppv_band_limit_hz");
  if (options.band_limit_hz > 0.0) return options.band_limit_hz;
  const ForceHistory f = drop_force_history(load, options.samples_per_pulse);
  const double nyquist = 0.5 / f.dt_s;
  // Zero-padded to at least 1 s and 16 record lengths: a fine frequency grid for the cumulative
  // energy.
  const double record_s = static_cast<double>(f.force_n.size()) * f.dt_s;
  const auto padded = static_cast<std::size_t>(std::ceil(std::max(1.0, 16.0 * record_s) / f.dt_s));
  const Spectrum s = real_fourier_transform(f.force_n, f.dt_s, std::max(padded, f.force_n.size()));
  double total = 0.0;
  for (const auto& v : s.value) total += std::norm(v);
  // The synthesis tapers the top 20 % of its band (site_response.hpp): the energy criterion is
  // applied at the start of the taper, 0.8 f_B.
  double above = total, f_energy = s.frequency_hz.back();
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    above -= std::norm(s.value[k]);
    if (above <= options.band_energy_fraction * total) {
      f_energy = s.frequency_hz[k];
      break;
    }
  }
  const double band = 10.0 * std::ceil(f_energy / 0.8 / 10.0);
  return std::min(band, nyquist);
}

std::vector<double> falling_weight_ppv(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                                       const std::vector<PpvObservation>& observations,
                                       const PpvModelOptions& options) {
  throw_if(profile_violations(profile) + load_violations(load) +
               observation_violations(observations, RowNames::observations) +
               model_option_violations(options),
           "falling_weight_ppv");
  // One receiver per distinct distance, whatever the components observed there.
  std::vector<double> distances_m;
  distances_m.reserve(observations.size());
  for (const PpvObservation& o : observations) distances_m.push_back(o.distance_m);
  std::sort(distances_m.begin(), distances_m.end());
  distances_m.erase(std::unique(distances_m.begin(), distances_m.end()), distances_m.end());
  const ForceHistory force = drop_force_history(load, options.samples_per_pulse);
  const double band = ppv_band_limit_hz(load, options);
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = force.dt_s;
  const double nearest = distances_m.front();
  if (options.disc_by_cubature && nearest >= kCubatureMinimumDistanceRadii * load.plate_radius_m) {
    // The disc as point loads: Stroud's degree-3 rule S2:3-1 on the disc, four points at radius
    // a/√2 with weight 1/4 each, here at (±a/2, ±a/2). The receivers are on the x axis, so the
    // points at ±y give them the same v_x and v_z (their v_y cancel): each pair is one point of
    // weight 1/2 at +y, and the y component is not used. The two share one point-load wavenumber
    // integral per frequency; the Bessel functions of the 2 × m offsets dominate the cost.
    loads.footprint.shape = halfspace::SurfaceLoad::Shape::point;
    const double half = 0.5 * load.plate_radius_m;
    const std::pair<Eigen::Vector2d, double> rule[] = {{{half, half}, 0.5}, {{-half, half}, 0.5}};
    for (const auto& [centre, weight] : rule) {
      loads.centres_m.push_back(centre);
      loads.forces_n.push_back(force.force_n);
      for (double& f : loads.forces_n.back()) f *= weight;
    }
  } else {
    loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
    loads.footprint.radius_m = load.plate_radius_m;
    loads.centres_m = {Eigen::Vector2d::Zero()};
    loads.forces_n = {force.force_n};
  }
  std::vector<Receiver> receivers;
  for (std::size_t i = 0; i < distances_m.size(); ++i) {
    receivers.push_back({fmt::format("r{}", i), distances_m[i], 0.0, 0.0});
  }
  const halfspace::ReceiverVelocities v =
      halfspace::receiver_velocities(profile, loads, receivers, band, options.integration);
  // Each observation takes the peak of its component from the histories of its distance.
  std::vector<double> ppv, q;
  ppv.reserve(observations.size());
  for (const PpvObservation& o : observations) {
    const auto receiver = static_cast<std::size_t>(
        std::lower_bound(distances_m.begin(), distances_m.end(), o.distance_m) - distances_m.begin());
    const auto& history = v.velocity_m_per_s.at(receiver);
    const auto& vx = history[0];
    const auto& vz = history[2];
    q.resize(vz.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
      switch (o.component) {
        case PpvComponent::vertical:
          q[i] = std::abs(vz[i]);
          break;
        case PpvComponent::radial:
          q[i] = std::abs(vx[i]);
          break;
        case PpvComponent::vector_sum:
          q[i] = std::sqrt(vx[i] * vx[i] + vz[i] * vz[i]);  // v_y = 0 on the x axis
          break;
        default:
          throw NotImplemented("PpvComponent " + std::to_string(static_cast<int>(o.component)));
      }
    }
    ppv.push_back(refined_peak(q));
  }
  return ppv;
}

std::vector<double> falling_weight_ppv(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                                       const std::vector<double>& distances_m,
                                       const PpvModelOptions& options) {
  throw_if(profile_violations(profile) + load_violations(load) +
               observation_violations(ppv_observations(distances_m, options.component), RowNames::distances) +
               model_option_violations(options),
           "falling_weight_ppv");
  return falling_weight_ppv(profile, load, ppv_observations(distances_m, options.component), options);
}

std::vector<double> synthetic_ppv(const std::vector<SoilLayer>& truth, const FallingWeightLoad& load,
                                  const std::vector<double>& distances_m, double noise, unsigned seed,
                                  const PpvModelOptions& options) {
  throw_if(observation_violations(ppv_observations(distances_m, options.component), RowNames::distances),
           "synthetic_ppv");
  return synthetic_ppv(truth, load, ppv_observations(distances_m, options.component), noise, seed, options);
}

std::vector<double> synthetic_ppv(const std::vector<SoilLayer>& truth, const FallingWeightLoad& load,
                                  const std::vector<PpvObservation>& observations, double noise,
                                  unsigned seed, const PpvModelOptions& options) {
  if (!(noise >= 0.0 && std::isfinite(noise))) {
    throw InvalidInput(
        fmt::format("synthetic_ppv: noise = {}: σ of ln PPV must be a finite number >= 0", noise));
  }
  std::vector<double> ppv = falling_weight_ppv(truth, load, observations, options);
  if (noise == 0.0) return ppv;
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, noise);
  for (double& v : ppv) v *= std::exp(normal(generator));
  return ppv;
}

std::string parameter_name(SoilParameter parameter) {
  switch (parameter) {
    case SoilParameter::top_youngs_modulus:
      return "top_youngs_modulus_pa";
    case SoilParameter::top_thickness:
      return "top_thickness_m";
    case SoilParameter::halfspace_youngs_modulus:
      return "halfspace_youngs_modulus_pa";
    case SoilParameter::damping_ratio:
      return "damping_ratio";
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
    out << fmt::format(" ± {:.3g} ({:.1f} %){}\n", standard_deviation[j], 100.0 * log_standard_deviation[j],
                       identifiable[j] ? "" : "  NOT IDENTIFIABLE");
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
      "  {} iterations, {} forward evaluations ({} in the initial search) of {:.3f} s, {:.2f} s in all; "
      "Ceres: {}\n",
      iterations, forward_evaluations, search_evaluations, forward_evaluation_s, wall_time_s, ceres_message);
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

  PpvResiduals cost_function(start, load, observations, ppv_m_per_s, options);
  PpvResiduals* residuals = &cost_function;
  const Eigen::VectorXd x_start = Eigen::Map<const Eigen::VectorXd>(x.data(), ni);
  const Eigen::VectorXd r_start = residuals->residuals_at(x_start);
  result.initial_cost = 0.5 * r_start.squaredNorm();
  if (options.initial_search) {
    const Eigen::VectorXd guess = searched_start(*residuals, x_start, r_start, options, result.search_log);
    for (std::size_t j = 0; j < n; ++j) x[j] = guess[static_cast<Eigen::Index>(j)];
  }
  result.search_evaluations = residuals->evaluations();
  for (std::size_t j = 0; j < n; ++j) result.searched.push_back(std::exp(x[j]));
  LmProblem lm(*residuals, x, options);
  ceres::Problem& problem = *lm.problem;
  const ceres::Solver::Options solver = solver_options(options, options.max_iterations);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  result.cost = summary.final_cost;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.ceres_message = summary.message;
  if (!residuals->last_failure().empty())
    result.ceres_message += " (last model failure: " + residuals->last_failure() + ")";
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  for (std::size_t j = 0; j < n; ++j) result.value.push_back(std::exp(x[j]));
  Eigen::VectorXd x_final = Eigen::Map<const Eigen::VectorXd>(x.data(), ni);
  result.profile = residuals->profile_at(x_final);

  const bool sigma_known = options.noise_sigma_ln > 0.0;
  const double sigma = sigma_known ? options.noise_sigma_ln : 1.0;

  // The residuals at the solution (cached: no new forward evaluation).
  result.observations = observations;
  std::vector<double> r(m);
  const double* parameter_blocks[] = {x.data()};
  const bool evaluated = residuals->Evaluate(parameter_blocks, r.data(), nullptr);
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    result.residual_ln.push_back(sigma * r[i]);
    result.model_ppv_m_per_s.push_back(ppv_m_per_s[i] * std::exp(sigma * r[i]));
    sum_squares += result.residual_ln.back() * result.residual_ln.back();
  }
  result.rms_residual_ln = std::sqrt(sum_squares / static_cast<double>(m));
  result.rms_residual_db = 20.0 / std::numbers::ln10 * result.rms_residual_ln;

  // Covariance of x: (JᵀJ)⁻¹ from Ceres, times s² = 2·cost/(m − n) when σ is not known; first
  // with the Jacobian of the fit, then (secant_covariance) with steps of 2σ_j.
  result.noise_variance_scale = sigma_known ? 1.0 : 2.0 * result.cost / static_cast<double>(m - n);
  const auto covariance_now = [&]() -> std::optional<Eigen::MatrixXd> {
    std::vector<double> jacobian_row_major(m * n), rr(m);
    double* jacobian_blocks[] = {jacobian_row_major.data()};
    if (!residuals->Evaluate(parameter_blocks, rr.data(), jacobian_blocks)) return std::nullopt;
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
        jacobian_row_major.data(), static_cast<Eigen::Index>(m), ni);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jac.transpose() * jac);
    const double largest = eigen.eigenvalues().maxCoeff();
    result.reciprocal_condition =
        largest > 0.0 ? std::max(0.0, eigen.eigenvalues().minCoeff()) / largest : 0.0;
    if (!(result.reciprocal_condition >= options.min_reciprocal_condition)) return std::nullopt;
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
  // The first pass (the fit's Jacobian), then the secant (steps of 2σ_j of the first pass).
  std::optional<Eigen::MatrixXd> local, secant;
  if (evaluated) local = covariance_now();
  double reciprocal_condition = result.reciprocal_condition;
  if (local) {
    for (Eigen::Index j = 0; j < ni; ++j)
      result.local_log_standard_deviation.push_back(std::sqrt((*local)(j, j)));
    if (options.secant_covariance) {
      std::vector<double> steps;
      for (double s : result.local_log_standard_deviation) {
        steps.push_back(std::clamp(kSecantStepSigmas * s, options.derivative_step_ln, kMaxSecantStep));
      }
      residuals->set_steps(steps);
      secant = covariance_now();
      reciprocal_condition = std::min(reciprocal_condition, result.reciprocal_condition);
    }
  }
  result.reciprocal_condition = reciprocal_condition;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.standard_deviation.assign(n, nan);
  result.log_standard_deviation.assign(n, nan);
  result.correlation = Eigen::MatrixXd::Constant(ni, ni, nan);
  result.identifiable.assign(n, true);
  std::vector<std::string> reasons;
  const auto correlation_of = [](const Eigen::MatrixXd& c) {
    Eigen::MatrixXd rho(c.rows(), c.cols());
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      for (Eigen::Index j = 0; j < c.cols(); ++j) rho(i, j) = c(i, j) / std::sqrt(c(i, i) * c(j, j));
    }
    return rho;
  };
  if (!local) {
    result.identifiable.assign(n, false);
    reasons.push_back(
        fmt::format("the covariance is rank-deficient or ill-conditioned (reciprocal condition number of JᵀJ "
                    "{:.3g}, minimum {:.3g}): the data do not determine every parameter; fit fewer",
                    result.reciprocal_condition, options.min_reciprocal_condition));
  } else {
    // Reported: the secant's covariance when there is one. Judged: the worse of both (a flat
    // direction at the minimum is not made identifiable by a secant clamped at 25 %).
    const Eigen::MatrixXd& c = secant ? *secant : *local;
    result.correlation = correlation_of(c);
    for (Eigen::Index j = 0; j < ni; ++j) {
      const double s = std::sqrt(std::max(0.0, c(j, j)));
      result.log_standard_deviation[static_cast<std::size_t>(j)] = s;
      result.standard_deviation[static_cast<std::size_t>(j)] = result.value[static_cast<std::size_t>(j)] * s;
    }
    const Eigen::MatrixXd local_correlation = correlation_of(*local);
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
    const auto [lo, hi] = parameter_bounds(options, options.parameters[j]);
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

  // Quality of the fit.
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

  result.forward_evaluations = residuals->evaluations();
  result.forward_evaluation_s =
      result.forward_evaluations > 0 ? residuals->evaluation_time_s() / result.forward_evaluations : 0.0;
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
  const PpvResiduals residuals(profile, load, observations, ppv_m_per_s, options);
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
