// `railvib soil [CASE] (--loads DIR | --time) --out DIR`: the 3D FE soil under the sleeper forces
// of a track run, or under the [halfspace] validation load (pipeline/soil_stage.hpp's fe_stage),
// into DIR: receivers.csv and its displacement and acceleration twins, summary.json, snapshots.
#include <fmt/format.h>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/pipeline/soil_stage.hpp"

namespace railvib::app {

int run_soil(const SoilArgs& args) {
  const pipeline::Case c = pipeline::read_case(args.case_file, case_blocks_of("soil"));
  pipeline::check_fe_inputs(c, "`soil`");
  if (args.loads_dir.empty() && !args.time) {
    throw InvalidInput("soil: give --loads DIR (a `railvib track` output) or --time (the [halfspace] load)");
  }
  pipeline::SoilLoads loads;
  loads.force_history = args.time;
  if (!args.loads_dir.empty()) loads.sleepers = pipeline::read_sleeper_loads(args.loads_dir);
  ensure_output_folder(args.out_dir);
  // Every file is staged under a temporary name and renamed only when the run has succeeded.
  StagedOutput out(args.out_dir);
  std::vector<double> volume_times;
  std::vector<std::string> volume_files;
  pipeline::FeStageOptions options;
  options.who = "`soil`";
  options.default_snapshot_interval_s = args.default_snapshot_interval_s;
  options.volume_snapshot = [&](const soil::Mesh& mesh, double t, const Eigen::VectorXd& u,
                                const Eigen::VectorXd& v) {
    volume_files.push_back(fmt::format("volume_{:05d}.vtu", volume_files.size()));
    volume_times.push_back(t);
    out.add(volume_files.back(), [&](std::ostream& o) { soil::write_volume_vtu(o, mesh, u, v, t); });
  };
  const pipeline::SoilResponse response = pipeline::fe_stage(c, loads, options);
  if (!volume_files.empty()) {
    out.add("volume.pvd", [&](std::ostream& o) { soil::write_pvd(o, volume_times, volume_files); });
  }
  pipeline::write_fe_folder(response, volume_files.size(), out, args.out_dir);
  return 0;
}

VerbAction define_soil(CLI::App& command) {
  auto args = std::make_shared<SoilArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  auto* loads = command
                    .add_option("--loads", args->loads_dir,
                                "A `railvib track` output folder (sleepers.csv, sleeper_forces.csv)")
                    ->check(CLI::ExistingDirectory);
  command
      .add_flag("--time", args->time,
                "Validation load instead: the [halfspace] load (point, circle or rectangle) at the origin "
                "with halfspace.force_history, from rest")
      ->excludes(loads);
  command.add_option("--out", args->out_dir, "Output folder")->required();
  return [args] { return run_soil(*args); };
}

}  // namespace railvib::app
