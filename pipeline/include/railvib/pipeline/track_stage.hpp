// The vehicle–track stage in memory: the case's vehicle crossing its defect on the FE track
// (vehicle_track/), the sleeper forces it puts on the soil, and the run folder it writes
// (track/: sleeper_forces.csv, sleepers.csv, vehicle.csv, summary.json, run.json).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "railvib/common/csv.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"

namespace railvib::pipeline {

/// The version of railvib and the git revision it was built from (run.json of every stage).
[[nodiscard]] const char* program_version();
[[nodiscard]] const char* git_revision();

/// The vehicle–track run of a case and its wall time.
struct TrackRun {
  vehicle_track::TrackResult result;
  double wall_time_s = 0.0;  ///< of the simulation
};

/// Runs the vehicle–track simulation of `c` (which must hold CaseBlocks::vehicle_track), logging
/// what an engineer should know (a linear contact that pulls, a wheel that never reaches the
/// defect). InvalidInput names the case; NumericalError when the integration fails.
[[nodiscard]] TrackRun run_track(const Case& c);

/// Writes the stage's folder: sleeper_forces.csv, sleepers.csv, vehicle.csv, summary.json and
/// run.json (`command` and `wall_time_s` recorded there), staged and renamed together.
void write_track_folder(const Case& c, const TrackRun& run, const std::string& command, double wall_time_s,
                        const std::filesystem::path& dir);

/// The sleeper forces on the soil [N] (downward positive), sampled at dt_s from time_origin_s.
struct SleeperLoads {
  double dt_s = 0.0, time_origin_s = 0.0;
  std::vector<double> sleeper_x_m;
  std::vector<std::vector<double>> forces_n;  ///< [sleeper][sample]
};

/// The sleeper loads of a run in memory.
[[nodiscard]] SleeperLoads sleeper_loads(const vehicle_track::TrackResult& result);
/// The sleeper loads of a track folder (sleepers.csv, sleeper_forces.csv); InvalidInput naming the
/// file and line for a missing column or a non-uniform time step.
[[nodiscard]] SleeperLoads read_sleeper_loads(const std::filesystem::path& dir);

/// The uniform sampling interval of a time column [s]; InvalidInput naming the file and line
/// otherwise.
[[nodiscard]] double uniform_step(const CsvTable& table, const std::string& column);

}  // namespace railvib::pipeline
