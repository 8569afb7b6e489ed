#include "railvib/pipeline/simulate.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/metrics/band_limit.hpp"
#include "railvib/pipeline/assess_stage.hpp"

namespace railvib::pipeline {

namespace fs = std::filesystem;

namespace {

/// The soil and receivers as the soil stage used them, for run.json.
nlohmann::json resolved_soil(const Case& c, const std::string& method) {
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

/// PPV of the velocity vector of every receiver [m/s].
std::map<std::string, double> vector_ppv(const SoilResponse& r) {
  std::map<std::string, double> out;
  for (std::size_t j = 0; j < r.receivers.size(); ++j) {
    const auto& v = r.velocity_m_per_s[j];
    double peak = 0.0;
    for (std::size_t i = 0; i < v[2].size(); ++i)
      peak = std::max(peak, std::sqrt(v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]));
    out[r.receivers[j].name] = peak;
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

/// The convergence record of a halfspace response, or null.
nlohmann::json convergence_record(const SoilResponse& r) {
  return r.converged ? convergence_json(*r.converged, r.receivers, r.convergence_rules)
                     : nlohmann::json(nullptr);
}

/// The band-limit check of the soil stage's receiver velocities for run.json (metrics/band_limit.hpp),
/// with a warning naming the setting to raise when a receiver holds more than
/// kBandLimitedRolloffShare of its energy in the roll-off [0.8 f_B, f_B].
nlohmann::json band_limit_check(const SoilResponse& soil) {
  const double f_b = soil.band_limit_hz;
  const auto shares = metrics::rolloff_shares(receiver_records(soil), f_b);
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
        "Hz of the band limit; its PPV depends on the band limit (raise {} to converge it; docs/theory.md, "
        "\"The band limit\")",
        100.0 * worst->share, worst->receiver, worst->component, 0.8 * f_b, f_b,
        soil.method == "fe" ? "soil_fe.fmax_hz" : "halfspace.fmax_hz (or set it to \"auto\")");
  }
  nlohmann::json out = {{"band_limit_hz", f_b},
                        {"rolloff_hz", {0.8 * f_b, f_b}},
                        {"threshold_share", metrics::kBandLimitedRolloffShare},
                        {"rolloff_energy_share", per_receiver},
                        {"band_limited", limited}};
  if (soil.converged) {
    out["convergence"] = convergence_summary(convergence_record(soil));
  } else if (soil.method != "fe") {
    out["convergence"] = {{"automatic", false}};
  }
  return out;
}

/// For the FE method: the band the FE is limited to and how far its PPV lies from the converged
/// halfspace's on the same case.
nlohmann::json fe_against_converged_halfspace(const Case& c, const SoilResponse& fe,
                                              const SoilResponse& halfspace) {
  const nlohmann::json convergence = convergence_record(halfspace);
  const auto fe_ppv = vector_ppv(fe), halfspace_ppv = vector_ppv(halfspace);
  nlohmann::json per_receiver = nlohmann::json::object();
  for (const auto& [name, ppv] : fe_ppv) {
    const auto it = halfspace_ppv.find(name);
    if (it == halfspace_ppv.end()) continue;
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
std::string halfspace_reference_skipped(const Case& c) {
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

/// DIR/run.json: the run, its stages, the resolved case, the band check and the case text.
void write_run_json(const Case& c, const SimulateOptions& options, const SimulateResult& result) {
  nlohmann::json j;
  j["program"] = "railvib";
  j["version"] = program_version();
  j["git_revision"] = git_revision();
  j["command"] = "railvib simulate";
  j["case_source"] = c.source;
  j["soil_method"] = options.soil_method;
  j["threads"] = omp_get_max_threads();
  j["wall_time_s"] = result.wall_time_s;
  bool complete = true;
  nlohmann::json stage_list = nlohmann::json::array();
  for (const StageRecord& s : result.stages) {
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
  resolved["vehicle_track"] =
      result.track ? vehicle_track::resolved_track_case(c.track) : nlohmann::json(nullptr);
  resolved["soil"] = resolved_soil(c, options.soil_method);
  resolved["soil"]["fe_summary"] =
      result.soil && result.soil->fe ? result.soil->fe_summary : nlohmann::json(nullptr);
  j["resolved_case"] = resolved;
  j["band_limit"] = result.band_limit;
  j["case_text"] = c.text;
  write_file_atomically(options.out_dir / "run.json", [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

/// The chain's stages in order, each with what it does in memory and, with a run folder, writes.
struct Stage {
  StageRecord record;
  std::function<void()> run;
};

/// The soil stage of the method, its folder written when the run has one.
SoilResponse soil_stage(const Case& c, const SimulateOptions& options, const SleeperLoads& loads) {
  const bool sink = !options.out_dir.empty();
  const fs::path dir = options.out_dir / "soil";
  const SoilLoads given{loads, false};
  if (options.soil_method == "fe") {
    std::optional<StagedOutput> out;
    if (sink) out.emplace(dir);
    std::size_t volumes = 0;
    std::vector<double> volume_times;
    FeStageOptions fe;
    fe.default_snapshot_interval_s = sink ? kSurfaceSnapshotInterval_s : 0.0;
    if (sink) {
      fe.volume_snapshot = [&](const soil::Mesh& mesh, double t, const Eigen::VectorXd& u,
                               const Eigen::VectorXd& v) {
        out->add(fmt::format("volume_{:05d}.vtu", volumes++),
                 [&](std::ostream& o) { soil::write_volume_vtu(o, mesh, u, v, t); });
        volume_times.push_back(t);
      };
    }
    SoilResponse response = fe_stage(c, given, fe);
    if (sink) {
      if (volumes > 0) {
        std::vector<std::string> files;
        for (std::size_t i = 0; i < volumes; ++i) files.push_back(fmt::format("volume_{:05d}.vtu", i));
        out->add("volume.pvd", [&](std::ostream& o) { soil::write_pvd(o, volume_times, files); });
      }
      write_fe_folder(response, volumes, *out, dir);
    }
    return response;
  }
  HalfspaceStageOptions halfspace;
  halfspace.greens = options.greens;
  halfspace.frequency_response = sink;  // frf.csv of the run folder
  SoilResponse response = halfspace_stage(c, given, halfspace);
  if (sink) write_halfspace_folder(c, response, dir);
  return response;
}

/// The stages of the run in order, with what each does; the FE run's converged halfspace
/// reference is skipped when the case cannot give it.
std::vector<Stage> plan_stages(const Case& c, const SimulateOptions& options, SimulateResult& result) {
  const bool sink = !options.out_dir.empty();
  const fs::path dir = options.out_dir;
  std::vector<Stage> stages;
  stages.push_back({{"vehicle-track", "track"}, [&c, &result, sink, dir] {
                      const auto start = std::chrono::steady_clock::now();
                      result.track = run_track(c);
                      if (sink)
                        write_track_folder(c, *result.track, "railvib track", seconds_since(start),
                                           dir / "track");
                    }});
  const bool fe = options.soil_method == "fe";
  stages.push_back({{fe ? "soil (3D FE)" : "soil (layered halfspace)", "soil"}, [&c, &options, &result] {
                      result.soil = soil_stage(c, options, sleeper_loads(result.track->result));
                      try {
                        result.band_limit = band_limit_check(*result.soil);
                      } catch (const std::exception& e) {  // the metrics stage reports the records
                        result.band_limit = {{"error", e.what()}};
                      }
                    }});
  if (fe) {
    Stage reference{{"converged halfspace reference", "soil/halfspace_reference"}, [&c, &result, sink, dir] {
                      HalfspaceStageOptions automatic;
                      automatic.automatic_band = true;
                      automatic.frequency_response = sink;
                      result.halfspace_reference =
                          halfspace_stage(c, {sleeper_loads(result.track->result), false}, automatic);
                      if (sink)
                        write_halfspace_folder(c, *result.halfspace_reference,
                                               dir / "soil" / "halfspace_reference");
                      result.band_limit["fe_against_converged_halfspace"] =
                          fe_against_converged_halfspace(c, *result.soil, *result.halfspace_reference);
                      log_fe_against_halfspace(result.band_limit["fe_against_converged_halfspace"]);
                    }};
    const std::string skipped = halfspace_reference_skipped(c);
    if (!skipped.empty()) {
      reference.record.status = "skipped";
      reference.record.message = skipped;
    }
    stages.push_back(std::move(reference));
  }
  stages.push_back(
      {{"metrics", "."}, [&c, &result, sink, dir] {
         const std::string source =
             sink ? (dir / "soil" / "receivers.csv").string() : "the soil stage's receiver velocities";
         result.metrics = assess(c, *result.soil, source);
         if (sink) {
           metrics::write_metrics(result.metrics, c.assessment, dir);
           spdlog::info(
               "wrote metrics.json, third_octave.csv, spectra.csv, kb_f.csv, running_rms_wm.csv in {}",
               dir.string());
         }
       }});
  return stages;
}

}  // namespace

SimulateResult simulate(const Case& c, const SimulateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.soil_method != "halfspace" && options.soil_method != "fe") {
    throw InvalidInput(
        fmt::format("--soil-method = \"{}\": must be \"halfspace\" or \"fe\"", options.soil_method));
  }
  RAILVIB_VERIFY(c.blocks == CaseBlocks::all, "simulate takes a case read whole");
  check_soil_method_inputs(c, options.soil_method);
  const bool sink = !options.out_dir.empty();
  if (sink) ensure_output_folder(options.out_dir);
  SimulateResult result;
  std::vector<Stage> stages = plan_stages(c, options, result);
  for (const Stage& s : stages) result.stages.push_back(s.record);
  for (std::size_t i = 0; i < stages.size(); ++i) {
    StageRecord& record = result.stages[i];
    const std::string where = sink ? " → " + (options.out_dir / record.folder).string() : std::string();
    if (record.status == "skipped") {
      spdlog::info("stage {}/{}: {} skipped: {}", i + 1, stages.size(), record.name, record.message);
      continue;
    }
    spdlog::info("stage {}/{}: {}{}", i + 1, stages.size(), record.name, where);
    const auto stage_start = std::chrono::steady_clock::now();
    try {
      stages[i].run();
      record.wall_time_s = seconds_since(stage_start);
      record.status = "done";
      spdlog::info("stage {}/{}: {} done in {:.1f} s", i + 1, stages.size(), record.name, record.wall_time_s);
    } catch (const std::exception& e) {
      record.wall_time_s = seconds_since(stage_start);
      record.status = "failed";
      record.message = e.what();
      result.wall_time_s = seconds_since(start);
      if (sink) {
        write_run_json(c, options, result);
        spdlog::error("stage {}/{} ({}) failed; the outputs of the earlier stages are kept in {}", i + 1,
                      stages.size(), record.name, options.out_dir.string());
      }
      throw;
    }
  }
  result.wall_time_s = seconds_since(start);
  if (sink) write_run_json(c, options, result);
  return result;
}

}  // namespace railvib::pipeline
