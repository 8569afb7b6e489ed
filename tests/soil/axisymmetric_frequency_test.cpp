// The axisymmetric model against the analytical halfspace of this suite: the paper's validation
// case (a 0.5 m disc on the homogeneous soil, E 250 MPa, ν 0.3, ρ 1500 kg/m³) and its layered site.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "railvib/halfspace/site_response.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/soil/axisymmetric.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

/// The mesh adapted to f: a square of max(`wavelengths` λ_R, 12 m), elements of
/// min(λ_R/`per_wavelength`, 1 m).
AxisymmetricMeshSpec mesh_for(double f_hz, const SoilLayer& soil, double wavelengths, double per_wavelength) {
  const double rayleigh = 0.9274 * soil.shear_wave_speed_m_per_s() / f_hz;  // c_R/c_S at ν = 0.3
  AxisymmetricMeshSpec spec;
  spec.radius_m = spec.depth_m = std::max(wavelengths * rayleigh, 12.0);
  spec.element_size_m = std::min(rayleigh / per_wavelength, 1.0);
  spec.load_radius_m = 0.5;
  return spec;
}

TEST(AxisymmetricFrequency, DampedSoilMatchesTheHalfspaceFrom5To100Hz) {
  // The frequency-domain solve (complex moduli, dashpots, one sparse LU per frequency) on a soil
  // damped enough (β = 0.1) that waves reflected by the border have decayed by e^{−2πβ·2·3} ≈
  // 2 % before they return to 8 m: |u_z| at 8 m within 5 % of the halfspace with the same β, on
  // meshes of 4 λ_R and 20 elements per λ_R. (The damping makes the amplitude at 8 m sensitive
  // to the mesh's phase error through e^{−β k r}: with 10 elements per λ_R it was 12 % low at
  // 95 Hz. With the paper's β = 0.0002 the reflections do not decay and |u_z| oscillates by
  // ±20 % about the reference even at 10 λ_R: the study of issue 5.) Control: the reference of a
  // soil 10 % stiffer is missed by more.
  auto profile = test::homogeneous();
  profile[0].damping_ratio = 0.1;
  auto stiffer = profile;
  stiffer[0].youngs_modulus_pa *= 1.1;
  halfspace::SurfaceLoad disc;
  disc.shape = halfspace::SurfaceLoad::Shape::disc;
  disc.radius_m = 0.5;
  std::vector<double> frequencies;
  for (double f = 5.0; f <= 100.0 + 1e-9; f += 5.0) frequencies.push_back(f);
  std::vector<halfspace::ComplexFrequency> omegas;
  for (double f : frequencies) omegas.emplace_back(2.0 * std::numbers::pi * f, 0.0);
  const std::vector<Eigen::Vector2d> at_8m{Eigen::Vector2d(8.0, 0.0)};
  const auto reference = halfspace::frequency_sweep(profile, omegas, disc, at_8m, {true, false, false});
  const auto stiffer_reference =
      halfspace::frequency_sweep(stiffer, omegas, disc, at_8m, {true, false, false});
  const auto fe = axisymmetric_frequency_sweep(
      profile, frequencies, [&](double f) { return mesh_for(f, profile[0], 4.0, 20.0); }, {8.0});
  double worst = 0.0, worst_control = 0.0;
  for (std::size_t k = 0; k < frequencies.size(); ++k) {
    const double ratio = std::abs(fe[k][0]) / std::abs(reference[k][0](2, 2));
    const double control = std::abs(fe[k][0]) / std::abs(stiffer_reference[k][0](2, 2));
    worst = std::max(worst, std::abs(ratio - 1.0));
    worst_control = std::max(worst_control, std::abs(control - 1.0));
    std::printf("%5.1f Hz: |u_z| FE / halfspace %.4f (the stiffer soil's %.4f)\n", frequencies[k], ratio,
                control);
  }
  std::printf("worst |u_z| error 5–100 Hz: %.4f (control %.4f)\n", worst, worst_control);
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(worst_control, 0.05);
}

TEST(AxisymmetricFrequency, ThePapersSoilWithAMatchedLayerMatchesTheHalfspaceFrom5To100Hz) {
  // The case: the paper's β = 0.0002, domains of T_d = max(3 λ_R, 10 m) with 12 elements
  // per λ_R, |u_z| at 8 m within 5 % of the halfspace from 5 to 100 Hz. The dashpot border alone
  // cannot do it at this damping (the control, below: 0.75–1.24; docs/theory.md explains why);
  // a perfectly matched layer of 1 λ_R around the domain (σ₀ for R₀ = 1e-4) does. Measured:
  // within 3.8 % (the largest errors at 90–100 Hz, where 8 m is 3.4 λ_R and the mesh's phase
  // error tells; with 20 elements per λ_R 1.3 % on domains of 1.5 λ_R).
  auto profile = test::homogeneous();
  profile[0].damping_ratio = 0.0002;
  halfspace::SurfaceLoad disc;
  disc.shape = halfspace::SurfaceLoad::Shape::disc;
  disc.radius_m = 0.5;
  std::vector<double> frequencies;
  for (double f = 5.0; f <= 100.0 + 1e-9; f += 5.0) frequencies.push_back(f);
  std::vector<halfspace::ComplexFrequency> omegas;
  for (double f : frequencies) omegas.emplace_back(2.0 * std::numbers::pi * f, 0.0);
  const auto reference =
      halfspace::frequency_sweep(profile, omegas, disc, {Eigen::Vector2d(8.0, 0.0)}, {true, false, false});
  auto mesh = [&](double f, bool matched_layer) {
    const double rayleigh = 0.9274 * profile[0].shear_wave_speed_m_per_s() / f;
    AxisymmetricMeshSpec spec;
    spec.radius_m = spec.depth_m = std::max(3.0 * rayleigh, 10.0);
    spec.element_size_m = std::min(rayleigh / 12.0, 1.0);
    spec.load_radius_m = 0.5;
    spec.pml_thickness_m = matched_layer ? rayleigh : 0.0;
    return spec;
  };
  const auto with_pml =
      axisymmetric_frequency_sweep(profile, frequencies, [&](double f) { return mesh(f, true); }, {8.0});
  const auto dashpots_only =
      axisymmetric_frequency_sweep(profile, frequencies, [&](double f) { return mesh(f, false); }, {8.0});
  double worst = 0.0, worst_dashpots = 0.0;
  for (std::size_t k = 0; k < frequencies.size(); ++k) {
    const double exact = std::abs(reference[k][0](2, 2));
    const double ratio = std::abs(with_pml[k][0]) / exact, control = std::abs(dashpots_only[k][0]) / exact;
    worst = std::max(worst, std::abs(ratio - 1.0));
    worst_dashpots = std::max(worst_dashpots, std::abs(control - 1.0));
    std::printf("%5.1f Hz: |u_z| FE / halfspace %.4f with the matched layer, %.4f with dashpots only\n",
                frequencies[k], ratio, control);
  }
  std::printf("worst |u_z| error 5–100 Hz: %.4f with the matched layer, %.4f with dashpots only\n", worst,
              worst_dashpots);
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(worst_dashpots, 0.1);
}

/// The largest |ratio − 1| of |u_r| and of |u_z| over the frequencies.
struct ComponentErrors {
  double radial = 0.0, vertical = 0.0;
};

/// `fe`'s (u_r, u_z) at one distance against the halfspace's `reference` there, frequency by
/// frequency (result[frequency][0] of the two sweeps).
ComponentErrors component_errors(const std::vector<std::vector<Eigen::Vector2cd>>& fe,
                                 const std::vector<std::vector<Eigen::Matrix3cd>>& reference,
                                 const std::vector<double>& frequencies, bool print) {
  ComponentErrors worst;
  for (std::size_t k = 0; k < frequencies.size(); ++k) {
    const Eigen::Matrix3cd& h = reference[k][0];
    const double radial = std::abs(fe[k][0].x()) / std::abs(h(0, 2));
    const double vertical = std::abs(fe[k][0].y()) / std::abs(h(2, 2));
    worst.radial = std::max(worst.radial, std::abs(radial - 1.0));
    worst.vertical = std::max(worst.vertical, std::abs(vertical - 1.0));
    if (print) {
      std::printf("%5.1f Hz: |u_r| FE / halfspace %.4f (|u_r/u_z| %.3f), |u_z| %.4f\n", frequencies[k],
                  radial, std::abs(h(0, 2) / h(2, 2)), vertical);
    }
  }
  return worst;
}

TEST(AxisymmetricFrequency, TheLayeredSitesRadialAndVerticalResponseAt8mMatchTheHalfspace) {
  // The horizontal response of the layered site, checked independently of the 3D FE: the
  // halfspace's u_r and u_z at 8 m of a 0.5 m disc on 2.5 m of E 120 MPa over E 704 MPa (β
  // 0.0003) against the axisymmetric model with a matched layer, 6–22 Hz (the tram's low 1/3-
  // octave bands at 8 m, where u_r/u_z peaks at 1.3 near 17 Hz). Meshes: max(3 λ_R, 12 m) of the
  // bottom layer's Rayleigh wavelength, a matched layer of one such λ_R, elements of 1/12 of the
  // top layer's λ_R (at most 0.5 m). Measured: within 2.1 % (u_r) and 2.9 % (u_z), the largest
  // at 22 Hz; the error grows with frequency, as the mesh's dispersion does (8 % at 28 Hz).
  // Control: the reference of a top layer 20 % thicker (3 m) is missed by more than 10 %
  // (measured 23 % and 63 %; with 10 % thicker the radial error is only 8 %).
  auto profile = test::paper_layered();
  for (auto& l : profile) l.damping_ratio = 0.0003;
  auto thicker = profile;
  thicker.front().thickness_m *= 1.2;
  std::vector<double> frequencies;
  for (double f = 6.0; f <= 22.0 + 1e-9; f += 2.0) frequencies.push_back(f);
  std::vector<halfspace::ComplexFrequency> omegas;
  for (double f : frequencies) omegas.emplace_back(2.0 * std::numbers::pi * f, 0.0);
  halfspace::SurfaceLoad disc;
  disc.shape = halfspace::SurfaceLoad::Shape::disc;
  disc.radius_m = 0.5;
  const std::vector<Eigen::Vector2d> at_8m{Eigen::Vector2d(8.0, 0.0)};
  const auto reference = halfspace::frequency_sweep(profile, omegas, disc, at_8m, {true, true, false});
  const auto thicker_reference =
      halfspace::frequency_sweep(thicker, omegas, disc, at_8m, {true, true, false});
  auto mesh = [&](double f) {
    const double top = 0.9274 * profile.front().shear_wave_speed_m_per_s() / f;
    const double bottom = 0.9274 * profile.back().shear_wave_speed_m_per_s() / f;
    AxisymmetricMeshSpec spec;
    spec.radius_m = spec.depth_m = std::max(3.0 * bottom, 12.0);
    spec.element_size_m = std::min(top / 12.0, 0.5);
    spec.load_radius_m = 0.5;
    spec.pml_thickness_m = bottom;
    return spec;
  };
  const auto fe = axisymmetric_surface_frequency_sweep(profile, frequencies, mesh, {8.0});
  const ComponentErrors worst = component_errors(fe, reference, frequencies, true);
  const ComponentErrors control = component_errors(fe, thicker_reference, frequencies, false);
  std::printf(
      "layered site at 8 m, 6–22 Hz: worst |u_r| error %.4f, |u_z| %.4f; against the thicker top layer "
      "%.4f, %.4f\n",
      worst.radial, worst.vertical, control.radial, control.vertical);
  EXPECT_LT(worst.radial, 0.04);
  EXPECT_LT(worst.vertical, 0.04);
  EXPECT_GT(control.radial, 0.1);
  EXPECT_GT(control.vertical, 0.1);
}

TEST(AxisymmetricTime, DiscPulseMatchesTheHalfspaceReferenceAt2And8m) {
  // The Lamb problem of the 3D tests in the axisymmetric model: a 30 ms Hann pulse of 10 kN on
  // the 0.5 m disc, a 14 m square of 0.125 m elements with dashpots, no damping; the vertical
  // surface velocity at 2 and 8 m over 0.08 s (before the border's echoes reach 8 m) against the
  // halfspace reference. Criteria of the 3D case: peak within 5 %, correlation >= 0.98. Control:
  // a 10 m domain without dashpots, whose echoes arrive inside the window, fails them.
  const auto profile = test::homogeneous();
  const double pulse = 0.03, t_end = 0.08, dt_force = 2.5e-4;
  std::vector<double> force;
  for (double t = 0.0; t <= t_end + 1e-12; t += dt_force)
    force.push_back(t < pulse ? 1e4 * std::pow(std::sin(std::numbers::pi * t / pulse), 2) : 0.0);
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = dt_force;
  loads.centres_m = {Eigen::Vector2d::Zero()};
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = 0.5;
  loads.forces_n = {force};
  const auto reference =
      halfspace::receiver_velocities(profile, loads, {{"A", 2.0, 0.0, 0.0}, {"B", 8.0, 0.0, 0.0}}, 400.0);
  auto compare = [&](const AxisymmetricTimeResponse& fe, std::size_t j) {
    const auto& ref = reference.velocity_m_per_s[j][2];
    double ab = 0.0, aa = 0.0, bb = 0.0, peak_fe = 0.0, peak_ref = 0.0;
    std::size_t i_fe = 0;
    for (std::size_t i = 0; i < ref.size() && static_cast<double>(i) * dt_force <= t_end - 1e-3; ++i) {
      const double t = static_cast<double>(i) * dt_force;
      while (i_fe + 1 < fe.time_s.size() && fe.time_s[i_fe + 1] < t) ++i_fe;
      const double w = std::clamp((t - fe.time_s[i_fe]) / (fe.time_s[i_fe + 1] - fe.time_s[i_fe]), 0.0, 1.0);
      const double a = t < fe.time_s.front()
                           ? 0.0
                           : (1.0 - w) * fe.velocity_m_per_s[j][i_fe] + w * fe.velocity_m_per_s[j][i_fe + 1];
      ab += a * ref[i];
      aa += a * a;
      bb += ref[i] * ref[i];
      peak_fe = std::max(peak_fe, std::abs(a));
      peak_ref = std::max(peak_ref, std::abs(ref[i]));
    }
    return std::pair(peak_fe / peak_ref, ab / std::sqrt(aa * bb));
  };
  AxisymmetricMeshSpec spec;
  spec.radius_m = spec.depth_m = 14.0;
  spec.element_size_m = 0.125;
  spec.load_radius_m = 0.5;
  const AxisymmetricTimeResponse fe =
      axisymmetric_time_response(axisymmetric_model(spec, profile), force, dt_force, {2.0, 8.0}, t_end);
  for (std::size_t j = 0; j < 2; ++j) {
    const auto [peak, correlation] = compare(fe, j);
    std::printf("axisymmetric, r = %s m: peak ratio %.4f, correlation %.4f (dt %.3g s)\n", j == 0 ? "2" : "8",
                peak, correlation, fe.time_step_s);
    EXPECT_NEAR(peak, 1.0, 0.05);
    EXPECT_GE(correlation, 0.98);
  }
  // The spectrum of the response, |V(f)| = |Σ v(t) e^{−iωt} Δt| over the window, against the
  // reference's where the pulse has energy (|V_ref| above 10 % of its largest, 2–60 Hz): within
  // 5 % at 8 m.
  {
    const auto& ref = reference.velocity_m_per_s[1][2];
    std::vector<double> sampled;
    for (std::size_t i = 0; i < ref.size() && static_cast<double>(i) * dt_force <= t_end - 1e-3; ++i) {
      const double t = static_cast<double>(i) * dt_force;
      std::size_t k = 0;
      while (k + 1 < fe.time_s.size() && fe.time_s[k + 1] < t) ++k;
      const double w = std::clamp((t - fe.time_s[k]) / (fe.time_s[k + 1] - fe.time_s[k]), 0.0, 1.0);
      sampled.push_back(t < fe.time_s.front()
                            ? 0.0
                            : (1.0 - w) * fe.velocity_m_per_s[1][k] + w * fe.velocity_m_per_s[1][k + 1]);
    }
    auto spectrum = [&](const std::vector<double>& v, double f) {
      std::complex<double> sum = 0.0;
      for (std::size_t i = 0; i < sampled.size(); ++i)
        sum += v[i] * std::exp(std::complex<double>(
                          0.0, -2.0 * std::numbers::pi * f * static_cast<double>(i) * dt_force));
      return std::abs(sum) * dt_force;
    };
    double largest = 0.0;
    for (double f = 2.0; f <= 60.0; f += 2.0) largest = std::max(largest, spectrum(ref, f));
    double worst = 0.0;
    for (double f = 2.0; f <= 60.0; f += 2.0) {
      const double exact = spectrum(ref, f);
      if (exact >= 0.1 * largest) worst = std::max(worst, std::abs(spectrum(sampled, f) / exact - 1.0));
    }
    std::printf("axisymmetric spectrum at 8 m, 2–60 Hz where the pulse has energy: worst |V| error %.4f\n",
                worst);
    EXPECT_LT(worst, 0.05);
  }
  spec.radius_m = spec.depth_m = 10.0;
  AxisymmetricModel free = axisymmetric_model(spec, profile);
  free.damping_n_s_per_m_per_rad.setZero();
  const auto [peak, correlation] =
      compare(axisymmetric_time_response(free, force, dt_force, {2.0, 8.0}, t_end), 1);
  std::printf("control, 10 m without dashpots, r = 8 m: peak ratio %.4f, correlation %.4f\n", peak,
              correlation);
  EXPECT_TRUE(std::abs(peak - 1.0) > 0.05 || correlation < 0.98);
}

}  // namespace
}  // namespace railvib::soil
