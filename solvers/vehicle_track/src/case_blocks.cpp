#include "railvib/vehicle_track/case_blocks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <initializer_list>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"

namespace railvib::vehicle_track {

const char* to_string(ContactLaw law) {
  switch (law) {
    case ContactLaw::linear:
      return "linear";
    case ContactLaw::hertz:
      return "hertz";
  }
  throw NotImplemented("to_string(ContactLaw)");
}

const char* to_string(DefectKind kind) {
  switch (kind) {
    case DefectKind::none:
      return "none";
    case DefectKind::step:
      return "step";
    case DefectKind::bump:
      return "bump";
    case DefectKind::dipped_joint:
      return "dipped_joint";
    case DefectKind::measured:
      return "measured";
  }
  throw NotImplemented("to_string(DefectKind)");
}

const char* to_string(ReceptancePosition position) {
  switch (position) {
    case ReceptancePosition::sleeper:
      return "sleeper";
    case ReceptancePosition::midspan:
      return "midspan";
  }
  throw NotImplemented("to_string(ReceptancePosition)");
}

namespace {

VehicleModel read_vehicle(CaseTable& t) {
  VehicleModel v;
  v.speed_m_per_s = t.required_number("speed_m_per_s", Bounds::closed(0.0, 150.0));
  v.carbody_mass_kg = t.required_number("carbody_mass_kg", Bounds::positive());
  v.bogie_mass_kg = t.required_number("bogie_mass_kg", Bounds::positive());
  v.bogie_pitch_inertia_kg_m2 = t.required_number("bogie_pitch_inertia_kg_m2", Bounds::positive());
  v.wheelbase_m = t.required_number("wheelbase_m", Bounds::left_open(0.0, 20.0));
  v.front_axle_mass_kg = t.required_number("front_axle_mass_kg", Bounds::positive());
  v.rear_axle_mass_kg = t.required_number("rear_axle_mass_kg", Bounds::positive());
  v.motor_mass_kg = t.required_number("motor_mass_kg", Bounds::non_negative());
  v.primary_stiffness_n_per_m = t.required_number("primary_stiffness_n_per_m", Bounds::positive());
  v.primary_damping_n_s_per_m = t.required_number("primary_damping_n_s_per_m", Bounds::non_negative());
  v.secondary_stiffness_n_per_m = t.required_number("secondary_stiffness_n_per_m", Bounds::positive());
  v.secondary_damping_n_s_per_m = t.required_number("secondary_damping_n_s_per_m", Bounds::non_negative());
  v.wheel_radius_m = t.required_number("wheel_radius_m", Bounds::left_open(0.0, 2.0));
  v.front_axle_start_x_m = t.required_number("front_axle_start_x_m", {});
  v.gravity_m_per_s2 = t.number("gravity_m_per_s2", 9.81, Bounds::closed(0.0, 100.0));
  t.reject_unknown_keys();
  return v;
}

TrackModel read_track(CaseTable& t) {
  TrackModel m;
  m.sleeper_count = static_cast<int>(t.required_integer("sleeper_count", 5, 100000));
  m.sleeper_spacing_m = t.required_number("sleeper_spacing_m", Bounds::left_open(0.0, 5.0));
  m.elements_per_span = static_cast<int>(t.integer("elements_per_span", 4, 1, 64));
  m.rail_youngs_modulus_pa = t.required_number("rail_youngs_modulus_pa", Bounds::positive());
  m.rail_second_moment_m4 = t.required_number("rail_second_moment_m4", Bounds::positive());
  m.rail_mass_per_length_kg_per_m = t.required_number("rail_mass_per_length_kg_per_m", Bounds::positive());
  m.sleeper_mass_kg = t.required_number("sleeper_mass_kg", Bounds::positive());
  m.railpad_stiffness_n_per_m = t.required_number("railpad_stiffness_n_per_m", Bounds::positive());
  m.railpad_damping_n_s_per_m = t.required_number("railpad_damping_n_s_per_m", Bounds::non_negative());
  m.ballast_stiffness_n_per_m = t.required_number("ballast_stiffness_n_per_m", Bounds::positive());
  m.ballast_damping_n_s_per_m = t.required_number("ballast_damping_n_s_per_m", Bounds::non_negative());
  m.rail_damping_ratio = t.number("rail_damping_ratio", 0.01, Bounds::closed(0.0, 0.2));
  m.rails_per_sleeper = static_cast<int>(t.integer("rails_per_sleeper", 2, 1, 2));
  t.reject_unknown_keys();
  return m;
}

ContactModel read_contact(CaseTable& t) {
  ContactModel c;
  c.law = t.choice("law", "linear", {"linear", "hertz"}) == "hertz" ? ContactLaw::hertz : ContactLaw::linear;
  c.hertz_constant_n_per_m1p5 = t.required_number("hertz_constant_n_per_m1p5", Bounds::positive());
  c.linear_stiffness_n_per_m = t.number("linear_stiffness_n_per_m", 0.0, Bounds::non_negative());
  t.reject_unknown_keys();
  return c;
}

/// Reads and checks a measured profile: columns x_m, height_m; x strictly increasing.
void read_profile(const std::filesystem::path& path, DefectModel& d) {
  const CsvTable csv = read_csv(path, {"x_m", "height_m"});
  d.profile_x_m = csv.column("x_m");
  d.profile_height_m = csv.column("height_m");
  if (csv.row_count() < 2) {
    throw InvalidInput(
        fmt::format("{}: {} data rows: a profile needs at least 2", csv.source, csv.row_count()));
  }
  for (std::size_t i = 1; i < csv.row_count(); ++i) {
    if (!(d.profile_x_m[i] > d.profile_x_m[i - 1])) {
      throw InvalidInput(fmt::format("{}:{}: x_m = {}: must be greater than the previous x_m = {}",
                                     csv.source, csv.lines[i], d.profile_x_m[i], d.profile_x_m[i - 1]));
    }
  }
  for (std::size_t i = 0; i < csv.row_count(); ++i) {
    if (std::abs(d.profile_height_m[i]) > 0.05) {
      throw InvalidInput(fmt::format("{}:{}: height_m = {}: must be within ±0.05 m", csv.source, csv.lines[i],
                                     d.profile_height_m[i]));
    }
  }
}

/// Records an error for each of `keys` present in the defect block although `kind` does not use
/// it (rather than calling a documented key unknown).
void reject_unused_defect_keys(CaseTable& t, const std::string& kind,
                               std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    if (t.has(key)) {
      t.error(key, fmt::format("is not used with kind = \"{}\": remove it", kind));
    }
    t.skip(key);
  }
}

DefectModel read_defect(CaseDocument& document, CaseTable& t) {
  DefectModel d;
  const std::size_t errors_before = document.errors().size();
  const std::string kind = t.required_choice("kind", {"none", "step", "bump", "dipped_joint", "measured"});
  const bool kind_valid = document.errors().size() == errors_before;
  d.wheel_radius_filter = t.boolean("wheel_radius_filter", false);
  if (!kind_valid) {
    // Without a valid kind the other keys cannot be checked; the kind's error says it all.
    d.kind = DefectKind::none;
    for (const char* key : {"x_m", "height_m", "length_m", "profile_csv"}) t.skip(key);
  } else if (kind == "none") {
    d.kind = DefectKind::none;
    reject_unused_defect_keys(t, kind, {"x_m", "height_m", "length_m", "profile_csv"});
  } else if (kind == "measured") {
    d.kind = DefectKind::measured;
    reject_unused_defect_keys(t, kind, {"x_m", "height_m", "length_m"});
    const std::string file = t.required_string("profile_csv");
    if (!file.empty()) {
      try {
        read_profile(document.resolve(file), d);
        // The profile's extent is the defect's: start x_m and length_m.
        d.x_m = d.profile_x_m.front();
        d.length_m = d.profile_x_m.back() - d.profile_x_m.front();
      } catch (const InvalidInput& e) {
        t.error("profile_csv", fmt::format("= \"{}\": {}", file, e.what()));
      }
    }
  } else {
    reject_unused_defect_keys(t, kind, {"profile_csv"});
    d.kind = kind == "step" ? DefectKind::step : kind == "bump" ? DefectKind::bump : DefectKind::dipped_joint;
    d.x_m = t.required_number("x_m", {});
    const Bounds height_rule =
        d.kind == DefectKind::step ? Bounds::closed(-0.05, 0.05) : Bounds::left_open(0.0, 0.05);
    d.height_m = t.required_number("height_m", height_rule);
    if (d.kind == DefectKind::step && d.height_m == 0.0 && t.has("height_m")) {
      t.error("height_m", "= 0: a step must have a non-zero height (use kind = \"none\")");
    }
    d.length_m = t.required_number("length_m", Bounds::left_open(0.0, 10.0));
  }
  t.reject_unknown_keys();
  return d;
}

IntegrationOptions read_simulation(CaseTable& t) {
  IntegrationOptions o;
  o.duration_s = t.required_number("duration_s", Bounds::left_open(0.0, 100.0));
  o.output_step_s = t.number("output_step_s", 1e-4, Bounds::left_open(0.0, 1.0));
  // Compared only with a valid duration: a rejected one is replaced by 0.
  if (o.duration_s > 0.0 && o.output_step_s > o.duration_s) {
    t.error("output_step_s", fmt::format("= {}: must be <= duration_s = {}", o.output_step_s, o.duration_s));
  }
  o.relative_tolerance = t.number("relative_tolerance", 1e-4, Bounds::closed(1e-12, 1e-2));
  o.displacement_tolerance_m = t.number("displacement_tolerance_m", 1e-8, Bounds::positive());
  o.velocity_tolerance_m_per_s = t.number("velocity_tolerance_m_per_s", 1e-5, Bounds::positive());
  o.max_step_s = t.number("max_step_s", 0.0, Bounds::non_negative());
  o.max_steps = static_cast<long>(t.integer("max_steps", 2000000, 100, 1000000000));
  o.max_order = static_cast<int>(t.integer("max_order", 2, 1, 5));
  o.quasi_static_start = t.boolean("quasi_static_start", true);
  t.reject_unknown_keys();
  return o;
}

ReceptanceOptions read_receptance(CaseTable& t) {
  ReceptanceOptions r;
  r.position = t.choice("position", "midspan", {"midspan", "sleeper"}) == "sleeper"
                   ? ReceptancePosition::sleeper
                   : ReceptancePosition::midspan;
  const auto fmin = t.optional_number("fmin_hz", Bounds::non_negative());
  const auto fmax = t.optional_number("fmax_hz", Bounds::positive());
  r.fmin_hz = fmin.value_or(10.0);
  r.fmax_hz = fmax.value_or(2000.0);
  r.df_hz = t.number("df_hz", 5.0, Bounds::positive());
  // Compare only values that are valid (or absent): a rejected one was already reported.
  const bool fmin_ok = fmin || !t.has("fmin_hz"), fmax_ok = fmax || !t.has("fmax_hz");
  if (fmin_ok && fmax_ok && r.fmax_hz <= r.fmin_hz) {
    t.error("fmax_hz", fmt::format("= {}: must be > fmin_hz = {}", r.fmax_hz, r.fmin_hz));
  }
  t.reject_unknown_keys();
  return r;
}

/// Cross-block rules: both wheels stay over the modelled rail for the whole run, two spans
/// away from its ends, and the defect lies on the rail.
void check_layout(CaseTable& root, const TrackCase& c) {
  const double margin = 2.0 * c.track.sleeper_spacing_m;
  const double rail_start = c.track.sleeper_x_m(0);
  const double rail_end = c.track.sleeper_x_m(c.track.sleeper_count - 1);
  const double rear_start = c.vehicle.front_axle_start_x_m - c.vehicle.wheelbase_m;
  const double front_end =
      c.vehicle.front_axle_start_x_m + c.vehicle.speed_m_per_s * c.integration.duration_s;
  if (rear_start < rail_start + margin || front_end > rail_end - margin) {
    root.error(
        "track",
        fmt::format("has sleepers from x = {:.3f} m to {:.3f} m, but the wheels run from x = {:.3f} m (rear "
                    "axle at t = 0) to {:.3f} m (front axle at the end): the wheels must stay two spans "
                    "inside the rail; raise track.sleeper_count or move vehicle.front_axle_start_x_m",
                    rail_start, rail_end, rear_start, front_end));
  }
  if (c.defect.kind != DefectKind::none) {
    if (c.defect.x_m < rail_start || c.defect.x_m + c.defect.length_m > rail_end) {
      root.error("defect",
                 fmt::format("from x = {} m to {} m does not lie on the rail ({:.3f} m to {:.3f} m)",
                             c.defect.x_m, c.defect.x_m + c.defect.length_m, rail_start, rail_end));
    }
  }
}

}  // namespace

TrackCase read_track_case(CaseDocument& document, CaseTable& root) {
  TrackCase c;
  if (auto title = root.optional_string("title")) c.title = *title;
  auto vehicle = root.required_table("vehicle");
  c.vehicle = read_vehicle(vehicle);
  auto track = root.required_table("track");
  c.track = read_track(track);
  auto contact = root.required_table("contact");
  c.contact = read_contact(contact);
  auto defect = root.required_table("defect");
  c.defect = read_defect(document, defect);
  auto simulation = root.required_table("simulation");
  c.integration = read_simulation(simulation);
  if (auto receptance = root.table("receptance")) c.receptance = read_receptance(*receptance);
  if (document.errors().empty()) check_layout(root, c);
  return c;
}

}  // namespace railvib::vehicle_track
