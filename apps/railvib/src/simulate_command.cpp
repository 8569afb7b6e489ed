// `railvib simulate [CASE] --out DIR [--soil-method halfspace|fe]`: the whole chain of DESIGN.md
// in one run folder. Each stage is the command of the same name, run in-process into its own
// sub-folder, so a run folder holds exactly what the stage commands write:
//   1. vehicle–track  → DIR/track/  (sleeper forces, vehicle response: `railvib track`)
//   2. soil           → DIR/soil/   (receiver velocities: `railvib halfspace --loads` or
//                                    `railvib soil --loads`)
//   3. metrics        → DIR/        (metrics.json and its CSVs: `railvib assess DIR`)
// and DIR/run.json (version, revision, the case text and its resolved values, the stages with
// their wall times, threads). A failing stage leaves the earlier stages' outputs in place and
// records itself in run.json.
#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "default_case.hpp"
#include "git_revision.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "whole_case.hpp"

namespace railvib::app {

namespace fs = std::filesystem;

namespace {

/// Ground-surface snapshots of the FE soil for ParaView (soil/surface.pvd) when the case's
/// [soil_fe] sets no snapshot_interval_s: every 20 ms, 30 files over the shipped case's 0.6 s.
constexpr double kSurfaceSnapshotInterval_s = 0.02;

/// One stage of the chain as run.json records it.
struct StageRecord {
  StageRecord(std::string stage_name, std::string stage_folder)
      : name(std::move(stage_name)), folder(std::move(stage_folder)) {}
  std::string name, folder, status = "not run", message;
  double wall_time_s = 0.0;
};

/// The JSON of a file, or null when it is missing or unreadable (a stage that did not run).
nlohmann::json json_file_or_null(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

/// The soil and receivers as the soil stage used them, for run.json.
nlohmann::json resolved_soil(const WholeCase& c, const std::string& method) {
  nlohmann::json layers = nlohmann::json::array();
  for (const SoilLayer& l : c.layers) {
    nlohmann::json j = {{"youngs_modulus_pa", l.youngs_modulus_pa},
                        {"poisson_ratio", l.poisson_ratio},
                        {"density_kg_per_m3", l.density_kg_per_m3},
                        {"damping_ratio", l.damping_ratio},
                        {"shear_wave_speed_m_per_s", l.shear_wave_speed_m_per_s()},
                        {"compression_wave_speed_m_per_s", l.compression_wave_speed_m_per_s()}};
    j["thickness_m"] =
        std::isfinite(l.thickness_m) ? nlohmann::json(l.thickness_m) : nlohmann::json("halfspace");
    layers.push_back(j);
  }
  nlohmann::json receivers = nlohmann::json::array();
  for (const Receiver& r : c.receivers) {
    receivers.push_back({{"name", r.name}, {"x_m", r.x_m}, {"y_m", r.y_m}, {"z_m", r.z_m}});
  }
  return {{"method", method}, {"layers", layers}, {"receivers", receivers}};
}

void write_run_json(const SimulateArgs& args, const WholeCase& c, const std::vector<StageRecord>& stages,
                    double wall_time_s) {
  const fs::path dir(args.out_dir);
  nlohmann::json j;
  j["program"] = "railvib";
  j["version"] = RAILVIB_VERSION;
  j["git_revision"] = kGitRevision;
  j["command"] = "railvib simulate";
  j["case_source"] = c.source;
  j["soil_method"] = args.soil_method;
  j["threads"] = omp_get_max_threads();
  j["wall_time_s"] = wall_time_s;
  bool complete = true;
  nlohmann::json stage_list = nlohmann::json::array();
  for (const StageRecord& s : stages) {
    complete = complete && s.status == "done";
    nlohmann::json e = {
        {"name", s.name}, {"folder", s.folder}, {"status", s.status}, {"wall_time_s", s.wall_time_s}};
    if (!s.message.empty()) e["message"] = s.message;
    stage_list.push_back(e);
  }
  j["complete"] = complete;
  j["stages"] = stage_list;
  // The resolved case: the vehicle–track values as the track stage used them, the soil and
  // receivers, and the soil stage's own summary (mesh, time step: FE); the case text verbatim.
  nlohmann::json resolved;
  const nlohmann::json track_run = json_file_or_null(dir / "track" / "run.json");
  resolved["vehicle_track"] = track_run.is_object() && track_run.contains("resolved_case")
                                  ? track_run["resolved_case"]
                                  : nlohmann::json(nullptr);
  resolved["soil"] = resolved_soil(c, args.soil_method);
  resolved["soil"]["fe_summary"] = json_file_or_null(dir / "soil" / "summary.json");
  j["resolved_case"] = resolved;
  j["case_text"] = case_text_or_default(args.case_file);
  write_file_atomically(dir / "run.json", [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

}  // namespace

int run_simulate(const SimulateArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.soil_method != "halfspace" && args.soil_method != "fe") {
    throw InvalidInput(
        fmt::format("--soil-method = \"{}\": must be \"halfspace\" or \"fe\"", args.soil_method));
  }
  // Every block of the case is read and checked first, so that a misspelt key or a value out of
  // range anywhere fails now and not after the vehicle–track stage.
  const WholeCase c = read_whole_case(args.case_file);
  check_soil_method_inputs(c, args.soil_method);
  std::error_code ec;
  fs::create_directories(args.out_dir, ec);
  if (ec || !fs::is_directory(args.out_dir)) {
    throw InvalidInput(fmt::format("--out = \"{}\": cannot create the output folder{}", args.out_dir,
                                   ec ? ": " + ec.message() : std::string()));
  }
  const fs::path dir(args.out_dir);
  const std::string track_dir = (dir / "track").string(), soil_dir = (dir / "soil").string();
  std::vector<StageRecord> stages{
      {"vehicle-track", "track"},
      {args.soil_method == "fe" ? "soil (3D FE)" : "soil (layered halfspace)", "soil"},
      {"metrics", "."}};
  const auto vehicle_track_stage = [&] { return run_track({args.case_file, track_dir}); };
  const auto soil_stage = [&] {
    if (args.soil_method == "fe") {
      SoilArgs soil;
      soil.case_file = args.case_file;
      soil.loads_dir = track_dir;
      soil.out_dir = soil_dir;
      soil.default_snapshot_interval_s = kSurfaceSnapshotInterval_s;
      return run_soil(soil);
    }
    HalfspaceArgs halfspace;
    halfspace.case_file = args.case_file;
    halfspace.loads_dir = track_dir;
    halfspace.out_dir = soil_dir;
    return run_halfspace(halfspace);
  };
  const auto metrics_stage = [&] {
    AssessArgs assess;
    assess.run_dir = args.out_dir;
    assess.case_file = args.case_file;
    return run_assess(assess);
  };
  const std::vector<std::function<int()>> actions{vehicle_track_stage, soil_stage, metrics_stage};
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  for (std::size_t i = 0; i < stages.size(); ++i) {
    StageRecord& stage = stages[i];
    spdlog::info("stage {}/{}: {} → {}", i + 1, stages.size(), stage.name, (dir / stage.folder).string());
    const auto stage_start = std::chrono::steady_clock::now();
    try {
      const int code = actions[i]();
      stage.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      if (code != 0) throw NumericalError(fmt::format("the stage ended with exit code {}", code));
      stage.status = "done";
      spdlog::info("stage {}/{}: {} done in {:.1f} s", i + 1, stages.size(), stage.name, stage.wall_time_s);
    } catch (const std::exception& e) {
      stage.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      stage.status = "failed";
      stage.message = e.what();
      write_run_json(args, c, stages, elapsed());
      spdlog::error("stage {}/{} ({}) failed; the outputs of the earlier stages are kept in {}", i + 1,
                    stages.size(), stage.name, args.out_dir);
      throw;
    }
  }
  write_run_json(args, c, stages, elapsed());
  spdlog::info("simulation complete in {:.1f} s: run.json, metrics.json, track/, soil/ in {}", elapsed(),
               args.out_dir);
  return 0;
}

}  // namespace railvib::app
