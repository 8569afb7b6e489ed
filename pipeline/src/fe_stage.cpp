// The 3D FE method of the soil stage (soil_stage.hpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <numbers>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/pipeline/soil_stage.hpp"

namespace railvib::pipeline {

namespace {

/// The [halfspace] validation load (point, circle or rectangle at the origin) as an FE footprint.
soil::Footprint validation_footprint(const HalfspaceBlock& block) {
  const halfspace::SurfaceLoad load = halfspace::surface_load(block);
  soil::Footprint f;
  f.shape = load.shape == halfspace::SurfaceLoad::Shape::point  ? soil::Footprint::Shape::point
            : load.shape == halfspace::SurfaceLoad::Shape::disc ? soil::Footprint::Shape::disc
                                                                : soil::Footprint::Shape::rectangle;
  f.radius_m = load.radius_m;
  f.length_m = load.length_m;
  f.width_m = load.width_m;
  f.angle_rad = load.angle_rad;
  return f;
}

/// The loads as the FE run takes them, and the time of their first sample.
soil::FeLoads fe_loads(const Case& c, const SoilLoads& given, double& time_origin_s) {
  soil::FeLoads loads;
  if (given.force_history) {
    if (!c.halfspace || !c.halfspace->force_history) {
      throw InvalidInput(c.source +
                         ": halfspace.force_history is not given: --time needs a force history CSV");
    }
    const CsvTable history = read_csv(c.base_directory / *c.halfspace->force_history, {"time_s", "force_n"});
    loads.from_rest = true;
    loads.dt_s = uniform_step(history, "time_s");
    loads.forces_n = {history.column("force_n")};
    loads.footprints = {validation_footprint(*c.halfspace)};
    time_origin_s = history.column("time_s").front();
    return loads;
  }
  RAILVIB_VERIFY(given.sleepers.has_value(), "sleeper loads or a force history");
  const HalfspaceBlock footprint_source = c.halfspace.value_or(HalfspaceBlock{});
  const SleeperLoads& track = *given.sleepers;
  loads.dt_s = track.dt_s;
  loads.forces_n = track.forces_n;
  for (double x : track.sleeper_x_m) {
    soil::Footprint f;
    f.shape = soil::Footprint::Shape::rectangle;
    f.centre_m = Eigen::Vector2d(x, 0.0);
    f.length_m = footprint_source.sleeper_length_m;
    f.width_m = footprint_source.sleeper_width_m;
    f.angle_rad = 0.5 * std::numbers::pi;  // the sleeper's length lies across the track (y)
    loads.footprints.push_back(f);
  }
  time_origin_s = track.time_origin_s;
  return loads;
}

/// summary.json of an FE run: the mesh, the time step, the damping fit, the border.
nlohmann::json fe_summary(const soil::FeSoilOptions& options, const soil::FeRunResult& result,
                          bool from_rest) {
  nlohmann::json summary;
  summary["elements"] = result.mesh.elements;
  summary["nodes"] = result.mesh.nodes;
  summary["smallest_edge_m"] = result.mesh.smallest_edge_m;
  summary["largest_edge_m"] = result.mesh.largest_edge_m;
  summary["worst_jacobian_ratio"] = result.mesh.worst_jacobian_ratio;
  summary["least_elements_per_wavelength"] = result.mesh.least_elements_per_wavelength;
  summary["least_elements_per_wavelength_near_receivers"] = result.mesh.least_elements_per_wavelength_in_zone;
  summary["geometry"] = options.geometry == soil::FeSoilOptions::Geometry::box          ? "box"
                        : options.geometry == soil::FeSoilOptions::Geometry::hemisphere ? "hemisphere"
                                                                                        : "file";
  summary["time_step_s"] = result.time_step_s;
  summary["stability_limit_s"] = result.stability_limit_s;
  summary["steps"] = result.steps;
  summary["wall_time_s"] = result.wall_s;
  nlohmann::json damping = nlohmann::json::array();
  for (const auto& c : result.rayleigh) {
    damping.push_back(
        {{"a_per_s", c.a_per_s}, {"b_s", c.b_s}, {"worst_zeta_over_beta_deviation", c.worst_ratio}});
  }
  summary["rayleigh_damping_per_layer"] = damping;
  summary["rayleigh_band_hz"] = {0.1 * options.fmax_hz, options.fmax_hz};
  std::string boundary = options.infinite_elements
                             ? "Lysmer-Kuhlemeyer dashpots and condensed infinite elements"
                             : "Lysmer-Kuhlemeyer dashpots";
  if (options.absorbing_layer_thickness_m > 0.0 && options.absorbing_layer_damping_per_s > 0.0) {
    boundary += fmt::format(", an absorbing layer of {} m (a_max {} 1/s)",
                            options.absorbing_layer_thickness_m, options.absorbing_layer_damping_per_s);
  }
  summary["boundary"] =
      boundary + (from_rest ? "; load from rest" : "; loads relative to their first sample");
  return summary;
}

}  // namespace

SoilResponse fe_stage(const Case& c, const SoilLoads& given, const FeStageOptions& options) {
  check_fe_inputs(c, options.who);
  soil::FeSoilOptions fe_options = c.soil_fe;
  if (fe_options.snapshot_interval_s == 0.0)
    fe_options.snapshot_interval_s = options.default_snapshot_interval_s;
  SoilResponse out;
  out.method = "fe";
  out.receivers = c.receivers;
  const soil::FeLoads loads = fe_loads(c, given, out.time_origin_s);
  out.fe = soil::run_fe_soil(
      c.layers, fe_options, loads, c.receivers,
      [](const soil::FeProgress& p) {
        spdlog::info("step {}/{}, t = {:.4f} s, elapsed {:.0f} s, remaining {:.0f} s", p.step, p.steps,
                     p.time_s, p.elapsed_s, p.remaining_s);
      },
      options.volume_snapshot);
  out.dt_s = loads.dt_s;
  out.velocity_m_per_s = out.fe->velocity_m_per_s;
  out.band_limit_hz = soil::load_band_limit_hz(c.soil_fe);
  out.fe_summary = fe_summary(fe_options, *out.fe, loads.from_rest);
  return out;
}

}  // namespace railvib::pipeline
