// Lamb's problem: the vertical surface displacement of an undamped homogeneous halfspace under a
// vertical Hann force pulse, from the halfspace method (wavenumber integration of the ring
// Green's function, complex-frequency FFT synthesis) against Pekeris' closed form convolved with
// the same pulse (halfspace/lamb_pulse.hpp). The soil is the paper's validation halfspace
// (E 250 MPa, ν 0.3, ρ 1500 kg/m³) without damping: the closed form is elastic.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "railvib/common/csv.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/halfspace/lamb_pulse.hpp"
#include "railvib/halfspace/time_synthesis.hpp"
#include "railvib/halfspace/wavenumber_integration.hpp"
#include "railvib/validation/soil_cases.hpp"

namespace railvib::validation {

namespace {

/// The criterion: the largest difference over the whole window within 1 % of the peak (the
/// synthesis error budget measured in tests/halfspace/lamb_time_domain_test.cpp is ~0.1 %).
constexpr double kLambTolerance = 0.01;

}  // namespace

CaseReport run_lamb_case(const std::filesystem::path& suite_dir, bool quick, const ProgressLine& progress) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "lamb";
  report.title = "Lamb's problem: the layered-halfspace method against Pekeris' closed form";
  report.folder = "lamb";
  SoilLayer soil;
  soil.youngs_modulus_pa = 250e6;
  soil.poisson_ratio = 0.3;
  soil.density_kg_per_m3 = 1500.0;
  soil.damping_ratio = 0.0;
  const halfspace::HannForcePulse pulse{1000.0, 0.02};
  const double dt = 5e-4;
  const std::size_t n = 600;  // 0.3 s: every arrival at 32 m has passed
  std::vector<double> force(n), time(n);
  for (std::size_t i = 0; i < n; ++i) {
    time[i] = static_cast<double>(i) * dt;
    force[i] = pulse.force_n(time[i]);
  }
  halfspace::SynthesisOptions synthesis;
  synthesis.max_amplification = 100.0;  // e^{ηT}: keeps the integration error below 0.12 %
  const halfspace::SynthesisPlan plan = halfspace::plan_synthesis(dt, n, 0.0, 1000.0, synthesis);
  const std::vector<double> distances =
      quick ? std::vector<double>{2.0, 8.0} : std::vector<double>{2.0, 8.0, 32.0};
  std::vector<std::vector<double>> synthesised, closed_form;
  std::vector<std::string> header{"time_s"};
  for (double r : distances) {
    if (progress) progress(fmt::format("lamb: r = {} m", r));
    const auto transfer = [&](std::complex<double> omega) {
      const halfspace::RingIntegrator ring({soil}, omega, r, halfspace::AxisymmetricShape::point, 0.0,
                                           {true, false, false});
      return ring.at(r).vertical_z;
    };
    synthesised.push_back(halfspace::synthesize_response(plan, force, transfer, n));
    std::vector<double> exact(n);
    double peak = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      exact[i] = halfspace::lamb_vertical_hann_pulse_displacement_m(
          pulse.peak_force_n, pulse.duration_s, r, time[i], soil.shear_modulus_pa(),
          soil.shear_wave_speed_m_per_s(), soil.poisson_ratio);
      peak = std::max(peak, std::abs(exact[i]));
    }
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(synthesised.back()[i] - exact[i]));
    closed_form.push_back(exact);
    report.criteria.push_back(at_most(fmt::format("largest difference / peak displacement at {} m", r),
                                      worst / peak, kLambTolerance));
    header.push_back(fmt::format("uz_r{}_halfspace_m", r));
    header.push_back(fmt::format("uz_r{}_closed_form_m", r));
  }
  std::vector<const std::vector<double>*> columns{&time};
  for (std::size_t j = 0; j < distances.size(); ++j) {
    columns.push_back(&synthesised[j]);
    columns.push_back(&closed_form[j]);
  }
  const auto dir = suite_dir / report.folder;
  std::filesystem::create_directories(dir);
  StagedOutput out(dir);
  out.add("surface_displacement.csv", [&](std::ostream& o) { write_csv(o, header, columns); });
  out.commit();
  for (std::size_t j = 0; j < distances.size(); ++j) {
    FigureSpec f;
    f.id = fmt::format("lamb_r{}", distances[j]);
    f.title = fmt::format(
        "Vertical surface displacement at {} m under a 20 ms, 1 kN Hann pulse (down positive)", distances[j]);
    f.csv = report.folder + "/surface_displacement.csv";
    f.x = "time_s";
    f.y = {header[1 + 2 * j], header[2 + 2 * j]};
    f.labels = {"halfspace method", "closed form (Pekeris)"};
    f.xlabel = "time [s]";
    f.ylabel = "displacement [m]";
    report.figures.push_back(f);
  }
  report.summary = fmt::format(
      "Homogeneous elastic halfspace (E 250 MPa, nu 0.3, rho 1500 kg/m3, no damping) under a vertical point "
      "force sin^2(pi t/T), T = 20 ms, 1 kN. The halfspace method's vertical surface displacement over 0.3 s "
      "at {} m is compared sample by sample with Pekeris' closed form convolved with the same pulse; the "
      "criterion is 1 % of the peak over the whole window (arrivals, Rayleigh pulse and return to rest).",
      fmt::join(distances, ", "));
  report.wall_time_s = seconds_since(start);
  return report;
}

}  // namespace railvib::validation
