#include "railvib/common/fft.hpp"

#include <fftw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace railvib {

Spectrum real_fourier_transform(const std::vector<double>& samples, double dt_s, std::size_t padded_length) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw std::invalid_argument("real_fourier_transform: dt_s must be > 0");
  const std::size_t n = std::max(samples.size(), padded_length);
  Spectrum s;
  if (n == 0) return s;
  const std::size_t bins = n / 2 + 1;
  auto* in = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  auto* out = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins));
  std::unique_ptr<double, decltype(&fftw_free)> in_owner(in, fftw_free);
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> out_owner(out, fftw_free);
  if (!in || !out) throw std::bad_alloc();
  // FFTW_ESTIMATE plans do not touch the input; the planner runs under the suite's lock.
  fftw_plan plan = nullptr;
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  }
  if (!plan) throw std::runtime_error("fftw_plan_dft_r2c_1d failed");
  std::fill(in, in + n, 0.0);
  std::copy(samples.begin(), samples.end(), in);
  fftw_execute(plan);
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(plan);
  }
  s.frequency_hz.resize(bins);
  s.value.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    s.frequency_hz[k] = static_cast<double>(k) / (static_cast<double>(n) * dt_s);
    s.value[k] = dt_s * std::complex<double>(out[k][0], out[k][1]);  // FFTW is unnormalised
  }
  return s;
}

std::mutex& fftw_planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::vector<double> low_pass_filtered(const std::vector<double>& samples, double dt_s, double cutoff_hz,
                                      double taper_fraction) {
  if (!(dt_s > 0.0) || !(cutoff_hz > 0.0) || !(taper_fraction >= 0.0 && taper_fraction < 1.0)) {
    throw std::invalid_argument("low_pass_filtered: needs dt_s > 0, cutoff_hz > 0, taper_fraction in [0, 1)");
  }
  const std::size_t m = samples.size();
  if (m < 2) return samples;
  // Even extension x₀ … x_{m−1} x_{m−2} … x₁: periodic without a jump, so nothing rings from the
  // ends (the record need not end where it starts).
  const std::size_t n = 2 * m - 2;
  const std::size_t bins = n / 2 + 1;
  auto* in = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  auto* out = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins));
  std::unique_ptr<double, decltype(&fftw_free)> in_owner(in, fftw_free);
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> out_owner(out, fftw_free);
  if (!in || !out) throw std::bad_alloc();
  fftw_plan forward = nullptr, backward = nullptr;
  auto destroy = [&] {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
  };
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    forward = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
    backward = fftw_plan_dft_c2r_1d(static_cast<int>(n), out, in, FFTW_ESTIMATE);
  }
  if (!forward || !backward) {
    destroy();
    throw std::runtime_error("fftw plan creation failed");
  }
  for (std::size_t i = 0; i < m; ++i) in[i] = samples[i];
  for (std::size_t i = m; i < n; ++i) in[i] = samples[n - i];
  fftw_execute(forward);
  const double taper_start = (1.0 - taper_fraction) * cutoff_hz;
  for (std::size_t k = 0; k < bins; ++k) {
    const double f = static_cast<double>(k) / (static_cast<double>(n) * dt_s);
    double w = 1.0;
    if (f >= cutoff_hz) {
      w = 0.0;
    } else if (f > taper_start) {
      w = 0.5 * (1.0 + std::cos(std::numbers::pi * (f - taper_start) / (cutoff_hz - taper_start)));
    }
    w /= static_cast<double>(n);  // FFTW's round trip multiplies by n
    out[k][0] *= w;
    out[k][1] *= w;
  }
  fftw_execute(backward);
  destroy();
  return std::vector<double>(in, in + m);
}

std::vector<double> hann_windowed(const std::vector<double>& samples) {
  std::vector<double> w(samples);
  const double n = static_cast<double>(samples.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double s = std::sin(std::numbers::pi * static_cast<double>(i) / std::max(n - 1.0, 1.0));
    w[i] *= s * s;
  }
  return w;
}

std::vector<double> blackman_harris_windowed(const std::vector<double>& samples) {
  constexpr double a0 = 0.35875, a1 = 0.48829, a2 = 0.14128, a3 = 0.01168;
  std::vector<double> w(samples);
  const double n = static_cast<double>(samples.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double theta = 2.0 * std::numbers::pi * static_cast<double>(i) / std::max(n - 1.0, 1.0);
    w[i] *= a0 - a1 * std::cos(theta) + a2 * std::cos(2.0 * theta) - a3 * std::cos(3.0 * theta);
  }
  return w;
}

SpectralPeak spectral_peak(const Spectrum& s, double lo_hz, double hi_hz) {
  SpectralPeak best;
  double at_lo = -1.0, at_hi = 0.0;
  for (std::size_t k = 0; k < s.frequency_hz.size(); ++k) {
    const double f = s.frequency_hz[k];
    if (f < lo_hz || f > hi_hz) continue;
    const double a = std::abs(s.value[k]);
    if (at_lo < 0.0) at_lo = a;
    at_hi = a;
    if (a > best.amplitude) {
      best.amplitude = a;
      best.frequency_hz = f;
    }
  }
  if (at_lo < 0.0) {
    const double top = s.frequency_hz.empty() ? 0.0 : s.frequency_hz.back();
    const double df = s.frequency_hz.size() > 1 ? s.frequency_hz[1] - s.frequency_hz[0] : 0.0;
    throw std::invalid_argument(fmt::format(
        "spectral_peak: [{}, {}] Hz holds no spectral line (the spectrum spans 0-{} Hz at df = {} Hz)", lo_hz,
        hi_hz, top, df));
  }
  const double ends = std::max(at_lo, at_hi);
  if (ends > 0.0) {
    best.prominence = best.amplitude / ends;
  } else {
    best.prominence = best.amplitude > 0.0 ? std::numeric_limits<double>::infinity() : 1.0;
  }
  return best;
}

std::vector<double> dominant_frequencies_hz(const Spectrum& s, double fmin_hz, double fmax_hz,
                                            std::size_t count, double exclusion_ratio) {
  std::vector<std::pair<double, double>> peaks;  // (|X|, f)
  for (std::size_t k = 1; k + 1 < s.value.size(); ++k) {
    const double f = s.frequency_hz[k];
    if (f < fmin_hz || f > fmax_hz) continue;
    const double a = std::abs(s.value[k]);
    if (a > std::abs(s.value[k - 1]) && a >= std::abs(s.value[k + 1])) peaks.emplace_back(a, f);
  }
  std::sort(peaks.begin(), peaks.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<double> result;
  for (const auto& [amplitude, f] : peaks) {
    if (result.size() == count) break;
    const bool near_a_larger_one = std::any_of(result.begin(), result.end(), [&, f = f](double taken) {
      return std::abs(f - taken) < exclusion_ratio * taken;
    });
    if (!near_a_larger_one) result.push_back(f);
  }
  return result;
}

}  // namespace railvib
