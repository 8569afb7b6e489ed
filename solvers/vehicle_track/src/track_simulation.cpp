#include "railvib/vehicle_track/track_simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/vehicle_track/coupled_system.hpp"
#include "railvib/vehicle_track/vehicle.hpp"

namespace railvib::vehicle_track {

namespace {

/// Rail-end deflection over peak rail deflection for one static solution.
double end_ratio(const CoupledSystem& system, const Eigen::VectorXd& q) {
  const TrackStructure& track = system.track();
  double peak = 0.0;
  for (int j = 0; j < track.rail_node_count(); ++j) {
    peak = std::max(peak, std::abs(q[TrackStructure::rail_deflection_dof(j)]));
  }
  const double ends = std::max(std::abs(q[TrackStructure::rail_deflection_dof(0)]),
                               std::abs(q[TrackStructure::rail_deflection_dof(track.rail_node_count() - 1)]));
  return peak > 0.0 ? ends / peak : 0.0;
}

/// The worst end ratio with the vehicle at its first and last positions.
double end_deflection_ratio(const CoupledSystem& system, double duration_s) {
  return std::max(end_ratio(system, system.static_equilibrium(0.0)),
                  end_ratio(system, system.static_equilibrium(duration_s)));
}

}  // namespace

double end_deflection_ratio(const TrackCase& c) {
  return end_deflection_ratio(CoupledSystem(c), c.integration.duration_s);
}

TrackResult simulate_track(const TrackCase& c) {
  const CoupledSystem system(c);
  TrackResult r;
  TrackSummary& s = r.summary;
  const TrackStructure& track = system.track();
  const int sleepers = c.track.sleeper_count;

  s.end_deflection_ratio = end_deflection_ratio(system, c.integration.duration_s);
  constexpr double kEndRatioLimit = 1e-2;
  if (s.end_deflection_ratio > kEndRatioLimit) {
    throw InvalidInput(
        fmt::format("'track.sleeper_count' = {}: the static rail deflection at the rail ends is {:.2g} of "
                    "its peak (must be <= {:g}): the ends would disturb the result; add sleepers",
                    sleepers, s.end_deflection_ratio, kEndRatioLimit));
  }

  s.vehicle_modes_hz = vehicle_modes_hz(c.vehicle);
  s.static_wheel_load_n = system.static_wheel_loads_n();
  for (int w = 0; w < 2; ++w) {
    s.contact_stiffness_n_per_m[w] = system.contact_laws()[w].linear_stiffness_n_per_m();
    s.defect_times_s[w] = c.vehicle.speed_m_per_s > 0.0
                              ? (c.defect.x_m - system.wheel_x_m(w, 0.0)) / c.vehicle.speed_m_per_s
                              : std::numeric_limits<double>::infinity();
    s.peak_contact_force_n[w] = -std::numeric_limits<double>::infinity();
    s.min_contact_force_n[w] = std::numeric_limits<double>::infinity();
  }
  s.vehicle_modes_on_contact_springs_hz =
      vehicle_modes_on_contact_springs_hz(c.vehicle, s.contact_stiffness_n_per_m);
  s.static_vehicle_load_n =
      c.vehicle.gravity_m_per_s2 *
      (c.vehicle.carbody_mass_kg + c.vehicle.bogie_mass_kg + c.vehicle.front_axle_mass_kg +
       c.vehicle.rear_axle_mass_kg + c.vehicle.motor_mass_kg);
  for (int k = 0; k < sleepers; ++k) r.sleeper_x_m.push_back(c.track.sleeper_x_m(k));
  r.sleeper_force_n.resize(static_cast<std::size_t>(sleepers));

  const auto observer = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& a) {
    r.time_s.push_back(t);
    const Eigen::VectorXd f = track.sleeper_forces_n(q, v);
    for (int k = 0; k < sleepers; ++k) r.sleeper_force_n[static_cast<std::size_t>(k)].push_back(f[k]);
    for (int d = 0; d < kVehicleDofs; ++d) {
      r.displacement[d].push_back(q[system.vehicle_dof(d)]);
      r.velocity[d].push_back(v[system.vehicle_dof(d)]);
      r.acceleration[d].push_back(a[system.vehicle_dof(d)]);
    }
    for (int w = 0; w < 2; ++w) {
      const ContactState cs = system.contact_state(w, q, t);
      r.contact_force_n[w].push_back(cs.force.force_n);
      double rail = 0.0;
      for (int i = 0; i < 4; ++i) rail += cs.point.shape[i] * q[cs.point.dofs[i]];
      r.rail_deflection_under_wheel_m[w].push_back(rail);
    }
  };
  r.integration = integrate(system, c.integration, step_limits(system, c.integration), observer);

  s.static_sleeper_force_sum_n = 0.0;
  for (int k = 0; k < sleepers; ++k)
    s.static_sleeper_force_sum_n += r.sleeper_force_n[static_cast<std::size_t>(k)].front();
  for (int w = 0; w < 2; ++w) {
    for (double f : r.contact_force_n[w]) {
      s.peak_contact_force_n[w] = std::max(s.peak_contact_force_n[w], f);
      s.min_contact_force_n[w] = std::min(s.min_contact_force_n[w], f);
    }
    s.contact_lost[w] = s.min_contact_force_n[w] <= 0.0;
  }
  for (int k = 0; k < sleepers; ++k) {
    for (double f : r.sleeper_force_n[static_cast<std::size_t>(k)]) {
      if (f > s.peak_sleeper_force_n) {
        s.peak_sleeper_force_n = f;
        s.peak_sleeper_index = k;
      }
    }
  }
  // Dominant frequencies of the motor (front wheel) and bogie pitch accelerations: Hann window,
  // zero padding to a power of two >= 8 N. Peaks closer than 25 % to a larger one are fringes of
  // the same resonance (two impacts 0.2 s apart ripple the spectrum every 5 Hz).
  const auto dominant = [&](const std::vector<double>& signal) {
    if (signal.size() <= 8) return std::vector<double>{};
    std::size_t padded = 1;
    while (padded < 8 * signal.size()) padded *= 2;
    const Spectrum spectrum =
        real_fourier_transform(hann_windowed(signal), c.integration.output_step_s, padded);
    return dominant_frequencies_hz(spectrum, 0.5, 1000.0, 5, 0.25);
  };
  s.motor_acceleration_dominant_frequencies_hz = dominant(r.acceleration[kFrontWheel]);
  s.bogie_pitch_acceleration_dominant_frequencies_hz = dominant(r.acceleration[kPitch]);
  return r;
}

nlohmann::json resolved_track_case(const TrackCase& c) {
  const VehicleModel& v = c.vehicle;
  const TrackModel& t = c.track;
  const DefectModel& d = c.defect;
  const IntegrationOptions& o = c.integration;
  nlohmann::json j;
  j["title"] = c.title;
  j["vehicle"] = {{"speed_m_per_s", v.speed_m_per_s},
                  {"carbody_mass_kg", v.carbody_mass_kg},
                  {"bogie_mass_kg", v.bogie_mass_kg},
                  {"bogie_pitch_inertia_kg_m2", v.bogie_pitch_inertia_kg_m2},
                  {"wheelbase_m", v.wheelbase_m},
                  {"front_axle_mass_kg", v.front_axle_mass_kg},
                  {"rear_axle_mass_kg", v.rear_axle_mass_kg},
                  {"motor_mass_kg", v.motor_mass_kg},
                  {"primary_stiffness_n_per_m", v.primary_stiffness_n_per_m},
                  {"primary_damping_n_s_per_m", v.primary_damping_n_s_per_m},
                  {"secondary_stiffness_n_per_m", v.secondary_stiffness_n_per_m},
                  {"secondary_damping_n_s_per_m", v.secondary_damping_n_s_per_m},
                  {"wheel_radius_m", v.wheel_radius_m},
                  {"front_axle_start_x_m", v.front_axle_start_x_m},
                  {"gravity_m_per_s2", v.gravity_m_per_s2}};
  j["track"] = {{"sleeper_count", t.sleeper_count},
                {"sleeper_spacing_m", t.sleeper_spacing_m},
                {"elements_per_span", t.elements_per_span},
                {"rail_youngs_modulus_pa", t.rail_youngs_modulus_pa},
                {"rail_second_moment_m4", t.rail_second_moment_m4},
                {"rail_mass_per_length_kg_per_m", t.rail_mass_per_length_kg_per_m},
                {"sleeper_mass_kg", t.sleeper_mass_kg},
                {"railpad_stiffness_n_per_m", t.railpad_stiffness_n_per_m},
                {"railpad_damping_n_s_per_m", t.railpad_damping_n_s_per_m},
                {"ballast_stiffness_n_per_m", t.ballast_stiffness_n_per_m},
                {"ballast_damping_n_s_per_m", t.ballast_damping_n_s_per_m},
                {"rail_damping_ratio", t.rail_damping_ratio},
                {"rails_per_sleeper", t.rails_per_sleeper}};
  j["contact"] = {{"law", to_string(c.contact.law)},
                  {"hertz_constant_n_per_m1p5", c.contact.hertz_constant_n_per_m1p5},
                  {"linear_stiffness_n_per_m", c.contact.linear_stiffness_n_per_m}};
  j["defect"] = {{"kind", to_string(d.kind)},
                 {"x_m", d.x_m},
                 {"height_m", d.height_m},
                 {"length_m", d.length_m},
                 {"wheel_radius_filter", d.wheel_radius_filter},
                 {"profile_points", d.profile_x_m.size()}};
  j["simulation"] = {{"duration_s", o.duration_s},
                     {"output_step_s", o.output_step_s},
                     {"relative_tolerance", o.relative_tolerance},
                     {"displacement_tolerance_m", o.displacement_tolerance_m},
                     {"velocity_tolerance_m_per_s", o.velocity_tolerance_m_per_s},
                     {"max_step_s", o.max_step_s},
                     {"max_steps", o.max_steps},
                     {"max_order", o.max_order},
                     {"quasi_static_start", o.quasi_static_start}};
  return j;
}

void write_track_outputs(const TrackResult& r, const TrackCase& c, const RunInfo& run,
                         const std::filesystem::path& dir) {
  StagedOutput out(dir);
  out.add("run.json", [&](std::ostream& o) {
    nlohmann::json j;
    j["program"] = "railvib";
    j["version"] = run.program_version;
    j["git_revision"] = run.git_revision;
    j["command"] = run.command;
    j["case_source"] = run.case_source;
    j["resolved_case"] = resolved_track_case(c);
    j["wall_time_s"] = run.wall_time_s;
    j["threads"] = run.threads;
    o << j.dump(2) << '\n';
  });
  out.add("sleepers.csv", [&](std::ostream& o) {
    std::vector<double> index;
    for (std::size_t k = 0; k < r.sleeper_x_m.size(); ++k) index.push_back(static_cast<double>(k));
    write_csv(o, {"index", "x_m"}, {&index, &r.sleeper_x_m});
  });
  out.add("sleeper_forces.csv", [&](std::ostream& o) {
    std::vector<std::string> header{"time_s"};
    std::vector<const std::vector<double>*> columns{&r.time_s};
    for (std::size_t k = 0; k < r.sleeper_force_n.size(); ++k) {
      header.push_back(fmt::format("s{:03d}_n", k));
      columns.push_back(&r.sleeper_force_n[k]);
    }
    write_csv(o, header, columns);
  });
  out.add("vehicle.csv", [&](std::ostream& o) {
    std::vector<std::string> header{"time_s"};
    std::vector<const std::vector<double>*> columns{&r.time_s};
    for (int d = 0; d < kVehicleDofs; ++d) {
      const bool pitch = d == kPitch;
      header.push_back(fmt::format("{}_{}", kVehicleBodyNames[d], pitch ? "rad" : "z_m"));
      header.push_back(fmt::format("{}_{}", kVehicleBodyNames[d], pitch ? "rad_per_s" : "vz_m_per_s"));
      header.push_back(fmt::format("{}_{}", kVehicleBodyNames[d], pitch ? "rad_per_s2" : "az_m_per_s2"));
      columns.push_back(&r.displacement[d]);
      columns.push_back(&r.velocity[d]);
      columns.push_back(&r.acceleration[d]);
    }
    for (int w = 0; w < 2; ++w) {
      header.push_back(fmt::format("{}_contact_force_n", w == 0 ? "front" : "rear"));
      columns.push_back(&r.contact_force_n[w]);
    }
    for (int w = 0; w < 2; ++w) {
      header.push_back(fmt::format("{}_rail_deflection_m", w == 0 ? "front" : "rear"));
      columns.push_back(&r.rail_deflection_under_wheel_m[w]);
    }
    write_csv(o, header, columns);
  });
  out.add("summary.json", [&](std::ostream& o) {
    const TrackSummary& s = r.summary;
    nlohmann::json j;
    j["title"] = c.title;
    j["vehicle_modes_hz"] = s.vehicle_modes_hz;
    j["vehicle_modes_on_contact_springs_hz"] = s.vehicle_modes_on_contact_springs_hz;
    j["wheels"] = {"front", "rear"};
    j["defect_times_s"] = s.defect_times_s;
    j["static_wheel_load_n"] = s.static_wheel_load_n;
    j["contact_stiffness_n_per_m"] = s.contact_stiffness_n_per_m;
    j["contact_law"] = to_string(c.contact.law);
    j["peak_contact_force_n"] = s.peak_contact_force_n;
    j["min_contact_force_n"] = s.min_contact_force_n;
    j["contact_lost"] = s.contact_lost;
    j["motor_acceleration_dominant_frequencies_hz"] = s.motor_acceleration_dominant_frequencies_hz;
    j["bogie_pitch_acceleration_dominant_frequencies_hz"] =
        s.bogie_pitch_acceleration_dominant_frequencies_hz;
    j["motor_acceleration_frequency_resolution_hz"] = 1.0 / c.integration.duration_s;
    j["static_sleeper_force_sum_n"] = s.static_sleeper_force_sum_n;
    j["static_vehicle_load_n"] = s.static_vehicle_load_n;
    j["end_deflection_ratio"] = s.end_deflection_ratio;
    j["peak_sleeper_force_n"] = s.peak_sleeper_force_n;
    j["peak_sleeper_index"] = s.peak_sleeper_index;
    j["sleeper_force_convention"] =
        "force of the whole sleeper on the soil, positive downward, including the static vehicle "
        "load and excluding the track's self-weight";
    const IntegrationSummary& i = r.integration;
    j["integration"] = {
        {"method", fmt::format("SUNDIALS IDA (variable-step BDF, orders 1-{}), KLU sparse direct solver",
                               c.integration.max_order)},
        {"steps", i.steps},
        {"residual_evaluations", i.residual_evaluations},
        {"jacobian_evaluations", i.jacobian_evaluations},
        {"nonlinear_iterations", i.nonlinear_iterations},
        {"error_test_failures", i.error_test_failures},
        {"convergence_failures", i.convergence_failures},
        {"max_step_s", i.max_step_s},
        {"defect_max_step_s", i.defect_max_step_s},
        {"relative_tolerance", c.integration.relative_tolerance},
        {"wall_time_s", i.wall_time_s}};
    o << j.dump(2) << '\n';
  });
  out.commit();
}

}  // namespace railvib::vehicle_track
