// The halfspace method of the soil stage (soil_stage.hpp).
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/metrics/third_octave.hpp"
#include "railvib/pipeline/soil_stage.hpp"

namespace railvib::pipeline {

namespace {

/// The frequencies of frf.csv: fmin_hz to `fmax_hz` every df_hz, without 0 Hz (a point load's
/// static response is singular).
std::vector<double> frequency_grid(const HalfspaceBlock& block, double fmax_hz) {
  std::vector<double> frequencies;
  const auto count = static_cast<std::size_t>(std::floor((fmax_hz - block.fmin_hz) / block.df_hz + 1e-9)) + 1;
  for (std::size_t i = 0; i < count; ++i) {
    const double f = block.fmin_hz + static_cast<double>(i) * block.df_hz;
    if (f > 0.0) frequencies.push_back(f);
  }
  return frequencies;
}

/// A receiver at a point load is singular.
void check_point_load_receivers(const Case& c) {
  if (halfspace::surface_load(*c.halfspace).shape != halfspace::SurfaceLoad::Shape::point) return;
  for (const Receiver& r : c.receivers) {
    if (r.x_m == 0.0 && r.y_m == 0.0) {
      throw InvalidInput(
          fmt::format("{}: receiver '{}' is at the point load (x_m = y_m = 0): the response of "
                      "halfspace.load = \"point\" is singular there; use load = \"circle\" or "
                      "move the receiver",
                      c.source, r.name));
    }
  }
}

/// The load histories as the superposition takes them, and the time of their first sample.
std::optional<halfspace::VerticalLoads> vertical_loads(const Case& c, const SoilLoads& given,
                                                       double& time_origin_s) {
  const HalfspaceBlock& block = *c.halfspace;
  if (given.force_history) {
    const CsvTable history = read_csv(c.base_directory / *block.force_history, {"time_s", "force_n"});
    halfspace::VerticalLoads loads;
    loads.start = halfspace::VerticalLoads::Start::from_rest;
    loads.dt_s = uniform_step(history, "time_s");
    loads.centres_m = {Eigen::Vector2d::Zero()};
    loads.forces_n = {history.column("force_n")};
    loads.footprint = halfspace::surface_load(block);
    time_origin_s = history.column("time_s").front();
    return loads;
  }
  if (!given.sleepers) return std::nullopt;
  const SleeperLoads& track = *given.sleepers;
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::preloaded;
  loads.dt_s = track.dt_s;
  for (double x : track.sleeper_x_m) loads.centres_m.emplace_back(x, 0.0);
  loads.forces_n = track.forces_n;
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::rectangle;
  loads.footprint.length_m = block.sleeper_length_m;
  loads.footprint.width_m = block.sleeper_width_m;
  loads.footprint.angle_rad = 0.5 * std::numbers::pi;  // the sleeper's length lies across the track (y)
  time_origin_s = track.time_origin_s;
  return loads;
}

/// The convergence rules for a case: its [halfspace] ceiling and its assessment's bands.
BandConvergenceOptions band_convergence_options(const HalfspaceBlock& block,
                                                const metrics::AssessmentOptions& assessment) {
  BandConvergenceOptions o;
  o.ceiling_hz = block.fmax_ceiling_hz;
  o.first_band_number = assessment.first_band_number();
  o.last_band_number = assessment.last_band_number();
  o.band_method = assessment.band_method;
  return o;
}

/// A warning naming the receivers when the band did not converge below the ceiling.
void warn_if_unconverged(const ConvergedSuperposition& c) {
  if (c.converged) return;
  const BandStep* last = c.sequence.empty() ? nullptr : &c.sequence.back();
  spdlog::warn(
      "the halfspace band did not converge below halfspace.fmax_ceiling_hz = {:.0f} Hz: {} still changed "
      "(last raise: PPV by {:.2f} %, levels by {:.2f} dB); the results are those at {:.0f} Hz: raise "
      "fmax_ceiling_hz (up to the loads' Nyquist frequency) to converge them",
      c.ceiling_hz, fmt::join(c.unconverged_receivers, ", "), last ? 100.0 * last->largest_ppv_change : 0.0,
      last ? last->largest_level_change_db : 0.0, c.band_limit_hz);
}

/// A warning when the loads carry energy above the band limit of the time synthesis.
void warn_if_band_limited(const halfspace::ReceiverVelocities& v, double band_limit_hz) {
  if (v.force_energy_above_band > 1e-3) {
    spdlog::warn(
        "{:.2g} % of the force energy lies above halfspace.fmax_hz = {} Hz and is cut off: the velocities "
        "are "
        "low-pass filtered there and ring at {} Hz, also before the arrivals; raise fmax_hz to keep it",
        100.0 * v.force_energy_above_band, band_limit_hz, band_limit_hz);
  }
}

/// halfspace_frf without its checks.
FrequencyResponse sweep_frequency_response(const Case& c, double fmax_hz, bool components,
                                           const halfspace::WavenumberIntegrationOptions& integration) {
  const halfspace::SurfaceLoad load = halfspace::surface_load(*c.halfspace);
  FrequencyResponse out;
  out.components = components;
  for (const Receiver& r : c.receivers) out.offsets_m.emplace_back(r.x_m, r.y_m);
  out.frequency_hz = frequency_grid(*c.halfspace, fmax_hz);
  std::vector<halfspace::ComplexFrequency> omegas;
  for (double f : out.frequency_hz) omegas.emplace_back(2.0 * std::numbers::pi * f, 0.0);
  const auto start = std::chrono::steady_clock::now();
  out.flexibility_m_per_n = halfspace::frequency_sweep(c.layers, omegas, load, out.offsets_m,
                                                       {true, true, components}, integration);
  spdlog::info("frequency response: {} frequencies up to {:.4g} Hz x {} receivers in {:.2f} s",
               out.frequency_hz.size(), fmax_hz, c.receivers.size(), seconds_since(start));
  return out;
}

}  // namespace

double frequency_response_band_hz(const Case& c) {
  check_halfspace_inputs(c);
  if (!c.halfspace->fmax_auto) return c.halfspace->fmax_hz;
  return metrics::third_octave_band(c.assessment.last_band_number()).upper_hz;
}

FrequencyResponse halfspace_frf(const Case& c, double fmax_hz, bool components,
                                const halfspace::WavenumberIntegrationOptions& integration) {
  check_halfspace_inputs(c);
  check_point_load_receivers(c);
  return sweep_frequency_response(c, fmax_hz, components, integration);
}

SoilResponse halfspace_stage(const Case& c, const SoilLoads& given, const HalfspaceStageOptions& options) {
  // 1. The case's soil, receivers and grid, and the loads, checked before any long computation.
  check_halfspace_inputs(c);
  HalfspaceBlock block = *c.halfspace;
  if (options.automatic_band) block.fmax_auto = true;
  if (given.force_history && !block.force_history) {
    throw InvalidInput(c.source + ": halfspace.force_history is not given: --time needs a force history CSV");
  }
  check_point_load_receivers(c);
  SoilResponse out;
  out.method = "halfspace";
  out.receivers = c.receivers;
  const std::optional<halfspace::VerticalLoads> loads = vertical_loads(c, given, out.time_origin_s);

  // 2. Their superposition at the band limit, fixed or converged. k_max = 4 ω/c_S moves the tram
  // case's velocities by 2e-5 of their peak against 8 ω/c_S at half its cost (docs/theory.md,
  // "The band limit").
  out.convergence_rules = band_convergence_options(block, c.assessment);
  const halfspace::WavenumberIntegrationOptions integration{.kmax_factor = 4.0};
  std::optional<halfspace::ReceiverVelocities> velocities;
  out.band_limit_hz = block.fmax_hz;
  const auto t0 = std::chrono::steady_clock::now();
  if (loads && block.fmax_auto) {
    out.converged = converged_superposition(c.layers, *loads, c.receivers, out.convergence_rules, integration,
                                            options.greens);
    warn_if_unconverged(*out.converged);
    out.band_limit_hz = out.converged->band_limit_hz;
    velocities = out.converged->velocities;
  } else if (loads) {
    velocities = halfspace::receiver_velocities(c.layers, *loads, c.receivers, block.fmax_hz, integration,
                                                options.greens);
    warn_if_band_limited(*velocities, block.fmax_hz);
  } else if (block.fmax_auto) {
    // No superposition to converge: the frequency response covers the assessment's bands.
    out.band_limit_hz = metrics::third_octave_band(out.convergence_rules.last_band_number).upper_hz;
  }
  if (velocities) {
    spdlog::info("{}: {} load histories, {} receivers, {} frequencies up to {:.4g} Hz{} in {:.2f} s",
                 given.force_history ? "time response" : "tram superposition", loads->forces_n.size(),
                 c.receivers.size(), velocities->frequencies, out.band_limit_hz,
                 out.converged ? (out.converged->converged ? " (converged)" : " (NOT converged)") : "",
                 seconds_since(t0));
    out.dt_s = velocities->dt_s;
    out.velocity_m_per_s = std::move(velocities->velocity_m_per_s);
  }
  // 3. The frequency response over the same band.
  if (options.frequency_response) {
    out.frf =
        sweep_frequency_response(c, out.band_limit_hz, options.components,
                                 block.fmax_auto ? integration : halfspace::WavenumberIntegrationOptions{});
  }
  return out;
}

}  // namespace railvib::pipeline
