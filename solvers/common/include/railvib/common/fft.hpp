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

/// Frequencies of the `count` largest local maxima of |X(f)| within [fmin, fmax], largest first.
/// A maximum closer than exclusion_ratio·f to a larger one already taken is skipped, so that the
/// fringes of one broad resonance do not stand for several (0: every local maximum counts).
[[nodiscard]] std::vector<double> dominant_frequencies_hz(const Spectrum& spectrum, double fmin_hz,
                                                          double fmax_hz, std::size_t count,
                                                          double exclusion_ratio = 0.0);

}  // namespace railvib
