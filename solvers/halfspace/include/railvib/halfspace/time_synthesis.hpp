// Time responses of a linear, causal, time-invariant system from its frequency response, by FFT
// with the complex-frequency ("exponential window") technique.
//
// Conventions (docs/theory.md, DESIGN.md "Conventions"): X(ω) = ∫ x(t) e^{−iωt} dt, harmonic time
// dependence e^{+iωt}, so a causal impulse response h(t) (h = 0 for t < 0) has a transfer function
// H(ω) = ∫₀^∞ h(t) e^{−iωt} dt that is analytic in the lower half-plane Im ω < 0. The response
// y = h * x can therefore be computed along the shifted line ω_c = ω − iη (η > 0 [1/s]):
//     y(t) e^{−ηt} = (1/2π) ∫ H(ω − iη) X(ω − iη) e^{iωt} dω,   X(ω − iη) = ∫ x(t) e^{−ηt} e^{−iωt} dt.
// Discretised on N = padded_samples samples t_n = nΔt, f_k = k/(NΔt), ω_k = 2π f_k:
//     X_k = Δt Σₙ xₙ e^{−η tₙ} e^{−i2πkn/N}                  (damped_spectrum, k = 0..K)
//     yₙ  = e^{η tₙ} (1/(NΔt)) Σ_k w_k H(ω_k − iη) X_k e^{+i2πkn/N}   (damped_inverse)
// with Hermitian symmetry for k < 0, K = ⌊f_B N Δt⌋ the last bin at or below the band limit f_B,
// and w_k an optional raised-cosine taper (1 below (1 − taper_fraction) f_B, falling to 0 at f_B;
// w_k = 1 for every k ≤ K when taper_fraction = 0). Bins above K are zero.
//
// Why it works (Phinney 1965; Kausel & Roësset 1992, "Frequency domain analysis of undamped
// systems", J. Eng. Mech. 118(4):721–734; Kausel 2006, "Fundamental solutions in elastodynamics",
// Cambridge UP): the discrete inverse returns the PERIODIC sum Σ_p y(t + pT) e^{−η(t + pT)}, T = NΔt.
// Causality removes p < 0 on 0 ≤ t < T, so after multiplying by e^{ηt}
//     y_computed(t) = y(t) + Σ_{p≥1} e^{−ηpT} y(t + pT):
// the wrap-around of the late response into the window is suppressed by ε = e^{−ηT}
// (wrap_around_suppression), and H is evaluated a distance η off the real axis, so an UNDAMPED
// system (poles on the real axis, e.g. 1/(k − mω²)) is finite at every bin. With ε = 1 (η = 0) the
// method is the ordinary FFT convolution, which is only offered as a control.
//
// The trade-off, and how the plan chooses N and η: η = ln(1/ε)/T. Every error made in the damped
// domain (round-off, noise in x, the spectrum cut at f_B, aliasing of x's samples) is multiplied by
// e^{η(t − t')} on its way from the time t' where it is made to the output time t, up to
// A = e^{η T_out} at the end of the output window T_out. The plan keeps A ≤ max_amplification
// (default 1e4, i.e. about 4 of the 16 digits of a double) by padding to
// T ≥ T_out · ln(1/ε)/ln(max_amplification) (and T ≥ T_out), rounded up to an FFT-friendly
// 2^a 3^b 5^c 7^d sample count. With the defaults (ε = 1e-4, A ≤ 1e4) the padding is only the
// output window itself. Consequences for the caller:
//   - the wrap-around error is at most ε·max|y(t > T)|: ε of the peak for an undamped system,
//     less when the response decays (tests/halfspace/time_synthesis_test.cpp measures both);
//   - errors spread over the whole window (round-off ~1e-16, noise in x) reach A times their size
//     at its end; errors that stay where they are made (the spectrum of H X above f_B and the
//     aliasing of x's samples, for an H that is local at high frequency like 1/(k − mω²)) are
//     amplified only by e^{η × their spread}. Either way the input must be essentially band-limited
//     to f_B (resample, or smooth the force history, otherwise);
//   - a sharp cut at f_B (taper_fraction = 0) is best when |H X| is already negligible there (the
//     taper is a low-pass filter, and what it removes below f_B is error too); when it is not, a
//     taper softens the Gibbs ringing. It acts as the filter w(t)·e^{ηt}, not w(t), so its width
//     Δf [Hz] should be many times η [1/s] (e^{η/Δf} ≈ 1).
// FFTW's unnormalised transforms are scaled explicitly here: Δt forward, 1/(NΔt) inverse.
//
// Threads: plan_synthesis() creates the FFTW plans (FFTW_ESTIMATE) under a mutex of this file;
// FFTW's planner is global, so do not call it while other code plans FFTW transforms on another
// thread. damped_spectrum(), damped_inverse() and synthesize_response() only execute the shared,
// immutable plans on their own buffers and may be called concurrently with one plan.
#pragma once

#include <complex>
#include <concepts>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

namespace railvib::halfspace {

/// Numerical choices of the synthesis (see the file comment for the trade-off).
struct SynthesisOptions {
  /// ε = e^{−η T_pad}: the factor by which the response beyond the padded length is suppressed
  /// when it wraps into the window; 0 < ε ≤ 1. ε = 1 gives η = 0, the plain FFT method (controls).
  double wrap_around_suppression = 1e-4;
  /// Largest admissible amplification e^{η T_out} of damped-domain errors at the end of the output
  /// window; > 1. The padding grows to meet it; keep it at or below about 1e4.
  double max_amplification = 1e4;
  /// Width of the raised-cosine taper below the band limit, as a fraction of it; [0, 1). 0: the
  /// spectrum is cut sharply at f_B.
  double taper_fraction = 0.0;
  /// The output samples the caller keeps, when fewer than the wrap-free window (a response that
  /// must settle before it may wrap around, but is only wanted over the input's span): the
  /// amplification bound max_amplification then applies at the last kept sample, so that the
  /// padding is T ≥ max(T_out, T_kept · ln(1/ε)/ln(max_amplification)). 0: the whole window.
  std::size_t kept_output_samples = 0;
};

namespace detail {
struct FftwPlans;  // the r2c and c2r plans of one padded length (defined in time_synthesis.cpp)
}  // namespace detail

/// The time and frequency grids, the decay rate η and the FFTW plans of one synthesis. Made by
/// plan_synthesis(); immutable and cheap to copy (the plans are shared).
class SynthesisPlan {
 public:
  /// Sampling interval Δt [s].
  [[nodiscard]] double dt_s() const { return dt_s_; }
  /// Largest number of input samples x₀..x_{M−1} (their time span is t = 0 .. (M − 1)Δt).
  [[nodiscard]] std::size_t input_samples() const { return input_samples_; }
  /// Number of output samples free of wrap-around: input samples + ⌈response duration / Δt⌉.
  [[nodiscard]] std::size_t output_samples() const { return output_samples_; }
  /// FFT length N ≥ output_samples(), 2^a 3^b 5^c 7^d.
  [[nodiscard]] std::size_t padded_samples() const { return padded_samples_; }
  /// η = ln(1/ε) / (N Δt) [1/s]; 0 when ε = 1.
  [[nodiscard]] double decay_rate_per_s() const { return decay_rate_per_s_; }
  /// e^{−η N Δt}, the wrap-around suppression actually achieved (= the requested ε).
  [[nodiscard]] double wrap_around_suppression() const { return wrap_around_suppression_; }
  /// e^{η (kept − 1) Δt}: the amplification of damped-domain errors at the last output sample
  /// kept (SynthesisOptions::kept_output_samples, or the whole window); ≤ max_amplification.
  [[nodiscard]] double amplification() const { return amplification_; }
  /// The band limit f_B [Hz] asked for; the last bin is f_K ≤ f_B.
  [[nodiscard]] double band_limit_hz() const { return band_limit_hz_; }
  /// Number of frequency bins K + 1 (k = 0..K, f_K ≤ f_B).
  [[nodiscard]] std::size_t bins() const { return frequency_hz_.size(); }
  /// f_k = k / (N Δt) [Hz], k = 0..K.
  [[nodiscard]] const std::vector<double>& frequency_hz() const { return frequency_hz_; }
  /// ω_k − iη [rad/s], k = 0..K: where H must be evaluated.
  [[nodiscard]] const std::vector<std::complex<double>>& complex_angular_frequency_rad_per_s() const {
    return complex_angular_frequency_rad_per_s_;
  }
  /// w_k ∈ [0, 1], the taper applied to the response spectrum by damped_inverse(), k = 0..K.
  [[nodiscard]] const std::vector<double>& taper() const { return taper_; }

 private:
  friend SynthesisPlan plan_synthesis(double, std::size_t, double, double, const SynthesisOptions&);
  friend std::vector<std::complex<double>> damped_spectrum(const SynthesisPlan&, const std::vector<double>&);
  friend std::vector<double> damped_inverse(const SynthesisPlan&, const std::vector<std::complex<double>>&,
                                            std::size_t);
  SynthesisPlan() = default;

  double dt_s_ = 0.0;
  std::size_t input_samples_ = 0;
  std::size_t output_samples_ = 0;
  std::size_t padded_samples_ = 0;
  double decay_rate_per_s_ = 0.0;
  double wrap_around_suppression_ = 1.0;
  double amplification_ = 1.0;
  double band_limit_hz_ = 0.0;
  std::vector<double> frequency_hz_;
  std::vector<std::complex<double>> complex_angular_frequency_rad_per_s_;
  std::vector<double> taper_;
  std::shared_ptr<const detail::FftwPlans> fft_;
};

/// Plans the synthesis of an input of up to `input_samples` samples at Δt = `dt_s` [s] (> 0) whose
/// response is wanted for `response_duration_s` [s] (≥ 0) after the input ends, i.e. on the
/// output window 0 ≤ t < (input_samples + ⌈response_duration_s/Δt⌉) Δt, with H evaluated up to
/// `band_limit_hz` (0 < f_B ≤ 1/(2Δt), at least one bin above 0 Hz). Throws railvib::InvalidInput
/// (a std::invalid_argument) naming the offending argument. Not thread-safe with other FFTW planning.
[[nodiscard]] SynthesisPlan plan_synthesis(double dt_s, std::size_t input_samples, double response_duration_s,
                                           double band_limit_hz, const SynthesisOptions& options = {});

/// The same with SynthesisOptions::wrap_around_suppression = `wrap_around_suppression` and the other
/// options at their defaults.
[[nodiscard]] SynthesisPlan plan_synthesis(double dt_s, std::size_t input_samples, double response_duration_s,
                                           double band_limit_hz, double wrap_around_suppression);

/// X(ω_k − iη) = Δt Σₙ xₙ e^{−η tₙ} e^{−i2πkn/N} for k = 0..K [unit of x · s]: the spectrum of the
/// damped, zero-padded samples (at most plan.input_samples(), all finite).
[[nodiscard]] std::vector<std::complex<double>> damped_spectrum(const SynthesisPlan& plan,
                                                                const std::vector<double>& samples);

/// yₙ = e^{η tₙ} (1/(NΔt)) Σ_k w_k Y_k e^{+i2πkn/N} for n < output_samples (≤ plan.output_samples()),
/// from Y_k = Y(ω_k − iη), k = 0..K (response_spectrum.size() == plan.bins()) [unit of Y / s]; bins
/// above K are zero and the negative ones are the complex conjugates. The imaginary parts of Y_0
/// and, when K = N/2, of the Nyquist bin do not enter (they vanish for a real system and input).
[[nodiscard]] std::vector<double> damped_inverse(const SynthesisPlan& plan,
                                                 const std::vector<std::complex<double>>& response_spectrum,
                                                 std::size_t output_samples);

/// The response y = h * x on the first `output_samples` samples (≤ plan.output_samples()) of the
/// system whose transfer function is `transfer(ω_c)` (std::complex<double> → std::complex<double>,
/// ω_c [rad/s] with Im ω_c = −η ≤ 0, e^{+iωt} convention). Multiply H by iω_c for the time
/// derivative of the response.
template <typename Transfer>
requires std::invocable<const Transfer&, std::complex<double>> &&
    std::convertible_to<std::invoke_result_t<const Transfer&, std::complex<double>>, std::complex<double>>
[[nodiscard]] std::vector<double> synthesize_response(const SynthesisPlan& plan,
                                                      const std::vector<double>& samples,
                                                      const Transfer& transfer, std::size_t output_samples) {
  std::vector<std::complex<double>> spectrum = damped_spectrum(plan, samples);
  const std::vector<std::complex<double>>& omega = plan.complex_angular_frequency_rad_per_s();
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    spectrum[k] *= static_cast<std::complex<double>>(transfer(omega[k]));
  }
  return damped_inverse(plan, spectrum, output_samples);
}

}  // namespace railvib::halfspace
