// `railvib simulate [CASE] --out DIR [--soil-method halfspace|fe]`: the whole chain of DESIGN.md
// in one run folder. Each stage is the command of the same name, run in-process into its own
// sub-folder, so a run folder holds exactly what the stage commands write:
//   1. vehicle–track  → DIR/track/  (sleeper forces, vehicle response: `railvib track`)
//   2. soil           → DIR/soil/   (receiver velocities: `railvib halfspace --loads` or
//                                    `railvib soil --loads`)
//   3. metrics        → DIR/        (metrics.json and its CSVs: `railvib assess DIR`)
// and, with --soil-method fe, between 2 and 3 the converged halfspace on the same case →
// DIR/soil/halfspace_reference/ (`railvib halfspace --loads` with fmax_hz = "auto"), so that the
// run says by how much the FE's band limit lowers its PPV; and DIR/run.json (version, revision,
// the case text and its resolved values, the stages with their wall times, threads, the soil
// method's band: how it converged, or the FE's against the halfspace's). A failing stage leaves
// the earlier stages' outputs in place and records itself in run.json.
#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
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
#include "railvib/metrics/band_limit.hpp"
#include "railvib/metrics/receivers_csv.hpp"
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

/// The soil stage's band limit f_B [Hz]: the halfspace synthesis rolls off to halfspace.fmax_hz
/// (or to the band its convergence chose, soil/convergence.json), the FE's load filter to 1.25
/// soil_fe.fmax_hz.
double soil_band_limit_hz(const WholeCase& c, const std::string& method, const nlohmann::json& convergence) {
  if (method == "fe") return soil::load_band_limit_hz(c.soil_fe);
  if (convergence.is_object() && convergence.contains("band_limit_hz"))
    return convergence["band_limit_hz"].get<double>();
  return c.halfspace->fmax_hz;
}

/// PPV of the velocity vector of every receiver of a receivers.csv [m/s].
std::map<std::string, double> vector_ppv(const fs::path& receivers_csv) {
  std::map<std::string, double> out;
  for (const auto& r : metrics::read_receiver_records(receivers_csv)) {
    double peak = 0.0;
    for (std::size_t i = 0; i < r.vz_m_per_s.size(); ++i)
      peak = std::max(peak, std::sqrt(r.vx_m_per_s[i] * r.vx_m_per_s[i] + r.vy_m_per_s[i] * r.vy_m_per_s[i] +
                                      r.vz_m_per_s[i] * r.vz_m_per_s[i]));
    out[r.name] = peak;
  }
  return out;
}

/// What the band's convergence record of a halfspace run says, for run.json: the band used, the
/// sequence, each receiver's last two PPVs and, when it did not converge, who did not.
nlohmann::json convergence_summary(const nlohmann::json& convergence) {
  nlohmann::json sequence_hz = nlohmann::json::array(), last_two = nlohmann::json::object();
  const auto& steps = convergence["sequence"];
  for (const auto& step : steps) sequence_hz.push_back(step["band_limit_hz"]);
  if (steps.size() >= 2) {
    const auto &a = steps[steps.size() - 2]["ppv_m_per_s"], &b = steps.back()["ppv_m_per_s"];
    for (const auto& [name, value] : a.items()) last_two[name] = {value, b[name]};
  }
  return {{"automatic", true},
          {"band_limit_hz", convergence["band_limit_hz"]},
          {"converged", convergence["converged"]},
          {"unconverged_receivers", convergence["unconverged_receivers"]},
          {"ceiling_hz", convergence["ceiling_hz"]},
          {"rule", convergence["rule"]},
          {"sequence_hz", sequence_hz},
          {"last_two_ppv_m_per_s", last_two}};
}

/// The band-limit check of the soil stage's receiver velocities for run.json (metrics/band_limit.hpp),
/// with a warning naming the setting to raise when a receiver holds more than
/// kBandLimitedRolloffShare of its energy in the roll-off [0.8 f_B, f_B].
nlohmann::json band_limit_check(const WholeCase& c, const std::string& method, const fs::path& soil_dir) {
  const nlohmann::json convergence =
      method == "fe" ? nlohmann::json(nullptr) : json_file_or_null(soil_dir / "convergence.json");
  const double f_b = soil_band_limit_hz(c, method, convergence);
  const auto shares =
      metrics::rolloff_shares(metrics::read_receiver_records(soil_dir / "receivers.csv"), f_b);
  nlohmann::json per_receiver = nlohmann::json::object();
  const metrics::RolloffShare* worst = nullptr;
  for (const auto& s : shares) {
    per_receiver[s.receiver] = {{"component", std::string(1, s.component)}, {"share", s.share}};
    if (!worst || s.share > worst->share) worst = &s;
  }
  const bool limited = worst && worst->share > metrics::kBandLimitedRolloffShare;
  if (limited) {
    spdlog::warn(
        "the soil response is band-limited: {:.0f} % of {} v{}'s energy lies in the roll-off {:.0f}-{:.0f} "
        "Hz "
        "of the band limit; its PPV depends on the band limit (raise {} to converge it; docs/theory.md, "
        "\"The band limit\")",
        100.0 * worst->share, worst->receiver, worst->component, 0.8 * f_b, f_b,
        method == "fe" ? "soil_fe.fmax_hz" : "halfspace.fmax_hz (or set it to \"auto\")");
  }
  nlohmann::json out = {{"band_limit_hz", f_b},
                        {"rolloff_hz", {0.8 * f_b, f_b}},
                        {"threshold_share", metrics::kBandLimitedRolloffShare},
                        {"rolloff_energy_share", per_receiver},
                        {"band_limited", limited}};
  if (convergence.is_object()) {
    out["convergence"] = convergence_summary(convergence);
  } else if (method != "fe") {
    out["convergence"] = {{"automatic", false}};
  }
  return out;
}

/// For the FE method: the band the FE is limited to and how far its PPV lies from the converged
/// halfspace's on the same case (the halfspace stage run into soil/halfspace_reference/).
nlohmann::json fe_against_converged_halfspace(const WholeCase& c, const fs::path& soil_dir) {
  const fs::path reference_dir = soil_dir / "halfspace_reference";
  const nlohmann::json convergence = json_file_or_null(reference_dir / "convergence.json");
  const auto fe = vector_ppv(soil_dir / "receivers.csv");
  const auto halfspace = vector_ppv(reference_dir / "receivers.csv");
  nlohmann::json per_receiver = nlohmann::json::object();
  for (const auto& [name, ppv] : fe) {
    const auto it = halfspace.find(name);
    if (it == halfspace.end()) continue;
    per_receiver[name] = {{"fe_ppv_m_per_s", ppv},
                          {"halfspace_ppv_m_per_s", it->second},
                          {"fe_to_halfspace_ppv_ratio", ppv / it->second}};
  }
  return {{"fe_band_limit_hz", soil::load_band_limit_hz(c.soil_fe)},
          {"fe_fmax_hz", c.soil_fe.fmax_hz},
          {"halfspace", convergence.is_object() ? convergence_summary(convergence) : nlohmann::json(nullptr)},
          {"receivers", per_receiver},
          {"folder", "soil/halfspace_reference"}};
}

/// Why the FE run gets no converged halfspace reference (empty when it does).
std::string halfspace_reference_skipped(const WholeCase& c) {
  if (!c.halfspace) return "the case has no [halfspace] block (the sleeper footprint and the band's ceiling)";
  for (const Receiver& r : c.receivers) {
    if (r.z_m != 0.0)
      return fmt::format("receiver '{}' is buried (z_m = {}): the halfspace gives the surface motion only",
                         r.name, r.z_m);
  }
  return {};
}

/// The FE's band and its PPV against the converged halfspace, one line per receiver.
void log_fe_against_halfspace(const nlohmann::json& comparison) {
  const nlohmann::json& hs = comparison["halfspace"];
  spdlog::info(
      "the FE soil is band-limited to {:.0f} Hz (soil_fe.fmax_hz = {:.0f} Hz); the halfspace {} at {:.0f} "
      "Hz:",
      comparison["fe_band_limit_hz"].get<double>(), comparison["fe_fmax_hz"].get<double>(),
      hs.is_object() && hs["converged"].get<bool>() ? "converges" : "does not converge",
      hs.is_object() ? hs["band_limit_hz"].get<double>() : 0.0);
  for (const auto& [name, r] : comparison["receivers"].items()) {
    spdlog::info("  {}: FE PPV {:.3f} mm/s, converged halfspace {:.3f} mm/s (FE/halfspace {:.3f})", name,
                 1e3 * r["fe_ppv_m_per_s"].get<double>(), 1e3 * r["halfspace_ppv_m_per_s"].get<double>(),
                 r["fe_to_halfspace_ppv_ratio"].get<double>());
  }
}

void write_run_json(const SimulateArgs& args, const WholeCase& c, const std::vector<StageRecord>& stages,
                    double wall_time_s, const nlohmann::json& band_limit) {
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
    complete = complete && (s.status == "done" || s.status == "skipped");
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
  j["band_limit"] = band_limit;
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
  // The FE run is compared with the converged halfspace on the same case, when the halfspace can
  // give it (a [halfspace] block, every receiver on the surface).
  const std::string reference_skipped = halfspace_reference_skipped(c);
  if (args.soil_method == "fe") {
    stages.insert(stages.begin() + 2,
                  StageRecord{"converged halfspace reference", "soil/halfspace_reference"});
    if (!reference_skipped.empty()) {
      stages[2].status = "skipped";
      stages[2].message = reference_skipped;
    }
  }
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
  const auto reference_stage = [&] {
    HalfspaceArgs halfspace;
    halfspace.case_file = args.case_file;
    halfspace.loads_dir = track_dir;
    halfspace.out_dir = (dir / "soil" / "halfspace_reference").string();
    halfspace.automatic_band = true;
    return run_halfspace(halfspace);
  };
  const auto metrics_stage = [&] {
    AssessArgs assess;
    assess.run_dir = args.out_dir;
    assess.case_file = args.case_file;
    return run_assess(assess);
  };
  std::vector<std::function<int()>> actions{vehicle_track_stage, soil_stage, metrics_stage};
  if (args.soil_method == "fe") actions.insert(actions.begin() + 2, reference_stage);
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  nlohmann::json band_limit = nullptr;  // after the soil stage
  for (std::size_t i = 0; i < stages.size(); ++i) {
    StageRecord& stage = stages[i];
    if (stage.status == "skipped") {
      spdlog::info("stage {}/{}: {} skipped: {}", i + 1, stages.size(), stage.name, stage.message);
      continue;
    }
    spdlog::info("stage {}/{}: {} → {}", i + 1, stages.size(), stage.name, (dir / stage.folder).string());
    const auto stage_start = std::chrono::steady_clock::now();
    try {
      const int code = actions[i]();
      stage.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      if (code != 0) throw NumericalError(fmt::format("the stage ended with exit code {}", code));
      stage.status = "done";
      spdlog::info("stage {}/{}: {} done in {:.1f} s", i + 1, stages.size(), stage.name, stage.wall_time_s);
      if (stage.folder == "soil") {
        try {
          band_limit = band_limit_check(c, args.soil_method, dir / "soil");
        } catch (const std::exception& e) {  // the metrics stage reports an unreadable file
          band_limit = {{"error", e.what()}};
        }
      }
      if (stage.folder == "soil/halfspace_reference" && band_limit.is_object()) {
        band_limit["fe_against_converged_halfspace"] = fe_against_converged_halfspace(c, dir / "soil");
        log_fe_against_halfspace(band_limit["fe_against_converged_halfspace"]);
      }
    } catch (const std::exception& e) {
      stage.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      stage.status = "failed";
      stage.message = e.what();
      write_run_json(args, c, stages, elapsed(), band_limit);
      spdlog::error("stage {}/{} ({}) failed; the outputs of the earlier stages are kept in {}", i + 1,
                    stages.size(), stage.name, args.out_dir);
      throw;
    }
  }
  write_run_json(args, c, stages, elapsed(), band_limit);
  spdlog::info("simulation complete in {:.1f} s: run.json, metrics.json, track/, soil/ in {}", elapsed(),
               args.out_dir);
  return 0;
}

}  // namespace railvib::app
