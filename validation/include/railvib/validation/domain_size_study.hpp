// The domain-size study of Kouroussis, Verlinden & Conti (2009, Fig. 4): a vertical disc load on
// the surface of a soil, modelled by the axisymmetric finite elements of solvers/soil truncated at
// a square domain of size T_d (radius R = depth D = T_d), against the halfspace reference of this
// suite, for domain sizes from 0.5 to 4 Rayleigh wavelengths.
//
// - Frequency domain: at each frequency f the domain is T_d = n λ_R(f) (λ_R = c_R / f of the top
//   layer) on a mesh of min(λ_R / elements_per_rayleigh_wavelength, max_element_size_m) elements,
//   one model per (f, n), for each border: Lysmer dashpots (the paper's FE/IE border as it acts in
//   a dynamic analysis: ABAQUS's infinite elements then hold their static force constant), mapped
//   infinite elements whose static stiffness stays active next to the dashpots, and a perfectly
//   matched layer of one λ_R (railvib's).
//   Error: | |u_z^FE| / |u_z^ref| − 1 | at the receivers inside the domain.
// - Time domain: an impact (a Hann pulse of `pulse_duration_s`), T_d = n λ_R(f_c) with f_c the
//   centroid of the pulse's energy spectrum, with dashpots (the paper's border) and with infinite
//   elements and dashpots;
//   peak ratio, normalised zero-lag cross-correlation and the largest relative error of the
//   velocity spectrum where the reference has energy (|V| ≥ 10 % of its maximum), at each receiver.
//
// The paper's claims under test: in the frequency domain the result oscillates unless T_d ≥ 3 λ_R
// (with ≥ 10 elements per λ_R); in the time domain it stays close to the reference whatever T_d.
#pragma once

#include <complex>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/soil/axisymmetric.hpp"

namespace railvib::validation {

/// How the truncated domain ends.
enum class DomainBorder { dashpots, infinite_elements, matched_layer };

[[nodiscard]] const char* border_name(DomainBorder border);

struct DomainSizeStudySpec {
  /// The soil (top to bottom); default: the paper's validation soil, E 250 MPa, ν 0.3, ρ 1500 kg/m³,
  /// β 0.0002, homogeneous.
  std::vector<SoilLayer> profile = paper_validation_soil();
  double load_radius_m = 0.5;
  /// Surface distances of the receivers; the study's criteria use the last one (8 m).
  std::vector<double> receivers_m{0.0, 2.0, 8.0};
  /// T_d / λ_R of the study.
  std::vector<double> domain_sizes_in_rayleigh_wavelengths{0.5, 1.0, 1.5, 2.0, 3.0, 4.0};

  // Frequency domain.
  std::vector<double> frequencies_hz = every_5_hz_from_5_to_100();  ///< > 0 [Hz]
  /// Element size λ_R / n at each frequency (>= 2; the paper asks for at least 10; 15 keeps the
  /// discretisation error at 8 m below 3 %) …
  double elements_per_rayleigh_wavelength = 15.0;
  double max_element_size_m = 1.0;  ///< … but no larger than this [m] (> 0)
  /// Elements no larger than this within r, depth <= 2 a of the load (0: no refinement).
  double load_element_size_m = 0.125;
  double matched_layer_rayleigh_wavelengths = 1.0;  ///< PML thickness / λ_R (> 0)
  std::vector<DomainBorder> frequency_borders{DomainBorder::dashpots, DomainBorder::infinite_elements,
                                              DomainBorder::matched_layer};

  // Time domain.
  bool time_domain = true;
  double pulse_duration_s = 0.04;     ///< T_p of the Hann impact [s] (> 0)
  double pulse_force_n = 1e4;         ///< its peak [N] (≠ 0; the comparison is linear)
  double time_element_size_m = 0.25;  ///< uniform, no load-zone refinement [m] (> 0)
  /// The comparison window; 0: 2 (T_p + r_max / c_R) + 0.05 s.
  double time_window_s = 0.0;
  std::vector<DomainBorder> time_borders{DomainBorder::dashpots, DomainBorder::infinite_elements};

  [[nodiscard]] static std::vector<SoilLayer> paper_validation_soil();
  [[nodiscard]] static std::vector<double> every_5_hz_from_5_to_100();
  /// Fewer frequencies and domain sizes, for CI: 10, 35, 60, 85 Hz (3 λ_R reaches beyond 8 m up to
  /// 88 Hz) and T_d of 0.5, 1, 3 λ_R.
  [[nodiscard]] static DomainSizeStudySpec quick();
};

/// Reads the optional [domain_size] block of a case (docs/input.md) into `spec` (its frequencies
/// become four from fmin to fmax with `quick`); problems are recorded in the block's document.
void read_domain_size_block(CaseTable& root, bool quick, DomainSizeStudySpec& spec);

/// One frequency-domain model: u_z (down, per newton of the disc load) at every receiver.
struct FrequencyRun {
  double frequency_hz = 0.0;
  double domain_size_in_rayleigh_wavelengths = 0.0, domain_size_m = 0.0, element_size_m = 0.0;
  DomainBorder border = DomainBorder::dashpots;
  std::size_t dofs = 0;
  std::vector<std::complex<double>> fe_m_per_n, reference_m_per_n;  ///< per receiver
  std::vector<bool> receiver_inside;  ///< receiver strictly inside the FE domain (before any PML)
  double seconds = 0.0;               ///< wall time of this model (build and solve)
};

/// One time-domain model: velocities on the reference's time grid and the comparison.
struct TimeRun {
  double domain_size_in_rayleigh_wavelengths = 0.0, domain_size_m = 0.0;
  DomainBorder border = DomainBorder::dashpots;
  std::size_t dofs = 0;
  double time_step_s = 0.0, seconds = 0.0;
  std::vector<std::vector<double>> velocity_m_per_s;  ///< [receiver][sample], z up
  std::vector<bool> receiver_inside;
  std::vector<double> peak_ratio, correlation, spectrum_error;  ///< per receiver
};

struct DomainSizeStudy {
  DomainSizeStudySpec spec;
  double rayleigh_speed_m_per_s = 0.0;  ///< of the top layer
  std::vector<FrequencyRun> frequency;
  // Time domain.
  double pulse_centroid_hz = 0.0, pulse_rayleigh_wavelength_m = 0.0;
  double reference_dt_s = 0.0;
  std::vector<double> pulse_force_n;                            ///< on the reference's grid
  std::vector<std::vector<double>> reference_velocity_m_per_s;  ///< [receiver][sample], z up
  std::vector<TimeRun> time;  ///< border-major, then the domain sizes in the spec's order
  double frequency_seconds = 0.0, time_seconds = 0.0;  ///< wall time of each analysis
};

/// Runs the study; `progress` (may be empty) receives one line per finished model.
[[nodiscard]] DomainSizeStudy run_domain_size_study(
    const DomainSizeStudySpec& spec, const std::function<void(const std::string&)>& progress = {});

/// Runs `model` (one of the study's time-domain models, or one altered for a control case) under
/// the study's pulse and compares it with the study's reference at each receiver; the study must
/// have run its time domain. `domain_size_m` decides which receivers lie inside.
[[nodiscard]] TimeRun evaluate_time_model(const DomainSizeStudy& study, const soil::AxisymmetricModel& model,
                                          double domain_size_m);

/// The worst frequency-domain error | |u_FE|/|u_ref| − 1 | at `receiver` over the frequencies
/// at which it lies inside the domain, for one border and T_d / λ_R; NaN when it never does.
[[nodiscard]] double worst_frequency_error(const DomainSizeStudy& study, DomainBorder border,
                                           double domain_size_in_rayleigh_wavelengths, std::size_t receiver);

/// The study's criteria (the and the paper's).
inline constexpr double kFrequencyTolerance = 0.05;  ///< | |u_FE| / |u_ref| − 1 |
inline constexpr double kPeakTolerance = 0.05;       ///< | peak ratio − 1 |
inline constexpr double kMinimumCorrelation = 0.98;  ///< zero-lag normalised cross-correlation
inline constexpr double kSpectrumTolerance = 0.05;   ///< | |V_FE| / |V_ref| − 1 | where V_ref has energy

/// The receiver lies inside the domain and meets the peak and correlation criteria there.
[[nodiscard]] bool time_run_passes(const TimeRun& run, std::size_t receiver);

/// The criteria of the study and the paper's claims, judged on the numbers at the last receiver.
/// The paper's border is `dashpots` (its infinite elements act as dashpots in a dynamic step).
/// NaN where nothing was run or the receiver was never inside.
struct DomainSizeVerdict {
  /// The best frequency border within kFrequencyTolerance for every frequency with T_d ≥ 3 λ_R.
  bool frequency_large_domain_within_5_percent = false;
  DomainBorder best_border = DomainBorder::matched_layer;
  double best_border_worst_error = 0.0;
  /// The paper's border: its worst error for T_d ≥ 3 λ_R and below.
  double paper_frequency_large_error = 0.0, paper_frequency_small_error = 0.0;
  bool paper_frequency_claim_holds = false;    ///< within the tolerance from 3 λ_R on
  bool paper_frequency_fails_below_3 = false;  ///< beyond the tolerance below 3 λ_R
  /// Every T_d passes with the paper's border (a receiver outside a domain counts as a failure).
  bool time_every_domain_passes = false;
  double time_worst_peak_error = 0.0, time_lowest_correlation = 1.0;  ///< the paper's border
  /// The smallest T_d / λ_R from which on every larger one passes, per time border (NaN: none).
  std::vector<double> time_passes_from;
  /// The same for the spectrum criterion, the paper's border.
  double time_spectrum_within_5_percent_from = 0.0;
  std::string conclusion;
};

[[nodiscard]] DomainSizeVerdict judge_domain_size_study(const DomainSizeStudy& study);

/// Writes frequency_<border>.csv, table_frequency.csv, time_response_<border>.csv,
/// table_time_<border>.csv and
/// domain_size.json into `directory` (created), all renamed into place together at the end.
void write_domain_size_study(const DomainSizeStudy& study, const std::filesystem::path& directory);

}  // namespace railvib::validation
