#include "commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "default_case.hpp"
#include "git_revision.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/metrics/assessment_options.hpp"
#include "railvib/metrics/third_octave.hpp"
#include "railvib/pipeline/converged_superposition.hpp"
#include "railvib/soil/fe_simulation.hpp"
#include "railvib/validation/domain_size_study.hpp"
#include "railvib/vehicle_track/case_blocks.hpp"
#include "railvib/vehicle_track/contact.hpp"
#include "railvib/vehicle_track/receptance.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"
#include "railvib/vehicle_track/vehicle.hpp"
#include "whole_case.hpp"

namespace railvib::app {

namespace vt = railvib::vehicle_track;

namespace {

/// Top-level blocks of the shared soil part of a case (read by `check`, skipped by `track`).
constexpr const char* kSoilBlocks[] = {"soil",        "receivers",   "halfspace", "soil_fe",
                                       "domain_size", "calibration", "assessment"};

CaseDocument load_case(const std::string& case_file) {
  if (case_file.empty()) {
    spdlog::info("no case file given: using the embedded Brussels T2000 case");
    return CaseDocument::parse_string(kDefaultCase, kDefaultCaseName);
  }
  return CaseDocument::parse_file(case_file);
}

/// Reads the vehicle–track blocks; the soil blocks are left for the commands that use them.
vt::TrackCase read_track_blocks(CaseDocument& document) {
  CaseTable root = document.root();
  vt::TrackCase c = vt::read_track_case(document, root);
  for (const char* block : kSoilBlocks) root.skip(block);
  root.reject_unknown_keys();
  document.throw_if_errors();
  return c;
}

void print_derived(const vt::TrackCase& c, const std::vector<SoilLayer>& layers,
                   const std::vector<Receiver>& receivers) {
  const auto loads = vt::static_wheel_loads_n(c.vehicle);
  const auto modes = vt::vehicle_modes_hz(c.vehicle);
  const double ei = c.track.rail_youngs_modulus_pa * c.track.rail_second_moment_m4;
  const double d = c.track.sleeper_spacing_m;
  const double pinned_pinned_hz = c.track.pinned_pinned_rad_per_s() / (2 * std::numbers::pi);
  const double kp = c.track.railpad_stiffness_n_per_m, kb = c.track.ballast_stiffness_n_per_m;
  const double foundation = kp * kb / (kp + kb) / d;  // Winkler modulus [N/m²]
  const double beta = std::pow(foundation / (4.0 * ei), 0.25);
  std::array<double, 2> k_h{};
  for (int w = 0; w < 2; ++w) k_h[w] = vt::WheelRailContact(c.contact, loads[w]).linear_stiffness_n_per_m();
  const auto contact_modes = vt::vehicle_modes_on_contact_springs_hz(c.vehicle, k_h);
  std::printf("case: %s\n", c.title.c_str());
  std::printf("vehicle (one rail of the symmetric model)\n");
  std::printf("  static wheel load            front %.1f N, rear %.1f N\n", loads[0], loads[1]);
  std::printf("  linearised contact k_H       front %.4g N/m, rear %.4g N/m\n", k_h[0], k_h[1]);
  std::printf("  modes, wheels held           %s Hz (bounce, bogie bounce, pitch)\n",
              fmt::format("{:.3f}", fmt::join(modes, ", ")).c_str());
  std::printf("  modes, wheels on k_H         %s Hz\n",
              fmt::format("{:.2f}", fmt::join(contact_modes, ", ")).c_str());
  if (c.vehicle.speed_m_per_s > 0.0 && c.defect.kind != vt::DefectKind::none) {
    const double t1 = (c.defect.x_m - c.vehicle.front_axle_start_x_m) / c.vehicle.speed_m_per_s;
    std::printf("  wheels on the defect         front %.4f s, rear %.4f s\n", t1,
                t1 + c.vehicle.wheelbase_m / c.vehicle.speed_m_per_s);
  }
  std::printf("track\n");
  std::printf("  rail                         x = %.3f m to %.3f m, %d elements, %d DOFs\n",
              c.track.sleeper_x_m(0), c.track.sleeper_x_m(c.track.sleeper_count - 1),
              (c.track.sleeper_count - 1) * c.track.elements_per_span,
              2 * ((c.track.sleeper_count - 1) * c.track.elements_per_span + 1) + c.track.sleeper_count);
  std::printf("  static stiffness             %.4g N/m above a sleeper, %.4g N/m at mid-span\n",
              vt::static_track_stiffness_n_per_m(c.track, vt::ReceptancePosition::sleeper),
              vt::static_track_stiffness_n_per_m(c.track, vt::ReceptancePosition::midspan));
  std::printf("  pinned-pinned frequency      %.1f Hz\n", pinned_pinned_hz);
  std::printf("  Winkler beta, 1/beta         %.4f 1/m, %.3f m\n", beta, 1.0 / beta);
  if (c.vehicle.speed_m_per_s > 0.0) {
    std::printf("  sleeper-passing frequency    %.2f Hz\n", c.vehicle.speed_m_per_s / d);
  }
  for (std::size_t i = 0; i < layers.size(); ++i) {
    std::printf("soil layer %zu                   %s: c_P %.1f m/s, c_S %.1f m/s\n", i,
                std::isfinite(layers[i].thickness_m) ? fmt::format("{} m", layers[i].thickness_m).c_str()
                                                     : "halfspace",
                layers[i].compression_wave_speed_m_per_s(), layers[i].shear_wave_speed_m_per_s());
  }
  for (const auto& r : receivers) {
    std::printf("receiver %-8s              (%.2f, %.2f, %.2f) m\n", r.name.c_str(), r.x_m, r.y_m, r.z_m);
  }
}

void check_frequency_grid(double fmin, double fmax, double df) {
  if (!(fmin >= 0.0) || !std::isfinite(fmin))
    throw InvalidInput(fmt::format("--fmin = {}: must be >= 0 Hz", fmin));
  if (!(df > 0.0) || !std::isfinite(df)) throw InvalidInput(fmt::format("--df = {}: must be > 0 Hz", df));
  if (!(fmax > fmin) || !std::isfinite(fmax)) {
    throw InvalidInput(fmt::format("--fmax = {}: must be > fmin = {} Hz", fmax, fmin));
  }
  if ((fmax - fmin) / df > 1e6)
    throw InvalidInput(fmt::format("--df = {}: gives more than 10^6 frequencies", df));
}

/// Top-level blocks of the vehicle–track part of a case (skipped by `halfspace`).
constexpr const char* kTrackBlocks[] = {"title",  "vehicle",    "track",     "contact",
                                        "defect", "simulation", "receptance"};

/// Writes receivers.csv: time_s,<name>_vx_m_per_s,<name>_vy_m_per_s,<name>_vz_m_per_s,...
void write_receivers_csv(std::ostream& o, const std::vector<Receiver>& receivers,
                         const halfspace::ReceiverVelocities& v, double time_origin_s) {
  std::vector<std::string> header{"time_s"};
  std::vector<const std::vector<double>*> columns;
  std::vector<double> time(v.velocity_m_per_s.front()[0].size());
  for (std::size_t i = 0; i < time.size(); ++i) time[i] = time_origin_s + static_cast<double>(i) * v.dt_s;
  columns.push_back(&time);
  for (std::size_t j = 0; j < receivers.size(); ++j) {
    for (int c = 0; c < 3; ++c) {
      header.push_back(receivers[j].name + "_v" + "xyz"[c] + "_m_per_s");
      columns.push_back(&v.velocity_m_per_s[j][static_cast<std::size_t>(c)]);
    }
  }
  write_csv(o, header, columns);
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

/// Uniform sampling interval of a time column; InvalidInput naming the file and line otherwise.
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

/// The sleeper forces of a `railvib track` run (sleepers.csv, sleeper_forces.csv).
struct TrackLoads {
  double dt_s = 0.0, time_origin_s = 0.0;
  std::vector<double> sleeper_x_m;
  std::vector<std::vector<double>> forces_n;
};

TrackLoads read_track_loads(const std::filesystem::path& dir) {
  const CsvTable sleepers = read_csv(dir / "sleepers.csv", {"index", "x_m"});
  const CsvTable forces = read_csv(dir / "sleeper_forces.csv", {"time_s"});
  TrackLoads loads;
  loads.dt_s = uniform_step(forces, "time_s");
  loads.time_origin_s = forces.column("time_s").front();
  loads.sleeper_x_m = sleepers.column("x_m");
  for (std::size_t s = 0; s < loads.sleeper_x_m.size(); ++s) {
    loads.forces_n.push_back(forces.column(fmt::format("s{:03d}_n", s)));
  }
  return loads;
}

/// Removes the snapshot files of an earlier run in `dir` that this run did not write: surface
/// and volume VTU files numbered from `surface_count` (`volume_count`) on, and a collection
/// file without snapshots.
void remove_stale_snapshots(const std::filesystem::path& dir, std::size_t surface_count,
                            std::size_t volume_count) {
  for (const auto& [prefix, count] :
       {std::pair<std::string, std::size_t>{"surface", surface_count}, {"volume", volume_count}}) {
    if (count == 0) std::filesystem::remove(dir / (prefix + ".pvd"));
    for (std::size_t i = count;; ++i) {
      if (!std::filesystem::remove(dir / fmt::format("{}_{:05d}.vtu", prefix, i))) break;
    }
  }
}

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

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string case_text_or_default(const std::string& case_file) {
  return case_file.empty() ? std::string(kDefaultCase) : read_text_file(case_file);
}

void skip_case_blocks(CaseTable& root) {
  for (const char* b : kTrackBlocks) root.skip(b);
  for (const char* b : kSoilBlocks) root.skip(b);
}

namespace {

/// What `halfspace` needs of a case: soil, surface receivers, the [halfspace] grid and a damped
/// soil (the frequency response of an undamped one is singular on the real axis).
void check_halfspace_inputs(const std::vector<SoilLayer>& layers, const std::vector<Receiver>& receivers,
                            const std::optional<HalfspaceBlock>& block, const std::string& source) {
  if (layers.empty()) throw InvalidInput(source + ": [[soil.layers]] is missing: `halfspace` needs the soil");
  if (receivers.empty())
    throw InvalidInput(source + ": [[receivers]] is missing: `halfspace` needs receivers");
  if (!block)
    throw InvalidInput(source + ": [halfspace] is missing: `halfspace` needs its frequency grid and load");
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (!(layers[i].damping_ratio > 0.0)) {
      throw InvalidInput(fmt::format(
          "{}: soil.layers[{}].damping_ratio = 0: the frequency response of an undamped soil is singular on "
          "the real frequency axis (surface-wave poles); give damping_ratio >= 1e-4",
          source, i));
    }
  }
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].damping_ratio < 1e-4) {
      spdlog::warn(
          "{}: soil.layers[{}].damping_ratio = {}: below 1e-4 the surface-wave poles lie so close to "
          "the real wavenumber axis that the integration needs many more panels (max_panels) and "
          "the far field is dominated by barely attenuated waves",
          source, i, layers[i].damping_ratio);
    }
  }
  for (const Receiver& r : receivers) {
    if (r.z_m != 0.0) {
      throw InvalidInput(
          fmt::format("{}: receiver '{}': z_m = {}: the halfspace method gives the surface motion "
                      "only (z_m = 0)",
                      source, r.name, r.z_m));
    }
  }
}

}  // namespace

WholeCase read_whole_case(const std::string& case_file) {
  CaseDocument document = load_case(case_file);
  CaseTable root = document.root();
  WholeCase c;
  c.source = document.source_name();
  c.track = vt::read_track_case(document, root);
  c.layers = read_soil_layers(root);
  c.receivers = read_receivers(root);
  c.halfspace = read_halfspace_block(root);
  c.soil_fe = soil::read_soil_fe_block(root, document.base_directory());
  validation::DomainSizeStudySpec domain_size;
  validation::read_domain_size_block(root, false, domain_size);
  (void)metrics::read_assessment_block(root);  // checked here; read by `assess` and `simulate`
  root.skip("calibration");                    // the record of a railvib calibrate run
  root.reject_unknown_keys();
  document.throw_if_errors();
  return c;
}

void check_soil_method_inputs(const WholeCase& c, const std::string& method) {
  if (method == "halfspace") {
    check_halfspace_inputs(c.layers, c.receivers, c.halfspace, c.source);
    return;
  }
  if (c.layers.empty())
    throw InvalidInput(c.source + ": [[soil.layers]] is missing: the FE soil needs the soil");
  if (c.receivers.empty())
    throw InvalidInput(c.source + ": [[receivers]] is missing: the FE soil needs receivers");
}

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

/// frf.csv (and frf_matrix.csv) of the [halfspace] load at the origin.
void add_frequency_response(StagedOutput& out, const std::vector<SoilLayer>& layers,
                            const std::vector<Receiver>& receivers, const HalfspaceBlock& block,
                            double fmax_hz, bool components,
                            const halfspace::WavenumberIntegrationOptions& integration) {
  const halfspace::SurfaceLoad load = halfspace::surface_load(block);
  std::vector<Eigen::Vector2d> offsets;
  for (const Receiver& r : receivers) offsets.emplace_back(r.x_m, r.y_m);
  const std::vector<double> frequencies = frequency_grid(block, fmax_hz);
  std::vector<halfspace::ComplexFrequency> omegas;
  for (double f : frequencies) omegas.emplace_back(2.0 * std::numbers::pi * f, 0.0);
  const auto start = std::chrono::steady_clock::now();
  const auto sweep =
      halfspace::frequency_sweep(layers, omegas, load, offsets, {true, true, components}, integration);
  out.add("frf.csv", [&, sweep](std::ostream& o) {
    o << "frequency_hz,receiver,r_m,uz_re_m_per_n,uz_im_m_per_n,ur_re_m_per_n,ur_im_m_per_n\n";
    for (std::size_t k = 0; k < frequencies.size(); ++k) {
      for (std::size_t j = 0; j < receivers.size(); ++j) {
        const double r = offsets[j].norm();
        const auto& f = sweep[k][j];
        // Radial: the horizontal displacement along the offset, positive away from the load.
        const std::complex<double> ur =
            r > 0.0 ? (f(0, 2) * offsets[j].x() + f(1, 2) * offsets[j].y()) / r : std::complex<double>(0.0);
        o << fmt::format("{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", frequencies[k],
                         receivers[j].name, r, f(2, 2).real(), f(2, 2).imag(), ur.real(), ur.imag());
      }
    }
  });
  if (components) {
    // The full 3×3 flexibility in the case's axes (x along, y across, z up): loads and
    // displacements along x, y, z; the soil's z-down entries change sign where one index is z.
    out.add("frf_matrix.csv", [&, sweep](std::ostream& o) {
      o << "frequency_hz,receiver,r_m";
      const char* axis = "xyz";
      for (int load_axis = 0; load_axis < 3; ++load_axis) {
        for (int u = 0; u < 3; ++u) {
          o << fmt::format(",u{0}_f{1}_re_m_per_n,u{0}_f{1}_im_m_per_n", axis[u], axis[load_axis]);
        }
      }
      o << "\n";
      for (std::size_t k = 0; k < frequencies.size(); ++k) {
        for (std::size_t j = 0; j < receivers.size(); ++j) {
          o << fmt::format("{:.10g},{},{:.10g}", frequencies[k], receivers[j].name, offsets[j].norm());
          for (int load_axis = 0; load_axis < 3; ++load_axis) {
            for (int u = 0; u < 3; ++u) {
              const double sign = ((u == 2) != (load_axis == 2)) ? -1.0 : 1.0;
              const std::complex<double> v = sign * sweep[k][j](u, load_axis);
              o << fmt::format(",{:.10g},{:.10g}", v.real() + 0.0, v.imag() + 0.0);  // no "-0"
            }
          }
          o << "\n";
        }
      }
    });
  }
  spdlog::info("frequency response: {} frequencies up to {:.4g} Hz x {} receivers in {:.2f} s",
               frequencies.size(), fmax_hz, receivers.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

/// The load histories of `--time` (the case's force history, from rest) or `--loads` (the sleeper
/// forces of a `railvib track` run, preloaded), read and checked before any long computation.
std::optional<halfspace::VerticalLoads> read_load_histories(const HalfspaceArgs& args,
                                                            const HalfspaceBlock& block,
                                                            double& time_origin_s) {
  if (args.time) {
    const std::filesystem::path case_dir = args.case_file.empty()
                                               ? std::filesystem::current_path()
                                               : std::filesystem::path(args.case_file).parent_path();
    const CsvTable history = read_csv(case_dir / *block.force_history, {"time_s", "force_n"});
    halfspace::VerticalLoads loads;
    loads.start = halfspace::VerticalLoads::Start::from_rest;
    loads.dt_s = uniform_step(history, "time_s");
    loads.centres_m = {Eigen::Vector2d::Zero()};
    loads.forces_n = {history.column("force_n")};
    loads.footprint = halfspace::surface_load(block);
    time_origin_s = history.column("time_s").front();
    return loads;
  }
  if (args.loads_dir.empty()) return std::nullopt;
  const TrackLoads track = read_track_loads(args.loads_dir);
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

/// convergence.json: the band limits tried, each receiver's PPV at each, the changes, the verdict.
nlohmann::json convergence_json(const pipeline::ConvergedSuperposition& c,
                                const std::vector<Receiver>& receivers,
                                const pipeline::BandConvergenceOptions& o) {
  nlohmann::json sequence = nlohmann::json::array();
  for (const auto& step : c.sequence) {
    nlohmann::json ppv = nlohmann::json::object();
    for (std::size_t j = 0; j < receivers.size(); ++j) ppv[receivers[j].name] = step.ppv_m_per_s[j];
    sequence.push_back({{"band_limit_hz", step.band_limit_hz},
                        {"ppv_m_per_s", ppv},
                        {"largest_ppv_change", step.largest_ppv_change},
                        {"largest_ppv_change_receiver", step.largest_ppv_change_receiver},
                        {"largest_level_change_db", step.largest_level_change_db},
                        {"largest_level_change_at", step.largest_level_change_at},
                        {"wall_time_s", step.wall_time_s}});
  }
  return {{"band_limit_hz", c.band_limit_hz},
          {"converged", c.converged},
          {"unconverged_receivers", c.unconverged_receivers},
          {"ceiling_hz", c.ceiling_hz},
          {"rule",
           {{"ppv_tolerance", o.ppv_tolerance},
            {"level_tolerance_db", o.level_tolerance_db},
            {"raise_factor", o.raise_factor},
            {"bands_hz",
             {metrics::third_octave_band(o.first_band_number).nominal_label,
              metrics::third_octave_band(o.last_band_number).nominal_label}},
            {"band_method", metrics::to_string(o.band_method)},
            {"judged_energy_share", o.judged_energy_share}}},
          {"sequence", sequence}};
}

/// The convergence rules for a case: its [halfspace] ceiling and its assessment's bands.
pipeline::BandConvergenceOptions band_convergence_options(const HalfspaceBlock& block,
                                                          const metrics::AssessmentOptions& assessment) {
  pipeline::BandConvergenceOptions o;
  o.ceiling_hz = block.fmax_ceiling_hz;
  o.first_band_number = assessment.first_band_number();
  o.last_band_number = assessment.last_band_number();
  o.band_method = assessment.band_method;
  return o;
}

/// A warning naming the receivers when the band did not converge below the ceiling.
void warn_if_unconverged(const pipeline::ConvergedSuperposition& c) {
  if (c.converged) return;
  const pipeline::BandStep* last = c.sequence.empty() ? nullptr : &c.sequence.back();
  spdlog::warn(
      "the halfspace band did not converge below halfspace.fmax_ceiling_hz = {:.0f} Hz: {} still changed "
      "(last raise: PPV by {:.2f} %, levels by {:.2f} dB); the results are those at {:.0f} Hz: raise "
      "fmax_ceiling_hz (up to the loads' Nyquist frequency) to converge them",
      c.ceiling_hz, fmt::join(c.unconverged_receivers, ", "), last ? 100.0 * last->largest_ppv_change : 0.0,
      last ? last->largest_level_change_db : 0.0, c.band_limit_hz);
}

}  // namespace

int run_halfspace(const HalfspaceArgs& args) {
  // 1. The case: soil, receivers, [halfspace]; the assessment's bands when the band is automatic.
  CaseDocument document = load_case(args.case_file);
  CaseTable root = document.root();
  const auto layers = read_soil_layers(root);
  const auto receivers = read_receivers(root);
  auto block = read_halfspace_block(root);
  const metrics::AssessmentOptions assessment = metrics::read_assessment_block(root);
  if (block && args.automatic_band) block->fmax_auto = true;
  for (const char* b : kTrackBlocks) root.skip(b);
  root.skip("soil_fe");
  root.skip("domain_size");
  root.skip("calibration");
  root.reject_unknown_keys();
  document.throw_if_errors();
  const std::string source = document.source_name();
  check_halfspace_inputs(layers, receivers, block, source);
  if (args.time && !block->force_history) {
    throw InvalidInput(source + ": halfspace.force_history is not given: --time needs a force history CSV");
  }
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec)
    throw InvalidInput(
        fmt::format("--out = \"{}\": cannot create the folder: {}", args.out_dir, ec.message()));
  if (halfspace::surface_load(*block).shape == halfspace::SurfaceLoad::Shape::point) {
    for (const Receiver& r : receivers) {
      if (r.x_m == 0.0 && r.y_m == 0.0) {
        throw InvalidInput(
            fmt::format("{}: receiver '{}' is at the point load (x_m = y_m = 0): the response of "
                        "halfspace.load = \"point\" is singular there; use load = \"circle\" or "
                        "move the receiver",
                        source, r.name));
      }
    }
  }

  // 2. The load histories, and their superposition at the band limit (fixed or converged).
  double time_origin_s = 0.0;
  const std::optional<halfspace::VerticalLoads> loads = read_load_histories(args, *block, time_origin_s);
  const pipeline::BandConvergenceOptions convergence_rules = band_convergence_options(*block, assessment);
  // k_max = 4 ω/c_S moves the tram case's velocities by 2e-5 of their peak against 8 ω/c_S at
  // half its cost (docs/theory.md, "The band limit").
  const halfspace::WavenumberIntegrationOptions integration{.kmax_factor = 4.0};
  std::optional<halfspace::ReceiverVelocities> velocities;
  std::optional<pipeline::ConvergedSuperposition> converged;
  double band_limit_hz = block->fmax_hz;
  const auto t0 = std::chrono::steady_clock::now();
  if (loads && block->fmax_auto) {
    converged = pipeline::converged_superposition(layers, *loads, receivers, convergence_rules, integration);
    warn_if_unconverged(*converged);
    band_limit_hz = converged->band_limit_hz;
    velocities = converged->velocities;
  } else if (loads) {
    velocities = halfspace::receiver_velocities(layers, *loads, receivers, block->fmax_hz, integration);
    warn_if_band_limited(*velocities, block->fmax_hz);
  } else if (block->fmax_auto) {
    // No superposition to converge: the frequency response covers the assessment's bands.
    band_limit_hz = metrics::third_octave_band(convergence_rules.last_band_number).upper_hz;
  }
  if (velocities) {
    spdlog::info("{}: {} load histories, {} receivers, {} frequencies up to {:.4g} Hz{} in {:.2f} s",
                 args.time ? "time response" : "tram superposition", loads->forces_n.size(), receivers.size(),
                 velocities->frequencies, band_limit_hz,
                 converged ? (converged->converged ? " (converged)" : " (NOT converged)") : "",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

  // 3. The outputs, written together: frf.csv over the same band, receivers.csv, convergence.json.
  StagedOutput out(args.out_dir);
  add_frequency_response(out, layers, receivers, *block, band_limit_hz, args.components,
                         block->fmax_auto ? integration : halfspace::WavenumberIntegrationOptions{});
  if (velocities) {
    out.add("receivers.csv",
            [&](std::ostream& o) { write_receivers_csv(o, receivers, *velocities, time_origin_s); });
  }
  if (converged) {
    out.add("convergence.json", [&](std::ostream& o) {
      o << convergence_json(*converged, receivers, convergence_rules).dump(2) << '\n';
    });
  }
  out.commit();
  spdlog::info("wrote frf.csv{}{}{} in {}", args.components ? ", frf_matrix.csv" : "",
               velocities ? ", receivers.csv" : "", converged ? ", convergence.json" : "", args.out_dir);
  return 0;
}

int run_soil(const SoilArgs& args) {
  CaseDocument document = load_case(args.case_file);
  CaseTable root = document.root();
  const auto layers = read_soil_layers(root);
  const auto receivers = read_receivers(root);
  const auto block = read_halfspace_block(root);
  soil::FeSoilOptions options = soil::read_soil_fe_block(root, document.base_directory());
  if (options.snapshot_interval_s == 0.0) options.snapshot_interval_s = args.default_snapshot_interval_s;
  for (const char* b : kTrackBlocks) root.skip(b);
  root.skip("domain_size");
  root.skip("calibration");
  root.skip("assessment");
  root.reject_unknown_keys();
  document.throw_if_errors();
  const std::string source = document.source_name();
  if (layers.empty()) throw InvalidInput(source + ": [[soil.layers]] is missing: `soil` needs the soil");
  if (receivers.empty()) throw InvalidInput(source + ": [[receivers]] is missing: `soil` needs receivers");
  if (args.loads_dir.empty() && !args.time) {
    throw InvalidInput("soil: give --loads DIR (a `railvib track` output) or --time (the [halfspace] load)");
  }
  // The loads are read and checked before the long run.
  soil::FeLoads loads;
  double time_origin_s = 0.0;
  const HalfspaceBlock footprint_source = block.value_or(HalfspaceBlock{});
  if (args.time) {
    if (!block || !block->force_history) {
      throw InvalidInput(source + ": halfspace.force_history is not given: --time needs a force history CSV");
    }
    const CsvTable history =
        read_csv(document.base_directory() / *block->force_history, {"time_s", "force_n"});
    loads.from_rest = true;
    loads.dt_s = uniform_step(history, "time_s");
    loads.forces_n = {history.column("force_n")};
    loads.footprints = {validation_footprint(*block)};
    time_origin_s = history.column("time_s").front();
  } else {
    const TrackLoads track = read_track_loads(args.loads_dir);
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
  }
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) {
    throw InvalidInput(
        fmt::format("--out = \"{}\": cannot create the folder: {}", args.out_dir, ec.message()));
  }
  // Every file is staged under a temporary name and renamed only when the run has succeeded.
  StagedOutput out(args.out_dir);
  std::vector<double> volume_times;
  std::vector<std::string> volume_files;
  const soil::VolumeSnapshotSink write_volume = [&](const soil::Mesh& mesh, double t,
                                                    const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
    volume_files.push_back(fmt::format("volume_{:05d}.vtu", volume_files.size()));
    volume_times.push_back(t);
    out.add(volume_files.back(), [&](std::ostream& o) { soil::write_volume_vtu(o, mesh, u, v, t); });
  };
  const auto result = soil::run_fe_soil(
      layers, options, loads, receivers,
      [](const soil::FeProgress& p) {
        spdlog::info("step {}/{}, t = {:.4f} s, elapsed {:.0f} s, remaining {:.0f} s", p.step, p.steps,
                     p.time_s, p.elapsed_s, p.remaining_s);
      },
      write_volume);
  if (!volume_files.empty()) {
    out.add("volume.pvd", [&](std::ostream& o) { soil::write_pvd(o, volume_times, volume_files); });
  }
  halfspace::ReceiverVelocities v;
  v.dt_s = loads.dt_s;
  v.velocity_m_per_s = result.velocity_m_per_s;
  out.add("receivers.csv", [&](std::ostream& o) { write_receivers_csv(o, receivers, v, time_origin_s); });
  // Displacement and acceleration in the same layout, with their own unit suffixes.
  std::vector<double> record_time(result.time_s.size());
  for (std::size_t i = 0; i < record_time.size(); ++i) record_time[i] = time_origin_s + result.time_s[i];
  auto write_field = [&](std::ostream& o, const std::vector<std::array<std::vector<double>, 3>>& field,
                         const char* symbol, const char* unit) {
    std::vector<std::string> header{"time_s"};
    std::vector<const std::vector<double>*> columns{&record_time};
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      for (std::size_t c = 0; c < 3; ++c) {
        header.push_back(fmt::format("{}_{}{}_{}", receivers[j].name, symbol, "xyz"[c], unit));
        columns.push_back(&field[j][c]);
      }
    }
    write_csv(o, header, columns);
  };
  out.add("receivers_displacement.csv",
          [&](std::ostream& o) { write_field(o, result.displacement_m, "u", "m"); });
  out.add("receivers_acceleration.csv",
          [&](std::ostream& o) { write_field(o, result.acceleration_m_per_s2, "a", "m_per_s2"); });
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
      boundary + (loads.from_rest ? "; load from rest" : "; loads relative to their first sample");
  out.add("summary.json", [&](std::ostream& o) { o << summary.dump(2) << "\n"; });
  if (!result.snapshots.empty()) {
    std::vector<double> times;
    std::vector<std::string> files;
    for (std::size_t i = 0; i < result.snapshots.size(); ++i) {
      files.push_back(fmt::format("surface_{:05d}.vtu", i));
      times.push_back(result.snapshots[i].time_s);
      out.add(files.back(),
              [&, i](std::ostream& o) { soil::write_surface_vtu(o, result.mesh_used, result.snapshots[i]); });
    }
    out.add("surface.pvd", [&](std::ostream& o) { soil::write_pvd(o, times, files); });
  }
  out.commit();
  remove_stale_snapshots(args.out_dir, result.snapshots.size(), volume_files.size());
  spdlog::info(
      "FE soil: {} elements, {} nodes, dt {:.3g} s, {} steps in {:.1f} s; wrote receivers.csv, "
      "summary.json in {}",
      result.mesh.elements, result.mesh.nodes, result.time_step_s, result.steps, result.wall_s, args.out_dir);
  return 0;
}

int run_check(const CheckArgs& args) {
  if (args.print_template) {
    if (!args.case_file.empty()) {
      throw InvalidInput(fmt::format("check --template takes no CASE (got \"{}\")", args.case_file));
    }
    std::fputs(kDefaultCase, stdout);
    return 0;
  }
  const WholeCase c = read_whole_case(args.case_file);
  print_derived(c.track, c.layers, c.receivers);
  std::printf("%s: valid\n", c.source.c_str());
  return 0;
}

int run_track(const TrackArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  CaseDocument document = load_case(args.case_file);
  const vt::TrackCase c = read_track_blocks(document);
  // Refuse an unusable output folder before the simulation, not after it.
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec || !std::filesystem::is_directory(args.out_dir)) {
    throw InvalidInput(fmt::format("--out = \"{}\": cannot create the output folder{}", args.out_dir,
                                   ec ? ": " + ec.message() : std::string()));
  }
  spdlog::info("vehicle-track: {} sleepers, {} s at {:.3f} m/s, {} contact, defect '{}'",
               c.track.sleeper_count, c.integration.duration_s, c.vehicle.speed_m_per_s,
               vt::to_string(c.contact.law), vt::to_string(c.defect.kind));
  vt::TrackResult result;
  try {
    result = vt::simulate_track(c);
  } catch (const InvalidInput& e) {
    throw InvalidInput(fmt::format("{}: {}", document.source_name(), e.what()));
  }
  spdlog::info("integration: {}", result.integration.brief_report());
  const auto& s = result.summary;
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
  vt::RunInfo run;
  run.program_version = RAILVIB_VERSION;
  run.git_revision = kGitRevision;
  run.command = "railvib track";
  run.case_source = document.source_name();
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  vt::write_track_outputs(result, c, run, args.out_dir);
  spdlog::info("peak contact force: front {:.1f} N, rear {:.1f} N (static {:.1f} N, {:.1f} N)",
               s.peak_contact_force_n[0], s.peak_contact_force_n[1], s.static_wheel_load_n[0],
               s.static_wheel_load_n[1]);
  spdlog::info("peak sleeper force: {:.1f} N at sleeper {}", s.peak_sleeper_force_n, s.peak_sleeper_index);
  spdlog::info("wrote sleeper_forces.csv, sleepers.csv, vehicle.csv, summary.json, run.json in {}",
               args.out_dir);
  return 0;
}

int run_receptance(const ReceptanceArgs& args) {
  CaseDocument document = load_case(args.case_file);
  vt::TrackCase c = read_track_blocks(document);
  vt::ReceptanceOptions r = c.receptance;
  if (args.position) {
    if (*args.position == "midspan") {
      r.position = vt::ReceptancePosition::midspan;
    } else if (*args.position == "sleeper") {
      r.position = vt::ReceptancePosition::sleeper;
    } else {
      throw InvalidInput(
          fmt::format("--position = \"{}\": must be \"midspan\" or \"sleeper\"", *args.position));
    }
  }
  r.fmin_hz = args.fmin_hz.value_or(r.fmin_hz);
  r.fmax_hz = args.fmax_hz.value_or(r.fmax_hz);
  r.df_hz = args.df_hz.value_or(r.df_hz);
  check_frequency_grid(r.fmin_hz, r.fmax_hz, r.df_hz);
  const auto samples = vt::track_receptance(c.track, r.position, r.fmin_hz, r.fmax_hz, r.df_hz);
  std::vector<double> f, re, im;
  for (const auto& s : samples) {
    f.push_back(s.frequency_hz);
    re.push_back(s.receptance_m_per_n.real());
    im.push_back(s.receptance_m_per_n.imag());
  }
  write_file_atomically(args.out_file, [&](std::ostream& o) {
    write_csv(o, {"frequency_hz", "receptance_re_m_per_n", "receptance_im_m_per_n"}, {&f, &re, &im});
  });
  spdlog::info("receptance at {} ({} frequencies, {} to {} Hz) written to {}", vt::to_string(r.position),
               samples.size(), r.fmin_hz, r.fmax_hz, args.out_file);
  return 0;
}

}  // namespace railvib::app
