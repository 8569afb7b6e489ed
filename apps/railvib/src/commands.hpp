// The subcommands of railvib. Each returns the process exit code; errors propagate as
// exceptions and are mapped to exit codes in main (InvalidInput 2, others 1).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace railvib {
class CaseTable;
}

namespace railvib::app {

/// The whole text of a file (std::ios::binary); InvalidInput naming the file when it cannot be opened.
[[nodiscard]] std::string read_text_file(const std::filesystem::path& path);
/// The text of a case file, or the embedded default case for an empty name.
[[nodiscard]] std::string case_text_or_default(const std::string& case_file);

/// Marks every top-level block a railvib command reads as known, for a command that reads only
/// some of them (reject_unknown_keys then catches misspelt blocks only).
void skip_case_blocks(CaseTable& root);

struct CheckArgs {
  std::string case_file;  ///< empty: the embedded default case
  bool print_template = false;
};
struct TrackArgs {
  std::string case_file;
  std::string out_dir;
};
struct ReceptanceArgs {
  std::string case_file;
  std::optional<double> fmin_hz, fmax_hz, df_hz;
  std::optional<std::string> position;
  std::string out_file;
};

struct HalfspaceArgs {
  std::string case_file;
  std::string out_dir;
  bool time = false;            ///< also receivers.csv for the case's force history
  std::string loads_dir;        ///< a `railvib track` output folder: the tram superposition
  bool components = false;      ///< also frf_matrix.csv: all three load directions and components
  bool automatic_band = false;  ///< as if halfspace.fmax_hz = "auto" (the FE run's converged reference)
};

struct SoilArgs {
  std::string case_file;
  std::string loads_dir;  ///< a `railvib track` output folder
  bool time = false;      ///< the [halfspace] load and force history at the origin instead
  std::string out_dir;
  /// Surface snapshots (VTU, PVD) every this long when the case's [soil_fe] asks for none [s];
  /// 0: none (`railvib soil`); `railvib simulate` asks for some.
  double default_snapshot_interval_s = 0.0;
};

struct ValidateArgs {
  std::string case_name;  ///< one validation case (validation_case_names()); empty: every case
  std::string case_file;  ///< optional: the soil ([[soil.layers]]) and a [domain_size] block
  std::string out_dir;
  bool quick = false;  ///< the CI variant: fewer frequencies and domain sizes
};

struct SimulateArgs {
  std::string case_file;  ///< empty: the embedded default case
  std::string out_dir;
  std::string soil_method = "halfspace";  ///< halfspace | fe
};

struct CalibrateTrackArgs {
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

struct CalibrateSoilArgs {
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

struct ReportArgs {
  std::string dir;  ///< a `railvib simulate` run folder, a `railvib validate` folder, or both
};

struct AssessArgs {
  std::string run_dir;    ///< a run folder with receivers.csv (or soil/receivers.csv)
  std::string case_file;  ///< the run's case: receiver positions, [assessment]; empty: the embedded case
};

struct SynthesizeArgs {
  std::string what;  ///< track | soil
  std::string case_file;
  std::string out_dir;
  unsigned seed = 1;
};

int run_check(const CheckArgs& args);
int run_simulate(const SimulateArgs& args);
int run_calibrate_track(const CalibrateTrackArgs& args);
int run_calibrate_soil(const CalibrateSoilArgs& args);
int run_synthesize(const SynthesizeArgs& args);
int run_validate(const ValidateArgs& args);
int run_soil(const SoilArgs& args);
int run_halfspace(const HalfspaceArgs& args);
int run_track(const TrackArgs& args);
int run_receptance(const ReceptanceArgs& args);
int run_report(const ReportArgs& args);
int run_assess(const AssessArgs& args);

}  // namespace railvib::app
