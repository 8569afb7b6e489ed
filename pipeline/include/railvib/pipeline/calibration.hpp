// The site calibrations and their synthetic measurements, from files to files (what `railvib
// calibrate track|soil` and `railvib synthesize track|soil` run; identification/ holds the fits):
//   - calibrate_track: railpad and ballast stiffness and damping (and the sleeper mass) from a
//     measured vertical track receptance (CSV or UFF 58);
//   - calibrate_soil: the top layer's modulus and thickness and the halfspace's modulus (and the
//     damping) from falling-weight PPV against distance, the record's band converged;
//   - synthesize: SYNTHETIC measurements of a case's known values with seeded noise, and the truth.
// Each writes the calibrated case (the user's case with the fitted values replaced and a
// [calibration.*] record appended) and fit.json beside it, renamed into place together.
#pragma once

#include <optional>
#include <string>

#include "railvib/pipeline/case.hpp"

namespace railvib::pipeline {

/// The case blocks each reads: the track's, the soil layers; synthesize the one or the other by
/// what it synthesizes (kSynthesizeBlocks: their union, for the verb table).
inline constexpr CaseBlocks kCalibrateTrackBlocks = CaseBlocks::vehicle_track;
inline constexpr CaseBlocks kCalibrateSoilBlocks = CaseBlocks::soil;
inline constexpr CaseBlocks kSynthesizeTrackBlocks = CaseBlocks::vehicle_track;
inline constexpr CaseBlocks kSynthesizeSoilBlocks = CaseBlocks::soil;
inline constexpr CaseBlocks kSynthesizeBlocks = kSynthesizeTrackBlocks | kSynthesizeSoilBlocks;

struct CalibrateTrackOptions {
  std::string case_file;        ///< empty: the embedded default case
  std::string receptance_file;  ///< CSV (the design's contract) or UFF 58 (.uff, .unv)
  int uff_record = -1;          ///< which FRF of a UFF file (-1: its only one)
  std::optional<double> fmin_hz, fmax_hz;
  std::optional<std::string> position;  ///< sleeper | midspan (default: the case's [receptance])
  bool fit_sleeper_mass = false;
  double magnitude_noise = 0.0;  ///< σ of ln|α| of the measurement, when known
  double phase_noise_deg = 0.0;  ///< σ of its phase [deg], when known
  std::string out_file;
};

struct CalibrateSoilOptions {
  std::string case_file;
  std::string ppv_file;
  std::string force_file;  ///< time_s,force_n; empty: the modelled drop
  double drop_mass_kg = 50.0, drop_height_m = 1.0, contact_stiffness_n_per_m = 7.9e5, plate_radius_m = 0.15;
  /// Damping fitted: "" (the case's ratios as given), "common" (one factor on every layer's) or
  /// "per-layer" (the top layer's and the halfspace's).
  std::string fit_damping;
  double noise = 0.0;                          ///< σ of ln PPV, when known
  double lowpass_hz = 0.0, highpass_hz = 0.0;  ///< the recorder's filters [Hz]; 0: none
  double band_hz = 0.0;                        ///< the model's band limit [Hz]; 0: converged
  std::string out_file;
};

struct SynthesizeOptions {
  std::string what;  ///< track | soil
  std::string case_file;
  std::string out_dir;
  unsigned seed = 1;
};

/// Fits the track of the case (`case_file`, or the embedded case) to the receptance and writes
/// `out_file` and fit.json; returns 0. InvalidInput names the file, line or option.
int calibrate_track(const CalibrateTrackOptions& options);
/// Fits the soil of the case to the PPV and writes `out_file` and fit.json; returns 0.
int calibrate_soil(const CalibrateSoilOptions& options);
/// Writes synthetic measurements (`what` = track: receptance.csv, accelerance.uff; soil: ppv.csv,
/// force.csv) with truth.toml and README.md into `out_dir`; returns 0.
int synthesize(const SynthesizeOptions& options);

}  // namespace railvib::pipeline
