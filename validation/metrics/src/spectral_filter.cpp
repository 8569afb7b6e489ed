#include "spectral_filter.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>

#include "railvib/common/fft.hpp"

namespace railvib::metrics::detail {

std::size_t fft_friendly_length(std::size_t n) {
  if (n <= 1) return 1;
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2u, 3u, 5u}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

struct PaddedSpectrum::Inverse {
  fftw_complex* frequency = nullptr;
  double* time = nullptr;
  fftw_plan plan = nullptr;
  ~Inverse() {
    if (plan) {
      const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      fftw_destroy_plan(plan);
    }
    fftw_free(frequency);
    fftw_free(time);
  }
};

PaddedSpectrum::PaddedSpectrum(const std::vector<double>& samples, double dt_s, double padded_duration_s)
    : record_length_(samples.size()), dt_s_(dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("PaddedSpectrum: dt_s must be > 0");
  if (samples.empty()) throw std::invalid_argument("PaddedSpectrum: empty record");
  const double wanted = std::max(padded_duration_s / dt_s, static_cast<double>(samples.size()));
  padded_length_ = fft_friendly_length(static_cast<std::size_t>(std::ceil(wanted)));
  const std::size_t bins = padded_length_ / 2 + 1;

  auto inverse = std::make_unique<Inverse>();
  inverse->frequency = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins));
  inverse->time = static_cast<double*>(fftw_malloc(sizeof(double) * padded_length_));
  if (!inverse->frequency || !inverse->time) throw std::bad_alloc();
  const int n = static_cast<int>(padded_length_);
  fftw_plan forward = nullptr;
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    forward = fftw_plan_dft_r2c_1d(n, inverse->time, inverse->frequency, FFTW_ESTIMATE);
    inverse->plan = fftw_plan_dft_c2r_1d(n, inverse->frequency, inverse->time, FFTW_ESTIMATE);
  }
  if (!forward || !inverse->plan) {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    if (forward) fftw_destroy_plan(forward);
    throw std::runtime_error("PaddedSpectrum: FFTW could not make a plan");
  }
  std::fill(inverse->time, inverse->time + padded_length_, 0.0);
  std::copy(samples.begin(), samples.end(), inverse->time);
  fftw_execute(forward);
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(forward);
  }
  spectrum_.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    spectrum_[k] = dt_s * std::complex<double>(inverse->frequency[k][0], inverse->frequency[k][1]);
  }
  inverse_ = inverse.release();
}

PaddedSpectrum::~PaddedSpectrum() { delete inverse_; }

double PaddedSpectrum::one_sided_weight(std::size_t k) const {
  if (k == 0) return 1.0;
  if (padded_length_ % 2 == 0 && k == padded_length_ / 2) return 1.0;
  return 2.0;
}

std::vector<double> PaddedSpectrum::filtered(const FrequencyResponse& response, std::size_t count) const {
  count = std::min(count, padded_length_);
  const double df = bin_width_hz();
  for (std::size_t k = 0; k < spectrum_.size(); ++k) {
    const std::complex<double> y = response(static_cast<double>(k) * df) * spectrum_[k];
    inverse_->frequency[k][0] = y.real();
    inverse_->frequency[k][1] = y.imag();
  }
  fftw_execute(inverse_->plan);  // unnormalised: Σ_k Y_k e^{+i2πkn/N} over the whole circle
  std::vector<double> y(count);
  for (std::size_t n = 0; n < count; ++n) y[n] = df * inverse_->time[n];
  return y;
}

double PaddedSpectrum::filtered_energy(const FrequencyResponse& response) const {
  const double df = bin_width_hz();
  double energy = 0.0;
  for (std::size_t k = 0; k < spectrum_.size(); ++k) {
    energy += one_sided_weight(k) * std::norm(response(static_cast<double>(k) * df) * spectrum_[k]);
  }
  return energy * df;
}

PaddedSpectrum::EnergyAndRunningMaximum PaddedSpectrum::filtered_energy_and_running_rms_max(
    const FrequencyResponse& response, double tau_s) const {
  const double df = bin_width_hz();
  EnergyAndRunningMaximum out;
  for (std::size_t k = 0; k < spectrum_.size(); ++k) {
    const std::complex<double> y = response(static_cast<double>(k) * df) * spectrum_[k];
    out.energy += one_sided_weight(k) * std::norm(y);
    inverse_->frequency[k][0] = y.real();
    inverse_->frequency[k][1] = y.imag();
  }
  out.energy *= df;
  fftw_execute(inverse_->plan);  // unnormalised: Σ_k Y_k e^{+i2πkn/N} over the whole circle
  const double alpha = -std::expm1(-dt_s_ / tau_s);  // 1 − e^{−Δt/τ}, as exponential_running_rms
  double mean_square = 0.0, largest = 0.0;
  for (std::size_t n = 0; n < padded_length_; ++n) {
    const double x = df * inverse_->time[n];
    mean_square += alpha * (x * x - mean_square);
    largest = std::max(largest, mean_square);
  }
  out.running_rms_max = std::sqrt(largest);
  return out;
}

double PaddedSpectrum::band_energy(double lower_hz, double upper_hz) const {
  const double df = bin_width_hz();
  const double nyquist_hz = 0.5 / dt_s_;
  lower_hz = std::max(lower_hz, 0.0);
  upper_hz = std::min(upper_hz, nyquist_hz);
  if (!(upper_hz > lower_hz)) return 0.0;
  const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(lower_hz / df - 0.5)));
  const auto last = std::min(spectrum_.size() - 1, static_cast<std::size_t>(std::ceil(upper_hz / df + 0.5)));
  double energy = 0.0;
  for (std::size_t k = first; k <= last; ++k) {
    const double cell_low = std::max(0.0, (static_cast<double>(k) - 0.5) * df);
    const double cell_high = std::min(nyquist_hz, (static_cast<double>(k) + 0.5) * df);
    const double overlap = std::min(cell_high, upper_hz) - std::max(cell_low, lower_hz);
    if (overlap > 0.0) energy += 2.0 * std::norm(spectrum_[k]) * overlap;
  }
  return energy;
}

}  // namespace railvib::metrics::detail
