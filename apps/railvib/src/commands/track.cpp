// `railvib track [CASE] --out DIR`: the vehicle–track stage (pipeline/track_stage.hpp) into DIR:
// sleeper_forces.csv, sleepers.csv, vehicle.csv, summary.json, run.json.
#include <spdlog/spdlog.h>

#include <chrono>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/pipeline/track_stage.hpp"

namespace railvib::app {

int run_track(const TrackArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const pipeline::Case c = pipeline::read_case(args.case_file, case_blocks_of("track"));
  ensure_output_folder(args.out_dir);  // refused before the simulation, not after it
  const pipeline::TrackRun run = pipeline::run_track(c);
  pipeline::write_track_folder(c, run, "railvib track", seconds_since(start), args.out_dir);
  spdlog::info("wrote sleeper_forces.csv, sleepers.csv, vehicle.csv, summary.json, run.json in {}",
               args.out_dir);
  return 0;
}

VerbAction define_track(CLI::App& command) {
  auto args = std::make_shared<TrackArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  command.add_option("--out", args->out_dir, "Output folder")->required();
  return [args] { return run_track(*args); };
}

}  // namespace railvib::app
