// The whole chain of DESIGN.md in memory — case → vehicle–track → soil → metrics — and, when asked,
// its run folder (what `railvib simulate` writes):
//   1. vehicle–track  → DIR/track/  (sleeper forces, vehicle response)
//   2. soil           → DIR/soil/   (receiver velocities: the layered halfspace, or the 3D FE)
//   3. metrics        → DIR/        (metrics.json and its CSVs)
// and, with the FE method, between 2 and 3 the converged halfspace on the same case →
// DIR/soil/halfspace_reference/, so that the run says by how much the FE's band limit lowers its
// PPV; and DIR/run.json (version, revision, the case text and its resolved values, the stages
// with their wall times, threads, the soil method's band: how it converged, or the FE's against
// the halfspace's). A stage that fails leaves the earlier stages' outputs in place, records
// itself in run.json and throws on.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "railvib/metrics/receiver_metrics.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/soil_stage.hpp"
#include "railvib/pipeline/track_stage.hpp"

namespace railvib::pipeline {

struct SimulateOptions {
  std::string soil_method = "halfspace";  ///< "halfspace" | "fe"
  /// The run folder to write; empty: none (the results stay in memory).
  std::filesystem::path out_dir;
  /// The Green's functions of the halfspace kept across runs (SuperpositionGreensCache): a study
  /// over the vehicle or the track pays for the soil once. nullptr: none kept.
  std::shared_ptr<halfspace::SuperpositionGreensCache> greens;
};

/// One stage of the chain as run.json records it.
struct StageRecord {
  StageRecord(std::string stage_name, std::string stage_folder)
      : name(std::move(stage_name)), folder(std::move(stage_folder)) {}
  std::string name, folder, status = "not run", message;
  double wall_time_s = 0.0;
};

struct SimulateResult {
  std::optional<TrackRun> track;
  std::optional<SoilResponse> soil;
  std::optional<SoilResponse> halfspace_reference;  ///< FE: the converged halfspace on the same case
  std::vector<metrics::ReceiverMetrics> metrics;
  /// The band-limit check of the soil response (run.json's band_limit): the roll-off energy share
  /// per receiver, the convergence of the band, the FE's PPV against the converged halfspace's.
  nlohmann::json band_limit;
  std::vector<StageRecord> stages;
  double wall_time_s = 0.0;
};

/// Runs the chain on a case read with CaseBlocks::all (see the file comment). Throws InvalidInput
/// for an unknown method or a case that lacks what the method needs, before the first stage; a
/// failing stage's exception after run.json records it.
[[nodiscard]] SimulateResult simulate(const Case& c, const SimulateOptions& options = {});

/// Surface snapshots of the FE soil for ParaView (soil/surface.pvd) when the case's [soil_fe]
/// sets no snapshot_interval_s and the run writes a folder: every 20 ms.
inline constexpr double kSurfaceSnapshotInterval_s = 0.02;

}  // namespace railvib::pipeline
