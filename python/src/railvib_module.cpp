// The Python module `railvib` (its compiled part, railvib._railvib): the in-memory pipeline of
// pipeline/ for scripts — a case read once and edited by key path, the vehicle–track, soil and
// metrics stages and the whole chain with results as numpy arrays and dicts, and the program's
// calibrations. Errors are Python exceptions carrying the program's messages: InvalidInput (a
// ValueError) for bad input, NumericalError (a RuntimeError) when a computation fails. Units are
// SI, with the unit in every name, as in the program's files.
#include <fmt/format.h>
#include <pybind11/complex.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "case_values.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/metrics/receiver_metrics.hpp"
#include "railvib/pipeline/assess_stage.hpp"
#include "railvib/pipeline/calibration.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/simulate.hpp"
#include "railvib/pipeline/soil_stage.hpp"
#include "railvib/pipeline/track_stage.hpp"

namespace py = pybind11;
namespace pl = railvib::pipeline;

namespace {

/// A numpy copy of a vector.
py::array_t<double> array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// A numpy copy of rows of equal length: shape (rows, columns).
template <class Rows>
py::array_t<double> matrix(const Rows& rows) {
  const std::size_t n = rows.size(), m = n ? rows[0].size() : 0;
  py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j)
      a(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = rows[i][j];
  }
  return out;
}

/// A JSON text as Python objects (json.loads).
py::object from_json_text(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

/// The sample times t_i = origin + i dt of a record of n samples [s].
py::array_t<double> sample_times(double origin_s, double dt_s, std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = origin_s + static_cast<double>(i) * dt_s;
  return array(t);
}

/// The vehicle–track run: times, sleeper forces, contact forces, vehicle states, summary.
py::dict track_dict(const pl::TrackRun& run) {
  const auto& r = run.result;
  py::dict d;
  d["time_s"] = array(r.time_s);
  d["sleeper_x_m"] = array(r.sleeper_x_m);
  d["sleeper_force_n"] = matrix(r.sleeper_force_n);
  d["contact_force_n"] = matrix(r.contact_force_n);
  d["rail_deflection_under_wheel_m"] = matrix(r.rail_deflection_under_wheel_m);
  py::dict displacement, velocity, acceleration;
  for (std::size_t k = 0; k < railvib::vehicle_track::kVehicleBodyNames.size(); ++k) {
    const char* name = railvib::vehicle_track::kVehicleBodyNames[k];
    displacement[name] = array(r.displacement[k]);
    velocity[name] = array(r.velocity[k]);
    acceleration[name] = array(r.acceleration[k]);
  }
  d["displacement"] = displacement;
  d["velocity"] = velocity;
  d["acceleration"] = acceleration;
  const auto& s = r.summary;
  d["summary"] = py::dict(py::arg("peak_contact_force_n") = s.peak_contact_force_n,
                          py::arg("min_contact_force_n") = s.min_contact_force_n,
                          py::arg("static_wheel_load_n") = s.static_wheel_load_n,
                          py::arg("peak_sleeper_force_n") = s.peak_sleeper_force_n,
                          py::arg("static_sleeper_force_sum_n") = s.static_sleeper_force_sum_n,
                          py::arg("static_vehicle_load_n") = s.static_vehicle_load_n,
                          py::arg("peak_sleeper_index") = s.peak_sleeper_index,
                          py::arg("vehicle_modes_hz") = s.vehicle_modes_hz,
                          py::arg("defect_times_s") = s.defect_times_s);
  d["wall_time_s"] = run.wall_time_s;
  return d;
}

/// The soil response: times, each receiver's velocity (3 × samples, x y z, z up), the band.
py::dict soil_dict(const pl::SoilResponse& r) {
  py::dict d;
  d["method"] = r.method;
  const std::size_t n = r.velocity_m_per_s.empty() ? 0 : r.velocity_m_per_s.front()[0].size();
  d["time_s"] = sample_times(r.time_origin_s, r.dt_s, n);
  py::dict velocity;
  for (std::size_t j = 0; j < r.velocity_m_per_s.size(); ++j)
    velocity[r.receivers[j].name.c_str()] = matrix(r.velocity_m_per_s[j]);
  d["velocity_m_per_s"] = velocity;
  d["band_limit_hz"] = r.band_limit_hz;
  if (r.converged)
    d["convergence"] =
        from_json_text(pl::convergence_json(*r.converged, r.receivers, r.convergence_rules).dump());
  if (r.fe) d["fe_summary"] = from_json_text(r.fe_summary.dump());
  return d;
}

/// The records of velocities given as {name: (3, n) array}, in the case's receiver order, with
/// their positions.
pl::SoilResponse response_from_arrays(const pl::Case& c, double dt_s, double start_time_s,
                                      const py::dict& velocities) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw railvib::InvalidInput(fmt::format("assess: dt_s = {}: must be > 0 s", dt_s));
  if (!std::isfinite(start_time_s))
    throw railvib::InvalidInput(fmt::format("assess: start_time_s = {}: must be finite", start_time_s));
  pl::SoilResponse r;
  r.dt_s = dt_s;
  r.time_origin_s = start_time_s;
  for (const auto& [key, value] : velocities) {
    const std::string name = py::str(key);
    if (std::none_of(c.receivers.begin(), c.receivers.end(),
                     [&](const railvib::Receiver& x) { return x.name == name; }))
      throw railvib::InvalidInput("assess: receiver '" + name + "' is not among the case's [[receivers]]");
  }
  for (const railvib::Receiver& receiver : c.receivers) {
    if (!velocities.contains(receiver.name)) continue;
    const auto a = velocities[py::str(receiver.name)]
                       .cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    if (a.ndim() != 2 || a.shape(0) != 3)
      throw railvib::InvalidInput("assess: receiver '" + receiver.name +
                                  "': the velocity must have shape (3, samples)");
    const auto v = a.unchecked<2>();
    if (v.shape(1) < 2)
      throw railvib::InvalidInput("assess: receiver '" + receiver.name +
                                  "': a record needs at least two samples");
    if (!r.velocity_m_per_s.empty() &&
        static_cast<std::size_t>(v.shape(1)) != r.velocity_m_per_s.front()[0].size())
      throw railvib::InvalidInput("assess: receiver '" + receiver.name +
                                  "': every receiver's record must have the same samples");
    std::array<std::vector<double>, 3> rows;
    for (py::ssize_t k = 0; k < 3; ++k) {
      for (py::ssize_t i = 0; i < v.shape(1); ++i) rows[static_cast<std::size_t>(k)].push_back(v(k, i));
    }
    r.receivers.push_back(receiver);
    r.velocity_m_per_s.push_back(std::move(rows));
  }
  if (r.receivers.empty()) throw railvib::InvalidInput("assess: no receiver velocities given");
  return r;
}

/// The metrics of a response as metrics.json's dict.
py::object metrics_dict(const std::vector<railvib::metrics::ReceiverMetrics>& m, const pl::Case& c) {
  return from_json_text(railvib::metrics::metrics_json_text(m, c.assessment));
}

/// A fit's record (fit.json beside the calibrated case) and the calibrated case.
py::dict calibration_dict(const std::string& out_file) {
  const std::filesystem::path out(out_file);
  py::dict d;
  d["case_file"] = out.string();
  d["fit"] = from_json_text(railvib::read_text_file(out.parent_path() / "fit.json"));
  return d;
}

void bind_case(py::module_& m) {
  py::class_<pl::Case>(m, "Case",
                       "A railvib case: every block read and checked; values read and set by key path")
      .def_static(
          "load",
          [](const std::string& path) {
            if (path.empty())
              throw railvib::InvalidInput(
                  "Case.load: give a case file (Case.default() is the embedded case)");
            return pl::read_case(path);
          },
          py::arg("path"), "Reads and checks a case file (TOML)")
      .def_static(
          "default", [] { return pl::parse_case(pl::default_case_text(), pl::default_case_name(), "."); },
          "The embedded Brussels T2000 case")
      .def_static(
          "from_text",
          [](const std::string& text, const std::string& name, const std::string& base) {
            return pl::parse_case(text, name, base);
          },
          py::arg("text"), py::arg("name") = "<text>", py::arg("base_directory") = ".")
      .def_property_readonly("source", [](const pl::Case& c) { return c.source; })
      .def_property_readonly("text", [](const pl::Case& c) { return c.text; })
      .def_property_readonly("receivers",
                             [](const pl::Case& c) {
                               py::list out;
                               for (const auto& r : c.receivers)
                                 out.append(py::dict(py::arg("name") = r.name, py::arg("x_m") = r.x_m,
                                                     py::arg("y_m") = r.y_m, py::arg("z_m") = r.z_m));
                               return out;
                             })
      .def(
          "get",
          [](const pl::Case& c, const std::string& key) { return railvib::python::case_value(c, key); },
          py::arg("key"),
          "The value at a key path such as \"vehicle.speed_m_per_s\" or \"soil.layers[1].youngs_modulus_pa\"")
      .def(
          "set",
          [](pl::Case& c, const std::string& key, const py::object& value) {
            railvib::python::set_case_value(c, key, value);
          },
          py::arg("key"), py::arg("value"),
          "Sets the value at a key path; the case is read and checked again")
      .def("__getitem__",
           [](const pl::Case& c, const std::string& key) { return railvib::python::case_value(c, key); })
      .def("__setitem__", [](pl::Case& c, const std::string& key,
                             const py::object& value) { railvib::python::set_case_value(c, key, value); })
      .def("copy", [](const pl::Case& c) { return c; })
      .def("__repr__", [](const pl::Case& c) { return "<railvib.Case " + c.source + ">"; });
}

void bind_stages(py::module_& m) {
  py::class_<railvib::halfspace::SuperpositionGreensCache,
             std::shared_ptr<railvib::halfspace::SuperpositionGreensCache>>(
      m, "GreensCache",
      "The halfspace's Green's functions kept across runs on the same soil, receivers, sleepers and time "
      "grid")
      .def(py::init<>())
      .def_property_readonly("reused_bins", &railvib::halfspace::SuperpositionGreensCache::reused_bins)
      .def_property_readonly("evaluated_bins", &railvib::halfspace::SuperpositionGreensCache::evaluated_bins);
  m.def(
      "track", [](const pl::Case& c) { return track_dict(pl::run_track(c)); }, py::arg("case"),
      "The vehicle-track stage: sleeper forces, contact forces, vehicle states (numpy arrays), summary");
  m.def(
      "halfspace_frf",
      [](const pl::Case& c, std::optional<double> fmax_hz, bool components) {
        const double fmax = fmax_hz.value_or(pl::frequency_response_band_hz(c));
        if (!(fmax > c.halfspace->fmin_hz) || !(fmax <= 1e5)) {
          throw railvib::InvalidInput(
              fmt::format("halfspace_frf: fmax_hz = {}: must be in (halfspace.fmin_hz = {}, 1e5] Hz", fmax,
                          c.halfspace->fmin_hz));
        }
        const auto frf = pl::halfspace_frf(c, fmax, components);
        const std::size_t nf = frf.frequency_hz.size(), nr = c.receivers.size();
        py::array_t<std::complex<double>> uz({static_cast<py::ssize_t>(nf), static_cast<py::ssize_t>(nr)});
        auto a = uz.mutable_unchecked<2>();
        for (std::size_t k = 0; k < nf; ++k) {
          for (std::size_t j = 0; j < nr; ++j)
            a(static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(j)) = frf.flexibility_m_per_n[k][j](2, 2);
        }
        py::list names;
        for (const auto& r : c.receivers) names.append(r.name);
        return py::dict(py::arg("frequency_hz") = array(frf.frequency_hz), py::arg("receivers") = names,
                        py::arg("uz_m_per_n") = uz);
      },
      py::arg("case"), py::arg("fmax_hz") = py::none(), py::arg("components") = false,
      "The vertical surface flexibility u_z/F_z (z down) of the [halfspace] load at each receiver: frequency "
      "x receiver");
  m.def(
      "simulate",
      [](const pl::Case& c, const std::string& soil_method, const std::string& out_dir,
         std::shared_ptr<railvib::halfspace::SuperpositionGreensCache> greens) {
        pl::SimulateOptions o;
        o.soil_method = soil_method;
        o.out_dir = out_dir;
        o.greens = std::move(greens);
        pl::SimulateResult r;
        {
          const pl::Case copy = c;  // the caller's case may change in another thread meanwhile
          py::gil_scoped_release release;
          r = pl::simulate(copy, o);
        }
        py::dict d;
        d["track"] = track_dict(*r.track);
        d["soil"] = soil_dict(*r.soil);
        if (r.halfspace_reference) d["halfspace_reference"] = soil_dict(*r.halfspace_reference);
        d["metrics"] = metrics_dict(r.metrics, c);
        d["band_limit"] = from_json_text(r.band_limit.dump());
        d["wall_time_s"] = r.wall_time_s;
        return d;
      },
      py::arg("case"), py::arg("soil_method") = "halfspace", py::arg("out_dir") = "",
      py::arg("greens") = nullptr,
      "The whole chain in memory (a run folder too with out_dir): {'track', 'soil', 'metrics', 'band_limit', "
      "...}");
  m.def(
      "assess",
      [](const pl::Case& c, double dt_s, const py::dict& velocities, double start_time_s) {
        const pl::SoilResponse r = response_from_arrays(c, dt_s, start_time_s, velocities);
        return metrics_dict(pl::assess(pl::receiver_records(r), c.assessment, "assess"), c);
      },
      py::arg("case"), py::arg("dt_s"), py::arg("velocity_m_per_s"), py::arg("start_time_s") = 0.0,
      "The metrics and verdicts (metrics.json's dict) of velocities {receiver: (3, samples) array}");
}

void bind_calibration(py::module_& m) {
  m.def(
      "calibrate_track",
      [](const std::string& case_file, const std::string& receptance, const std::string& out,
         std::optional<double> fmin_hz, std::optional<double> fmax_hz, bool fit_sleeper_mass,
         double magnitude_noise, double phase_noise_deg) {
        pl::CalibrateTrackOptions a;
        a.case_file = case_file;
        a.receptance_file = receptance;
        a.out_file = out;
        a.fmin_hz = fmin_hz;
        a.fmax_hz = fmax_hz;
        a.fit_sleeper_mass = fit_sleeper_mass;
        a.magnitude_noise = magnitude_noise;
        a.phase_noise_deg = phase_noise_deg;
        pl::calibrate_track(a);
        return calibration_dict(out);
      },
      py::arg("case_file"), py::arg("receptance"), py::arg("out"), py::arg("fmin_hz") = py::none(),
      py::arg("fmax_hz") = py::none(), py::arg("fit_sleeper_mass") = false, py::arg("magnitude_noise") = 0.0,
      py::arg("phase_noise_deg") = 0.0,
      "`railvib calibrate track`: writes the calibrated case `out` and fit.json beside it; returns "
      "fit.json's dict");
  m.def(
      "calibrate_soil",
      [](const std::string& case_file, const std::string& ppv, const std::string& out,
         const std::string& force, double noise, double band_hz, const std::string& fit_damping) {
        pl::CalibrateSoilOptions a;
        a.case_file = case_file;
        a.ppv_file = ppv;
        a.out_file = out;
        a.force_file = force;
        a.noise = noise;
        a.band_hz = band_hz;
        a.fit_damping = fit_damping;
        pl::calibrate_soil(a);
        return calibration_dict(out);
      },
      py::arg("case_file"), py::arg("ppv"), py::arg("out"), py::arg("force") = "", py::arg("noise") = 0.0,
      py::arg("band_hz") = 0.0, py::arg("fit_damping") = "",
      "`railvib calibrate soil`: writes the calibrated case `out` and fit.json beside it; returns fit.json's "
      "dict");
}

}  // namespace

PYBIND11_MODULE(_railvib, m) {
  m.doc() = "railvib: ground vibration from railway vehicles (the in-memory pipeline)";
  py::register_exception<railvib::InvalidInput>(m, "InvalidInput", PyExc_ValueError);
  py::register_exception<railvib::NumericalError>(m, "NumericalError", PyExc_RuntimeError);
  m.attr("__version__") = pl::program_version();
  m.attr("git_revision") = pl::git_revision();
  m.def(
      "set_log_level",
      [](const std::string& level) {
        if (level != "debug" && level != "info" && level != "warn" && level != "error" && level != "off") {
          throw railvib::InvalidInput("set_log_level: \"" + level +
                                      "\": give \"debug\", \"info\", \"warn\", \"error\" or \"off\"");
        }
        spdlog::set_level(spdlog::level::from_str(level));
      },
      py::arg("level"), "The log's level: \"info\" (the default), \"warn\", \"error\" or \"off\"");
  spdlog::set_pattern("railvib: %v");
  bind_case(m);
  bind_stages(m);
  bind_calibration(m);
}
