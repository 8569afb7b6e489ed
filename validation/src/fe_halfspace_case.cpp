// The 3D FE soil against the layered-halfspace method on the same problem: a 0.5 m disc on the
// ground surface loaded from rest by a 40 ms Hann pulse of 10 kN, receivers on the surface. The
// FE model is the paper's: a half-sphere with Lysmer–Kuhlemeyer dashpots on its border and
// Rayleigh damping matched to β (soil/fe_simulation.hpp); the reference is exact for the layered
// halfspace (halfspace/site_response.hpp). Both are band-limited by the same raised cosine over
// the top 20 % of f_max, so their histories compare sample by sample, border echoes included.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "railvib/common/csv.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/soil/fe_simulation.hpp"
#include "railvib/validation/soil_cases.hpp"

namespace railvib::validation {

namespace {

/// Criteria of the comparison within the resolved band: 8 elements per shear wavelength at f_max
/// on the default half-sphere, whose shell grades coarser and whose dashpots echo a few percent
/// over the window (docs/theory.md), allow 10 % on the peak and 0.97 on the correlation — twice
/// the domain-size study's bounds, which hold for the axisymmetric model at λ_R/15 elements.
constexpr double kPeakTolerance = 0.10;
constexpr double kMinimumCorrelation = 0.97;
/// Largest share of the unfiltered FE velocity's energy above the load band (1.25 f_max). The
/// band-limited load carries 2e-7 there and the reference's 0.2 s record 0.3 % (its truncation);
/// measured after the load fix 1.0 % (quick) and 0.1 % (full), against 5-17 % when the load was
/// cut at its onset (tests/soil/fe_load_band_test.cpp). The bound, twice the quick value, was set
/// after that measurement.
constexpr double kMaximumShareAboveBand = 0.02;

std::vector<SoilLayer> homogeneous_validation_soil() {
  SoilLayer s;  // K2009's homogeneous validation halfspace (PROVENANCE.md)
  s.youngs_modulus_pa = 250e6;
  s.poisson_ratio = 0.3;
  s.density_kg_per_m3 = 1500.0;
  s.damping_ratio = 0.0002;
  return {s};
}

}  // namespace

std::vector<SoilLayer> paper_layered_site() {
  SoilLayer top;  // K2009's layered site (datasets/brussels_t2000/case.toml)
  top.thickness_m = 2.5;
  top.youngs_modulus_pa = 120e6;
  top.poisson_ratio = 0.3;
  top.density_kg_per_m3 = 1600.0;
  top.damping_ratio = 0.0003;
  SoilLayer bottom = top;
  bottom.thickness_m = std::numeric_limits<double>::infinity();
  bottom.youngs_modulus_pa = 704e6;
  bottom.density_kg_per_m3 = 3500.0;
  return {top, bottom};
}

double energy_share_above(const std::vector<double>& v, double dt_s, double frequency_hz) {
  const Spectrum s = real_fourier_transform(v, dt_s);
  double all = 0.0, above = 0.0;
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    all += std::norm(s.value[k]);
    if (s.frequency_hz[k] > frequency_hz) above += std::norm(s.value[k]);
  }
  return all > 0.0 ? above / all : 0.0;
}

Agreement agreement(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  double ab = 0.0, aa = 0.0, bb = 0.0, peak_a = 0.0, peak_b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
    peak_a = std::max(peak_a, std::abs(a[i]));
    peak_b = std::max(peak_b, std::abs(b[i]));
  }
  return {peak_a / peak_b, ab / std::sqrt(aa * bb)};
}

CaseReport run_fe_halfspace_case(const std::filesystem::path& suite_dir, bool quick,
                                 const ProgressLine& progress) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "fe-halfspace";
  report.title = "3D FE soil against the layered-halfspace method (disc pulse, homogeneous and layered)";
  report.folder = "fe_halfspace";
  const double fmax_hz = quick ? 30.0 : 50.0;
  const double dt = 2e-4, duration = quick ? 0.2 : 0.3, pulse_s = 0.04;
  const std::vector<double> distances =
      quick ? std::vector<double>{2.0, 8.0} : std::vector<double>{2.0, 8.0, 14.0};
  std::vector<double> force, time;
  for (double t = 0.0; t <= duration + 1e-12; t += dt) {
    time.push_back(t);
    force.push_back(t < pulse_s ? 1e4 * std::pow(std::sin(std::numbers::pi * t / pulse_s), 2) : 0.0);
  }
  std::vector<Receiver> receivers;
  for (double r : distances) receivers.push_back({fmt::format("r{}", r), 0.0, r, 0.0});
  const auto dir = suite_dir / report.folder;
  std::filesystem::create_directories(dir);
  double fe_energy_above_band = 0.0;
  std::string outside_core;
  for (const auto& [site, profile] :
       {std::pair<std::string, std::vector<SoilLayer>>{"homogeneous", homogeneous_validation_soil()},
        {"layered", paper_layered_site()}}) {
    if (progress) progress(fmt::format("fe-halfspace: {} soil, FE at {} Hz", site, fmax_hz));
    soil::FeSoilOptions options;
    options.fmax_hz = fmax_hz;
    soil::FeLoads loads;
    loads.from_rest = true;
    loads.dt_s = dt;
    soil::Footprint disc;
    disc.shape = soil::Footprint::Shape::disc;
    disc.radius_m = 0.5;
    loads.footprints = {disc};
    loads.forces_n = {force};
    const soil::FeRunResult fe = soil::run_fe_soil(profile, options, loads, receivers);
    halfspace::VerticalLoads reference_loads;
    reference_loads.start = halfspace::VerticalLoads::Start::from_rest;
    reference_loads.dt_s = dt;
    reference_loads.centres_m = {Eigen::Vector2d::Zero()};
    reference_loads.forces_n = {force};
    reference_loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
    reference_loads.footprint.radius_m = 0.5;
    const auto reference = halfspace::receiver_velocities(profile, reference_loads, receivers,
                                                          soil::load_band_limit_hz(options));
    std::vector<std::string> header{"time_s"};
    std::vector<std::vector<double>> series;
    for (std::size_t j = 0; j < distances.size(); ++j) {
      for (int c : {2, 1}) {  // vertical, then radial (y: the receivers lie on the y axis)
        const char axis = "xyz"[c];
        std::vector<double> a = fe.velocity_m_per_s[j][static_cast<std::size_t>(c)];
        std::vector<double> b = reference.velocity_m_per_s[j][static_cast<std::size_t>(c)];
        a.resize(time.size());
        b.resize(time.size());
        fe_energy_above_band =
            std::max(fe_energy_above_band, energy_share_above(a, dt, soil::load_band_limit_hz(options)));
        // Judged within the FE's resolved band: both low-pass filtered alike at f_max (flat to
        // 0.8 f_max). Between f_max and 1.25 f_max the FE's dispersion grows (6.4-8 elements per
        // wavelength); at the quick 30 Hz the unfiltered comparison fails there (docs/theory.md).
        a = low_pass_filtered(a, dt, fmax_hz, 0.2);
        b = low_pass_filtered(b, dt, fmax_hz, 0.2);
        const Agreement g = agreement(a, b);
        // Judged in the half-sphere's uniform core (r <= 0.4 R, its default box core); beyond it
        // the shell grades coarser and the result is reported only.
        const bool in_core = distances[j] <= 0.4 * options.radius_m;
        if (c == 2 && !in_core) {
          outside_core +=
              fmt::format("{}{} at {} m: peak ratio {:.3f}, correlation {:.3f}",
                          outside_core.empty() ? "" : "; ", site, distances[j], g.peak_ratio, g.correlation);
        }
        if (c == 2 && in_core) {
          report.criteria.push_back(
              ratio_within(fmt::format("{}: peak v_z ratio FE/halfspace at {} m", site, distances[j]),
                           g.peak_ratio, kPeakTolerance));
          report.criteria.push_back(
              at_least(fmt::format("{}: correlation of v_z at {} m", site, distances[j]), g.correlation,
                       kMinimumCorrelation));
        }
        header.push_back(fmt::format("v{}_r{}_fe_m_per_s", axis, distances[j]));
        header.push_back(fmt::format("v{}_r{}_halfspace_m_per_s", axis, distances[j]));
        series.push_back(std::move(a));
        series.push_back(std::move(b));
      }
    }
    std::vector<const std::vector<double>*> columns{&time};
    for (const auto& s : series) columns.push_back(&s);
    const std::string file = site + ".csv";
    StagedOutput out(dir);
    out.add(file, [&](std::ostream& o) { write_csv(o, header, columns); });
    out.commit();
    for (std::size_t j = 0; j < distances.size(); ++j) {
      FigureSpec f;
      f.id = fmt::format("fe_halfspace_{}_r{}", site, distances[j]);
      f.title =
          fmt::format("{} soil: vertical surface velocity at {} m (z up), 40 ms 10 kN pulse on a 0.5 m disc",
                      site == "layered" ? "Layered" : "Homogeneous", distances[j]);
      f.csv = report.folder + "/" + file;
      f.x = "time_s";
      f.y = {header[1 + 4 * j], header[2 + 4 * j]};
      f.labels = {"3D FE (half-sphere, dashpots)", "layered halfspace"};
      f.xlabel = "time [s]";
      f.ylabel = "velocity [m/s]";
      report.figures.push_back(f);
    }
  }
  report.criteria.push_back(
      at_most("largest share of the unfiltered FE velocity's energy above the load band",
              fe_energy_above_band, kMaximumShareAboveBand, "-"));
  report.summary = fmt::format(
      "A 0.5 m disc loaded from rest by a 40 ms Hann pulse of 10 kN, on the paper's homogeneous validation "
      "soil (E 250 MPa, nu 0.3, rho 1500, beta 0.0002) and on its layered site (2.5 m of E 120 MPa over E "
      "704 MPa). FE: the default half-sphere of 20 m with dashpots, 8 elements per shear wavelength at {} "
      "Hz; "
      "reference: the layered-halfspace method under the same load filter (flat to f_max, rolled off to 1.25 "
      "f_max). Surface velocities at {} m over {} "
      "s, "
      "border echoes included, both low-pass filtered alike at f_max (flat to 0.8 f_max: the band the mesh "
      "resolves at 10 elements per wavelength): peak within {:.0f} %, correlation at least {}. Unfiltered, "
      "{:.2f} % of the FE velocity's energy lies above the load band (1.25 f_max; at most 2 %): the FE is "
      "driven by the band-limited load from the onset of its filter's precursor, not by one cut at t = 0 "
      "(soil::band_limited_loads). Judged in the uniform core (r <= 0.4 R = 8 m); in the graded shell, "
      "reported only: {}.",
      fmax_hz, fmt::join(distances, ", "), duration, 100 * kPeakTolerance, kMinimumCorrelation,
      100 * fe_energy_above_band, outside_core.empty() ? "none" : outside_core);
  report.wall_time_s = seconds_since(start);
  return report;
}

}  // namespace railvib::validation
