// Fourier transforms (FFTW) with the convention of DESIGN.md, scaled in this one place:
//   X(f) = ∫ x(t) e^{−i2πft} dt  ≈  Δt Σₙ xₙ e^{−i2πkn/N},   f_k = k / (N Δt).
#pragma once

#include <complex>
#include <mutex>
#include <vector>

namespace railvib {

struct Spectrum {
  std::vector<double> frequency_hz;
  std::vector<std::complex<double>> value;  ///< X(f_k) [unit of x · s]
};

/// FFTW's planner (plan creation and destruction) is not thread-safe in FFTW 3: every plan of the
/// suite is made and destroyed under this one lock (executing distinct plans is thread-safe).
[[nodiscard]] std::mutex& fftw_planner_mutex();

/// One-sided transform of a real signal sampled at Δt, zero-padded to `padded_length` samples
/// (0: no padding); the frequencies run from 0 to the Nyquist frequency.
[[nodiscard]] Spectrum real_fourier_transform(const std::vector<double>& samples, double dt_s,
                                              std::size_t padded_length = 0);

/// The signal low-pass filtered at `cutoff_hz` by a zero-phase FFT filter: the spectrum of its
/// even extension is kept below (1 − taper_fraction) cutoff, rolled off by a raised cosine up
/// to the cutoff, and removed above. Zero phase means no delay, and a precursor of the ringing
/// before sharp events (small with a taper).
[[nodiscard]] std::vector<double> low_pass_filtered(const std::vector<double>& samples, double dt_s,
                                                    double cutoff_hz, double taper_fraction = 0.2);

/// The signal times a Hann window w_n = sin²(π n / (N − 1)).
[[nodiscard]] std::vector<double> hann_windowed(const std::vector<double>& samples);

/// The signal times the 4-term Blackman–Harris window (Harris 1978, Proc. IEEE 66:51, Table I):
/// w_n = a₀ − a₁ cos θ + a₂ cos 2θ − a₃ cos 3θ, θ = 2π n / (N − 1), a = 0.35875, 0.48829,
/// 0.14128, 0.01168. Its sidelobes stay 92 dB down (Hann: 31 dB, falling 18 dB per octave): a
/// weak resonance keeps its peak next to one a thousand times stronger.
[[nodiscard]] std::vector<double> blackman_harris_windowed(const std::vector<double>& samples);

/// The largest |X(f)| within [lo_hz, hi_hz] and its frequency; prominence = that value over the
/// larger of |X| at the interval's two ends (1 when the largest value is at an end: no peak
/// inside; infinite when both ends are 0 and it is not). Throws std::invalid_argument when no line
/// lies in the interval.
struct SpectralPeak {
  double frequency_hz = 0.0, amplitude = 0.0, prominence = 0.0;
};
[[nodiscard]] SpectralPeak spectral_peak(const Spectrum& spectrum, double lo_hz, double hi_hz);

/// Frequencies of the `count` largest local maxima of |X(f)| within [fmin, fmax], largest first.
/// A maximum closer than exclusion_ratio·f to a larger one already taken is skipped, so that the
/// fringes of one broad resonance do not stand for several (0: every local maximum counts).
[[nodiscard]] std::vector<double> dominant_frequencies_hz(const Spectrum& spectrum, double fmin_hz,
                                                          double fmax_hz, std::size_t count,
                                                          double exclusion_ratio = 0.0);

}  // namespace railvib
