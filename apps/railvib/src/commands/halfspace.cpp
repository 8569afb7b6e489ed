// `railvib halfspace [CASE] --out DIR [--time | --loads DIR] [--components]`: the layered
// halfspace's frequency response at the receivers (frf.csv), and the ground velocity under the
// [halfspace] force history (--time) or the sleeper forces of a track run (--loads):
// pipeline/soil_stage.hpp's halfspace_stage into DIR.
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/pipeline/soil_stage.hpp"

namespace railvib::app {

int run_halfspace(const HalfspaceArgs& args) {
  const pipeline::Case c = pipeline::read_case(args.case_file, case_blocks_of("halfspace"));
  pipeline::check_halfspace_inputs(c);
  if (args.time && !c.halfspace->force_history) {
    throw InvalidInput(c.source + ": halfspace.force_history is not given: --time needs a force history CSV");
  }
  ensure_output_folder(args.out_dir);
  pipeline::SoilLoads loads;
  loads.force_history = args.time;
  if (!args.loads_dir.empty()) loads.sleepers = pipeline::read_sleeper_loads(args.loads_dir);
  pipeline::HalfspaceStageOptions options;
  options.automatic_band = args.automatic_band;
  options.components = args.components;
  const pipeline::SoilResponse response = pipeline::halfspace_stage(c, loads, options);
  pipeline::write_halfspace_folder(c, response, args.out_dir);
  return 0;
}

VerbAction define_halfspace(CLI::App& command) {
  auto args = std::make_shared<HalfspaceArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  command.add_option("--out", args->out_dir, "Output folder")->required();
  command.add_flag("--components", args->components,
                   "Also frf_matrix.csv: displacements along x, y, z under loads along x, y, z (z up)");
  auto* time_flag = command.add_flag("--time", args->time,
                                     "Also receivers.csv: the velocities under halfspace.force_history");
  command
      .add_option("--loads", args->loads_dir,
                  "A `railvib track` output folder: receivers.csv from its sleeper forces")
      ->check(CLI::ExistingDirectory)
      ->excludes(time_flag);
  return [args] { return run_halfspace(*args); };
}

}  // namespace railvib::app
