// The vibration metrics of one receiver's velocity record and the metrics files of a run folder
// (`railvib assess RUN_DIR`, and `railvib simulate` after its soil stage).
//
// compute_receiver_metrics() forms, per component (x along the track, y across, z up):
//  - PPV max|v_c| and the dominant frequency (spectrum peak and zero crossing, peak.hpp); the PPV
//    of the vector max_t |v|;
//  - KB(t), KB_F(t) (τ = 0.125 s), KB_Fmax, the 30 s clock maxima KB_FTi, KB_FTm and KB_FTr for
//    `passes_per_period` passes (kb.hpp, per-train form; the KB building range 1–80 Hz);
//  - the RMS over the averaging duration, the largest τ = 0.125 s running RMS (L_v,Fmax) and the
//    largest linear 1 s running RMS (the FTA level);
//  - Wm-weighted acceleration (ISO 2631-2) from the velocity, its exponential running RMS with
//    τ = running_rms_tau_s and MTVV; VDV with Wd (x, y) and Wb (z) (BS 6472-1) per event and for the
//    period ((n VDV⁴)^¼), eVDV and crest factor;
//  - one-third-octave band RMS over the averaging duration and the Max-Hold-Fast band RMS
//    (third_octave.hpp), and the 1.25 Hz narrow-band spectrum (peak.hpp);
// and the verdicts of DIN 4150-2 (railway rules, the largest component), DIN 4150-3 (foundation,
// top floor, long term), FTA and BS 6472-1 (criteria.hpp). Everything is SI; decibels appear only
// in the files and the printed table.
//
// write_metrics() writes into `dir`, each file to a temporary name and all renamed together when
// complete (an earlier set stays intact until then):
//   metrics.json       per receiver the values above, the band levels per component with the
//                      reference in the key (`Lv_dB_re_1e-9_m_per_s`, `Lv_Fmax_dB_re_1e-9_m_per_s`,
//                      `Lv_VdB_re_1e-6_in_per_s`), the verdicts; the options and the standards'
//                      editions used. A level of a zero signal (−∞ dB) and an undefined value are null.
//   third_octave.csv   band_nominal_hz,band_centre_hz,band_lower_hz,band_upper_hz, then per receiver
//                      and component <name>_v<c>_Lv_dB_re_1e-9_m_per_s,
//                      <name>_v<c>_Lv_Fmax_dB_re_1e-9_m_per_s (empty for band_method = "fft"),
//                      <name>_v<c>_Lv_VdB_re_1e-6_in_per_s ("-inf" for 0)
//   spectra.csv        frequency_hz, per receiver and component <name>_v<c>_rms_m_per_s (RMS amplitude
//                      of the 1.25 Hz line) and <name>_v<c>_psd_m2_per_s2_per_hz
//   kb_f.csv           time_s, <name>_kb_f_<c> (KB_F, dimensionless)
//   running_rms_wm.csv time_s, <name>_awm_rms_<c>_m_per_s2 (Wm running RMS, τ = running_rms_tau_s)
// The two time histories are written every max(1, ⌊1 ms / dt⌋) samples (KB_F varies on τ = 125 ms);
// the reported maxima come from every sample.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "railvib/metrics/assessment_options.hpp"
#include "railvib/metrics/criteria.hpp"
#include "railvib/metrics/peak.hpp"
#include "railvib/metrics/third_octave.hpp"

namespace railvib {
class StagedOutput;
}

namespace railvib::metrics {

/// A receiver's velocity record. Axes: x along the track, y across, z up (vertical velocity positive
/// upward). The three components have the same length (>= 2 samples).
struct ReceiverRecord {
  std::string name;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  ///< position (reported only)
  double dt_s = 0.0;                       ///< uniform sampling interval [s]; > 0
  std::vector<double> vx_m_per_s, vy_m_per_s, vz_m_per_s;
  double start_time_s = 0.0;  ///< time of the first sample [s] (the time column of the CSVs)
};

/// The metrics of one velocity component.
struct ComponentMetrics {
  double ppv_m_per_s = 0.0;                 ///< max |v_c|
  DominantFrequency dominant_frequency{};   ///< spectrum peak and zero crossing [Hz]
  double rms_m_per_s = 0.0;                 ///< over the averaging duration
  double fast_max_rms_m_per_s = 0.0;        ///< max τ = 0.125 s exponential running RMS (L_v,Fmax)
  double max_1s_rms_m_per_s = 0.0;          ///< max linear 1 s running RMS (FTA)
  double kb_fmax = 0.0;                     ///< [-]
  std::vector<double> kb_clock_maxima;      ///< KB_FTi [-]
  double kb_ftm = 0.0;                      ///< [-]
  double kb_ftr = 0.0;                      ///< for passes_per_period passes [-]
  double wm_rms_m_per_s2 = 0.0;             ///< Wm-weighted acceleration, RMS over the averaging duration
  double wm_mtvv_m_per_s2 = 0.0;            ///< max of its running RMS (τ = running_rms_tau_s)
  Weighting vdv_weighting = Weighting::wb;  ///< Wd for x and y, Wb for z
  double vdv_m_per_s1_75 = 0.0;             ///< of the event
  double vdv_period_m_per_s1_75 = 0.0;      ///< of passes_per_period events: (n VDV⁴)^¼
  double evdv_m_per_s1_75 = 0.0;            ///< 1.4 a_rms T^¼ of the event
  double vdv_weighted_rms_m_per_s2 = 0.0;   ///< RMS of the Wd/Wb-weighted acceleration
  double crest_factor = 0.0;                ///< of the Wd/Wb-weighted acceleration (NaN for 0)
  std::vector<double> band_rms_m_per_s;     ///< per band, over the averaging duration
  std::vector<double> band_fast_max_rms_m_per_s;       ///< per band, Max-Hold-Fast (NaN with BandMethod::fft)
  std::vector<double> spectrum_mean_square_m2_per_s2;  ///< per 1.25 Hz line
  std::vector<double> kb_f;                            ///< KB_F(t) every series_stride samples
  std::vector<double> wm_running_rms_m_per_s2;         ///< Wm running RMS every series_stride samples
};

struct ReceiverMetrics {
  std::string name;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double dt_s = 0.0, start_time_s = 0.0;
  double duration_s = 0.0;                           ///< record length N dt
  double averaging_duration_s = 0.0;                 ///< T of the RMS values and band levels
  std::array<ComponentMetrics, 3> components;        ///< x, y, z
  double ppv_vector_sum_m_per_s = 0.0;               ///< max_t |v(t)|
  double ppv_vector_sum_time_s = 0.0;                ///< when it occurs
  std::size_t governing_kb_component = 2;            ///< the component of the largest KB_Fmax
  double kb_fmax = 0.0, kb_ftm = 0.0, kb_ftr = 0.0;  ///< the largest over the components
  std::vector<ThirdOctaveBand> bands;
  NarrowBandSpectrum spectrum_grid;  ///< frequencies, spacing, resolution (mean squares in components)
  std::size_t series_stride = 1;     ///< kb_f and wm_running_rms hold every series_stride-th sample
  std::vector<Verdict> verdicts;     ///< din4150_2, din4150_3_foundation, din4150_3_top_floor,
                                     ///< din4150_3_long_term, fta, bs6472_1
};

/// The metrics of one record. Thread-safe: records may be computed concurrently (FFTW plans are made
/// under the planner lock of railvib::common). Throws InvalidInput (naming the receiver, the quantity and the
/// rule) for an invalid record or options: unequal component lengths, fewer than 2 samples, non-finite
/// values, dt_s <= 0, a sample rate below 709.6 Hz for bands up to 315 Hz (the highest band must end
/// below the Nyquist frequency) or below 200 Hz (KB, Wm, Wd, Wb), or a measured record
/// (quiet_outside_record = false) that fills no 30 s clock.
[[nodiscard]] ReceiverMetrics compute_receiver_metrics(const ReceiverRecord& record,
                                                       const AssessmentOptions& options);

/// Writes metrics.json, third_octave.csv, spectra.csv, kb_f.csv and running_rms_wm.csv into `dir`
/// (created if needed), all renamed into place together.
void write_metrics(const std::vector<ReceiverMetrics>& metrics, const AssessmentOptions& options,
                   const std::filesystem::path& dir);
/// The same files added to a caller's staged output (committed with its other files).
void stage_metrics(StagedOutput& out, const std::vector<ReceiverMetrics>& metrics,
                   const AssessmentOptions& options);
/// The text of metrics.json (indented by 2), for a client that keeps the metrics in memory.
[[nodiscard]] std::string metrics_json_text(const std::vector<ReceiverMetrics>& metrics,
                                            const AssessmentOptions& options);

/// A short table, one line per receiver: PPV of the vector [mm/s] with f_dom, KB_Fmax, KB_FTr, the
/// largest one-third-octave level [dB re 1e-9 m/s] with its band and component, and the verdicts.
[[nodiscard]] std::string summary_table(const std::vector<ReceiverMetrics>& metrics,
                                        const AssessmentOptions& options);

}  // namespace railvib::metrics
