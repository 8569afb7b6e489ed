// `railvib assess RUN_DIR [--case CASE]`: the vibration metrics and verdicts of a run folder's
// receiver velocities (validation/metrics, docs/theory.md "Vibration metrics"). Reads
// RUN_DIR/receivers.csv (`railvib halfspace --loads`, `railvib soil`) or RUN_DIR/soil/receivers.csv
// (`railvib simulate`), the receiver positions and the [assessment] options of CASE (the embedded
// case without --case), writes metrics.json, third_octave.csv, spectra.csv, kb_f.csv and
// running_rms_wm.csv into RUN_DIR (renamed into place together) and prints a table.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/metrics/receiver_metrics.hpp"
#include "railvib/metrics/receivers_csv.hpp"
#include "railvib/pipeline/assess_stage.hpp"
#include "railvib/pipeline/case.hpp"

namespace railvib::app {

namespace {

namespace fs = std::filesystem;

/// RUN_DIR/receivers.csv, else RUN_DIR/soil/receivers.csv.
fs::path receivers_file(const fs::path& run_dir) {
  for (const fs::path& candidate : {run_dir / "receivers.csv", run_dir / "soil" / "receivers.csv"}) {
    if (fs::exists(candidate)) return candidate;
  }
  throw InvalidInput(fmt::format(
      "{}: no receivers.csv and no soil/receivers.csv: give a run folder of `railvib halfspace --loads`, "
      "`railvib soil` or `railvib simulate`",
      run_dir.string()));
}

}  // namespace

int run_assess(const AssessArgs& args) {
  const fs::path run_dir = args.run_dir;
  if (!fs::is_directory(run_dir)) {
    throw InvalidInput(fmt::format("RUN_DIR = \"{}\": not a folder", args.run_dir));
  }
  if (args.case_file.empty())
    spdlog::info("no --case given: receiver positions and options of the embedded case");
  const pipeline::Case c = pipeline::read_case(args.case_file, case_blocks_of("assess"));
  const fs::path csv = receivers_file(run_dir);
  std::vector<metrics::ReceiverRecord> records = metrics::read_receiver_records(csv);
  for (auto& record : records) {
    const auto receiver = std::find_if(c.receivers.begin(), c.receivers.end(),
                                       [&](const Receiver& r) { return r.name == record.name; });
    if (receiver == c.receivers.end()) {
      std::vector<std::string> names;
      for (const auto& r : c.receivers) names.push_back(r.name);
      throw InvalidInput(fmt::format(
          "{}: receiver '{}' is not among the [[receivers]] of {} ({}): give the run's case with --case",
          csv.string(), record.name, c.source,
          names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
    }
    record.x_m = receiver->x_m;
    record.y_m = receiver->y_m;
    record.z_m = receiver->z_m;
  }
  spdlog::info("{}: {} receivers, {} samples at dt = {:.6g} s", csv.string(), records.size(),
               records.front().vz_m_per_s.size(), records.front().dt_s);
  const auto results = pipeline::assess(records, c.assessment, csv.string());
  metrics::write_metrics(results, c.assessment, run_dir);
  std::fputs(metrics::summary_table(results, c.assessment).c_str(), stdout);
  spdlog::info("wrote metrics.json, third_octave.csv, spectra.csv, kb_f.csv, running_rms_wm.csv in {}",
               run_dir.string());
  return 0;
}

VerbAction define_assess(CLI::App& command) {
  auto args = std::make_shared<AssessArgs>();
  command
      .add_option("RUN_DIR", args->run_dir,
                  "A run folder with receivers.csv (`railvib halfspace --loads`, `railvib soil`) or "
                  "soil/receivers.csv (`railvib simulate`)")
      ->required()
      ->check(CLI::ExistingDirectory);
  command
      .add_option(
          "--case", args->case_file,
          "The run's case: receiver positions and the [assessment] block (default: the embedded case)")
      ->check(CLI::ExistingFile);
  return [args] { return run_assess(*args); };
}

}  // namespace railvib::app
