// The verbs of railvib as functions (commands/<verb>.cpp), for main's table (verb_table.hpp); the
// options of the verbs that are the pipeline's or the validation suite's are theirs. Each returns the process
// exit code; errors propagate as exceptions and are mapped to exit codes in main (InvalidInput 2, others 1).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "railvib/pipeline/calibration.hpp"
#include "railvib/validation/suite.hpp"

namespace railvib::app {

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

using ValidateArgs = validation::SuiteOptions;

struct SimulateArgs {
  std::string case_file;  ///< empty: the embedded default case
  std::string out_dir;
  std::string soil_method = "halfspace";  ///< halfspace | fe
};

using CalibrateTrackArgs = pipeline::CalibrateTrackOptions;
using CalibrateSoilArgs = pipeline::CalibrateSoilOptions;
using SynthesizeArgs = pipeline::SynthesizeOptions;

struct ReportArgs {
  std::string dir;  ///< a `railvib simulate` run folder, a `railvib validate` folder, or both
};

struct AssessArgs {
  std::string run_dir;    ///< a run folder with receivers.csv (or soil/receivers.csv)
  std::string case_file;  ///< the run's case: receiver positions, [assessment]; empty: the embedded case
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
