// Soil calibration from a falling-weight test: the moduli and the top-layer thickness of a layered
// halfspace fitted to the peak particle velocities (PPV) measured at the surface at several
// distances from the drop (metrics-and-formats.md §1.11 and §2.3; parameters.md §4).
//
// The forward model is falling_weight_model.hpp's falling_weight_ppv, at one band for the whole
// fit: the band the model converges at for the start profile (falling_weight_band), or the one
// SoilFitOptions::model fixes. The fitted profile is checked again at 1.5 times that band; when
// its PPVs move by more than the band's tolerance there, the fit goes on at the raised band from
// where it stopped (SoilFitResult::band_*).
//
// Fit (fit_soil). Unknowns x_j = ln p_j (positivity), one residual per observation (row) i,
//   r_i = ln(PPV_model,i / PPV_meas,i) / σ     (σ = SoilFitOptions::noise_sigma_ln, or 1),
// for m rows of any mix of components (the vertical and the radial PPV at each distance: m = 14
// for 7 distances; σ is the same for every row). The radial PPV responds to h₁ and E₂ otherwise
// than the vertical one at the same distance (the guided waves interfere differently in v_x and
// v_z), so both together determine the halfspace better: over 20 draws of 5 % noise on the
// paper's site the RMS error of E₂ fell from 7.6 % to 5.9 %, of E₁ from 2.3 % to 1.6 %
// (soil_coverage_test.cpp). Levenberg–Marquardt (Ceres, bounds in SI units) with a Jacobian by central
// differences of step h = SoilFitOptions::derivative_step_ln = 1e-2 in x (2n + 1 evaluations). Not smaller:
// the model jumps by up to 3e-5 in ln PPV where the FFT length of receiver_velocities changes with the
// slowest Rayleigh speed (i.e. with E₁), which a step of 1e-3 turned into 1.4 % errors of ∂r/∂ln E₁
// (measured against Ridders' extrapolation; 0.45 % of max |J| at 1e-2). A PPV is a maximum over
// time: where two peaks of |v| are equally high it has a kink (the radial PPV at 16 m has one
// within 0.1 % of the paper's h₁), where the central difference averages the slopes on both sides.
//
// Initial guess (SoilFitOptions::initial_search; every stage uses the residuals of all the rows,
// whatever their components). The PPV of a layer over a stiffer halfspace oscillates with
// distance and with h₁ (waves guided in the layer interfere): the least-squares cost has many
// local minima, and the basin of the truth is only about ±10 % wide in h₁ (measured
// on the paper's site), so a start 30–50 % off does not converge from where it is. The search:
//   1. the level: E₁ moves every residual nearly alike; two Gauss–Newton steps on ln E₁ alone,
//      with its sensitivity J_E from central differences of ±0.05 (5 evaluations);
//   2. a grid of the start values of the other parameters: h₁ × 2^(k/5), |k| ≤ 5 (15 % steps over a
//      factor 2 each way), E₂ × 2^(k/2), |k| ≤ 2, β × {0.5, 1, 2}, with E₁ corrected at every point
//      by the linearised level shift −J_E·r/J_E·J_E (55 evaluations for E₁, h₁, E₂);
//   3. Levenberg–Marquardt of 4 iterations from the 4 best grid points that are not grid
//      neighbours, with one-sided differences (n + 1 evaluations per Jacobian: a short run needs
//      the direction, not the covariance); the best end is the initial guess
//      (SoilFitResult::searched, search_log).
// Then Levenberg–Marquardt to convergence from the best end and from every other end within a
// factor 3 of its Σ r² (rivals; one that starts within 2 % in every parameter of the end of a fit
// already made is not fitted again), the lowest final cost winning: the h₁–E₂ valley holds more than
// one basin, and four iterations do not rank them (on broadband data of 8 vertical PPV values, a
// fit from the best end stopped in a second basin at h₁ +15 %, E₂ +62 % with Σr² 0.0039, its
// rival reached the truth's basin at 0.0020: soil_coverage_test.cpp). Measured with the 2 best
// grid points and no rivals, on the paper's site with 5 % noise (20 draws, 100 Hz band):
// 132–243 evaluations in all, 90–110 of them in the search, for the vertical PPV; 126–171 for the
// vertical and the radial (the same cost per evaluation); the 2 more grid points cost about 40
// evaluations, a rival 30–120.
//
// Covariance and diagnostics. The covariance of x is ceres::Covariance's (JᵀJ)⁻¹ (dense SVD)
// scaled by s² = 2·cost/(m − n) = Σ r_i²/(m − n) when σ is not known (unscaled when it is);
// standard deviations in SI units follow by the delta method, σ_p = p σ_x. The ripples of the PPV
// make the slope at the minimum a poor stand-in for the cost over the confidence region (the
// local σ of E₂ came out 20–30 % small against the spread of 20 noise draws, and its ±2σ covered
// the truth in 16 of 20 draws only), so by default (secant_covariance) J is evaluated again with
// central differences of ±2σ_j, the half-width of the reported interval (2n more evaluations);
// local_log_standard_deviation keeps the first σ. With the vertical and the radial PPV the secant
// σ of E₂ is still about 20 % small (RMS of ln(Ê₂/E₂)/σ over 20 draws: 1.23; ±2σ covered the
// truth in 17 of 20).
//
// Profile. The covariance is the cost's curvature; in the ripples it may bound the interval where
// the cost does not (a minimum in a narrow ripple of a wide valley: on broadband data of 8
// vertical PPV values, h₁ +8.8 % ± 3.3 % with σ known, while the cost at the truth with E₁, E₂
// refitted is only Δχ² = 3.7 above the minimum). So the profile S_j(t) = min over the other
// parameters of Σ r² at ln p_j = ln p̂_j ± t is probed on each side from t = 2σ_j outwards: the
// others start at their conditional shift t·C_kj/C_jj and take up to 3 Gauss–Newton steps with the
// Jacobian of the last covariance pass (the secant's; one evaluation each); while S_j − S_min < 4 (Δχ² = 4 in
// units of σ², or of s² when σ is estimated) the next probe goes to the quadratic extrapolation (at most 2t;
// three probes a side), and where it crosses 4 the half-width is interpolated linearly in √ΔS. The reported σ
// of ln p_j is the larger of the covariance's and half of each half-width (SoilFitResult::profile_lower_ln,
// profile_upper_ln): the wider of the linearised and the likelihood-ratio interval (Bates & Watts 1988,
// Nonlinear Regression Analysis, §6.1). A probe whose Σ r² falls below the minimum (by 5 % of the threshold)
// is a better minimum the search missed: the fit restarts from it (at most twice;
// SoilFitResult::profile_restarts). Cost: up to 3 probes of up to 4 evaluations on each side of each
// parameter (SoilFitResult::profile_evaluations). Over 20 draws (soil_coverage_test.cpp) the profile brought
// the h₁ coverage with σ known on the paper's site from 16 to 18 of 20.
//
// A parameter is reported not identifiable when
// |correlation| with another exceeds max_correlation, when σ_x (σ_p/p) exceeds
// max_relative_sigma (both judged on the worse of the two passes: a secant clamped at 25 % must not
// make a flat direction look determined), when the covariance is rank-deficient or
// ill-conditioned, or when it ends at a bound; its number is then not to be trusted. The fit is reported poor
// when Ceres did not converge, when (σ known) the χ² of m − n degrees of freedom has p < 1e-3, or (σ not
// known) when the RMS residual exceeds max_rms_residual_ln.
//
// Limits. The covariance and the profile are local: a second minimum that fits as well (possible
// with 7 PPV values; e.g. a 30 m top layer was fitted as 11.7 ± 1.2 m) is not detected unless a
// probe of the profile falls into it, nor a better minimum the search missed (on broadband data of
// 8 vertical PPV values, 1 of 40 draws ended in a second basin: soil_coverage_test.cpp). The
// profile's nuisance parameters take Gauss–Newton steps with a fixed Jacobian, not a full fit: where
// they do not reach their minimum, S_j is overestimated and the interval is too short. Seven PPV values
// say little about the layering: a two-layer fit of three-layer data can leave an RMS of only
// 0.03–0.10 (measured), so the poor-fit test needs σ (repeated drops give it). The model is linear
// elastic with hysteretic damping (the soil under a falling weight is often mildly non-linear near
// the plate); the plate is a uniform-pressure disc (no plate–soil interaction); each row is
// modelled by the component it was measured in, and the rows' noise is taken as independent with
// one σ (the vertical and the radial peak of one drop share the drop's scatter in energy, which a
// common factor of both rows would model better).
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/identification/falling_weight_model.hpp"

namespace railvib::identification {

/// The parameters that can be fitted. Modulus, thickness and damping ratio of the top layer are
/// those of profile[0], the halfspace's those of the last layer; layers in between stay fixed.
/// The damping ratios of the start profile are used as given unless fitted: one factor on all of
/// them (their ratios kept), or the top layer's and the halfspace's each.
enum class SoilParameter {
  top_youngs_modulus,        ///< E₁ [Pa]
  top_thickness,             ///< h₁ [m]
  halfspace_youngs_modulus,  ///< E of the halfspace [Pa]
  damping_factor,            ///< f [-]: every layer's β = f β_start (start value 1)
  top_damping_ratio,         ///< β₁ [-]
  halfspace_damping_ratio    ///< β of the halfspace [-]
};

/// The name of a parameter with its unit suffix, e.g. "top_youngs_modulus_pa".
[[nodiscard]] std::string parameter_name(SoilParameter parameter);

/// Numerics and diagnostics of fit_soil.
struct SoilFitOptions {
  /// The unknowns, each at most once; default E₁, h₁, E₂.
  std::vector<SoilParameter> parameters = {SoilParameter::top_youngs_modulus, SoilParameter::top_thickness,
                                           SoilParameter::halfspace_youngs_modulus};
  /// σ of ln PPV of the measurements if known (> 0), the same for every row: the residuals are
  /// divided by it and the covariance is not rescaled, and at least as many rows (PPV values) as
  /// parameters are needed. 0: not known; the covariance is scaled by s² = Σ r_i²/(m − n), which
  /// needs m > n rows.
  double noise_sigma_ln = 0.0;
  /// Bounds of the moduli [Pa]: 0 < min < max.
  double min_youngs_modulus_pa = 1e6;
  double max_youngs_modulus_pa = 1e11;
  /// Bounds of the top-layer thickness [m]: 0 < min < max.
  double min_thickness_m = 0.1;
  double max_thickness_m = 100.0;
  /// Bounds of the damping ratio [-]: 0 < min < max < 0.5.
  double min_damping_ratio = 1e-4;
  double max_damping_ratio = 0.3;
  /// Search for the initial guess before Levenberg–Marquardt (see the file comment); false:
  /// start from the start profile.
  bool initial_search = true;
  /// The forward model (band limit, integration; its component only for the fit given distances).
  PpvModelOptions model = {};
  /// Central-difference step h in x = ln p (a relative step of p); in [1e-5, 0.1]. 1e-2 steps over
  /// the model's jumps (see the file comment) at a truncation error of 0.45 % of max |J|.
  double derivative_step_ln = 1e-2;
  /// Compute the covariance from a Jacobian of central-difference steps h_j = 2σ_j (σ_j of a
  /// first pass with derivative_step_ln; h_j clamped to [derivative_step_ln, 0.25]): a secant over
  /// the reported ±2σ interval rather than the slope at the minimum, which the ripples of the PPV
  /// make unrepresentative (see the file comment; 2n more evaluations). false: the fit's Jacobian.
  bool secant_covariance = true;
  /// Levenberg–Marquardt iterations; >= 1.
  int max_iterations = 50;
  /// Ceres' stopping rules: relative cost change, relative step in x, gradient (max norm); > 0.
  double function_tolerance = 1e-6;
  double parameter_tolerance = 1e-5;
  double gradient_tolerance = 1e-10;
  /// |correlation| above which both parameters are reported not identifiable; in (0, 1).
  double max_correlation = 0.95;
  /// σ_p / p above which a parameter is reported not identifiable; > 0.
  double max_relative_sigma = 0.5;
  /// Reciprocal condition number of JᵀJ below which the covariance is reported
  /// ill-conditioned (and every parameter not identifiable); in (0, 1).
  double min_reciprocal_condition = 1e-10;
  /// Poor fit with σ known: the χ² = Σ r_i² of m − n degrees of freedom has an upper-tail
  /// probability below this; in (0, 1).
  double poor_fit_p_value = 1e-3;
  /// Poor fit with σ unknown: RMS of ln(PPV_model/PPV_meas) above this (0.2 ≈ 1.7 dB, four times
  /// a good site's 5 % scatter); > 0. A wrong layering can stay below it (see the file comment).
  double max_rms_residual_ln = 0.2;

  /// Every violated rule, one per line (empty when valid).
  [[nodiscard]] std::string validate() const;
};

/// The outcome of fit_soil; parameter vectors follow SoilFitOptions::parameters.
struct SoilFitResult {
  std::vector<std::string> names;                         ///< parameter_name of each unknown
  std::vector<double> initial;                            ///< start values [SI]
  std::vector<double> searched;                           ///< the initial guess after the search [SI]
  std::vector<double> value;                              ///< fitted values [SI]
  std::vector<double> standard_deviation;                 ///< σ_p = p σ_ln p [SI]; NaN when not computable
  std::vector<double> log_standard_deviation;             ///< σ of ln p [-]
  std::vector<double> local_log_standard_deviation;       ///< the same from the fit's Jacobian (first pass)
  std::vector<double> covariance_log_standard_deviation;  ///< the reported covariance's (before the profile)
  /// The profile's half-widths below and above ln p̂ at Δχ² = 4 (at least the covariance's 2σ or
  /// the distance to the bound; empty when the covariance is not computable);
  /// log_standard_deviation is at least half of each.
  std::vector<double> profile_lower_ln, profile_upper_ln;
  int profile_restarts = 0;                  ///< fits restarted from a lower point met on the profile
  Eigen::MatrixXd correlation;               ///< of ln p (n × n); NaN when not computable
  std::vector<bool> identifiable;            ///< per parameter (see the file comment)
  std::string identifiability_message;       ///< why a parameter is not identifiable; empty if all are
  std::vector<SoilLayer> profile;            ///< the start profile with the fitted values
  std::vector<PpvObservation> observations;  ///< the rows fitted (the next two follow them)
  std::vector<double> model_ppv_m_per_s;     ///< of the fitted profile, per row
  std::vector<double> residual_ln;           ///< ln(PPV_model,i / PPV_meas,i), per row
  double initial_cost = 0.0;                 ///< ½ Σ r_i² at the start (r scaled by σ if known)
  double cost = 0.0;                         ///< ½ Σ r_i² at the end
  double rms_residual_ln = 0.0;              ///< √(Σ ln² / m) of the unscaled residuals (all rows)
  double rms_residual_db = 0.0;              ///< the same in dB: 20 log₁₀(e) × rms_residual_ln
  double noise_variance_scale = 1.0;         ///< s² applied to (JᵀJ)⁻¹ (1 when σ is known)
  double reciprocal_condition = 0.0;  ///< λ_min/λ_max of JᵀJ at the solution (the smaller of both passes)
  bool converged = false;             ///< Ceres terminated by a tolerance
  int iterations = 0;                 ///< of the final Levenberg–Marquardt (successful and not)
  int forward_evaluations = 0;        ///< calls of the forward model
  double forward_evaluation_s = 0.0;  ///< mean wall time of one [s]
  int search_evaluations = 0;         ///< of the forward evaluations, those of the initial search
  int profile_evaluations = 0;        ///< ... and those of the profile's probes
  std::string search_log;             ///< what the initial search did, stage by stage
  double wall_time_s = 0.0;           ///< of the whole fit [s]
  double band_limit_hz = 0.0;         ///< the model's band limit in the fit [Hz]
  bool band_automatic = false;        ///< chosen by the model's convergence at the start profile
  bool band_converged = false;        ///< ... and it converged below the record's band
  double record_band_hz = 0.0;        ///< the band of the record, the sequence's cap [Hz]
  std::vector<double> band_sequence_hz;  ///< the band limits tried at the start profile
  /// At the fitted profile, the largest PPV change of one raise of the band (NaN when the band is
  /// fixed or already at the record's band); when it reached the tolerance the fit went on once at
  /// the raised band (band_raised) and this is the change that decided it.
  double band_check_change = std::numeric_limits<double>::quiet_NaN();
  bool band_raised = false;
  std::string ceres_message;    ///< Ceres' termination message
  bool poor_fit = false;        ///< the data are not explained by the model
  std::string poor_fit_reason;  ///< why (empty when not poor)

  /// A few lines: each parameter with value ± σ (or "not identifiable"), the fit quality (with
  /// the RMS residual of each component when there are several).
  [[nodiscard]] std::string brief_report() const;
};

/// Fits the parameters of `start` (the initial guess and the values held fixed) to the PPV
/// measured in the observations (one residual per row, any mix of components; options.model's
/// component is not used). Throws InvalidInput when the inputs break a rule (lengths differ, too
/// few rows, a distance or PPV not > 0, a start value outside the bounds, bad options); numerical
/// outcomes (no convergence, poor fit, non-identifiability) are in the result.
[[nodiscard]] SoilFitResult fit_soil(const std::vector<SoilLayer>& start, const FallingWeightLoad& load,
                                     const std::vector<PpvObservation>& observations,
                                     const std::vector<double>& ppv_m_per_s,
                                     const SoilFitOptions& options = {});

/// The same for PPV of options.model.component measured at the distances.
[[nodiscard]] SoilFitResult fit_soil(const std::vector<SoilLayer>& start, const FallingWeightLoad& load,
                                     const std::vector<double>& distances_m,
                                     const std::vector<double>& ppv_m_per_s,
                                     const SoilFitOptions& options = {});

/// The Jacobian of the fit's residuals at `profile`, ∂r_i/∂ln p_j, as fit_soil computes it, and the
/// comparison with ceres::GradientChecker's own (Ridders) differentiation.
struct SoilJacobianCheck {
  Eigen::MatrixXd jacobian;          ///< the fit's central differences (m × n)
  Eigen::MatrixXd numeric_jacobian;  ///< GradientChecker's
  double max_relative_error = 0.0;   ///< GradientChecker's measure
  bool passed = false;               ///< GradientChecker::Probe at `relative_precision`
  std::string error_log;             ///< GradientChecker's log when it did not pass
};

/// Probes the fit's Jacobian (one row per observation) at `profile` with ceres::GradientChecker.
[[nodiscard]] SoilJacobianCheck check_soil_jacobian(const std::vector<SoilLayer>& profile,
                                                    const FallingWeightLoad& load,
                                                    const std::vector<PpvObservation>& observations,
                                                    const std::vector<double>& ppv_m_per_s,
                                                    const SoilFitOptions& options, double relative_precision);

/// The same for PPV of options.model.component at the distances.
[[nodiscard]] SoilJacobianCheck check_soil_jacobian(const std::vector<SoilLayer>& profile,
                                                    const FallingWeightLoad& load,
                                                    const std::vector<double>& distances_m,
                                                    const std::vector<double>& ppv_m_per_s,
                                                    const SoilFitOptions& options, double relative_precision);

}  // namespace railvib::identification
