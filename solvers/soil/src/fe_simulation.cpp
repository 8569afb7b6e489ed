#include "railvib/soil/fe_simulation.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/soil/absorbing_layer.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/gmsh_import.hpp"
#include "railvib/soil/hemisphere_mesh.hpp"
#include "railvib/soil/infinite_elements.hpp"
#include "railvib/soil/volume_locator.hpp"

namespace railvib::soil {

namespace {

/// The footprint is its own mirror image about y = 0 (what a half model with symmetric_y solves).
bool symmetric_about_y0(const Footprint& fp) {
  if (fp.centre_m.y() != 0.0) return false;
  if (fp.shape != Footprint::Shape::rectangle) return true;
  const double quarter_turns = fp.angle_rad / (0.5 * std::numbers::pi);
  return std::abs(quarter_turns - std::round(quarter_turns)) < 1e-9;
}

/// The [soil_fe] keys that set the extent of the domain, with their values.
std::string domain_keys(const FeSoilOptions& o) {
  switch (o.geometry) {
    case FeSoilOptions::Geometry::box:
      return fmt::format("soil_fe.half_length_m = {} m, half_width_m = {} m, depth_m = {} m", o.half_length_m,
                         o.half_width_m, o.depth_m);
    case FeSoilOptions::Geometry::hemisphere:
      return fmt::format("soil_fe.radius_m = {} m", o.radius_m);
    case FeSoilOptions::Geometry::file:
      break;
  }
  return fmt::format("soil_fe.mesh_file = \"{}\"", o.mesh_file.string());
}

/// The filter's precursor is searched over this many taper periods 1/W before t = 0 (W = 0.2 f_c,
/// the width of low_pass_filtered's raised cosine). Its impulse response h(t) = (f₁ + f_c)
/// sinc((f₁ + f_c) t) cos(πWt)/(1 − 4W²t²), f₁ = 0.8 f_c, decays like 1/(4πW²|t|³): at 2/W it is
/// W/(32π · 1.8 f_c) = 1.1e-3 of h(0), and the precursor of a smoother load less (measured at
/// f_c = 37.5 Hz: above 1e-3 of the peak from −0.155 s for the fe-halfspace case's 40 ms pulse,
/// from −0.167 s for a step; the search spans 0.267 s).
constexpr double kPrecursorSearchTaperPeriods = 2.0;
/// The run starts where the precursor first exceeds this share of the largest filtered load: the
/// cut left there is a step of at most 1e-3 of the peak. For the fe-halfspace pulse (f_c 37.5 Hz)
/// it leaves 2e-7 of the load's energy above f_c (cut at t = 0 as before: 2.6e-3; at 1e-2: 2e-5).
constexpr double kPrecursorTolerance = 1e-3;

}  // namespace

FeSoilOptions read_soil_fe_block(CaseTable& root, const std::filesystem::path& case_directory) {
  FeSoilOptions o;
  auto t = root.table("soil_fe");
  if (!t) return o;
  const std::string geometry = t->choice("geometry", "hemisphere", {"hemisphere", "box", "file"});
  o.geometry = geometry == "box"    ? FeSoilOptions::Geometry::box
               : geometry == "file" ? FeSoilOptions::Geometry::file
                                    : FeSoilOptions::Geometry::hemisphere;
  // Keys of another geometry are errors, not silently ignored.
  const std::string context = fmt::format("geometry = \"{}\"", geometry);
  if (o.geometry == FeSoilOptions::Geometry::file) {
    const std::filesystem::path file = t->required_string("mesh_file");
    o.mesh_file = file.is_absolute() ? file : case_directory / file;
    if (!std::filesystem::is_regular_file(o.mesh_file)) {
      t->error("mesh_file", fmt::format("\"{}\" is not a readable file", o.mesh_file.string()));
    }
    o.mesh_scale_to_m = t->number("mesh_scale_to_m", o.mesh_scale_to_m, Bounds::positive());
  } else {
    for (const char* key : {"mesh_file", "mesh_scale_to_m"}) t->reject_unused(key, context);
  }
  if (o.geometry == FeSoilOptions::Geometry::hemisphere) {
    o.radius_m = t->number("radius_m", o.radius_m, Bounds::positive());
    o.inner_box_half_size_m =
        t->number("inner_box_half_size_m", o.inner_box_half_size_m, Bounds::non_negative());
    o.inner_box_depth_m = t->number("inner_box_depth_m", o.inner_box_depth_m, Bounds::non_negative());
  } else {
    for (const char* key : {"radius_m", "inner_box_half_size_m", "inner_box_depth_m"})
      t->reject_unused(key, context);
  }
  if (o.geometry == FeSoilOptions::Geometry::box) {
    o.half_length_m = t->number("half_length_m", o.half_length_m, Bounds::positive());
    o.half_width_m = t->number("half_width_m", o.half_width_m, Bounds::positive());
    o.depth_m = t->number("depth_m", o.depth_m, Bounds::positive());
  } else {
    for (const char* key : {"half_length_m", "half_width_m", "depth_m"}) t->reject_unused(key, context);
  }
  o.fmax_hz = t->number("fmax_hz", o.fmax_hz, Bounds::positive());
  o.elements_per_wavelength =
      t->number("elements_per_wavelength", o.elements_per_wavelength, Bounds::at_least(2.0));
  o.core_half_size_m = t->number("core_half_size_m", o.core_half_size_m, Bounds::non_negative());
  o.grading_ratio = t->number("grading_ratio", o.grading_ratio, Bounds::closed(1.0, 2.0));
  o.time_step_factor = t->number("time_step_factor", o.time_step_factor, Bounds::open(0.0, 1.0));
  o.symmetric_y = t->boolean("symmetric_y", o.symmetric_y);
  o.infinite_elements = t->boolean("infinite_elements", o.infinite_elements);
  o.absorbing_layer_thickness_m =
      t->number("absorbing_layer_thickness_m", o.absorbing_layer_thickness_m, Bounds::non_negative());
  o.absorbing_layer_damping_per_s =
      t->number("absorbing_layer_damping_per_s", o.absorbing_layer_damping_per_s, Bounds::non_negative());
  if (o.absorbing_layer_thickness_m > 0.0 && o.geometry == FeSoilOptions::Geometry::file) {
    t->error("absorbing_layer_thickness_m",
             fmt::format("= {}: the absorbing layer needs the border of a half-sphere or a box (geometry = "
                         "\"hemisphere\" or \"box\"); set it to 0 for a Gmsh file",
                         o.absorbing_layer_thickness_m));
  }
  if ((o.absorbing_layer_thickness_m > 0.0) != (o.absorbing_layer_damping_per_s > 0.0)) {
    t->error(
        "absorbing_layer_damping_per_s",
        fmt::format("= {} with absorbing_layer_thickness_m = {}: set both above 0 for a layer, or both to 0",
                    o.absorbing_layer_damping_per_s, o.absorbing_layer_thickness_m));
  }
  o.duration_s = t->number("duration_s", o.duration_s, Bounds::non_negative());
  o.snapshot_interval_s = t->number("snapshot_interval_s", o.snapshot_interval_s, Bounds::non_negative());
  o.volume_snapshots = t->boolean("volume_snapshots", o.volume_snapshots);
  if (o.volume_snapshots && o.snapshot_interval_s == 0.0) {
    t->error("volume_snapshots", "= true needs snapshot_interval_s > 0 (the instants of the snapshots)");
  }
  t->reject_unknown_keys();
  return o;
}

double load_band_limit_hz(const FeSoilOptions& options) { return 1.25 * options.fmax_hz; }

double border_depth_m(const FeSoilOptions& o, const Eigen::Vector3d& x) {
  if (o.geometry == FeSoilOptions::Geometry::hemisphere) return o.radius_m - x.norm();
  RAILVIB_VERIFY(o.geometry == FeSoilOptions::Geometry::box, "the border depth of a half-sphere or a box");
  double depth = std::min({o.half_length_m - std::abs(x.x()), o.depth_m + x.z()});
  depth = std::min(depth, o.symmetric_y ? o.half_width_m - x.y() : o.half_width_m - std::abs(x.y()));
  return depth;
}

namespace {
AbsorbingLayer absorbing_layer(const FeSoilOptions& o) {
  return {o.absorbing_layer_thickness_m, o.absorbing_layer_damping_per_s};
}
}  // namespace

BandLimitedLoads band_limited_loads(const FeSoilOptions& options, const FeLoads& loads) {
  RAILVIB_VERIFY(loads.dt_s > 0.0 && !loads.forces_n.empty(), "loads need dt_s > 0 and a force history");
  constexpr double kTaperFraction = 0.2;  // as the halfspace synthesis (site_response.cpp)
  const double cutoff_hz = std::min(load_band_limit_hz(options), 0.5 / loads.dt_s);
  const auto search = static_cast<std::size_t>(
      std::ceil(kPrecursorSearchTaperPeriods / (kTaperFraction * cutoff_hz * loads.dt_s)));
  // Each history relative to its start, after `search` samples of 0 (the soil before t = 0):
  // filtered so, the onset is band-limited too, and the samples before t = 0 hold the precursor.
  BandLimitedLoads out;
  out.dt_s = loads.dt_s;
  double peak = 0.0;
  for (const auto& f : loads.forces_n) {
    std::vector<double> padded(search + f.size(), 0.0);
    const double reference = loads.from_rest ? 0.0 : f.front();
    for (std::size_t i = 0; i < f.size(); ++i) padded[search + i] = f[i] - reference;
    out.forces_n.push_back(low_pass_filtered(padded, loads.dt_s, cutoff_hz, kTaperFraction));
    for (double x : out.forces_n.back()) peak = std::max(peak, std::abs(x));
  }
  // The earliest sample of any history whose precursor exceeds the tolerance starts the run.
  std::size_t first = search;
  for (const auto& f : out.forces_n) {
    for (std::size_t i = 0; i < first; ++i) {
      if (std::abs(f[i]) > kPrecursorTolerance * peak) {
        first = i;
        break;
      }
    }
  }
  for (auto& f : out.forces_n) f.erase(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(first));
  out.lead_samples = search - first;
  return out;
}

Mesh fe_soil_mesh(const std::vector<SoilLayer>& profile, const FeSoilOptions& o) {
  double slowest = std::numeric_limits<double>::infinity();
  for (const SoilLayer& s : profile) slowest = std::min(slowest, s.shear_wave_speed_m_per_s());
  const double element_size = slowest / (o.fmax_hz * o.elements_per_wavelength);
  if (o.geometry == FeSoilOptions::Geometry::file) {
    GmshImportOptions import;
    import.scale_to_m = o.mesh_scale_to_m;
    import.symmetric_y = o.symmetric_y;
    return read_gmsh_mesh(o.mesh_file, profile, import);
  }
  if (o.geometry == FeSoilOptions::Geometry::hemisphere) {
    if (element_size >= 0.1 * o.radius_m) {
      throw InvalidInput(fmt::format(
          "soil_fe: the element size c_S,min/(fmax_hz · elements_per_wavelength) = {:.3g} m must be below "
          "radius_m/10 = {:.3g} m: raise fmax_hz or elements_per_wavelength, or enlarge radius_m",
          element_size, 0.1 * o.radius_m));
    }
    HemisphereMeshSpec spec;
    spec.radius_m = o.radius_m;
    spec.element_size_m = element_size;
    spec.inner_box_half_size_m = o.inner_box_half_size_m;
    spec.inner_box_depth_m = o.inner_box_depth_m;
    spec.core_half_size_m = o.core_half_size_m;
    spec.grading_ratio = o.grading_ratio;
    spec.symmetric_y = o.symmetric_y;
    return hemisphere_mesh(spec, profile);
  }
  BoxMeshSpec spec;
  spec.half_length_m = o.half_length_m;
  spec.half_width_m = o.half_width_m;
  spec.depth_m = o.depth_m;
  spec.element_size_m = element_size;
  spec.core_half_size_m = o.core_half_size_m;
  spec.grading_ratio = o.grading_ratio;
  spec.symmetric_y = o.symmetric_y;
  return box_mesh(spec, profile);
}

FeRunResult run_fe_soil(const std::vector<SoilLayer>& profile, const FeSoilOptions& o, const FeLoads& loads,
                        const std::vector<Receiver>& receivers,
                        const std::function<void(const FeProgress&)>& progress,
                        const VolumeSnapshotSink& volume_snapshot) {
  const auto started = std::chrono::steady_clock::now();
  RAILVIB_VERIFY(!loads.forces_n.empty() && loads.forces_n.size() == loads.footprints.size(),
                 "one force history per footprint");
  for (const Receiver& r : receivers) {
    if (r.z_m > 0.0) {
      throw InvalidInput(fmt::format("receiver '{}': z_m = {} > 0: receivers lie on (z_m = 0) or in the soil",
                                     r.name, r.z_m));
    }
    if (o.symmetric_y && r.y_m < 0.0) {
      throw InvalidInput(
          fmt::format("receiver '{}': y_m = {} < 0 with soil_fe.symmetric_y = true: the mesh covers "
                      "y >= 0; mirror the receiver to y_m = {}",
                      r.name, r.y_m, -r.y_m));
    }
    if (o.geometry == FeSoilOptions::Geometry::box &&
        (std::abs(r.x_m) > o.half_length_m || std::abs(r.y_m) > o.half_width_m)) {
      throw InvalidInput(
          fmt::format("receiver '{}' at ({}, {}) m lies outside the FE box (half sizes {} × {} m): "
                      "enlarge soil_fe.half_length_m / half_width_m",
                      r.name, r.x_m, r.y_m, o.half_length_m, o.half_width_m));
    }
    const double distance = Eigen::Vector3d(r.x_m, r.y_m, r.z_m).norm();
    if (o.geometry == FeSoilOptions::Geometry::hemisphere && distance >= o.radius_m) {
      throw InvalidInput(fmt::format(
          "receiver '{}' at ({}, {}, {}) m lies {:.3g} m from the centre, outside the FE half-sphere of "
          "soil_fe.radius_m = {} m: enlarge the radius",
          r.name, r.x_m, r.y_m, r.z_m, distance, o.radius_m));
    }
  }
  if (!(o.absorbing_layer_thickness_m >= 0.0) || !(o.absorbing_layer_damping_per_s >= 0.0)) {
    throw InvalidInput(
        fmt::format("soil_fe.absorbing_layer_thickness_m = {} m, absorbing_layer_damping_per_s = {} 1/s: "
                    "both must be >= 0",
                    o.absorbing_layer_thickness_m, o.absorbing_layer_damping_per_s));
  }
  const bool absorbing = o.absorbing_layer_thickness_m > 0.0 && o.absorbing_layer_damping_per_s > 0.0;
  if (absorbing && o.geometry == FeSoilOptions::Geometry::file) {
    throw InvalidInput(fmt::format(
        "soil_fe.absorbing_layer_thickness_m = {} m with geometry = \"file\": the absorbing layer needs the "
        "border of a half-sphere or a box; set it to 0 for a Gmsh file",
        o.absorbing_layer_thickness_m));
  }
  if (absorbing) {
    for (const Receiver& r : receivers) {
      const double depth = border_depth_m(o, Eigen::Vector3d(r.x_m, r.y_m, r.z_m));
      if (depth < o.absorbing_layer_thickness_m) {
        throw InvalidInput(fmt::format(
            "receiver '{}' at ({}, {}, {}) m lies {:.3g} m inside the FE border, within its absorbing layer "
            "(soil_fe.absorbing_layer_thickness_m = {} m), which damps its motion: move it inwards, thin the "
            "layer or enlarge the domain ({})",
            r.name, r.x_m, r.y_m, r.z_m, depth, o.absorbing_layer_thickness_m, domain_keys(o)));
      }
    }
  }
  const Mesh mesh = fe_soil_mesh(profile, o);

  // The loads and receivers are checked before the costly set-up. Every footprint that carries
  // a load change must lie inside the domain (its mirror half outside with symmetric_y): a
  // footprint cut by the truncation would silently lose load. With symmetric_y the half model
  // answers a load symmetric about y = 0, so each loaded footprint must be one.
  const SurfaceLocator surface(mesh);
  double largest_change = 0.0;
  std::vector<double> change(loads.forces_n.size(), 0.0);
  for (std::size_t s = 0; s < loads.forces_n.size(); ++s) {
    for (double f : loads.forces_n[s])
      change[s] = std::max(change[s], std::abs(f - (loads.from_rest ? 0.0 : loads.forces_n[s].front())));
    largest_change = std::max(largest_change, change[s]);
  }
  std::vector<NodalWeights> load_weights;
  for (std::size_t s = 0; s < loads.footprints.size(); ++s) {
    const Footprint& fp = loads.footprints[s];
    if (o.symmetric_y && change[s] > 1e-3 * largest_change && !symmetric_about_y0(fp)) {
      throw InvalidInput(fmt::format(
          "load {} at ({}, {}) m (angle {} deg) is not symmetric about y = 0, which soil_fe.symmetric_y = "
          "true assumes: centre it on y = 0 with an angle of 0 or 90 deg, or set symmetric_y = false",
          s, fp.centre_m.x(), fp.centre_m.y(), fp.angle_rad * 180.0 / std::numbers::pi));
    }
    if (absorbing && change[s] > 1e-3 * largest_change) {
      // The footprint's farthest point from its centre: a load reaching into the layer is damped.
      const double reach = fp.shape == Footprint::Shape::disc ? fp.radius_m
                           : fp.shape == Footprint::Shape::rectangle
                               ? 0.5 * std::hypot(fp.length_m, fp.width_m)
                               : 0.0;
      const double depth = border_depth_m(o, Eigen::Vector3d(fp.centre_m.x(), fp.centre_m.y(), 0.0)) - reach;
      if (depth < o.absorbing_layer_thickness_m) {
        throw InvalidInput(
            fmt::format("load {} at ({}, {}) m carries a force change of {:.4g} N and reaches {:.3g} m "
                        "inside the FE border, "
                        "within its absorbing layer (soil_fe.absorbing_layer_thickness_m = {} m): thin the "
                        "layer or enlarge "
                        "the domain ({})",
                        s, fp.centre_m.x(), fp.centre_m.y(), change[s], depth, o.absorbing_layer_thickness_m,
                        domain_keys(o)));
      }
    }
    load_weights.push_back(footprint_weights(surface, fp));
    double share = 0.0;
    for (double w : load_weights.back().weights) share += w;
    const double expected = o.symmetric_y && fp.centre_m.y() == 0.0 ? 0.5 : 1.0;
    RAILVIB_VERIFY(share <= (1.0 + 1e-6) * expected, "a footprint carries more than its share of the load");
    if (share < (1.0 - 1e-6) * expected && change[s] > 1e-3 * largest_change) {
      throw InvalidInput(fmt::format(
          "load {} at x = {} m carries a force change of {:.4g} N but lies {:.0f} % outside the FE domain "
          "({}): enlarge it",
          s, loads.footprints[s].centre_m.x(), change[s], 100.0 * (1.0 - share / expected), domain_keys(o)));
    }
  }
  std::vector<NodalWeights> receiver_weights;
  const VolumeLocator volume(mesh);
  for (const Receiver& r : receivers) {
    const auto w = volume.locate(Eigen::Vector3d(r.x_m, r.y_m, r.z_m));
    if (!w) {
      throw InvalidInput(
          fmt::format("receiver '{}' at ({}, {}, {}) m lies outside the FE mesh ({}): move it "
                      "or enlarge the domain",
                      r.name, r.x_m, r.y_m, r.z_m, domain_keys(o)));
    }
    receiver_weights.push_back(*w);
  }

  FeRunResult result;
  double farthest_receiver = 0.0;
  for (const Receiver& r : receivers)
    farthest_receiver = std::max(farthest_receiver, Eigen::Vector3d(r.x_m, r.y_m, r.z_m).norm());
  result.mesh = mesh_report(mesh, profile, o.fmax_hz, std::max(farthest_receiver, o.core_half_size_m));
  const auto layers = elasticities(profile);
  ElasticOperator k(mesh, layers);
  // Rayleigh damping fitted to each layer's β on [f_max/10, f_max] (the analysed band).
  std::vector<double> a_layer, b_layer;
  double b_max = 0.0;
  for (const SoilLayer& layer : profile) {
    const RayleighCoefficients c =
        rayleigh_for_damping_ratio(layer.damping_ratio, 0.1 * o.fmax_hz, o.fmax_hz);
    a_layer.push_back(c.a_per_s);
    b_layer.push_back(c.b_s);
    b_max = std::max(b_max, c.b_s);
    result.rayleigh.push_back(c);
  }
  result.stability_limit_s = damped_time_step_limit_s(critical_time_step_s(k, 100), b_max);
  const double dt = o.time_step_factor * result.stability_limit_s;
  result.time_step_s = dt;
  CentralDifference solver(k, lysmer_dashpots(mesh, profile), dt);
  solver.set_fixed_dofs(symmetry_constraints(mesh));
  Eigen::VectorXd mass_damping = k.layer_weighted_mass(a_layer);
  if (absorbing) {
    mass_damping += absorbing_layer_mass_damping(
        mesh, k, absorbing_layer(o), [&o](const Eigen::Vector3d& x) { return border_depth_m(o, x); });
  }
  if (b_max > 0.0 || absorbing) solver.set_rayleigh_damping(mass_damping, b_layer);
  if (o.infinite_elements) {
    // The elements map each border face outwards along the rays from their pole (the origin):
    // a face seen edge-on or from behind has no such extension.
    for (const BoundaryFace& f : mesh.absorbing_faces) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (auto n : f.nodes) centre += 0.25 * mesh.nodes[static_cast<std::size_t>(n)];
      if (f.outward_normal.dot(centre) <= 0.1 * centre.norm()) {
        throw InvalidInput(fmt::format(
            "soil_fe.infinite_elements = true: the border face at ({:.3g}, {:.3g}, {:.3g}) m does not face "
            "away "
            "from the origin, the infinite elements' pole (they extend the border along the rays from it): "
            "set infinite_elements = false or use a border that surrounds the origin",
            centre.x(), centre.y(), centre.z()));
      }
    }
    solver.set_implicit_boundary_stiffness(mesh,
                                           infinite_element_stiffness(mesh, layers, Eigen::Vector3d::Zero()));
  }

  const std::size_t samples = loads.forces_n.front().size();
  for (const auto& f : loads.forces_n) RAILVIB_VERIFY(f.size() == samples, "force histories of one length");
  RAILVIB_VERIFY(samples >= 2 && loads.dt_s > 0.0, "force histories need two samples and dt_s > 0");
  const double record = static_cast<double>(samples - 1) * loads.dt_s;
  const double duration = o.duration_s > 0.0 ? std::min(o.duration_s, record) : record;
  for (std::size_t i = 0; static_cast<double>(i) * loads.dt_s <= duration + 1e-12 && i < samples; ++i) {
    result.time_s.push_back(static_cast<double>(i) * loads.dt_s);
  }
  result.velocity_m_per_s.assign(receivers.size(), {});
  for (auto& v : result.velocity_m_per_s) v.fill(std::vector<double>(result.time_s.size(), 0.0));
  result.displacement_m = result.velocity_m_per_s;

  // The loads relative to their first sample, low-pass filtered flat up to fmax and rolled off
  // to 1.25 fmax (load_band_limit_hz): as the halfspace synthesis band-limits them at that band
  // limit, so that the two methods compare without a filter of their own. Above 1.25 fmax (6.4
  // elements per wavelength) the mesh resolves nothing: content there would only excite spurious
  // mesh modes. The run starts from rest at t = −lead, the start of the filter's precursor.
  const BandLimitedLoads filtered = band_limited_loads(o, loads);
  const double lead = filtered.lead_s();
  result.load_lead_s = lead;
  const std::size_t applied = filtered.forces_n.front().size();
  // Force of footprint s at the run's time τ = t + lead, linear between samples.
  auto force_at = [&](std::size_t s, double tau) {
    const auto& f = filtered.forces_n[s];
    const double x = std::clamp(tau / loads.dt_s, 0.0, static_cast<double>(applied - 1));
    const auto i = std::min(static_cast<std::size_t>(x), applied - 2);
    const double w = x - static_cast<double>(i);
    return (1.0 - w) * f[i] + w * f[i + 1];
  };
  const long steps = static_cast<long>(std::ceil((lead + duration) / dt)) + 1;
  Eigen::VectorXd force = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()));
  // The samples are taken in the run's time τ = t + lead: sample i at τ = lead + t_i. At τ = 0 the
  // soil is at rest, so v(0) = 0 and u(0) = 0 start the interpolation; without a lead they are
  // sample 0 itself.
  auto sample_time = [&](std::size_t i) { return lead + result.time_s[i]; };
  const std::size_t first_sample = lead > 0.0 ? 0 : 1;
  std::vector<Eigen::Vector3d> previous(receivers.size(), Eigen::Vector3d::Zero());
  double previous_time = 0.0;
  std::size_t next_sample = first_sample;
  std::vector<Eigen::Vector3d> previous_u(receivers.size(), Eigen::Vector3d::Zero());
  double previous_u_time = 0.0;
  std::size_t next_u_sample = first_sample;
  auto last_report = std::chrono::steady_clock::now();
  // Surface snapshots: the surface nodes and faces once, the fields at every interval.
  SurfaceSnapshot surface_template;
  if (o.snapshot_interval_s > 0.0) {
    std::vector<std::int32_t> local(mesh.node_count(), -1);
    for (const auto& f : surface_faces(mesh)) {
      std::array<std::int32_t, 4> face{};
      for (std::size_t a = 0; a < 4; ++a) {
        auto& index = local[static_cast<std::size_t>(f[a])];
        if (index < 0) {
          index = static_cast<std::int32_t>(surface_template.nodes.size());
          surface_template.nodes.push_back(f[a]);
        }
        face[a] = index;
      }
      surface_template.faces.push_back(face);
    }
  }
  double next_snapshot = 0.0;
  for (long n = 0; n < steps && next_sample < result.time_s.size(); ++n) {
    force.setZero();
    for (std::size_t s = 0; s < load_weights.size(); ++s) {
      const double fz = -force_at(s, solver.time_s());  // downward load, z up
      for (std::size_t a = 0; a < load_weights[s].nodes.size(); ++a) {
        force[3 * load_weights[s].nodes[a] + 2] += fz * load_weights[s].weights[a];
      }
    }
    solver.step(force);
    const double t_half = solver.time_s() - 0.5 * dt;
    std::vector<Eigen::Vector3d> current(receivers.size(), Eigen::Vector3d::Zero());
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      for (std::size_t a = 0; a < receiver_weights[j].nodes.size(); ++a) {
        current[j] +=
            receiver_weights[j].weights[a] * solver.velocity().segment<3>(3 * receiver_weights[j].nodes[a]);
      }
    }
    while (next_sample < result.time_s.size() && sample_time(next_sample) <= t_half) {
      const double w = (sample_time(next_sample) - previous_time) / (t_half - previous_time);
      for (std::size_t j = 0; j < receivers.size(); ++j) {
        const Eigen::Vector3d v = (1.0 - w) * previous[j] + w * current[j];
        for (int c = 0; c < 3; ++c)
          result.velocity_m_per_s[j][static_cast<std::size_t>(c)][next_sample] = v[c];
      }
      ++next_sample;
    }
    previous = current;
    previous_time = t_half;
    // Displacements uⁿ⁺¹ at t_{n+1}, interpolated the same way.
    std::vector<Eigen::Vector3d> current_u(receivers.size(), Eigen::Vector3d::Zero());
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      for (std::size_t a = 0; a < receiver_weights[j].nodes.size(); ++a) {
        current_u[j] += receiver_weights[j].weights[a] *
                        solver.displacement().segment<3>(3 * receiver_weights[j].nodes[a]);
      }
    }
    while (next_u_sample < result.time_s.size() && sample_time(next_u_sample) <= solver.time_s()) {
      const double w = (sample_time(next_u_sample) - previous_u_time) / (solver.time_s() - previous_u_time);
      for (std::size_t j = 0; j < receivers.size(); ++j) {
        const Eigen::Vector3d u = (1.0 - w) * previous_u[j] + w * current_u[j];
        for (int c = 0; c < 3; ++c)
          result.displacement_m[j][static_cast<std::size_t>(c)][next_u_sample] = u[c];
      }
      ++next_u_sample;
    }
    previous_u = current_u;
    previous_u_time = solver.time_s();
    const double time_s = solver.time_s() - lead;  // t of the record (negative during the lead)
    if (o.snapshot_interval_s > 0.0 && time_s >= next_snapshot) {
      SurfaceSnapshot snap = surface_template;
      snap.time_s = time_s;
      for (auto node : snap.nodes) {
        const Eigen::Index d = 3 * node;
        snap.velocity_m_per_s.push_back(
            {solver.velocity()[d], solver.velocity()[d + 1], solver.velocity()[d + 2]});
        snap.displacement_m.push_back(
            {solver.displacement()[d], solver.displacement()[d + 1], solver.displacement()[d + 2]});
      }
      result.snapshots.push_back(std::move(snap));
      if (o.volume_snapshots && volume_snapshot) {
        volume_snapshot(mesh, time_s, solver.displacement(), solver.velocity());
      }
      next_snapshot += o.snapshot_interval_s;
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress && std::chrono::duration<double>(now - last_report).count() > 2.0) {
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - started).count();
      progress({n + 1, steps, time_s, elapsed,
                elapsed / static_cast<double>(n + 1) * static_cast<double>(steps - n - 1)});
    }
  }
  result.steps = solver.steps();
  // Accelerations from the sampled velocities.
  result.acceleration_m_per_s2 = result.velocity_m_per_s;
  const std::size_t m = result.time_s.size();
  for (std::size_t j = 0; j < receivers.size(); ++j) {
    for (std::size_t c = 0; c < 3; ++c) {
      const auto& v = result.velocity_m_per_s[j][c];
      auto& a = result.acceleration_m_per_s2[j][c];
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(i + 1, m - 1);
        a[i] = hi > lo ? (v[hi] - v[lo]) / (static_cast<double>(hi - lo) * loads.dt_s) : 0.0;
      }
    }
  }
  if (o.snapshot_interval_s > 0.0) result.mesh_used = mesh;
  result.wall_s = seconds_since(started);
  return result;
}

}  // namespace railvib::soil
