// Frequency-domain filtering of an offline record by an analog transfer function H(s), s = i2πf
// (the convention of DESIGN.md: X(f) = ∫ x(t) e^{−i2πft} dt, time dependence e^{+iωt}):
//
//   X_k = Δt Σₙ xₙ e^{−i2πkn/N},   y_n = Δf Σ_k H(i2πf_k) X_k e^{+i2πkn/N},   f_k = k Δf = k/(N Δt),
//
// on the record zero-padded to N samples, long enough for the filter's ring-out after the record
// (no circular wrap-around). This is the analog filter applied to the band-limited interpolant of
// the samples: no bilinear-transform warping, so the response is exact up to the Nyquist
// frequency (the route ISO 8041-1 allows for offline records). Energies follow from Parseval,
//   ∫ y² dt = Δf [ |Y_0|² + 2 Σ_{0<k<N/2} |Y_k|² + |Y_{N/2}|² ],
// without an inverse transform.
#pragma once

#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

namespace railvib::metrics::detail {

/// H(i2πf) of a filter, f in Hz.
using FrequencyResponse = std::function<std::complex<double>(double frequency_hz)>;

/// The smallest n' >= n of the form 2^a 3^b 5^c (fast FFTW sizes).
[[nodiscard]] std::size_t fft_friendly_length(std::size_t n);

/// One record's zero-padded spectrum, filtered by any number of responses. Not thread-safe:
/// one thread at a time per object (the inverse transform works in the object's buffers).
class PaddedSpectrum {
 public:
  /// `padded_duration_s`: the transform covers at least max(record, padded_duration_s).
  PaddedSpectrum(const std::vector<double>& samples, double dt_s, double padded_duration_s);
  PaddedSpectrum(const PaddedSpectrum&) = delete;
  PaddedSpectrum& operator=(const PaddedSpectrum&) = delete;
  ~PaddedSpectrum();

  [[nodiscard]] std::size_t record_length() const { return record_length_; }
  [[nodiscard]] std::size_t padded_length() const { return padded_length_; }
  [[nodiscard]] double dt_s() const { return dt_s_; }
  [[nodiscard]] double bin_width_hz() const { return 1.0 / (static_cast<double>(padded_length_) * dt_s_); }
  /// X_k, k = 0 … N/2 [unit of x · s].
  [[nodiscard]] const std::vector<std::complex<double>>& spectrum() const { return spectrum_; }
  /// Weight of bin k in the one-sided Parseval sum: 1 at DC and at Nyquist (N even), 2 otherwise.
  [[nodiscard]] double one_sided_weight(std::size_t k) const;

  /// y_n, n < count (<= padded_length()), of the record filtered by `response`.
  [[nodiscard]] std::vector<double> filtered(const FrequencyResponse& response, std::size_t count) const;
  /// ∫ y² dt over the padded record [unit² · s].
  [[nodiscard]] double filtered_energy(const FrequencyResponse& response) const;
  /// Both filtered_energy and the maximum over the padded record of y's exponential running RMS
  /// with time constant τ (running_rms.hpp's recursion), with `response` evaluated once per bin and
  /// the filtered signal kept in the object's buffer.
  struct EnergyAndRunningMaximum {
    double energy = 0.0;
    double running_rms_max = 0.0;
  };
  [[nodiscard]] EnergyAndRunningMaximum filtered_energy_and_running_rms_max(const FrequencyResponse& response,
                                                                            double tau_s) const;
  /// ∫ x² dt of the spectrum's part in [lower_hz, upper_hz) (an ideal band) [unit² · s]: the one-sided
  /// density 2|X_k|² held constant over each bin's cell [(k − ½)Δf, (k + ½)Δf) (clipped to
  /// [0, f_s/2]) and integrated over the interval, so that adjacent intervals share an edge bin in
  /// proportion and partition the energy exactly.
  [[nodiscard]] double band_energy(double lower_hz, double upper_hz) const;

 private:
  std::size_t record_length_;
  std::size_t padded_length_;
  double dt_s_;
  std::vector<std::complex<double>> spectrum_;
  struct Inverse;  // FFTW buffers and the complex-to-real plan
  Inverse* inverse_ = nullptr;
};

}  // namespace railvib::metrics::detail
