// Track support identification from a measured receptance (equations in track_fit.hpp).
#include "railvib/identification/track_fit.hpp"
#include "railvib/common/timing.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include "railvib/common/errors.hpp"

namespace railvib::identification {

namespace {

using Complex = std::complex<double>;
using vehicle_track::TrackModel;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
/// 20 log10(x) = kDbPerNeper · ln(x).
const double kDbPerNeper = 20.0 / std::log(10.0);

/// Not identifiable above this |correlation| with another parameter or relative σ.
constexpr double kUnidentifiableCorrelation = 0.95;
constexpr double kUnidentifiableRelativeSigma = 0.5;
/// Runs whose final cost is within this relative distance of the best, or within an RMS
/// weighted residual of 1e-6 of it (noise-free data), are "at the best".
constexpr double kSameMinimumRelativeCost = 1.0e-6;
constexpr double kSameMinimumCostPerResidual = 1.0e-12;
/// The whiteness test of the residuals needs this many frequencies: the lag-1 autocorrelation
/// of white noise has σ = 1/√n_f, so the default threshold 0.5 is >= 3.2 σ for n_f >= 40.
constexpr int kMinimumPointsForWhiteness = 40;
/// A θ within this of a bound [-] (a relative 1e-6 in p) counts as on the bound.
constexpr double kOnBoundTolerance = 1.0e-6;

/// Peak picking of the initial guess: the full-track and rail-on-pad peaks are searched below
/// kPinnedPinnedGuard f_pp (the pinned–pinned peak is not a support resonance); a rail-on-pad
/// peak must lie above kSecondPeakMinRatio f_1 and stand kPeakProminenceDb above the higher of
/// the minima on either side (five times the 0.1 dB scatter of 2 % noise smoothed over 3 points).
constexpr double kPinnedPinnedGuard = 0.8;
constexpr double kSecondPeakMinRatio = 1.3;
constexpr double kPeakProminenceDb = 0.5;
/// Points averaged at the low end of the band for |α_lo| and f_lo; the phase regression for τ
/// uses every frequency below kLowBandFraction f_1 (at least these).
constexpr int kLowEndPoints = 3;
constexpr double kLowBandFraction = 0.5;
/// The 3/4 power of κ in α widens the SDOF half-power band by √(2^{4/3} − 1).
const double kHalfPowerWidening = std::sqrt(std::pow(2.0, 4.0 / 3.0) - 1.0);

// ---------------------------------------------------------------------------------------------
// Parameters

/// The fitted parameters: k_p, c_p, k_b, c_b [, m_s], as TrackModel fields.
struct ParameterSet {
  bool fit_sleeper_mass = false;

  [[nodiscard]] int count() const { return fit_sleeper_mass ? 5 : 4; }

  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> n = {"railpad_stiffness_n_per_m", "railpad_damping_n_s_per_m",
                                  "ballast_stiffness_n_per_m", "ballast_damping_n_s_per_m"};
    if (fit_sleeper_mass) n.emplace_back("sleeper_mass_kg");
    return n;
  }

  [[nodiscard]] std::vector<double> values(const TrackModel& t) const {
    std::vector<double> v = {t.railpad_stiffness_n_per_m, t.railpad_damping_n_s_per_m,
                             t.ballast_stiffness_n_per_m, t.ballast_damping_n_s_per_m};
    if (fit_sleeper_mass) v.push_back(t.sleeper_mass_kg);
    return v;
  }

  [[nodiscard]] TrackModel with(TrackModel t, const double* p) const {
    t.railpad_stiffness_n_per_m = p[0];
    t.railpad_damping_n_s_per_m = p[1];
    t.ballast_stiffness_n_per_m = p[2];
    t.ballast_damping_n_s_per_m = p[3];
    if (fit_sleeper_mass) t.sleeper_mass_kg = p[4];
    return t;
  }

  /// ∂s/∂p_j in the order of names().
  void seat_derivatives(const SeatStiffness& s, Complex* d) const {
    d[0] = s.d_railpad_stiffness;
    d[1] = s.d_railpad_damping;
    d[2] = s.d_ballast_stiffness;
    d[3] = s.d_ballast_damping;
    if (fit_sleeper_mass) d[4] = s.d_sleeper_mass;
  }
};

// ---------------------------------------------------------------------------------------------
// Validation and data selection

void check_start(const TrackModel& start, const ParameterSet& parameters) {
  std::string errors;
  auto positive = [&errors](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      errors += fmt::format("{}start.{} = {}: must be finite and > 0 (fitted as ln p)",
                            errors.empty() ? "" : "; ", name, value);
    }
  };
  positive("railpad_stiffness_n_per_m", start.railpad_stiffness_n_per_m);
  positive("railpad_damping_n_s_per_m", start.railpad_damping_n_s_per_m);
  positive("ballast_stiffness_n_per_m", start.ballast_stiffness_n_per_m);
  positive("ballast_damping_n_s_per_m", start.ballast_damping_n_s_per_m);
  if (parameters.fit_sleeper_mass) {
    positive("sleeper_mass_kg", start.sleeper_mass_kg);
  } else if (!(start.sleeper_mass_kg >= 0.0)) {
    errors += fmt::format("{}start.sleeper_mass_kg = {} kg: must be >= 0 kg", errors.empty() ? "" : "; ",
                          start.sleeper_mass_kg);
  }
  if (!errors.empty()) throw InvalidInput("fit_track: " + errors);
}

void check_data(const std::vector<double>& f, const std::vector<Complex>& alpha) {
  if (f.size() != alpha.size()) {
    throw InvalidInput(fmt::format(
        "track receptance data: frequency_hz has {} values and receptance_m_per_n {}: must be equal",
        f.size(), alpha.size()));
  }
  if (f.empty()) throw InvalidInput("track receptance data: no frequencies: give at least one");
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!(f[i] > 0.0) || !std::isfinite(f[i])) {
      throw InvalidInput(
          fmt::format("track receptance data: frequency_hz[{}] = {} Hz: must be finite and > 0 Hz", i, f[i]));
    }
    if (i > 0 && !(f[i] > f[i - 1])) {
      throw InvalidInput(fmt::format(
          "track receptance data: frequency_hz[{}] = {} Hz: must be greater than frequency_hz[{}] = {} Hz "
          "(strictly increasing)",
          i, f[i], i - 1, f[i - 1]));
    }
    if (!std::isfinite(alpha[i].real()) || !std::isfinite(alpha[i].imag()) || alpha[i] == 0.0) {
      throw InvalidInput(
          fmt::format("track receptance data: receptance_m_per_n[{}] = ({}, {}) m/N at {} Hz: must be finite "
                      "and non-zero",
                      i, alpha[i].real(), alpha[i].imag(), f[i]));
    }
  }
}

/// The measured data of the fit, in the band and thinned.
struct FitData {
  std::vector<double> frequency_hz;
  std::vector<double> angular_frequency;
  std::vector<Complex> alpha;
  std::vector<double> log_magnitude;  ///< ln|α_m|
};

FitData select_data(const std::vector<double>& f, const std::vector<Complex>& alpha, const TrackFitOptions& o,
                    int parameter_count) {
  check_data(f, alpha);
  if (o.fmin_hz > f.back() || o.fmax_hz < f.front()) {
    throw InvalidInput(fmt::format(
        "fit_track: the band fmin_hz = {} Hz to fmax_hz = {} Hz lies outside the data ({} Hz to {} Hz): "
        "choose a band that overlaps the measured frequencies",
        o.fmin_hz, o.fmax_hz, f.front(), f.back()));
  }
  std::vector<std::size_t> in_band;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i] >= o.fmin_hz && f[i] <= o.fmax_hz) in_band.push_back(i);
  }
  std::vector<std::size_t> chosen = in_band;
  if (o.max_points > 0 && static_cast<int>(in_band.size()) > o.max_points) {
    chosen.clear();
    const double lo = std::log(f[in_band.front()]), hi = std::log(f[in_band.back()]);
    std::size_t cursor = 0;
    for (int t = 0; t < o.max_points; ++t) {
      const double target = lo + (hi - lo) * t / (o.max_points - 1);
      while (cursor + 1 < in_band.size() && std::abs(std::log(f[in_band[cursor + 1]]) - target) <=
                                                std::abs(std::log(f[in_band[cursor]]) - target)) {
        ++cursor;
      }
      if (chosen.empty() || chosen.back() != in_band[cursor]) chosen.push_back(in_band[cursor]);
    }
  }
  if (static_cast<int>(chosen.size()) < parameter_count + 1) {
    throw InvalidInput(fmt::format(
        "fit_track: only {} frequencies in the band fmin_hz = {} Hz to fmax_hz = {} Hz{}: need at least "
        "n + 1 = {} for n = {} fitted parameters (widen the band or raise max_points)",
        chosen.size(), o.fmin_hz, o.fmax_hz, o.max_points > 0 ? " after thinning to max_points" : "",
        parameter_count + 1, parameter_count));
  }
  FitData data;
  for (std::size_t i : chosen) {
    data.frequency_hz.push_back(f[i]);
    data.angular_frequency.push_back(2.0 * std::numbers::pi * f[i]);
    data.alpha.push_back(alpha[i]);
    data.log_magnitude.push_back(std::log(std::abs(alpha[i])));
  }
  return data;
}

// ---------------------------------------------------------------------------------------------
// Residuals and their analytic Jacobian

/// ln(|α_m|/|α|) and wrap(arg α_m − arg α) per frequency.
struct Misfit {
  std::vector<double> log_ratio;
  std::vector<double> phase_rad;
};

class Evaluator {
 public:
  Evaluator(const TrackReceptanceModel& model, const FitData& data, const TrackFitOptions& options,
            ParameterSet parameters)
      : model_(model),
        data_(data),
        parameters_(parameters),
        magnitude_weight_(options.magnitude_weight),
        phase_weight_(options.phase_weight) {}

  [[nodiscard]] int parameter_count() const { return parameters_.count(); }
  [[nodiscard]] int residuals_per_frequency() const {
    return (magnitude_weight_ > 0.0 ? 1 : 0) + (phase_weight_ > 0.0 ? 1 : 0);
  }
  [[nodiscard]] int residual_count() const {
    return residuals_per_frequency() * static_cast<int>(data_.frequency_hz.size());
  }
  [[nodiscard]] TrackModel model_at(const double* theta) const {
    double p[5];
    for (int j = 0; j < parameter_count(); ++j) p[j] = std::exp(theta[j]);
    return parameters_.with(model_.track(), p);
  }

  /// Residuals at θ = ln p and, if `jacobian` is given, ∂r/∂θ (row-major). False when the model
  /// cannot be evaluated there (Ceres then rejects the step).
  bool evaluate(const double* theta, double* residuals, double* jacobian, Misfit* misfit = nullptr) const {
    const int n = parameter_count();
    const std::size_t count = data_.frequency_hz.size();
    const TrackModel trial = model_at(theta);
    std::vector<Complex> seat(count), seat_derivative(count * static_cast<std::size_t>(n));
    std::vector<Complex> alpha, d_alpha_d_seat;
    try {
      for (std::size_t i = 0; i < count; ++i) {
        const SeatStiffness s = seat_stiffness(trial, data_.angular_frequency[i]);
        seat[i] = s.value_n_per_m;
        parameters_.seat_derivatives(s, &seat_derivative[i * static_cast<std::size_t>(n)]);
      }
      model_.evaluate(data_.angular_frequency, seat, alpha, jacobian != nullptr ? &d_alpha_d_seat : nullptr);
    } catch (const NumericalError&) {
      return false;
    }
    double p[5];
    for (int j = 0; j < n; ++j) p[j] = std::exp(theta[j]);
    if (misfit != nullptr) {
      misfit->log_ratio.resize(count);
      misfit->phase_rad.resize(count);
    }
    int row = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const Complex a = alpha[i];
      if (!std::isfinite(a.real()) || !std::isfinite(a.imag()) || a == 0.0) return false;
      const double log_ratio = data_.log_magnitude[i] - std::log(std::abs(a));
      const double phase = std::arg(data_.alpha[i] * std::conj(a));  // wrap(arg α_m − arg α)
      if (misfit != nullptr) {
        misfit->log_ratio[i] = log_ratio;
        misfit->phase_rad[i] = phase;
      }
      // ∂ ln α/∂θ_j = p_j (∂α/∂s)(∂s/∂p_j)/α; ln α = ln|α| + i arg α.
      Complex d_log_alpha[5];
      if (jacobian != nullptr) {
        const Complex q = d_alpha_d_seat[i] / a;
        for (int j = 0; j < n; ++j)
          d_log_alpha[j] = p[j] * q * seat_derivative[i * static_cast<std::size_t>(n) + j];
      }
      if (magnitude_weight_ > 0.0) {
        if (residuals != nullptr) residuals[row] = magnitude_weight_ * log_ratio;
        if (jacobian != nullptr) {
          for (int j = 0; j < n; ++j) jacobian[row * n + j] = -magnitude_weight_ * d_log_alpha[j].real();
        }
        ++row;
      }
      if (phase_weight_ > 0.0) {
        if (residuals != nullptr) residuals[row] = phase_weight_ * phase;
        if (jacobian != nullptr) {
          for (int j = 0; j < n; ++j) jacobian[row * n + j] = -phase_weight_ * d_log_alpha[j].imag();
        }
        ++row;
      }
    }
    return true;
  }

 private:
  const TrackReceptanceModel& model_;
  const FitData& data_;
  ParameterSet parameters_;
  double magnitude_weight_;
  double phase_weight_;
};

/// The cost of track_fit.hpp as one Ceres residual block: 2 n_f residuals, θ of size n.
class TrackCost final : public ceres::CostFunction {
 public:
  explicit TrackCost(const Evaluator& evaluator) : evaluator_(evaluator) {
    set_num_residuals(evaluator.residual_count());
    mutable_parameter_block_sizes()->push_back(evaluator.parameter_count());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return evaluator_.evaluate(parameters[0], residuals, jacobians != nullptr ? jacobians[0] : nullptr);
  }

 private:
  const Evaluator& evaluator_;
};

// ---------------------------------------------------------------------------------------------
// Initial guess from the data (the steps of InitialGuess::from_data)

/// Index of the largest value of y[lo, hi), or hi when the range is empty.
std::size_t argmax(const std::vector<double>& y, std::size_t lo, std::size_t hi) {
  std::size_t best = hi;
  for (std::size_t i = lo; i < hi; ++i) {
    if (best == hi || y[i] > y[best]) best = i;
  }
  return best;
}

/// The frequency where y falls below `level` walking from `peak` by `step` (±1), linearly
/// interpolated; 0 when y rises again or the range [lo, hi) ends first.
double crossing_hz(const std::vector<double>& f, const std::vector<double>& y, std::size_t peak, int step,
                   std::size_t lo, std::size_t hi, double level) {
  std::size_t i = peak;
  while (true) {
    const long next = static_cast<long>(i) + step;
    if (next < static_cast<long>(lo) || next >= static_cast<long>(hi)) return 0.0;
    const auto j = static_cast<std::size_t>(next);
    if (y[j] < level) {
      const double t = (y[i] - level) / (y[i] - y[j]);
      return f[i] + t * (f[j] - f[i]);
    }
    if (y[j] > y[i] + 1e-12) return 0.0;  // another rise before the half-power level
    i = j;
  }
}

struct Guess {
  TrackModel model;
  std::string notes;
};

Guess guess_from_data(const TrackModel& start, const TrackReceptanceModel& model, const FitData& data) {
  Guess g{start, ""};
  auto note = [&g](const std::string& text) { g.notes += (g.notes.empty() ? "" : "; ") + text; };
  const std::vector<double>& f = data.frequency_hz;
  const std::size_t count = f.size();
  const double ei = start.rail_youngs_modulus_pa * start.rail_second_moment_m4;
  const double d = start.sleeper_spacing_m;
  const double rail_mass = start.rail_mass_per_length_kg_per_m * d;  // m_R
  const double sleeper_mass = start.sleeper_mass_kg;                 // m_s
  const double f_pp = start.pinned_pinned_rad_per_s() / (2.0 * std::numbers::pi);

  // Low end of the band.
  const std::size_t low = std::min<std::size_t>(kLowEndPoints, count);
  double f_lo = 0.0, log_alpha_lo = 0.0;
  for (std::size_t i = 0; i < low; ++i) {
    f_lo += f[i] / static_cast<double>(low);
    log_alpha_lo += data.log_magnitude[i] / static_cast<double>(low);
  }

  // 1. Full-track resonance: maximum of the 3-point-smoothed ln|α| below 0.8 f_pp.
  std::vector<double> smooth(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < count ? i + 1 : i;
    smooth[i] = (data.log_magnitude[a] + data.log_magnitude[i] + data.log_magnitude[b]) / 3.0;
  }
  std::size_t end = 0;
  while (end < count && f[end] < kPinnedPinnedGuard * f_pp) ++end;
  const std::size_t peak = argmax(smooth, 0, end);
  double f_1 = 0.0;
  if (peak < end && peak > 0 && peak + 1 < end) {
    f_1 = f[peak];
  } else {
    note("no full-track resonance peak inside the band below 0.8 f_pp: k_p, k_b keep the start ratio");
  }
  const double detuning = f_1 > 0.0 ? 1.0 - (f_lo / f_1) * (f_lo / f_1) : 1.0;  // 1 − (f_lo/f_1)²

  // 2. Seat stiffness from the low-frequency magnitude (Winkler beam, discrete correction).
  const double beam_factor = 2.0 * std::pow(4.0 * ei, 0.25);
  const double kappa_lo = std::pow(beam_factor * std::exp(log_alpha_lo), -4.0 / 3.0);
  double s_0 = d * kappa_lo / std::max(detuning, 0.1);
  if (std::isfinite(s_0) && s_0 > 0.0) {
    std::vector<Complex> alpha_static;
    model.evaluate({0.0}, {Complex(s_0)}, alpha_static);
    const double k_discrete = 1.0 / alpha_static[0].real();
    const double k_winkler = beam_factor * std::pow(s_0 / d, 0.75);
    s_0 *= std::pow(k_winkler / k_discrete, 4.0 / 3.0);
  }
  if (!std::isfinite(s_0) || !(s_0 > 0.0)) {
    note("no seat stiffness from the low-frequency magnitude: the start model's support kept");
    return g;
  }

  // 3. k_p, k_b from the two-DOF model per seat.
  const double ratio_start = start.railpad_stiffness_n_per_m / start.ballast_stiffness_n_per_m;
  double k_p = s_0 * (1.0 + ratio_start), k_b = s_0 * (1.0 + 1.0 / ratio_start);  // series s_0, start ratio
  bool stiffness_found = false;
  double f_2 = 0.0;
  if (f_1 > 0.0) {
    // A rail-on-pad peak: the most prominent local maximum in (1.3 f_1, 0.8 f_pp).
    double best_prominence = kPeakProminenceDb / kDbPerNeper;
    for (std::size_t i = peak + 1; i + 1 < end; ++i) {
      if (f[i] <= kSecondPeakMinRatio * f_1 || smooth[i] < smooth[i - 1] || smooth[i] < smooth[i + 1]) {
        continue;
      }
      double left = smooth[i], right = smooth[i];
      for (std::size_t j = peak; j < i; ++j) left = std::min(left, smooth[j]);
      for (std::size_t j = i; j < end; ++j) right = std::min(right, smooth[j]);
      const double prominence = smooth[i] - std::max(left, right);
      if (prominence > best_prominence) {
        best_prominence = prominence;
        f_2 = f[i];
      }
    }
    const double w1 = 2.0 * std::numbers::pi * f_1;
    if (f_2 > 0.0) {
      // a k_p² − S k_p + P/m_s = 0, a = 1/m_R + 1/m_s, S = ω_1² + ω_2², P = ω_1² ω_2² m_R m_s.
      const double w2 = 2.0 * std::numbers::pi * f_2;
      const double a = 1.0 / rail_mass + 1.0 / sleeper_mass;
      const double sum = w1 * w1 + w2 * w2, product = w1 * w1 * w2 * w2 * rail_mass * sleeper_mass;
      const double discriminant = sum * sum - 4.0 * a * product / sleeper_mass;
      if (discriminant >= 0.0) {
        double best_error = std::numeric_limits<double>::infinity();
        for (double sign : {-1.0, 1.0}) {
          const double kp = (sum + sign * std::sqrt(discriminant)) / (2.0 * a);
          if (!(kp > 0.0)) continue;
          const double kb = product / kp;
          const double error = std::abs(std::log(kp * kb / (kp + kb) / s_0));
          if (error < best_error) {
            best_error = error;
            k_p = kp;
            k_b = kb;
            stiffness_found = true;
          }
        }
      }
      if (!stiffness_found) {
        note(fmt::format("the peaks f_1 = {} Hz, f_2 = {} Hz fit no two-DOF model", f_1, f_2));
      }
    }
    if (!stiffness_found) {
      // g(k_p) = (k_p − ω_1² m_R)(k_p + k_b − ω_1² m_s) − k_p², k_b = k_p s_0/(k_p − s_0):
      // its first root above s_0.
      auto characteristic = [&](double kp) {
        const double kb = kp * s_0 / (kp - s_0);
        return (kp - w1 * w1 * rail_mass) * (kp + kb - w1 * w1 * sleeper_mass) - kp * kp;
      };
      constexpr int kScanSteps = 240;  // k_p/s_0 − 1 from 1e-3 to 1e3, 40 per decade
      double previous_x = -3.0 * std::log(10.0);
      double previous = characteristic(s_0 * (1.0 + std::exp(previous_x)));
      for (int step = 1; step <= kScanSteps && !stiffness_found; ++step) {
        const double x = (-3.0 + 6.0 * step / kScanSteps) * std::log(10.0);
        const double value = characteristic(s_0 * (1.0 + std::exp(x)));
        if ((previous > 0.0) != (value > 0.0)) {
          double lo = previous_x, hi = x;
          for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            if ((characteristic(s_0 * (1.0 + std::exp(mid))) > 0.0) == (previous > 0.0)) {
              lo = mid;
            } else {
              hi = mid;
            }
          }
          k_p = s_0 * (1.0 + std::exp(0.5 * (lo + hi)));
          k_b = k_p * s_0 / (k_p - s_0);
          stiffness_found = true;
        }
        previous = value;
        previous_x = x;
      }
      if (!stiffness_found) {
        note(fmt::format("no two-DOF split of s_0 = {:.4g} N/m has its mode at f_1 = {} Hz: k_p/k_b kept",
                         s_0, f_1));
      }
    }
  }
  g.model.railpad_stiffness_n_per_m = k_p;
  g.model.ballast_stiffness_n_per_m = k_b;

  // 4. Damping: τ from the low-frequency phase, ζ_1 from the half-power width of the f_1 peak.
  //    τ by least squares through the origin, y_i = τ ω_i, over the frequencies below f_1/2
  //    (at least the lowest three): y_i = tan(−(4/3) φ_i) (1 − (f_i/f_1)²).
  double xy = 0.0, xx = 0.0;
  for (std::size_t i = 0; i < count && (i < low || (f_1 > 0.0 && f[i] <= kLowBandFraction * f_1)); ++i) {
    const double loss_angle = std::clamp(-std::arg(data.alpha[i]) / 0.75, 0.0, 0.45 * std::numbers::pi);
    const double ratio = f_1 > 0.0 ? f[i] / f_1 : 0.0;
    const double x = 2.0 * std::numbers::pi * f[i];
    xy += x * std::tan(loss_angle) * std::max(1.0 - ratio * ratio, 0.1);
    xx += x * x;
  }
  const double tau = xy / xx;
  bool damping_found = false;
  if (f_1 > 0.0 && tau > 0.0) {
    const double level = smooth[peak] - 0.5 * std::log(2.0);  // |α|max/√2
    const double below = crossing_hz(f, smooth, peak, -1, 0, end, level);
    const double above = crossing_hz(f, smooth, peak, +1, 0, end, level);
    const double width = below > 0.0 && above > 0.0 ? above - below
                         : below > 0.0              ? 2.0 * (f_1 - below)
                         : above > 0.0              ? 2.0 * (above - f_1)
                                                    : 0.0;
    if (width > 0.0) {
      const double zeta = width / (2.0 * kHalfPowerWidening * f_1);
      const double w1 = 2.0 * std::numbers::pi * f_1;
      const double r = 1.0 - w1 * w1 * rail_mass / k_p;
      // [s_0/k_p², s_0/k_b²; (1 − r)², r²] (c_p, c_b) = (τ, 2 ζ_1 ω_1 (m_R + m_s r²)).
      const double a11 = s_0 / (k_p * k_p), a12 = s_0 / (k_b * k_b), a21 = (1.0 - r) * (1.0 - r), a22 = r * r;
      const double b1 = tau, b2 = 2.0 * zeta * w1 * (rail_mass + sleeper_mass * r * r);
      const double det = a11 * a22 - a12 * a21;
      if (std::abs(det) > 1e-12 * (std::abs(a11 * a22) + std::abs(a12 * a21))) {
        const double c_p = (b1 * a22 - a12 * b2) / det, c_b = (a11 * b2 - a21 * b1) / det;
        if (c_p > 0.0 && c_b > 0.0) {
          g.model.railpad_damping_n_s_per_m = c_p;
          g.model.ballast_damping_n_s_per_m = c_b;
          damping_found = true;
        }
      }
    }
  }
  if (!damping_found) {
    if (tau > 0.0) {
      g.model.railpad_damping_n_s_per_m = tau * k_p;
      g.model.ballast_damping_n_s_per_m = tau * k_b;
      note("c_p, c_b from the low-frequency phase only (c = τ k)");
    } else {
      note("no phase lag at the low end of the band: c_p, c_b of the start model");
    }
  }
  return g;
}

/// Lag-1 autocorrelation Σ (r_i − r̄)(r_{i+1} − r̄) / Σ (r_i − r̄)² of a sequence [-].
double lag_one_autocorrelation(const std::vector<double>& r) {
  if (r.size() < 2) return 0.0;
  double mean = 0.0;
  for (double x : r) mean += x / static_cast<double>(r.size());
  double numerator = 0.0, denominator = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    denominator += (r[i] - mean) * (r[i] - mean);
    if (i + 1 < r.size()) numerator += (r[i] - mean) * (r[i + 1] - mean);
  }
  return denominator > 0.0 ? numerator / denominator : 0.0;
}

double sum_of_squares(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void TrackFitOptions::validate() const {
  std::string errors;
  auto check = [&errors](bool ok, const std::string& message) {
    if (!ok) errors += (errors.empty() ? "" : "; ") + message;
  };
  check(fmin_hz > 0.0 && std::isfinite(fmin_hz),
        fmt::format("fmin_hz = {} Hz: must be finite and > 0 Hz", fmin_hz));
  check(fmax_hz > fmin_hz && std::isfinite(fmax_hz),
        fmt::format("fmax_hz = {} Hz: must be finite and > fmin_hz = {} Hz", fmax_hz, fmin_hz));
  check(max_points == 0 || max_points >= 2,
        fmt::format("max_points = {}: must be 0 (all) or >= 2", max_points));
  check(magnitude_weight >= 0.0 && std::isfinite(magnitude_weight),
        fmt::format("magnitude_weight = {}: must be finite and >= 0", magnitude_weight));
  check(phase_weight >= 0.0 && std::isfinite(phase_weight),
        fmt::format("phase_weight = {} 1/rad: must be finite and >= 0", phase_weight));
  check(magnitude_weight > 0.0 || phase_weight > 0.0,
        "magnitude_weight and phase_weight are both 0: at least one must be > 0");
  check(multistart_count >= 1, fmt::format("multistart_count = {}: must be >= 1", multistart_count));
  check(multistart_log_spread >= 0.0 && std::isfinite(multistart_log_spread),
        fmt::format("multistart_log_spread = {}: must be finite and >= 0", multistart_log_spread));
  check(max_iterations >= 1, fmt::format("max_iterations = {}: must be >= 1", max_iterations));
  check(parameter_range > 1.0 && std::isfinite(parameter_range),
        fmt::format("parameter_range = {}: must be finite and > 1", parameter_range));
  check(magnitude_noise >= 0.0 && std::isfinite(magnitude_noise),
        fmt::format("magnitude_noise = {}: must be finite and >= 0 (0: unknown)", magnitude_noise));
  check(phase_noise_rad >= 0.0 && std::isfinite(phase_noise_rad),
        fmt::format("phase_noise_rad = {} rad: must be finite and >= 0 rad (0: unknown)", phase_noise_rad));
  check(poor_fit_rms_magnitude_db > 0.0,
        fmt::format("poor_fit_rms_magnitude_db = {} dB: must be > 0 dB", poor_fit_rms_magnitude_db));
  check(poor_fit_rms_phase_deg > 0.0,
        fmt::format("poor_fit_rms_phase_deg = {} deg: must be > 0 deg", poor_fit_rms_phase_deg));
  check(poor_fit_residual_autocorrelation > 0.0 && poor_fit_residual_autocorrelation < 1.0,
        fmt::format("poor_fit_residual_autocorrelation = {}: must be in (0, 1)",
                    poor_fit_residual_autocorrelation));
  check(poor_fit_reduced_chi_square > 1.0,
        fmt::format("poor_fit_reduced_chi_square = {}: must be > 1", poor_fit_reduced_chi_square));
  switch (initial_guess) {
    case InitialGuess::from_data:
    case InitialGuess::from_start:
      break;
    default:
      throw NotImplemented("TrackFitOptions::initial_guess");
  }
  if (!errors.empty()) throw InvalidInput("TrackFitOptions: " + errors);
}

TrackFitResiduals evaluate_track_fit_residuals(const TrackModel& model,
                                               const std::vector<double>& frequency_hz,
                                               const std::vector<Complex>& receptance_m_per_n,
                                               const TrackFitOptions& options) {
  options.validate();
  const ParameterSet parameters{options.fit_sleeper_mass};
  check_start(model, parameters);
  const FitData data = select_data(frequency_hz, receptance_m_per_n, options, parameters.count());
  const TrackReceptanceModel forward(model, options.position);
  const Evaluator evaluator(forward, data, options, parameters);
  std::vector<double> theta = parameters.values(model);
  for (double& t : theta) t = std::log(t);
  TrackFitResiduals out;
  out.parameter_names = parameters.names();
  out.frequency_hz = data.frequency_hz;
  out.residuals.resize(static_cast<std::size_t>(evaluator.residual_count()));
  out.jacobian.resize(out.residuals.size() * static_cast<std::size_t>(parameters.count()));
  if (!evaluator.evaluate(theta.data(), out.residuals.data(), out.jacobian.data())) {
    throw NumericalError("evaluate_track_fit_residuals: the track model cannot be evaluated at these values");
  }
  return out;
}

TrackFitResult fit_track(const TrackModel& start, const std::vector<double>& frequency_hz,
                         const std::vector<Complex>& receptance_m_per_n, const TrackFitOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  options.validate();
  const ParameterSet parameters{options.fit_sleeper_mass};
  const int n = parameters.count();
  check_start(start, parameters);
  const FitData data = select_data(frequency_hz, receptance_m_per_n, options, n);
  const TrackReceptanceModel forward(start, options.position);
  const Evaluator evaluator(forward, data, options, parameters);
  const int m = evaluator.residual_count();

  TrackFitResult result;
  result.parameter_names = parameters.names();
  result.frequency_count = static_cast<int>(data.frequency_hz.size());
  result.residual_count = m;
  result.band_min_hz = data.frequency_hz.front();
  result.band_max_hz = data.frequency_hz.back();

  // Initial guess and the starts of the multi-start guard.
  TrackModel initial = start;
  if (options.initial_guess == InitialGuess::from_data) {
    Guess guess = guess_from_data(start, forward, data);
    initial = guess.model;
    result.initial_guess_notes = guess.notes;
    for (double value : parameters.values(initial)) {
      if (!std::isfinite(value) || !(value > 0.0)) {
        initial = start;
        result.initial_guess_notes +=
            std::string(result.initial_guess_notes.empty() ? "" : "; ") +
            "the data gave a non-positive value: the start model is the initial guess";
        break;
      }
    }
  }
  result.initial_values = parameters.values(initial);
  std::vector<double> theta_0(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    theta_0[static_cast<std::size_t>(j)] = std::log(result.initial_values[static_cast<std::size_t>(j)]);
  std::vector<std::vector<double>> starts = {theta_0};
  if (options.initial_guess == InitialGuess::from_data && options.multistart_count >= 2) {
    std::vector<double> theta_start = parameters.values(start);
    for (double& t : theta_start) t = std::log(t);
    starts.push_back(theta_start);
  }
  std::mt19937 generator(options.multistart_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  while (static_cast<int>(starts.size()) < options.multistart_count) {
    std::vector<double> theta = theta_0;
    for (double& t : theta) t += options.multistart_log_spread * normal(generator);
    starts.push_back(theta);
  }
  const double log_range = std::log(options.parameter_range);

  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  // |ΔF|/F < 1e-8 moves θ by ~√(1e-8 m) σ (F ≈ m s²/2, 1 σ = s²/2 in F): 2e-3 σ for m = 800.
  solver_options.function_tolerance = 1e-8;
  solver_options.parameter_tolerance = 1e-8;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.num_threads = 1;  // the cost function runs its frequencies in parallel
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  {
    std::string error;
    if (!solver_options.IsValid(&error)) throw NumericalError("fit_track: invalid Ceres options: " + error);
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  TrackCost cost(evaluator);
  // The runs are independent: two threads run whole runs (one parallel region per fit, so a
  // loaded machine does not stall every cost evaluation on a thread wake-up); the frequency
  // loop inside the forward model then runs serially. The result does not depend on the
  // thread count: the best run is chosen afterwards, in run order.
  struct RunOutcome {
    std::vector<double> theta;
    double final_cost = std::numeric_limits<double>::infinity();
    int iterations = 0;
    bool converged = false;
    std::string message;
  };
  std::vector<RunOutcome> outcomes(starts.size());
  std::vector<std::exception_ptr> failures(starts.size());
  const auto run_count = static_cast<long>(starts.size());
#pragma omp parallel for schedule(dynamic, 1) if (run_count > 1)
  for (long run = 0; run < run_count; ++run) {
    try {
      RunOutcome& out = outcomes[static_cast<std::size_t>(run)];
      out.theta = starts[static_cast<std::size_t>(run)];
      for (int j = 0; j < n; ++j) {  // keep the scattered starts inside the bounds
        const auto k = static_cast<std::size_t>(j);
        out.theta[k] = std::clamp(out.theta[k], theta_0[k] - 0.99 * log_range, theta_0[k] + 0.99 * log_range);
      }
      ceres::Problem problem(problem_options);
      problem.AddResidualBlock(&cost, nullptr, out.theta.data());
      for (int j = 0; j < n; ++j) {
        problem.SetParameterLowerBound(out.theta.data(), j, theta_0[static_cast<std::size_t>(j)] - log_range);
        problem.SetParameterUpperBound(out.theta.data(), j, theta_0[static_cast<std::size_t>(j)] + log_range);
      }
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &problem, &summary);
      out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
      if (summary.IsSolutionUsable()) out.final_cost = summary.final_cost;
      out.converged = summary.termination_type == ceres::CONVERGENCE;
      out.message = summary.message;
    } catch (...) {  // carried out of the parallel region and rethrown below
      failures[static_cast<std::size_t>(run)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  std::vector<double> best_theta;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t run = 0; run < outcomes.size(); ++run) {
    const RunOutcome& out = outcomes[run];
    result.total_iterations += out.iterations;
    if (out.final_cost < best_cost) {
      best_cost = out.final_cost;
      best_theta = out.theta;
      result.best_run = static_cast<int>(run);
      result.iterations = out.iterations;
      result.converged = out.converged;
      result.termination_message = out.message;
    }
  }
  result.runs = static_cast<int>(starts.size());
  if (best_theta.empty()) {
    throw NumericalError(
        "fit_track: no Levenberg–Marquardt run gave a usable solution; check the data and the start model");
  }
  for (const RunOutcome& out : outcomes) {
    if (out.final_cost <= best_cost * (1.0 + kSameMinimumRelativeCost) + kSameMinimumCostPerResidual * m) {
      ++result.runs_at_best;
    }
  }

  result.final_cost = best_cost;
  result.final_values.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    result.final_values[static_cast<std::size_t>(j)] = std::exp(best_theta[static_cast<std::size_t>(j)]);
  result.fitted = parameters.with(start, result.final_values.data());
  result.residual_variance = 2.0 * best_cost / (m - n);

  // Misfit statistics.
  Misfit misfit;
  std::vector<double> residuals(static_cast<std::size_t>(m));
  if (!evaluator.evaluate(best_theta.data(), residuals.data(), nullptr, &misfit)) {
    throw NumericalError("fit_track: the track model cannot be evaluated at the optimum");
  }
  const auto nf = static_cast<double>(data.frequency_hz.size());
  result.rms_magnitude_residual_db = kDbPerNeper * std::sqrt(sum_of_squares(misfit.log_ratio) / nf);
  result.rms_phase_residual_deg = kDegPerRad * std::sqrt(sum_of_squares(misfit.phase_rad) / nf);
  result.magnitude_residual_autocorrelation = lag_one_autocorrelation(misfit.log_ratio);
  result.phase_residual_autocorrelation = lag_one_autocorrelation(misfit.phase_rad);
  const bool use_magnitude = options.magnitude_weight > 0.0, use_phase = options.phase_weight > 0.0;
  const bool noise_known =
      (!use_magnitude || options.magnitude_noise > 0.0) && (!use_phase || options.phase_noise_rad > 0.0);
  result.reduced_chi_square = kNaN;
  if (noise_known) {
    double chi_square = 0.0;
    if (use_magnitude) {
      chi_square += sum_of_squares(misfit.log_ratio) / (options.magnitude_noise * options.magnitude_noise);
    }
    if (use_phase) {
      chi_square += sum_of_squares(misfit.phase_rad) / (options.phase_noise_rad * options.phase_noise_rad);
    }
    result.reduced_chi_square = chi_square / (m - n);
  }

  // Covariance in θ: C = s² (JᵀJ)⁻¹ from ceres::Covariance (which returns (JᵀJ)⁻¹).
  result.standard_deviations.assign(static_cast<std::size_t>(n), kNaN);
  result.correlation = Eigen::MatrixXd::Constant(n, n, kNaN);
  {
    std::vector<double> theta = best_theta;
    ceres::Problem problem(problem_options);
    problem.AddResidualBlock(&cost, nullptr, theta.data());
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.num_threads = 1;
    ceres::Covariance covariance(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
    if (covariance.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
      if (covariance.GetCovarianceBlock(theta.data(), theta.data(), c.data())) {
        c *= result.residual_variance;
        result.covariance_ok = true;
        for (int i = 0; i < n; ++i) {
          result.standard_deviations[static_cast<std::size_t>(i)] =
              result.final_values[static_cast<std::size_t>(i)] * std::sqrt(c(i, i));
          for (int j = 0; j < n; ++j) result.correlation(i, j) = c(i, j) / std::sqrt(c(i, i) * c(j, j));
        }
      }
    }
  }

  // Identifiability and the poor-fit flag.
  std::vector<std::string> reasons;
  result.identifiable.assign(static_cast<std::size_t>(n), false);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool on_bound = std::abs(best_theta[k] - (theta_0[k] - log_range)) < kOnBoundTolerance ||
                          std::abs(best_theta[k] - (theta_0[k] + log_range)) < kOnBoundTolerance;
    if (on_bound) {
      reasons.push_back(fmt::format("{} = {:.4g} is on its bound (initial guess × or ÷ parameter_range = {})",
                                    result.parameter_names[k], result.final_values[k],
                                    options.parameter_range));
    }
    if (!result.covariance_ok || on_bound) continue;
    double largest_correlation = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j != i) largest_correlation = std::max(largest_correlation, std::abs(result.correlation(i, j)));
    }
    result.identifiable[k] =
        largest_correlation <= kUnidentifiableCorrelation &&
        result.standard_deviations[k] <= kUnidentifiableRelativeSigma * result.final_values[k];
  }
  if (!result.converged) {
    reasons.push_back("Levenberg–Marquardt did not converge: " + result.termination_message);
  }
  if (result.rms_magnitude_residual_db > options.poor_fit_rms_magnitude_db) {
    reasons.push_back(fmt::format("RMS magnitude residual {:.3g} dB > poor_fit_rms_magnitude_db = {} dB",
                                  result.rms_magnitude_residual_db, options.poor_fit_rms_magnitude_db));
  }
  if (use_phase && result.rms_phase_residual_deg > options.poor_fit_rms_phase_deg) {
    reasons.push_back(fmt::format("RMS phase residual {:.3g} deg > poor_fit_rms_phase_deg = {} deg",
                                  result.rms_phase_residual_deg, options.poor_fit_rms_phase_deg));
  }
  if (result.frequency_count >= kMinimumPointsForWhiteness) {
    if (use_magnitude &&
        result.magnitude_residual_autocorrelation > options.poor_fit_residual_autocorrelation) {
      reasons.push_back(fmt::format(
          "the magnitude residual is smooth in frequency, not noise: lag-1 autocorrelation {:.3g} > "
          "poor_fit_residual_autocorrelation = {}",
          result.magnitude_residual_autocorrelation, options.poor_fit_residual_autocorrelation));
    }
    if (use_phase && result.phase_residual_autocorrelation > options.poor_fit_residual_autocorrelation) {
      reasons.push_back(
          fmt::format("the phase residual is smooth in frequency, not noise: lag-1 autocorrelation {:.3g} > "
                      "poor_fit_residual_autocorrelation = {}",
                      result.phase_residual_autocorrelation, options.poor_fit_residual_autocorrelation));
    }
  }
  if (noise_known && result.reduced_chi_square > options.poor_fit_reduced_chi_square) {
    reasons.push_back(
        fmt::format("reduced chi-square {:.3g} > poor_fit_reduced_chi_square = {} with the given noise",
                    result.reduced_chi_square, options.poor_fit_reduced_chi_square));
  }
  result.poor_fit = !reasons.empty();
  for (const std::string& r : reasons)
    result.poor_fit_reason += (result.poor_fit_reason.empty() ? "" : "; ") + r;
  result.wall_time_s = seconds_since(clock_start);
  return result;
}

std::string TrackFitResult::brief_report() const {
  std::string out = fmt::format("track fit over {} frequencies ({} to {} Hz), {} residuals\n",
                                frequency_count, band_min_hz, band_max_hz, residual_count);
  for (std::size_t j = 0; j < parameter_names.size(); ++j) {
    out +=
        fmt::format("  {:<27} {:12.5g} ± {:<10.3g} (initial {:.5g}){}\n", parameter_names[j], final_values[j],
                    standard_deviations[j], initial_values[j], identifiable[j] ? "" : "  NOT IDENTIFIABLE");
  }
  out += fmt::format(
      "  RMS residual {:.3g} dB, {:.3g} deg (lag-1 autocorrelation {:.3f}, {:.3f}); cost {:.6g}; s² {:.4g}; "
      "reduced chi-square {:.4g}\n",
      rms_magnitude_residual_db, rms_phase_residual_deg, magnitude_residual_autocorrelation,
      phase_residual_autocorrelation, final_cost, residual_variance, reduced_chi_square);
  out += fmt::format("  run {} of {} kept ({} at the best cost), {} iterations ({} in all), {:.3f} s: {}\n",
                     best_run, runs, runs_at_best, iterations, total_iterations, wall_time_s,
                     termination_message);
  if (!initial_guess_notes.empty()) out += "  initial guess: " + initial_guess_notes + "\n";
  if (poor_fit) out += "  POOR FIT: " + poor_fit_reason + "\n";
  return out;
}

std::vector<Complex> synthetic_receptance(const TrackModel& truth, ReceptancePosition position,
                                          const std::vector<double>& frequency_hz, double magnitude_noise,
                                          double phase_noise_rad, unsigned seed) {
  if (!(magnitude_noise >= 0.0) || !std::isfinite(magnitude_noise)) {
    throw InvalidInput(
        fmt::format("synthetic_receptance: magnitude_noise = {}: must be finite and >= 0", magnitude_noise));
  }
  if (!(phase_noise_rad >= 0.0) || !std::isfinite(phase_noise_rad)) {
    throw InvalidInput(fmt::format(
        "synthetic_receptance: phase_noise_rad = {} rad: must be finite and >= 0 rad", phase_noise_rad));
  }
  const TrackReceptanceModel model(truth, position);
  std::vector<Complex> alpha = model.receptance_m_per_n(frequency_hz);
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Complex& a : alpha) {
    const double z = normal(generator);
    const double y = normal(generator);
    a *= std::exp(Complex(magnitude_noise * z, phase_noise_rad * y));
  }
  return alpha;
}

}  // namespace railvib::identification
