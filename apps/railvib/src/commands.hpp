// The subcommands of railvib. Each returns the process exit code; errors propagate as
// exceptions and are mapped to exit codes in main (InvalidInput 2, others 1).
#pragma once

#include <optional>
#include <string>

namespace railvib {
class CaseTable;
}

namespace railvib::app {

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
  bool time = false;        ///< also receivers.csv for the case's force history
  std::string loads_dir;    ///< a `railvib track` output folder: the tram superposition
  bool components = false;  ///< also frf_matrix.csv: all three load directions and components
};

struct SoilArgs {
  std::string case_file;
  std::string loads_dir;  ///< a `railvib track` output folder
  bool time = false;      ///< the [halfspace] load and force history at the origin instead
  std::string out_dir;
};

struct ValidateArgs {
  std::string case_name;  ///< the validation case (domain-size)
  std::string case_file;  ///< optional: the soil ([[soil.layers]]) and a [domain_size] block
  std::string out_dir;
  bool quick = false;  ///< the CI variant: fewer frequencies and domain sizes
};

int run_check(const CheckArgs& args);
int run_validate(const ValidateArgs& args);
int run_soil(const SoilArgs& args);
int run_halfspace(const HalfspaceArgs& args);
int run_track(const TrackArgs& args);
int run_receptance(const ReceptanceArgs& args);

}  // namespace railvib::app
