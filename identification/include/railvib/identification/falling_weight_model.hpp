// The falling-weight test's forward model: the peak particle velocities (PPV) at the surface of a
// layered halfspace at several distances from a drop on a loading plate (metrics-and-formats.md
// §1.11 and §2.3; parameters.md §4), what soil_fit.hpp fits and `railvib synthesize soil` makes
// measurement-like data with.
//
// The model (falling_weight_ppv). The drop's vertical force F(t) (downward positive) acts uniformly
// on the disc of the plate (radius a), from rest; the surface velocities at receivers on the x axis
// at the measurement distances r_i come from halfspace::SuperpositionSpectra (exact layer stiffness
// matrices, wavenumber integration, complex-frequency FFT synthesis), and each observation i (a
// distance r_i and a component c_i, PpvObservation) gives
//   PPV_i = max_t |v_c(r_i, t)|,   c = z (vertical), x (radial), or the vector sum √(v_x² + v_z²)
// (v_y = 0 on the x axis), the peak refined by a parabola through the largest sample and its
// neighbours. One synthesis at the distinct distances serves every component. F(t) is a measured
// force record or the modelled drop: a mass m falling from a height h hits the plate at
// v₀ = √(2 g h) and bounces off a linear contact spring k_c (the rubber buffer), giving the
// half-sine F(t) = m v₀ ω sin(ωt) for 0 ≤ t ≤ π/ω, ω = √(k_c/m) (impulse 2 m v₀). The defaults
// (50 kg, 1 m, k_c = 7.9e5 N/m) give a 25 ms pulse of 27.8 kN peak.
//
// The band. A real record is broadband: geophones and recorders pass several hundred hertz, and
// near a 0.15 m plate the PPV is carried far above 100 Hz (on the paper's site with β = 0.02 and a
// 15 ms pulse, the PPV at 2 m is 13.3 mm/s at a band limit of 100 Hz, 18.6 at 400, 19.32 at 800,
// 19.45 at 1600 Hz). So by default (band_limit_hz = 0) the model's band converges: from f_0, the
// band holding all but band_energy_fraction of the force's energy (divided by 0.8, the flat part
// of the synthesis), the band limit is raised by 1.5 until a raise moves every observation's PPV by
// less than band_ppv_tolerance (1 %), at most to the record's band (the Nyquist frequency of the
// force record, or of the modelled drop's samples) and band_ceiling_hz. When the recorder filtered
// the record, lowpass_hz and highpass_hz apply the same filters to the model (4th-order
// Butterworth, −3 dB at the given frequencies): the model then converges at a lower band.
//
// The disc. Its shape factor 2J₁(ka)/(ka) is exact. A degree-3 cubature of point loads (Stroud
// S2:3-1, four points at a/√2) costs less but is exact only while the band's shortest shear
// wavelength is long against the plate: it is used when k_S,max a <= 0.6 at the band limit and
// every distance is at least 5 a (within 2.5e-5 of the exact disc there, measured); above, it
// over-radiates (9 % too high at 2 m at 1600 Hz on the site above).
//
// The window. A PPV needs the motion only until the waves have passed the farthest receiver: the
// synthesis keeps the first 1.5 r_max/c_R,min + 2 T + 0.05 s (T the pulse or record length; c_R,min
// the slowest Rayleigh speed), which bounds the error amplification there and halves the bins of
// the whole settled window; a peak in the last tenth of the kept window is computed again over the
// whole window.
//
// The independent reference (reference_falling_weight_ppv) shares the physics but none of these
// numerical choices: the exact disc always, the band of the record (not a converged one), the
// wavenumber integration at twice its density and half its tolerance (k_max = 8 ω/c_S), and the
// plain FFT on the real frequency axis (no complex frequency) over a window three times the
// settling time; `railvib synthesize soil` makes its data with it, so that a round trip through the
// fit does not hide a simplification the generator shares. Both sum the Bessel functions with the
// fast sums of halfspace/bessel_sums.hpp: std::cyl_bessel_j gave the reference's PPV to 7 digits
// (site B of soil_broadband_test.cpp, band 1333 Hz) at 180 times the cost (267 s against 1.5 s).
#pragma once

#include <string>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/wavenumber_integration.hpp"
#include "railvib/identification/measurements.hpp"  // ForceHistory

namespace railvib::identification {

/// The falling-weight load: a measured force record (when force_n is not empty) or the modelled
/// drop (the half-sine of the file comment).
struct FallingWeightLoad {
  /// Drop mass m [kg]; > 0 (modelled drop).
  double drop_mass_kg = 50.0;
  /// Drop height h [m]; > 0 (modelled drop).
  double drop_height_m = 1.0;
  /// Contact (buffer) stiffness k_c [N/m]; > 0 (modelled drop). Pulse duration π √(m/k_c):
  /// 7.9e5 N/m with 50 kg gives 25 ms.
  double contact_stiffness_n_per_m = 7.9e5;
  /// Acceleration of gravity g [m/s²]; > 0.
  double gravity_m_per_s2 = 9.81;
  /// Radius a of the loading plate [m]; > 0. The force is spread uniformly over the disc.
  double plate_radius_m = 0.15;
  /// Sampling interval of force_n [s]; > 0 when force_n is given.
  double dt_s = 0.0;
  /// Measured force history [N], downward positive, F = 0 before the first and after the last
  /// sample; empty: the modelled drop.
  std::vector<double> force_n;
};

/// Impact speed v₀ = √(2 g h) of the modelled drop [m/s].
[[nodiscard]] double impact_speed_m_per_s(const FallingWeightLoad& load);
/// Duration π/ω = π √(m/k_c) of the modelled half-sine pulse [s].
[[nodiscard]] double pulse_duration_s(const FallingWeightLoad& load);
/// The force history of the load (downward positive): the measured one (source "measured"), or
/// the modelled half-sine sampled with `samples_per_pulse` intervals over its duration, the first
/// and last samples zero (source "modelled drop").
[[nodiscard]] ForceHistory drop_force_history(const FallingWeightLoad& load, int samples_per_pulse = 100);

/// Which velocity component the PPV is taken of (the `component` column of the PPV CSV).
enum class PpvComponent {
  vertical,   ///< 'z': v_z (up)
  radial,     ///< 'x': v_x, away from the drop (receivers on the x axis)
  vector_sum  ///< √(v_x² + v_y² + v_z²) at each instant
};

/// The component of a CSV code: 'z' vertical, 'x' radial, 'v' (or 's') vector sum; 'y' (the
/// transverse component, zero on the axis of an axisymmetric source) is an InvalidInput.
[[nodiscard]] PpvComponent ppv_component(char code);

/// The CSV code of a component: 'z', 'x' or 'v'.
[[nodiscard]] char ppv_component_code(PpvComponent component);

/// One PPV value to model or fit: a receiver on the x axis at a distance from the centre of the
/// plate, and the component its PPV is taken of (a triaxial geophone gives a vertical and a
/// radial observation at its distance).
struct PpvObservation {
  /// Distance r from the centre of the plate [m]; > 0.
  double distance_m = 0.0;
  /// The component of the PPV.
  PpvComponent component = PpvComponent::vertical;
};

/// One observation of `component` at each distance, in the order of the distances.
[[nodiscard]] std::vector<PpvObservation> ppv_observations(const std::vector<double>& distances_m,
                                                           PpvComponent component);

/// Numerics of the forward model.
struct PpvModelOptions {
  /// The component of the PPV for the functions given distances only (every PPV of this
  /// component); the functions given PpvObservation use each observation's own and ignore this.
  PpvComponent component = PpvComponent::vertical;
  /// Band limit f_B of the synthesis [Hz], >= 0; 0: chosen by convergence (the file comment).
  double band_limit_hz = 0.0;
  /// The start of the band's sequence: f_0 = f_e / 0.8, f_e the smallest frequency with at most
  /// this fraction of the force energy above it; in (0, 0.1]. 3e-3 gives 100 Hz for the default
  /// 25 ms pulse (above its main lobe, 1.5/duration = 60 Hz).
  double band_energy_fraction = 3e-3;
  /// The band has converged when a raise by 1.5 moves every PPV by less than this; in (0, 0.5).
  double band_ppv_tolerance = 0.01;
  /// The highest band limit tried [Hz] (also capped at the record's Nyquist frequency); > 0.
  double band_ceiling_hz = 2500.0;
  /// The recorder's filters, applied to the model's velocities: a 4th-order Butterworth low-pass
  /// with its −3 dB point at lowpass_hz and high-pass at highpass_hz [Hz]; 0: none;
  /// highpass_hz < lowpass_hz when both are given.
  double lowpass_hz = 0.0;
  double highpass_hz = 0.0;
  /// Samples per pulse duration of the modelled drop (Δt = duration / this, also the output
  /// sampling; its Nyquist frequency is the modelled record's band); >= 20.
  int samples_per_pulse = 100;
  /// Use the point-load cubature of the disc where it is exact (see the file comment); false:
  /// always the exact disc.
  bool disc_by_cubature = true;
  /// The wavenumber integration. Its relative tolerance sets the noise of the model (the
  /// adaptive panels change with the parameters), which the central differences divide by
  /// their step: keep it <= 1e-6. k_max = 4 ω/c_S (not 8) and 64 pole-scan samples (not 256)
  /// change the PPV by < 3e-5 at distances >= 5 plate radii and save 25 % (measured).
  halfspace::WavenumberIntegrationOptions integration = {.kmax_factor = 4.0, .pole_scan_samples = 64};
};

/// PPV [m/s] of each observation (its distance r_i > 0 m from the centre of the plate, its
/// component) at the surface of the layered `profile` (top to bottom, the last layer the
/// halfspace, whose damping ratio must be > 0), at options.band_limit_hz or, when it is 0, at the
/// converged band. Throws InvalidInput for bad input.
[[nodiscard]] std::vector<double> falling_weight_ppv(const std::vector<SoilLayer>& profile,
                                                     const FallingWeightLoad& load,
                                                     const std::vector<PpvObservation>& observations,
                                                     const PpvModelOptions& options = {});

/// The same for options.component at each distance r_i [m] (> 0).
[[nodiscard]] std::vector<double> falling_weight_ppv(const std::vector<SoilLayer>& profile,
                                                     const FallingWeightLoad& load,
                                                     const std::vector<double>& distances_m,
                                                     const PpvModelOptions& options = {});

/// One band limit of the sequence: each observation's PPV there, the largest relative change
/// against the step before (0 for the first).
struct PpvBandStep {
  double band_limit_hz = 0.0;
  std::vector<double> ppv_m_per_s;
  double largest_change = 0.0;
};

/// The model's converged band for a profile.
struct PpvBand {
  double band_limit_hz = 0.0;       ///< the band used: the last that passed (or the highest tried)
  bool converged = false;           ///< false: the ceiling or the record's band came first
  double record_band_hz = 0.0;      ///< the cap: min(the record's Nyquist frequency, band_ceiling_hz)
  std::vector<double> ppv_m_per_s;  ///< at band_limit_hz
  std::vector<PpvBandStep> sequence;
};

/// The converged band of the model for `profile` (options.band_limit_hz is not used).
[[nodiscard]] PpvBand falling_weight_band(const std::vector<SoilLayer>& profile,
                                          const FallingWeightLoad& load,
                                          const std::vector<PpvObservation>& observations,
                                          const PpvModelOptions& options = {});

/// Each observation's PPV at each of `band_limits_hz` (ascending, each <= the record's band), from
/// one evaluation of the frequency bins up to the highest (options.band_limit_hz is not used).
[[nodiscard]] std::vector<PpvBandStep> falling_weight_ppv_at_bands(
    const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
    const std::vector<PpvObservation>& observations, const std::vector<double>& band_limits_hz,
    const PpvModelOptions& options = {});

/// The first band limit of the sequence for this load, f_0 of the file comment [Hz] (the band
/// limit itself when options.band_limit_hz > 0).
[[nodiscard]] double ppv_band_limit_hz(const FallingWeightLoad& load, const PpvModelOptions& options = {});

/// The record's band: the Nyquist frequency of the force record (or of the modelled drop's
/// samples), at most options.band_ceiling_hz [Hz].
[[nodiscard]] double record_band_hz(const FallingWeightLoad& load, const PpvModelOptions& options = {});

/// PPV [m/s] of each observation by the independent reference of the file comment, at the
/// record's band (options' band, tolerance, cubature and integration are not used; its filters,
/// component and samples_per_pulse are).
[[nodiscard]] std::vector<double> reference_falling_weight_ppv(
    const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
    const std::vector<PpvObservation>& observations, const PpvModelOptions& options = {});

/// Synthetic measurements: `ppv` (clean values, e.g. of reference_falling_weight_ppv) times e^{ε_i},
/// ε_i ~ N(0, noise²) independent (multiplicative log-normal noise: ln PPV gets an additive
/// N(0, noise²); noise is σ of ln PPV, e.g. 0.05 for "5 %"; >= 0, 0 gives the clean values). The
/// draws come from std::mt19937(seed) through std::normal_distribution, one per value in order.
[[nodiscard]] std::vector<double> with_lognormal_noise(std::vector<double> ppv, double noise, unsigned seed);

/// Synthetic measurements of the fit's own model: falling_weight_ppv(truth, …) with
/// with_lognormal_noise (the first k values do not depend on the observations after them: the
/// vertical rows first, then the radial ones, give the vertical data of a vertical-only set of the
/// same seed). A round trip through fit_soil tests its consistency only (the file comment).
[[nodiscard]] std::vector<double> synthetic_ppv(const std::vector<SoilLayer>& truth,
                                                const FallingWeightLoad& load,
                                                const std::vector<PpvObservation>& observations, double noise,
                                                unsigned seed, const PpvModelOptions& options = {});

/// The same for options.component at each distance, the draws in the order of the distances.
[[nodiscard]] std::vector<double> synthetic_ppv(const std::vector<SoilLayer>& truth,
                                                const FallingWeightLoad& load,
                                                const std::vector<double>& distances_m, double noise,
                                                unsigned seed, const PpvModelOptions& options = {});

namespace detail {

/// The rules of the model's inputs, every violation on its own line (empty when valid).
[[nodiscard]] std::string profile_violations(const std::vector<SoilLayer>& profile);
[[nodiscard]] std::string load_violations(const FallingWeightLoad& load);
[[nodiscard]] std::string model_option_violations(const PpvModelOptions& options);
/// How the rows were given, for the messages: as distances_m (one component) or as observations.
enum class RowNames { distances, observations };
[[nodiscard]] std::string observation_violations(const std::vector<PpvObservation>& observations,
                                                 RowNames names);
/// Throws InvalidInput "<where>: <violations>" when there are any.
void throw_if(const std::string& violations, const std::string& where);

}  // namespace detail

}  // namespace railvib::identification
