#include "railvib/pipeline/track_stage.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "git_revision.hpp"
#include "railvib/common/errors.hpp"

namespace railvib::pipeline {

namespace vt = railvib::vehicle_track;

namespace {

/// Warnings on what the run did that an engineer should know.
void warn_about_run(const vt::TrackCase& c, const vt::TrackSummary& s) {
  if (c.contact.law == vt::ContactLaw::linear) {
    for (int w = 0; w < 2; ++w) {
      if (s.min_contact_force_n[w] < 0.0) {
        spdlog::warn(
            "the linear contact law pulled the {} wheel down with {:.1f} N: the wheel would "
            "have left the rail; contact.law = \"hertz\" models the loss of contact",
            w == 0 ? "front" : "rear", -s.min_contact_force_n[w]);
      }
    }
  }
  for (int w = 0; w < 2; ++w) {
    const double t = s.defect_times_s[w];
    if (c.defect.kind != vt::DefectKind::none && !(t >= 0.0 && t <= c.integration.duration_s)) {
      spdlog::warn(
          "the {} wheel does not reach the defect during the run (it would at t = {:.4g} s, "
          "simulation.duration_s = {} s)",
          w == 0 ? "front" : "rear", t, c.integration.duration_s);
    }
  }
}

}  // namespace

const char* program_version() { return RAILVIB_VERSION; }
const char* git_revision() { return kGitRevision; }

TrackRun run_track(const Case& case_data) {
  RAILVIB_VERIFY(has(case_data.blocks, CaseBlocks::vehicle_track),
                 "the case's vehicle-track blocks are read");
  const vt::TrackCase& c = case_data.track;
  spdlog::info("vehicle-track: {} sleepers, {} s at {:.3f} m/s, {} contact, defect '{}'",
               c.track.sleeper_count, c.integration.duration_s, c.vehicle.speed_m_per_s,
               vt::to_string(c.contact.law), vt::to_string(c.defect.kind));
  const auto start = std::chrono::steady_clock::now();
  TrackRun run;
  try {
    run.result = vt::simulate_track(c);
  } catch (const InvalidInput& e) {
    throw InvalidInput(fmt::format("{}: {}", case_data.source, e.what()));
  }
  run.wall_time_s = seconds_since(start);
  spdlog::info("integration: {}", run.result.integration.brief_report());
  warn_about_run(c, run.result.summary);
  const auto& s = run.result.summary;
  spdlog::info("peak contact force: front {:.1f} N, rear {:.1f} N (static {:.1f} N, {:.1f} N)",
               s.peak_contact_force_n[0], s.peak_contact_force_n[1], s.static_wheel_load_n[0],
               s.static_wheel_load_n[1]);
  spdlog::info("peak sleeper force: {:.1f} N at sleeper {}", s.peak_sleeper_force_n, s.peak_sleeper_index);
  return run;
}

void write_track_folder(const Case& c, const TrackRun& run, const std::string& command, double wall_time_s,
                        const std::filesystem::path& dir) {
  vt::RunInfo info;
  info.program_version = RAILVIB_VERSION;
  info.git_revision = kGitRevision;
  info.command = command;
  info.case_source = c.source;
  info.wall_time_s = wall_time_s;
  vt::write_track_outputs(run.result, c.track, info, dir);
}

SleeperLoads sleeper_loads(const vt::TrackResult& result) {
  RAILVIB_VERIFY(result.time_s.size() >= 2, "a track run of at least two samples");
  SleeperLoads loads;
  loads.dt_s = result.time_s[1] - result.time_s[0];
  loads.time_origin_s = result.time_s.front();
  loads.sleeper_x_m = result.sleeper_x_m;
  loads.forces_n = result.sleeper_force_n;
  return loads;
}

double uniform_step(const CsvTable& table, const std::string& column) {
  const auto& t = table.column(column);
  if (t.size() < 2) throw InvalidInput(fmt::format("{}: needs at least two rows", table.source));
  const double dt = t[1] - t[0];
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(std::abs((t[i] - t[i - 1]) - dt) <= 1e-6 * dt) || !(dt > 0.0)) {
      throw InvalidInput(
          fmt::format("{}:{}: {} = {}: the samples must be uniformly spaced and increasing "
                      "(step {} s from the first two rows)",
                      table.source, table.lines[i], column, t[i], dt));
    }
  }
  return dt;
}

SleeperLoads read_sleeper_loads(const std::filesystem::path& dir) {
  const CsvTable sleepers = read_csv(dir / "sleepers.csv", {"index", "x_m"});
  const CsvTable forces = read_csv(dir / "sleeper_forces.csv", {"time_s"});
  SleeperLoads loads;
  loads.dt_s = uniform_step(forces, "time_s");
  loads.time_origin_s = forces.column("time_s").front();
  loads.sleeper_x_m = sleepers.column("x_m");
  for (std::size_t s = 0; s < loads.sleeper_x_m.size(); ++s) {
    loads.forces_n.push_back(forces.column(fmt::format("s{:03d}_n", s)));
  }
  return loads;
}

}  // namespace railvib::pipeline
