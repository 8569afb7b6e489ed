// The falling-weight test on the layered site (the paper's Fig. 5): 50 kg dropped from 1 m on a
// buffered 0.15 m plate (identification/soil_fit.hpp's modelled drop: a 25 ms half-sine of
// 27.8 kN), peak particle velocity against distance from the 3D FE soil and from the layered-
// halfspace method, both band-limited alike (raised cosine over the top 20 % of f_max). The
// paper compares with PPV measured at the site, which railvib does not have; here the two soil
// methods check each other, and the attenuation law PPV = a r^(−b) fitted to each says how fast
// the vibration decays.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "railvib/common/csv.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/identification/soil_fit.hpp"
#include "railvib/metrics/peak.hpp"
#include "railvib/soil/fe_simulation.hpp"
#include "railvib/validation/soil_cases.hpp"

namespace railvib::validation {

namespace {

/// PPV of the two methods within 10 %: twice the peak tolerance of the pulse comparisons, since a
/// peak of a short band-limited pulse also depends on the FE's dispersion at the band's top.
constexpr double kPpvTolerance = 0.10;

/// Least-squares fit of ln PPV = ln a − b ln r: returns {a, b}.
std::pair<double, double> power_law(const std::vector<double>& r, const std::vector<double>& ppv) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double x = std::log(r[i]), y = std::log(ppv[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {std::exp((sy - slope * sx) / n), -slope};
}

}  // namespace

CaseReport run_falling_weight_case(const std::filesystem::path& suite_dir, bool quick,
                                   const ProgressLine& progress) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "falling-weight";
  report.title = "Falling-weight PPV against distance on the layered site, both soil methods";
  report.paper_figure = "Fig. 5";
  report.folder = "falling_weight";
  const std::vector<SoilLayer> profile = paper_layered_site();
  const double fmax_hz = quick ? 40.0 : 80.0;
  const std::vector<double> distances =
      quick ? std::vector<double>{2.0, 4.0, 8.0} : std::vector<double>{2.0, 4.0, 7.0, 11.0, 16.0};
  const identification::FallingWeightLoad drop;
  const identification::ForceHistory pulse = identification::drop_force_history(drop);
  // The record: the pulse, then rest until the Rayleigh wave has passed the farthest receiver
  // (c_R ≈ 160 m/s in the top layer) and the layer's ringing has decayed.
  const double duration_s = 0.12 + distances.back() / 160.0;
  std::vector<double> force = pulse.force_n;
  force.resize(static_cast<std::size_t>(std::ceil(duration_s / pulse.dt_s)) + 1, 0.0);
  std::vector<Receiver> receivers;
  for (double r : distances) receivers.push_back({fmt::format("r{}", r), 0.0, r, 0.0});

  if (progress) progress(fmt::format("falling-weight: FE at {} Hz, {} receivers", fmax_hz, distances.size()));
  soil::FeSoilOptions options;
  options.fmax_hz = fmax_hz;
  // The quick variant's coarser band is meshed finer: at 40 Hz and 8 elements per wavelength the
  // FE's dispersion at the band's top lifted the PPV to 1.036 / 1.095 / 1.095 of the halfspace's
  // (at the 10 % bound); at 12 it is 1.015-1.042, falling as h² (the element size stays above the
  // full variant's, c_S/640 at 80 Hz).
  options.elements_per_wavelength = quick ? 12.0 : options.elements_per_wavelength;
  soil::FeLoads loads;
  loads.from_rest = true;
  loads.dt_s = pulse.dt_s;
  soil::Footprint plate;
  plate.shape = soil::Footprint::Shape::disc;
  plate.radius_m = drop.plate_radius_m;
  loads.footprints = {plate};
  loads.forces_n = {force};
  const soil::FeRunResult fe = soil::run_fe_soil(profile, options, loads, receivers);
  if (progress) progress("falling-weight: layered halfspace");
  halfspace::VerticalLoads reference_loads;
  reference_loads.start = halfspace::VerticalLoads::Start::from_rest;
  reference_loads.dt_s = pulse.dt_s;
  reference_loads.centres_m = {Eigen::Vector2d::Zero()};
  reference_loads.forces_n = {force};
  reference_loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
  reference_loads.footprint.radius_m = drop.plate_radius_m;
  const auto reference =
      halfspace::receiver_velocities(profile, reference_loads, receivers, soil::load_band_limit_hz(options));

  std::vector<double> ppv_fe_z, ppv_hs_z, ppv_fe_r, ppv_hs_r;
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const std::size_t n = force.size();
    // Judged within the FE's resolved band: both low-pass filtered alike at f_max (flat to
    // 0.8 f_max), as in the fe-halfspace case.
    auto cut = [n, &pulse, fmax_hz](std::vector<double> v) {
      v.resize(n);
      return low_pass_filtered(v, pulse.dt_s, fmax_hz, 0.2);
    };
    ppv_fe_z.push_back(metrics::peak_value(cut(fe.velocity_m_per_s[j][2])));
    ppv_hs_z.push_back(metrics::peak_value(cut(reference.velocity_m_per_s[j][2])));
    ppv_fe_r.push_back(metrics::peak_value(cut(fe.velocity_m_per_s[j][1])));
    ppv_hs_r.push_back(metrics::peak_value(cut(reference.velocity_m_per_s[j][1])));
    report.criteria.push_back(
        ratio_within(fmt::format("vertical PPV ratio FE/halfspace at {} m", distances[j]),
                     ppv_fe_z[j] / ppv_hs_z[j], kPpvTolerance));
  }
  const auto [a_fe, b_fe] = power_law(distances, ppv_fe_z);
  const auto [a_hs, b_hs] = power_law(distances, ppv_hs_z);
  std::vector<double> law_fe, law_hs;
  for (double r : distances) {
    law_fe.push_back(a_fe * std::pow(r, -b_fe));
    law_hs.push_back(a_hs * std::pow(r, -b_hs));
  }
  const auto dir = suite_dir / report.folder;
  std::filesystem::create_directories(dir);
  StagedOutput out(dir);
  out.add("ppv.csv", [&](std::ostream& o) {
    write_csv(o,
              {"distance_m", "ppv_z_fe_m_per_s", "ppv_z_halfspace_m_per_s", "ppv_radial_fe_m_per_s",
               "ppv_radial_halfspace_m_per_s", "power_law_fe_m_per_s", "power_law_halfspace_m_per_s"},
              {&distances, &ppv_fe_z, &ppv_hs_z, &ppv_fe_r, &ppv_hs_r, &law_fe, &law_hs});
  });
  std::vector<double> time(force.size());
  for (std::size_t i = 0; i < time.size(); ++i) time[i] = static_cast<double>(i) * pulse.dt_s;
  out.add("force.csv", [&](std::ostream& o) { write_csv(o, {"time_s", "force_n"}, {&time, &force}); });
  out.commit();
  FigureSpec f;
  f.id = "falling_weight_ppv";
  f.title = fmt::format(
      "Falling weight (50 kg from 1 m) on the layered site: vertical PPV against distance, band below {} Hz; "
      "power laws b = {:.2f} (FE), {:.2f} (halfspace)",
      fmax_hz, b_fe, b_hs);
  f.csv = report.folder + "/ppv.csv";
  f.x = "distance_m";
  f.y = {"ppv_z_fe_m_per_s", "ppv_z_halfspace_m_per_s", "ppv_radial_fe_m_per_s",
         "ppv_radial_halfspace_m_per_s"};
  f.labels = {"vertical, 3D FE", "vertical, layered halfspace", "radial, 3D FE", "radial, layered halfspace"};
  f.xlabel = "distance from the plate [m]";
  f.ylabel = "PPV [m/s]";
  f.xscale = f.yscale = "log";
  f.kind = "loglog-scatter";
  report.figures.push_back(f);
  report.summary = fmt::format(
      "50 kg dropped from 1 m on a rubber-buffered 0.15 m plate (a 25 ms half-sine of {:.1f} kN) on the "
      "paper's "
      "layered site. Vertical PPV at {} m from the 3D FE half-sphere ({} elements per shear wavelength at {} "
      "Hz) and from the layered-halfspace method, both band-limited at {} Hz: within {:.0f} % at each "
      "distance. "
      "Attenuation law PPV = a r^-b: b = {:.2f} (FE), {:.2f} (halfspace). The paper compares with PPV "
      "measured "
      "at the site, which railvib does not hold.",
      metrics::peak_value(pulse.force_n) / 1e3, fmt::join(distances, ", "), options.elements_per_wavelength,
      fmax_hz, fmax_hz, 100 * kPpvTolerance, b_fe, b_hs);
  report.wall_time_s = seconds_since(start);
  return report;
}

}  // namespace railvib::validation
