// `railvib simulate [CASE] --out DIR [--soil-method halfspace|fe]`: the whole chain of DESIGN.md in
// one run folder (pipeline/simulate.hpp): DIR/track/, DIR/soil/ (and, for the FE,
// DIR/soil/halfspace_reference/), the metrics in DIR and DIR/run.json; the metrics' table on
// stdout.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/pipeline/simulate.hpp"

namespace railvib::app {

int run_simulate(const SimulateArgs& args) {
  // Every block of the case is read and checked first, so that a misspelt key or a value out of
  // range anywhere fails now and not after the vehicle–track stage.
  const pipeline::Case c = pipeline::read_case(args.case_file, case_blocks_of("simulate"));
  pipeline::SimulateOptions options;
  options.soil_method = args.soil_method;
  options.out_dir = args.out_dir;
  if (options.soil_method == "halfspace" || options.soil_method == "fe")
    pipeline::check_soil_method_inputs(c, options.soil_method);
  ensure_output_folder(args.out_dir);
  const pipeline::SimulateResult result = pipeline::simulate(c, options);
  std::fputs(metrics::summary_table(result.metrics, c.assessment).c_str(), stdout);
  spdlog::info("simulation complete in {:.1f} s: run.json, metrics.json, track/, soil/ in {}",
               result.wall_time_s, args.out_dir);
  return 0;
}

VerbAction define_simulate(CLI::App& command) {
  auto args = std::make_shared<SimulateArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML; default: the embedded T2000 case)")
      ->check(CLI::ExistingFile);
  command.add_option("--out", args->out_dir, "Run folder")->required();
  command
      .add_option("--soil-method", args->soil_method,
                  "halfspace: the analytical layered halfspace (seconds); fe: the paper's 3D FE soil "
                  "(minutes) (default halfspace)")
      ->check(CLI::IsMember({"halfspace", "fe"}));
  return [args] { return run_simulate(*args); };
}

}  // namespace railvib::app
