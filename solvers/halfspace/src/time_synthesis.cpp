// Complex-frequency time synthesis (see time_synthesis.hpp for the equations and the trade-offs).
#include "railvib/halfspace/time_synthesis.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>

#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"

namespace railvib::halfspace {

namespace detail {

/// The forward (r2c) and inverse (c2r) plans of one length n, made on fftw_malloc'ed arrays and
/// executed with FFTW's new-array interface on other fftw_malloc'ed (equally aligned) arrays.
struct FftwPlans {
  int n = 0;
  fftw_plan forward = nullptr;
  fftw_plan inverse = nullptr;
};

}  // namespace detail

namespace {

using Complex = std::complex<double>;

std::string format_value(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

[[noreturn]] void reject(const std::string& what) { throw InvalidInput(what); }

/// Owning fftw_malloc buffers.
struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
template <typename T>
std::unique_ptr<T, FftwFree> fftw_buffer(std::size_t count) {
  auto* p = static_cast<T*>(fftw_malloc(sizeof(T) * std::max<std::size_t>(count, 1)));
  if (p == nullptr) throw std::bad_alloc();
  return std::unique_ptr<T, FftwFree>(p);
}

std::shared_ptr<const detail::FftwPlans> make_plans(std::size_t n) {
  auto real = fftw_buffer<double>(n);
  auto spectrum = fftw_buffer<fftw_complex>(n / 2 + 1);
  const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  auto* plans = new detail::FftwPlans;
  plans->n = static_cast<int>(n);
  // FFTW_ESTIMATE does not overwrite the arrays while planning.
  plans->forward = fftw_plan_dft_r2c_1d(plans->n, real.get(), spectrum.get(), FFTW_ESTIMATE);
  plans->inverse = fftw_plan_dft_c2r_1d(plans->n, spectrum.get(), real.get(), FFTW_ESTIMATE);
  auto destroy = [](detail::FftwPlans* p) {
    const std::lock_guard<std::mutex> destroy_lock(fftw_planner_mutex());
    if (p->forward != nullptr) fftw_destroy_plan(p->forward);
    if (p->inverse != nullptr) fftw_destroy_plan(p->inverse);
    delete p;
  };
  if (plans->forward == nullptr || plans->inverse == nullptr) {
    if (plans->forward != nullptr) fftw_destroy_plan(plans->forward);
    if (plans->inverse != nullptr) fftw_destroy_plan(plans->inverse);
    delete plans;
    throw NumericalError("plan_synthesis: FFTW could not plan a real transform of length " +
                         std::to_string(n));
  }
  return std::shared_ptr<const detail::FftwPlans>(plans, destroy);
}

/// The smallest 2^a 3^b 5^c 7^d ≥ n (FFTW is fastest on such lengths).
std::size_t fft_friendly_length(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 2);; ++m) {
    std::size_t r = m;
    for (const std::size_t p : {2, 3, 5, 7}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

}  // namespace

SynthesisPlan plan_synthesis(double dt_s, std::size_t input_samples, double response_duration_s,
                             double band_limit_hz, const SynthesisOptions& options) {
  const std::string where = "plan_synthesis: ";
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    reject(where + "dt_s = " + format_value(dt_s) + ": must be > 0 s");
  if (input_samples == 0) reject(where + "input_samples = 0: the input needs at least one sample");
  if (!(response_duration_s >= 0.0) || !std::isfinite(response_duration_s)) {
    reject(where + "response_duration_s = " + format_value(response_duration_s) +
           ": must be finite and >= 0 s");
  }
  const double nyquist_hz = 0.5 / dt_s;
  if (!(band_limit_hz > 0.0) || !(band_limit_hz <= nyquist_hz * (1.0 + 1e-12))) {
    reject(where + "band_limit_hz = " + format_value(band_limit_hz) + ": must be > 0 Hz and <= the Nyquist " +
           "frequency 1/(2 dt_s) = " + format_value(nyquist_hz) + " Hz");
  }
  const double epsilon = options.wrap_around_suppression;
  if (!(epsilon > 0.0 && epsilon <= 1.0)) {
    reject(where + "SynthesisOptions::wrap_around_suppression = " + format_value(epsilon) +
           ": must be in (0, 1] (1e-4 is usual; 1 switches the exponential window off)");
  }
  const double max_amplification = options.max_amplification;
  if (!(max_amplification > 1.0) || !std::isfinite(max_amplification)) {
    reject(where + "SynthesisOptions::max_amplification = " + format_value(max_amplification) +
           ": must be finite and > 1 (about 1e4 keeps 12 of 16 digits)");
  }
  if (!(options.taper_fraction >= 0.0 && options.taper_fraction < 1.0)) {
    reject(where + "SynthesisOptions::taper_fraction = " + format_value(options.taper_fraction) +
           ": must be in [0, 1) (0: sharp cut at the band limit)");
  }

  // The output window: the input plus the response duration, in samples.
  const double response_samples_real = std::ceil(response_duration_s / dt_s - 1e-9);
  constexpr double kLargestLength = static_cast<double>(std::numeric_limits<int>::max() / 2);
  if (response_samples_real + static_cast<double>(input_samples) > kLargestLength) {
    reject(where + "response_duration_s = " + format_value(response_duration_s) +
           " s with dt_s = " + format_value(dt_s) + " s and " + std::to_string(input_samples) +
           " input samples: the output window is too long for one FFT");
  }
  const std::size_t output_samples =
      input_samples + static_cast<std::size_t>(std::max(response_samples_real, 0.0));

  if (options.kept_output_samples > output_samples) {
    reject(where + "SynthesisOptions::kept_output_samples = " + std::to_string(options.kept_output_samples) +
           ": exceeds the output window of " + std::to_string(output_samples) + " samples");
  }
  const std::size_t kept = options.kept_output_samples > 0 ? options.kept_output_samples : output_samples;

  // The padding: T >= T_out and e^{η T_kept} = ε^{−T_kept/T} <= max_amplification.
  const double stretch = std::log(1.0 / epsilon) / std::log(max_amplification);
  const double minimum_length =
      std::ceil(std::max(static_cast<double>(output_samples), stretch * static_cast<double>(kept)) - 1e-9);
  if (minimum_length > kLargestLength) {
    reject(where + "SynthesisOptions::wrap_around_suppression = " + format_value(epsilon) +
           " with max_amplification = " + format_value(max_amplification) + " needs " +
           format_value(minimum_length) + " samples of padding: too long for one FFT; relax one of them");
  }
  const std::size_t n = fft_friendly_length(static_cast<std::size_t>(minimum_length));
  const double period_s = static_cast<double>(n) * dt_s;

  const double k_real = std::floor(band_limit_hz * period_s * (1.0 + 1e-12));
  const std::size_t last_bin = std::min(n / 2, static_cast<std::size_t>(k_real));
  if (last_bin < 1) {
    reject(where + "band_limit_hz = " + format_value(band_limit_hz) +
           " Hz is below the frequency step 1/(N dt_s) = " + format_value(1.0 / period_s) + " Hz");
  }

  SynthesisPlan plan;
  plan.dt_s_ = dt_s;
  plan.input_samples_ = input_samples;
  plan.output_samples_ = output_samples;
  plan.padded_samples_ = n;
  plan.decay_rate_per_s_ = epsilon == 1.0 ? 0.0 : std::log(1.0 / epsilon) / period_s;
  plan.wrap_around_suppression_ = std::exp(-plan.decay_rate_per_s_ * period_s);
  plan.amplification_ = std::exp(plan.decay_rate_per_s_ * static_cast<double>(kept - 1) * dt_s);
  plan.band_limit_hz_ = band_limit_hz;
  const double taper_start_hz = (1.0 - options.taper_fraction) * band_limit_hz;
  plan.frequency_hz_.resize(last_bin + 1);
  plan.complex_angular_frequency_rad_per_s_.resize(last_bin + 1);
  plan.taper_.resize(last_bin + 1);
  for (std::size_t k = 0; k <= last_bin; ++k) {
    const double f = static_cast<double>(k) / period_s;
    plan.frequency_hz_[k] = f;
    plan.complex_angular_frequency_rad_per_s_[k] =
        Complex(2.0 * std::numbers::pi * f, -plan.decay_rate_per_s_);
    plan.taper_[k] = options.taper_fraction == 0.0 || f <= taper_start_hz
                         ? 1.0
                         : 0.5 * (1.0 + std::cos(std::numbers::pi * (f - taper_start_hz) /
                                                 (band_limit_hz - taper_start_hz)));
  }
  plan.fft_ = make_plans(n);
  return plan;
}

SynthesisPlan plan_synthesis(double dt_s, std::size_t input_samples, double response_duration_s,
                             double band_limit_hz, double wrap_around_suppression) {
  SynthesisOptions options;
  options.wrap_around_suppression = wrap_around_suppression;
  return plan_synthesis(dt_s, input_samples, response_duration_s, band_limit_hz, options);
}

std::vector<Complex> damped_spectrum(const SynthesisPlan& plan, const std::vector<double>& samples) {
  RAILVIB_VERIFY(plan.fft_ && static_cast<std::size_t>(plan.fft_->n) == plan.padded_samples_,
                 "the plan's FFTW plans belong to its length");
  if (samples.size() > plan.input_samples_) {
    reject("damped_spectrum: " + std::to_string(samples.size()) +
           " samples, but the plan was made for at most " + std::to_string(plan.input_samples_) +
           " input samples (plan_synthesis input_samples)");
  }
  const std::size_t n = plan.padded_samples_;
  auto real = fftw_buffer<double>(n);
  auto spectrum = fftw_buffer<fftw_complex>(n / 2 + 1);
  std::fill(real.get(), real.get() + n, 0.0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i])) {
      reject("damped_spectrum: sample " + std::to_string(i) + " = " + format_value(samples[i]) +
             " is not finite");
    }
    real.get()[i] = samples[i] * std::exp(-plan.decay_rate_per_s_ * static_cast<double>(i) * plan.dt_s_);
  }
  fftw_execute_dft_r2c(plan.fft_->forward, real.get(), spectrum.get());
  std::vector<Complex> result(plan.bins());
  for (std::size_t k = 0; k < result.size(); ++k) {
    result[k] = plan.dt_s_ * Complex(spectrum.get()[k][0], spectrum.get()[k][1]);  // FFTW is unnormalised
  }
  return result;
}

std::vector<double> damped_inverse(const SynthesisPlan& plan, const std::vector<Complex>& response_spectrum,
                                   std::size_t output_samples) {
  RAILVIB_VERIFY(plan.fft_ && static_cast<std::size_t>(plan.fft_->n) == plan.padded_samples_,
                 "the plan's FFTW plans belong to its length");
  if (response_spectrum.size() != plan.bins()) {
    reject("damped_inverse: response_spectrum has " + std::to_string(response_spectrum.size()) +
           " bins, the plan has " + std::to_string(plan.bins()) + " (k = 0..K up to the band limit)");
  }
  if (output_samples > plan.output_samples_) {
    reject("damped_inverse: output_samples = " + std::to_string(output_samples) +
           " exceeds the plan's wrap-free window of " + std::to_string(plan.output_samples_) +
           " samples (raise response_duration_s in plan_synthesis)");
  }
  const std::size_t n = plan.padded_samples_;
  auto spectrum = fftw_buffer<fftw_complex>(n / 2 + 1);
  auto real = fftw_buffer<double>(n);
  for (std::size_t k = 0; k < n / 2 + 1; ++k) {
    Complex value = 0.0;
    if (k < response_spectrum.size()) {
      value = plan.taper_[k] * response_spectrum[k];
      if (!std::isfinite(value.real()) || !std::isfinite(value.imag())) {
        reject("damped_inverse: response_spectrum[" + std::to_string(k) + "] at " +
               format_value(plan.frequency_hz_[k]) + " Hz is not finite");
      }
    }
    spectrum.get()[k][0] = value.real();
    spectrum.get()[k][1] = value.imag();
  }
  fftw_execute_dft_c2r(plan.fft_->inverse, spectrum.get(), real.get());  // destroys `spectrum`
  const double scale = 1.0 / (static_cast<double>(n) * plan.dt_s_);      // FFTW is unnormalised
  std::vector<double> result(output_samples);
  for (std::size_t i = 0; i < output_samples; ++i) {
    result[i] =
        scale * real.get()[i] * std::exp(plan.decay_rate_per_s_ * static_cast<double>(i) * plan.dt_s_);
  }
  return result;
}

}  // namespace railvib::halfspace
