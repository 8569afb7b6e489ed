// Identification of the track support (railpad and ballast) from a measured vertical
// driving-point track receptance α_m(f) [m/N] (e^{+iωt}; hammer on the railhead at a sleeper
// or mid-span, metrics-and-formats.md §2.2), by non-linear least squares (Ceres,
// Levenberg–Marquardt) on the vehicle_track model (TrackReceptanceModel, exact and fast).
//
// Parameters p = (k_p, c_p, k_b, c_b [, m_s]) per rail seat / half sleeper, identified as
// θ = ln p (positivity). Cost, over the n_f frequencies f_i of the band [fmin, fmax] (optionally
// thinned to at most max_points log-spaced ones):
//   F(θ) = ½ Σ_i [ r_mag,i² + r_phase,i² ],
//   r_mag,i   = w_mag   · ln(|α_m(f_i)| / |α(f_i; p)|)                      [-]
//   r_phase,i = w_phase · wrap(arg α_m(f_i) − arg α(f_i; p)) ∈ (−π, π]    [rad]
// (a residual kind with weight 0 is left out). With the noise levels σ_m (of ln|α_m|) and σ_φ
// [rad] known, w_mag = 1/σ_m and w_phase = 1/σ_φ make F half the χ² (maximum likelihood).
// Derivatives are analytic: one solve per frequency gives α and ∂α/∂s (s the seat stiffness,
// track_receptance_model.hpp eq. (3)), and ∂r/∂θ_j = −w Re|Im(p_j ∂α/∂p_j / α) (Re for the
// magnitude, Im for the phase, since ln α = ln|α| + i arg α).
//
// Initial guess from the data (documented in InitialGuess::from_data), a multi-start guard
// around it, and the covariance of ceres::Covariance scaled by the a-posteriori residual
// variance s² = 2F/(m − n) (m residuals, n parameters): C_θ = s² (JᵀJ)⁻¹, σ(p_j) = p_j √C_θ,jj
// (first order), correlations C_θ,ij / √(C_θ,ii C_θ,jj) (the same in θ and in p to first order).
//
// Limits: the model is the discretely supported Euler–Bernoulli rail with one pad–sleeper–
// ballast chain per seat and a rigid base (no soil, no embedded track); the rail values (EI,
// m_r, ζ_r), spacing and sleeper count are taken from the start model and not fitted.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "railvib/identification/track_receptance_model.hpp"
#include "railvib/vehicle_track/model.hpp"

namespace railvib::identification {

/// Typical noise of a hammer-measured receptance with good coherence (γ² > 0.95): 2 % on the
/// magnitude (σ of ln|α|) and 2° on the phase. The accuracy tests use these.
constexpr double kTypicalReceptanceMagnitudeNoise = 0.02;
constexpr double kTypicalReceptancePhaseNoiseRad = 2.0 * std::numbers::pi / 180.0;

/// Where the first Levenberg–Marquardt run starts.
enum class InitialGuess {
  /// From the data, with the rail, spacing and sleeper mass m_s of the start model
  /// (m_R = m_r d the rail mass per seat, f_lo the mean of the lowest three frequencies of the
  /// band, ln|α_lo| the mean of ln|α_m| there):
  ///  1. full-track resonance f_1: the maximum of |α| below 0.8 f_pp (f_pp = ω_pp/2π);
  ///  2. seat stiffness s_0 = k_p k_b/(k_p + k_b) from the low-frequency magnitude through the
  ///     beam on a Winkler foundation, α = 1/(2 (4EI)^{1/4} κ^{3/4}), κ = s/d − m_r ω²:
  ///     s_0 = d |κ_lo| / (1 − (f_lo/f_1)²), |κ_lo| = (2 (4EI)^{1/4} |α_lo|)^{−4/3}, then
  ///     corrected for the discrete supports by the model's static stiffness K_D(s_0):
  ///     s_0 ← s_0 (K_W(s_0)/K_D(s_0))^{4/3}, K_W = 2 (4EI)^{1/4} (s_0/d)^{3/4};
  ///  3. k_p, k_b from the two-DOF model per seat (rail mass m_R on the pad, sleeper m_s on the
  ///     ballast: the k = 0 cut-on of the continuously supported rail): if a second peak f_2
  ///     (rail on pad) is found between 1.3 f_1 and 0.8 f_pp, from
  ///     ω_1² ω_2² = k_p k_b/(m_R m_s) and ω_1² + ω_2² = k_p/m_R + (k_p + k_b)/m_s;
  ///     otherwise from ω_1 with k_b = k_p s_0/(k_p − s_0) in the characteristic equation
  ///     (k_p − ω_1² m_R)(k_p + k_b − ω_1² m_s) = k_p² (smallest root k_p > s_0);
  ///  4. c_p, c_b from two linear equations: the low-frequency phase, φ ≈ −(3/4) arg κ with
  ///     tan(arg κ) ≈ ω τ/(1 − (f/f_1)²), τ = s_0 (c_p/k_p² + c_b/k_b²), τ by least squares over
  ///     the frequencies below f_1/2 (at least the lowest three), and the half-power width
  ///     Δf of the f_1 peak, ζ_1 = Δf/(2 · 1.233 f_1) (the 3/4 power widens the half-power band
  ///     of an SDOF by √(2^{4/3} − 1) = 1.233), modal damping of the two-DOF mode φ = (1, r),
  ///     r = 1 − ω_1² m_R/k_p: c_p (1 − r)² + c_b r² = 2 ζ_1 ω_1 (m_R + m_s r²);
  ///     if that gives a non-positive value, c_p = τ k_p, c_b = τ k_b.
  /// A step that cannot be taken (no peak inside the band, no root) keeps the start model's
  /// value; `TrackFitResult::initial_guess_notes` says which.
  from_data,
  /// The support values of the start model.
  from_start,
};

/// Numerics and data selection of fit_track. All fields are checked by validate().
struct TrackFitOptions {
  double fmin_hz = 20.0;    ///< lower end of the fitted band [Hz]; > 0
  double fmax_hz = 2000.0;  ///< upper end [Hz]; > fmin_hz; the band must overlap the data
  /// At most this many frequencies, chosen nearest to log-spaced targets over the band (which
  /// also balances the decades); 0: every frequency of the band.
  int max_points = 0;
  double magnitude_weight = 1.0;  ///< w_mag [-]; >= 0; 1/σ_m for maximum likelihood
  double phase_weight = 1.0;      ///< w_phase [1/rad]; >= 0; 1/σ_φ; not both 0
  bool fit_sleeper_mass = false;  ///< also fit m_s (else the start model's m_s is kept)
  ReceptancePosition position = ReceptancePosition::midspan;  ///< where α_m was measured
  InitialGuess initial_guess = InitialGuess::from_data;
  /// Levenberg–Marquardt runs; >= 1. Run 0 starts at the initial guess, run 1 (from_data only)
  /// at the start model's values, the others at p_j exp(σ z_j), z_j ~ N(0, 1), around the
  /// initial guess. The run with the lowest final cost is kept. Runs are spread over the
  /// OpenMP threads; the result does not depend on the thread count.
  int multistart_count = 6;
  unsigned multistart_seed = 1;        ///< std::mt19937 seed of the scattered starts
  double multistart_log_spread = 0.5;  ///< σ of ln p of the scattered starts [-]; >= 0
  int max_iterations = 100;            ///< per run; >= 1
  /// θ is bounded to ln p_0 ± ln(parameter_range) (p_0 the initial guess), so a parameter the
  /// data do not constrain cannot run away; a result on a bound is reported. > 1.
  double parameter_range = 1.0e3;
  /// σ_m of ln|α_m| and σ_φ [rad] of arg α_m when known (> 0), for the reduced χ²; 0: unknown.
  double magnitude_noise = 0.0;
  double phase_noise_rad = 0.0;
  /// poor_fit when the RMS magnitude residual exceeds this [dB]. 1 dB ≈ 12 % in |α|: six times
  /// the 2 % scatter of a good hammer FRF, and well above the residual of a correct model.
  double poor_fit_rms_magnitude_db = 1.0;
  /// poor_fit when the RMS phase residual exceeds this [deg] (five times the typical 2°).
  double poor_fit_rms_phase_deg = 10.0;
  /// poor_fit when the lag-1 autocorrelation of the magnitude or the phase residual, in
  /// frequency order, exceeds this (with >= 40 fitted frequencies): a model that misses a
  /// feature leaves a residual that is smooth in frequency, noise leaves a white one (σ of the
  /// autocorrelation 1/√n_f, 0.05 for 400 points). Needs no noise level; noise correlated over
  /// neighbouring lines (strong windowing or smoothing of the FRF) also raises it.
  double poor_fit_residual_autocorrelation = 0.5;
  /// poor_fit when the noise is given and χ²/(m − n) exceeds this. For a correct model the
  /// reduced χ² is 1 ± √(2/(m − n)) (±0.07 for 400 residuals), so 2 is far outside.
  double poor_fit_reduced_chi_square = 2.0;

  /// Throws InvalidInput naming every field out of range and its rule.
  void validate() const;
};

/// Outcome of fit_track. Vectors are indexed like parameter_names.
struct TrackFitResult {
  /// TrackModel field names: railpad_stiffness_n_per_m, railpad_damping_n_s_per_m,
  /// ballast_stiffness_n_per_m, ballast_damping_n_s_per_m [, sleeper_mass_kg].
  std::vector<std::string> parameter_names;
  std::vector<double> initial_values;       ///< the initial guess (run 0) [SI]
  std::vector<double> final_values;         ///< the best run's result [SI]
  std::vector<double> standard_deviations;  ///< σ(p_j) [SI]; NaN when the covariance failed
  Eigen::MatrixXd correlation;              ///< n × n; NaN when the covariance failed
  /// false when max_{i≠j} |correlation_ij| > 0.95, σ/value > 0.5, the value is on a bound or
  /// the covariance failed.
  std::vector<bool> identifiable;
  vehicle_track::TrackModel fitted;  ///< the start model with the final values

  double final_cost = 0.0;                 ///< F at the optimum [-]
  double residual_variance = 0.0;          ///< s² = 2F/(m − n) [-]
  double rms_magnitude_residual_db = 0.0;  ///< RMS of 20 log10(|α_m|/|α|) [dB]
  double rms_phase_residual_deg = 0.0;     ///< RMS of wrap(arg α_m − arg α) [deg]
  double reduced_chi_square = 0.0;         ///< χ²/(m − n) with the given noise; NaN if not given
  /// Lag-1 autocorrelations of ln(|α_m|/|α|) and of the phase residual over frequency [-].
  double magnitude_residual_autocorrelation = 0.0;
  double phase_residual_autocorrelation = 0.0;
  int frequency_count = 0;                      ///< frequencies fitted (after thinning)
  int residual_count = 0;                       ///< m
  double band_min_hz = 0.0, band_max_hz = 0.0;  ///< lowest and highest fitted frequency [Hz]

  int iterations = 0;        ///< Levenberg–Marquardt iterations of the best run
  int total_iterations = 0;  ///< summed over all runs
  int runs = 0;              ///< multi-start runs made
  int best_run = 0;          ///< index of the kept run
  /// runs whose final cost is within 1e-6 (relative) of the best, or 1e-12 per residual
  /// (noise-free data): how often the starts agree
  int runs_at_best = 0;
  double wall_time_s = 0.0;         ///< of the whole fit_track call [s]
  bool converged = false;           ///< the best run ended in Ceres' CONVERGENCE
  std::string termination_message;  ///< Ceres' message of the best run
  bool covariance_ok = false;       ///< ceres::Covariance::Compute succeeded
  std::string initial_guess_notes;  ///< which initial-guess steps fell back (empty: none)

  bool poor_fit = false;        ///< the model does not explain the data (see the thresholds)
  std::string poor_fit_reason;  ///< every threshold exceeded, with the values; empty if fine

  /// A few lines: values ± σ, identifiability, RMS residuals, χ², runs, time.
  [[nodiscard]] std::string brief_report() const;
};

/// Fits k_p, c_p, k_b, c_b (and m_s with options.fit_sleeper_mass) of `start` to the measured
/// receptance α_m(f) (sizes equal; f strictly increasing, > 0 [Hz]; α_m finite, ≠ 0 [m/N]).
/// Throws InvalidInput for bad options or data: the band outside the data, fewer than n + 1
/// frequencies in the band (after thinning), non-positive or non-increasing frequencies.
/// Numerical outcomes (no convergence, a poor fit, a singular covariance) are in the result;
/// NumericalError only when no run gives a usable solution at all.
[[nodiscard]] TrackFitResult fit_track(const vehicle_track::TrackModel& start,
                                       const std::vector<double>& frequency_hz,
                                       const std::vector<std::complex<double>>& receptance_m_per_n,
                                       const TrackFitOptions& options);

/// The residual vector and its Jacobian that fit_track minimises, at the support values of
/// `model` (for derivative checks and plots).
struct TrackFitResiduals {
  std::vector<std::string> parameter_names;
  std::vector<double> frequency_hz;  ///< the fitted frequencies (band, thinned) [Hz]
  /// Per frequency: r_mag then r_phase (a kind with weight 0 is left out).
  std::vector<double> residuals;
  /// Row-major, residuals.size() × parameter count: ∂r_i/∂ln p_j.
  std::vector<double> jacobian;
};

/// Same validation as fit_track.
[[nodiscard]] TrackFitResiduals evaluate_track_fit_residuals(
    const vehicle_track::TrackModel& model, const std::vector<double>& frequency_hz,
    const std::vector<std::complex<double>>& receptance_m_per_n, const TrackFitOptions& options);

/// A synthetic measurement: α(f) of `truth` (TrackReceptanceModel, equal to
/// vehicle_track::track_receptance) with multiplicative log-normal magnitude noise and additive
/// phase noise, α_i · exp(σ_m z_i + i σ_φ y_i), z_i, y_i ~ N(0, 1) drawn in that order per
/// frequency from std::mt19937(seed) and std::normal_distribution (the draws depend on the
/// standard library's normal_distribution). σ_m = magnitude_noise (of ln|α|, so 0.02 ≈ 2 %),
/// σ_φ = phase_noise_rad; both >= 0. Frequencies > 0 [Hz].
[[nodiscard]] std::vector<std::complex<double>> synthetic_receptance(const vehicle_track::TrackModel& truth,
                                                                     ReceptancePosition position,
                                                                     const std::vector<double>& frequency_hz,
                                                                     double magnitude_noise,
                                                                     double phase_noise_rad, unsigned seed);

}  // namespace railvib::identification
