// Accuracy tests of the falling-weight soil calibration (identification/soil_fit.hpp): the modelled
// drop, the forward model (the disc cubature against the exact disc, the components, several
// components from one synthesis, a measured force record), the synthetic-data generator, the fit
// of the paper's layered site from noisy vertical and radial PPV (accuracy, speed), its Jacobian
// against finite differences and ceres::GradientChecker, the report of parameters the data cannot
// determine, a control with data of another model structure, and the input rules. The
// statistical claim (±2σ coverage over 20 noise draws) is in soil_coverage_test.cpp.
//
// The site: the paper's layered soil (parameters.md §3b): a top layer h₁ = 2.5 m, E₁ = 120 MPa,
// ν = 0.3, ρ = 1600 kg/m³ over a halfspace E₂ = 704 MPa, ν = 0.3, ρ = 3500 kg/m³, both with a
// hysteretic damping ratio β = 0.02 (the paper's 0.0003 is not used: the halfspace needs damping
// and 0.02 is typical of soil at small strain). The drop: 50 kg from 1 m on a plate of radius
// 0.15 m with a 25 ms half-sine pulse (parameters.md §4). These tests check the fit's mechanics,
// and the forward model and the data share one fixed band limit of 100 Hz (kBand, which keeps
// them fast); the converged broadband model, its independent reference and the fit of broadband
// data are soil_broadband_test.cpp's.
// Distances: 7 points between 2 and 30 m, roughly geometric (2, 4, 7, 11, 16, 22, 30 m). The
// sensitivities of PPV to h₁ and E₂ oscillate with distance (interference of the waves guided in
// the top layer), and with 2, 3, 5, 8, 12, 19, 30 m the h₁–E₂ correlation at the truth is 0.83
// (0.95 at a fitted point), against 0.67 here: the set was chosen for that (measured with a
// Jacobian at 28 distances; see the report of this change).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/identification/soil_fit.hpp"
#include "railvib_test.hpp"
#include "soil_site_fixture.hpp"

namespace railvib::identification {
namespace {

using railvib::test::is_close;

using test::paper_site;

/// The start of the fits: E₁ 40 % high, h₁ 40 % thick, E₂ 40 % low.
std::vector<SoilLayer> start_profile() {
  std::vector<SoilLayer> s = paper_site();
  s[0].youngs_modulus_pa *= 1.4;
  s[0].thickness_m *= 1.4;
  s[1].youngs_modulus_pa *= 0.6;
  return s;
}

const std::vector<double> kDistances_m = {2.0, 4.0, 7.0, 11.0, 16.0, 22.0, 30.0};

/// A triaxial geophone at each distance: the vertical PPV at every distance, then the radial one
/// (the rows of `railvib synthesize soil`).
std::vector<PpvObservation> vertical_and_radial(const std::vector<double>& distances_m) {
  std::vector<PpvObservation> out = ppv_observations(distances_m, PpvComponent::vertical);
  for (const PpvObservation& o : ppv_observations(distances_m, PpvComponent::radial)) out.push_back(o);
  return out;
}

/// The model's options of these tests: the fixed band limit 100 Hz (f_0 of the 25 ms pulse).
PpvModelOptions band_options(PpvComponent component = PpvComponent::vertical) {
  PpvModelOptions o;
  o.band_limit_hz = 100.0;
  o.component = component;
  return o;
}

/// The fit's options of these tests: the defaults at the fixed band.
SoilFitOptions fit_options() {
  SoilFitOptions o;
  o.model = band_options();
  return o;
}

/// σ of ln PPV of the synthetic measurements ("5 % noise").
constexpr double kNoise = 0.05;

double seconds_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return seconds_since(start);
}

void print_fit(const char* title, const SoilFitResult& r) {
  std::printf("%s\n%s  search: %s\n  correlation:\n", title, r.brief_report().c_str(), r.search_log.c_str());
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    std::printf("   ");
    for (Eigen::Index j = 0; j < r.correlation.cols(); ++j) std::printf(" %+7.3f", r.correlation(i, j));
    std::printf("\n");
  }
}

/// Runs f, expects InvalidInput whose message contains `rule`.
void expect_invalid(const std::function<void()>& f, const std::string& rule) {
  try {
    f();
    ADD_FAILURE() << "no InvalidInput; expected one naming '" << rule << "'";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << "message: " << e.what();
  }
}

TEST(FallingWeightLoad, ModelledDropIsTheHalfSinePulseOfTheDesign) {
  const FallingWeightLoad load;
  // v₀ = √(2 g h) = 4.429 m/s (parameters.md §4); duration π √(m/k_c) = 25.0 ms.
  EXPECT_TRUE(is_close(impact_speed_m_per_s(load), std::sqrt(2.0 * 9.81 * 1.0), 1e-15, 0.0));
  const double duration = pulse_duration_s(load);
  EXPECT_TRUE(is_close(duration, std::numbers::pi * std::sqrt(50.0 / 7.9e5), 1e-15, 0.0));
  EXPECT_GT(duration, 0.020);
  EXPECT_LT(duration, 0.030);
  const ForceHistory f = drop_force_history(load, 100);
  ASSERT_EQ(f.force_n.size(), 101u);
  EXPECT_EQ(f.force_n.front(), 0.0);
  EXPECT_EQ(f.force_n.back(), 0.0);
  // Sample 50 is t = duration/2, where sin(ωt) = 1: the peak m v₀ ω (27.8 kN).
  const double omega = std::sqrt(7.9e5 / 50.0);
  EXPECT_TRUE(is_close(f.force_n[50], 50.0 * impact_speed_m_per_s(load) * omega, 1e-12, 0.0));
  // The impulse 2 m v₀ (an elastic rebound); the rectangle rule on 100 intervals of a half sine
  // errs by π²/(12·100²) = 8.2e-5 relative.
  double impulse = 0.0;
  for (double v : f.force_n) impulse += v * f.dt_s;
  EXPECT_TRUE(is_close(impulse, 2.0 * 50.0 * impact_speed_m_per_s(load), 2e-4, 0.0));
  // The automatic band limit: 77 Hz holds all but 3e-3 of the force energy, / 0.8 (the taper)
  // and rounded up to 10 Hz: 100 Hz.
  EXPECT_EQ(ppv_band_limit_hz(load), 100.0);
  // A measured record is passed through as it is.
  FallingWeightLoad measured;
  measured.dt_s = 1e-3;
  measured.force_n = {0.0, 1.0, 2.0, 0.5};
  const ForceHistory g = drop_force_history(measured);
  EXPECT_EQ(g.dt_s, 1e-3);
  EXPECT_EQ(g.force_n, measured.force_n);
}

TEST(FallingWeightPpv, DiscCubatureAgreesWithTheExactDiscAtAQuarterOfTheCost) {
  // The disc of radius a as 4 point loads (degree-3 rule, 2 distinct sources for receivers on the x
  // axis) against the exact disc (shape factor 2J₁(ka)/(ka), wavenumbers up to 60/a). Measured: the
  // largest relative difference is 2.5e-5, the cubature 0.083 s against 0.355 s for the exact disc
  // on two cores (0.34 s against 1.46 s when they were shared with other jobs). Bound:
  // 1e-3, a margin of 40 over the measured difference and 50 times below the 5 % noise of the data.
  constexpr double kCubatureTolerance = 1e-3;
  const FallingWeightLoad load;
  PpvModelOptions exact = band_options();
  exact.disc_by_cubature = false;
  std::vector<double> cubature_ppv, exact_ppv;
  const double cubature_s = seconds_of(
      [&] { cubature_ppv = falling_weight_ppv(paper_site(), load, kDistances_m, band_options()); });
  const double exact_s =
      seconds_of([&] { exact_ppv = falling_weight_ppv(paper_site(), load, kDistances_m, exact); });
  std::printf("forward evaluation (7 distances, 2-30 m, f_B = 100 Hz): cubature %.3f s, exact disc %.3f s\n",
              cubature_s, exact_s);
  double worst = 0.0;
  for (std::size_t i = 0; i < kDistances_m.size(); ++i) {
    std::printf("  r %5.1f m: PPV %.6e m/s (cubature) %.6e m/s (disc)\n", kDistances_m[i], cubature_ppv[i],
                exact_ppv[i]);
    worst = std::max(worst, std::abs(cubature_ppv[i] / exact_ppv[i] - 1.0));
    EXPECT_TRUE(is_close(cubature_ppv[i], exact_ppv[i], kCubatureTolerance, 0.0)) << "r " << kDistances_m[i];
  }
  std::printf("largest relative difference %.2e\n", worst);
}

TEST(FallingWeightPpv, ComponentsAndAMeasuredForceRecord) {
  const FallingWeightLoad load;
  const PpvModelOptions radial = band_options(PpvComponent::radial);
  const PpvModelOptions vector_sum = band_options(PpvComponent::vector_sum);
  const auto z = falling_weight_ppv(paper_site(), load, kDistances_m, band_options());
  const auto x = falling_weight_ppv(paper_site(), load, kDistances_m, radial);
  const auto v = falling_weight_ppv(paper_site(), load, kDistances_m, vector_sum);
  for (std::size_t i = 0; i < z.size(); ++i) {
    std::printf("  r %5.1f m: PPV z %.4e, x %.4e, vector sum %.4e m/s\n", kDistances_m[i], z[i], x[i], v[i]);
    // The peak of √(v_x² + v_z²) is at least either peak (the peaks come from the same histories,
    // parabola-refined: 1e-3 allows for the refinement) and at most √(PPV_x² + PPV_z²).
    EXPECT_GT(x[i], 0.0);
    EXPECT_GE(v[i], std::max(x[i], z[i]) * (1.0 - 1e-3));
    EXPECT_LE(v[i], std::hypot(x[i], z[i]) * (1.0 + 1e-3));
  }
  EXPECT_EQ(ppv_component('z'), PpvComponent::vertical);
  EXPECT_EQ(ppv_component('x'), PpvComponent::radial);
  EXPECT_EQ(ppv_component('v'), PpvComponent::vector_sum);
  expect_invalid([] { (void)ppv_component('y'); }, "'y' is zero on the axis");
  // Several components in one call, in any order and with a distance repeated: one synthesis at
  // the distinct distances, each row the peak of its component, equal to the single-component
  // calls (the same histories: exact).
  const std::vector<PpvObservation> rows = {{30.0, PpvComponent::radial},    {2.0, PpvComponent::vertical},
                                            {7.0, PpvComponent::vector_sum}, {2.0, PpvComponent::radial},
                                            {30.0, PpvComponent::vertical},  {2.0, PpvComponent::radial}};
  const std::vector<double> three = {2.0, 7.0, 30.0};
  std::vector<double> z3, joint;
  const double single_s =
      seconds_of([&] { z3 = falling_weight_ppv(paper_site(), load, three, band_options()); });
  const double joint_s =
      seconds_of([&] { joint = falling_weight_ppv(paper_site(), load, rows, band_options()); });
  const auto x3 = falling_weight_ppv(paper_site(), load, three, radial);
  const auto v3 = falling_weight_ppv(paper_site(), load, three, vector_sum);
  const std::vector<double> expected = {x3[2], z3[0], v3[1], x3[0], z3[2], x3[0]};
  std::printf("6 rows of 3 components at 3 distances: %.3f s; the vertical PPV at the 3 distances: %.3f s\n",
              joint_s, single_s);
  ASSERT_EQ(joint.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(joint[i], expected[i]) << "row " << i;
  EXPECT_EQ(ppv_component_code(PpvComponent::vertical), 'z');
  EXPECT_EQ(ppv_component_code(PpvComponent::radial), 'x');
  EXPECT_EQ(ppv_component_code(PpvComponent::vector_sum), 'v');
  // The modelled pulse given as a measured record: the same computation, the same PPV.
  const ForceHistory f = drop_force_history(load);
  FallingWeightLoad measured;
  measured.dt_s = f.dt_s;
  measured.force_n = f.force_n;
  const auto m = falling_weight_ppv(paper_site(), measured, kDistances_m, band_options());
  for (std::size_t i = 0; i < z.size(); ++i) EXPECT_EQ(m[i], z[i]);
}

TEST(SyntheticPpv, IsTheModelTimesSeededLogNormalNoise) {
  const FallingWeightLoad load;
  const auto clean = falling_weight_ppv(paper_site(), load, kDistances_m, band_options());
  const auto noisy = synthetic_ppv(paper_site(), load, kDistances_m, kNoise, 7u, band_options());
  std::mt19937 generator(7u);
  std::normal_distribution<double> normal(0.0, kNoise);
  for (std::size_t i = 0; i < clean.size(); ++i)
    EXPECT_DOUBLE_EQ(noisy[i], clean[i] * std::exp(normal(generator)));
  EXPECT_EQ(synthetic_ppv(paper_site(), load, kDistances_m, 0.0, 7u, band_options()), clean);
  // Observations: one draw per row in their order, so the vertical rows first give the vertical
  // data of the same seed, and the radial rows get the next draws.
  const auto rows = vertical_and_radial(kDistances_m);
  const auto both = synthetic_ppv(paper_site(), load, rows, kNoise, 7u, band_options());
  const PpvModelOptions radial = band_options(PpvComponent::radial);
  const auto clean_x = falling_weight_ppv(paper_site(), load, kDistances_m, radial);
  ASSERT_EQ(both.size(), 2 * clean.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    EXPECT_EQ(both[i], noisy[i]);
    EXPECT_DOUBLE_EQ(both[clean.size() + i], clean_x[i] * std::exp(normal(generator)));
  }
  expect_invalid([&] { (void)synthetic_ppv(paper_site(), load, kDistances_m, -0.1, 7u); }, "noise = -0.1");
}

TEST(SoilFit, RecoversThePaperSiteFromNoisyVerticalAndRadialPpvStartingFortyPercentOff) {
  // The criteria: E₁ within 5 %, h₁ within 10 %, E₂ within 10 %, in at most 60 s on two
  // cores, from the vertical and the radial PPV at each of the 7 distances (a triaxial geophone),
  // 5 % noise on each. With the vertical PPV alone the fitted σ are about 2–3 %, 3–4 % and 7–10 %
  // (E₂), and over the 20 draws of soil_coverage_test.cpp all three criteria held in 15; with both
  // components σ ≈ 1.3–1.8 %, 2.0–2.3 % and 4–7 %, and they hold in 19 of 20 (the statistical claim
  // is the coverage test's; this test uses seed 3, one of the 19).
  // Measured (seed 3, σ estimated, s² = 2·cost/(m − n) = 1.6e-3): E₁ +1.91 % ± 1.1 %, h₁ +2.08 %
  // ± 1.5 %, E₂ +7.38 % ± 3.6 %; RMS residual 0.035 (z 0.023, x 0.044); about 150 forward
  // evaluations (110 in the search) of 0.035 s: 5 s on two cores. The vertical data of this seed
  // alone gave +1.40 %, +1.27 %, +1.98 %. (At the fixed 100 Hz band of these tests; the broadband
  // fit is soil_broadband_test.cpp's.)
  constexpr double kTopModulusTolerance = 0.05, kThicknessTolerance = 0.10, kHalfspaceModulusTolerance = 0.10;
  constexpr double kMaxWallTime_s = 60.0;
  const FallingWeightLoad load;
  const auto rows = vertical_and_radial(kDistances_m);
  const auto data = synthetic_ppv(paper_site(), load, rows, kNoise, 3u, band_options());
  const SoilFitResult r = fit_soil(start_profile(), load, rows, data, fit_options());
  print_fit("paper site, z and x at 7 distances, 5 % noise (seed 3):", r);
  ASSERT_EQ(r.residual_ln.size(), rows.size());
  ASSERT_EQ(r.observations.size(), rows.size());
  ASSERT_EQ(r.value.size(), 3u);
  const double errors[] = {r.value[0] / 120e6 - 1.0, r.value[1] / 2.5 - 1.0, r.value[2] / 704e6 - 1.0};
  std::printf(
      "errors: E1 %+.2f %%, h1 %+.2f %%, E2 %+.2f %%; wall time %.1f s, one forward evaluation %.3f s\n",
      100.0 * errors[0], 100.0 * errors[1], 100.0 * errors[2], r.wall_time_s, r.forward_evaluation_s);
  EXPECT_LT(std::abs(errors[0]), kTopModulusTolerance);
  EXPECT_LT(std::abs(errors[1]), kThicknessTolerance);
  EXPECT_LT(std::abs(errors[2]), kHalfspaceModulusTolerance);
  EXPECT_TRUE(r.converged) << r.ceres_message;
  EXPECT_FALSE(r.poor_fit) << r.poor_fit_reason;
  for (std::size_t j = 0; j < 3; ++j)
    EXPECT_TRUE(r.identifiable[j]) << r.names[j] << ": " << r.identifiability_message;
  EXPECT_LT(r.wall_time_s, kMaxWallTime_s);
}

TEST(SoilFit, ProfileIntervalEndsWhereAFullRefitOfTheOthersRisesByDeltaChiSquareFour) {
  // The reported interval's profile (soil_fit.hpp, "Profile": Gauss–Newton steps of the other
  // parameters with the minimum's Jacobian) against an independent profile: at each end
  // ln p̂_j ± w_j, the other two parameters fitted to convergence by Levenberg–Marquardt
  // (fit_soil with p_j held). With σ known, Δχ² = Σ r²/σ² − Σ r̂²/σ² there must be near 4: at
  // least 3 (an end much nearer than the likelihood-ratio bound would under-cover), and at most
  // 5.5 where the profile, not the covariance's 2σ, set the end. Control: at half the width the
  // rise is below 3, so the first bound can fail. (The vertical and the radial PPV at 7 distances,
  // seed 3, the fixed 100 Hz band, σ = 0.05 known.)
  // Measured: see the printout.
  constexpr double kMinRise = 3.0, kMaxRise = 5.5;
  const FallingWeightLoad load;
  const auto rows = vertical_and_radial(kDistances_m);
  const auto data = synthetic_ppv(paper_site(), load, rows, kNoise, 3u, band_options());
  SoilFitOptions options = fit_options();
  options.noise_sigma_ln = kNoise;
  const SoilFitResult r = fit_soil(start_profile(), load, rows, data, options);
  ASSERT_EQ(r.profile_lower_ln.size(), 3u);
  ASSERT_EQ(r.covariance_log_standard_deviation.size(), 3u);
  EXPECT_EQ(r.profile_restarts, 0);
  const auto rise_at = [&](std::size_t j, double t) {
    std::vector<SoilLayer> held = r.profile;
    switch (j) {
      case 0:
        held[0].youngs_modulus_pa *= std::exp(t);
        break;
      case 1:
        held[0].thickness_m *= std::exp(t);
        break;
      default:
        held[1].youngs_modulus_pa *= std::exp(t);
        break;
    }
    SoilFitOptions others = options;
    others.initial_search = false;
    others.parameters.clear();
    for (std::size_t k = 0; k < 3; ++k)
      if (k != j) others.parameters.push_back(options.parameters[k]);
    const SoilFitResult q = fit_soil(held, load, rows, data, others);
    return 2.0 * (q.cost - r.cost);
  };
  for (std::size_t j = 0; j < 3; ++j) {
    const double two_sigma = 2.0 * r.covariance_log_standard_deviation[j];
    for (const double side : {-1.0, 1.0}) {
      const double w = side < 0 ? r.profile_lower_ln[j] : r.profile_upper_ln[j];
      const double rise = rise_at(j, side * w), half_rise = rise_at(j, 0.5 * side * w);
      std::printf("%s %s: covariance 2σ %.4f, profile %.4f; Δχ² at the end %.2f, at half of it %.2f\n",
                  r.names[j].c_str(), side < 0 ? "below" : "above", two_sigma, w, rise, half_rise);
      EXPECT_GE(rise, kMinRise) << r.names[j] << (side < 0 ? " below" : " above");
      if (w > 1.01 * two_sigma) {
        EXPECT_LE(rise, kMaxRise) << r.names[j] << (side < 0 ? " below" : " above");
      }
      EXPECT_LT(half_rise, kMinRise) << "control: " << r.names[j];
    }
  }
}

TEST(SoilFit, JacobianAgreesWithFiniteDifferencesAndGradientChecker) {
  // The fit's Jacobian ∂r_i/∂ln p_j (central differences of step h = 1e-2; 14 rows: the vertical
  // and the radial PPV at 7 distances) at the truth, checked three ways:
  //   (1) it is the central difference of falling_weight_ppv at x ± h, (D⁺ + D⁻)/2 with the
  //       one-sided differences D± of this test: the rows, columns, signs and scaling of the
  //       implementation, to rounding (the same forward model at the same points);
  //   (2) against this test's central differences of step 3e-3, and (3) ceres::GradientChecker
  //       (Ridders' extrapolation from 0.1 % of |ln p| down), on the entries where the PPV is
  //       smooth over ±h.
  // A PPV is a maximum over time: where two peaks of |v| are equally high it has a kink and no
  // derivative (the radial PPV at 16 m has one within 0.1 % of the truth's h₁ and one within
  // 0.6 % of its E₂, measured). There the one-sided differences D⁺ and D⁻ differ by more than the
  // curvature of a smooth PPV gives, such an entry is reported as a kink, and the fit's slope must
  // lie between D⁻ and D⁺ (the average over the kink, which is what Levenberg–Marquardt needs of
  // it). Measured |D⁺ − D⁻|: 1.64 and 0.19 of max |J| at the two kinks, 0.18 and 0.18 in the h₁
  // column at 30 m (the ripples of the far field: smooth, but curved), at most 0.10 elsewhere;
  // the threshold 0.15 sits below the second kink, and the curved entries at 30 m get the weaker
  // check of a kink.
  // Measured: (1) 2.0e-13 of max |J| = 2.22; 4 entries over the threshold (x at 16 m, columns h₁
  // and E₂: the fit's +1.99 and −0.73 against +3.50 and −0.96 with a step of 3e-3 and +4.04, −1.06
  // from Ridders; the h₁ column at 30 m, z and x, where all three agree within 0.01); on the 38
  // other entries (2) 4.4e-3 and (3) 5.9e-3 of max |J|, the largest entry-wise relative
  // difference from Ridders 0.086 (∂r/∂ln h₁ of z at 22 m, −0.139 against −0.152: small and
  // on a rugged stretch of the PPV). Bounds: 1e-9 of max |J| for (1) (rounding); 2e-2 of max |J|
  // for (2) and (3); 0.3 entry-wise for Ridders, which still catches a wrong sign, factor or
  // column; at most 6 entries over the threshold.
  // A step of 1e-3 would be worse, not better: the model jumps by up to 3e-5 in ln PPV where the
  // FFT length of receiver_velocities changes with the slowest Rayleigh speed (E₁), and the fit's
  // E₁ column then differed from Ridders' by 1.4 % (measured).
  constexpr double kFitStep = 1e-2;  // SoilFitOptions::derivative_step_ln's default
  constexpr double kOwnStep = 3e-3;
  constexpr double kIdentityTolerance = 1e-9;  // of max |J|: the same model at the same points
  constexpr double kScaledTolerance = 2e-2;
  constexpr double kCheckerPrecision = 0.3;
  constexpr double kKinkJump = 0.15;  // |D⁺ − D⁻| above which an entry is a kink, of max |J|
  constexpr Eigen::Index kMaxKinks = 6;
  const FallingWeightLoad load;
  const auto rows = vertical_and_radial(kDistances_m);
  const auto data = synthetic_ppv(paper_site(), load, rows, kNoise, 3u, band_options());
  const SoilFitOptions options = fit_options();
  ASSERT_EQ(options.derivative_step_ln, kFitStep);
  const SoilJacobianCheck check =
      check_soil_jacobian(paper_site(), load, rows, data, options, kCheckerPrecision);
  const auto m = static_cast<Eigen::Index>(rows.size());
  ASSERT_EQ(check.jacobian.rows(), m);
  std::vector<double> log_data;
  for (double v : data) log_data.push_back(std::log(v));
  const auto log_ppv = [&](int j, double step) {
    std::vector<SoilLayer> p = paper_site();
    if (j == 0) p[0].youngs_modulus_pa = std::exp(std::log(p[0].youngs_modulus_pa) + step);
    if (j == 1) p[0].thickness_m = std::exp(std::log(p[0].thickness_m) + step);
    if (j == 2) p[1].youngs_modulus_pa = std::exp(std::log(p[1].youngs_modulus_pa) + step);
    Eigen::VectorXd out(m);
    const auto v = falling_weight_ppv(p, load, rows, band_options());
    for (Eigen::Index i = 0; i < m; ++i) out[i] = std::log(v[static_cast<std::size_t>(i)]);
    return out;
  };
  const Eigen::VectorXd centre = log_ppv(0, 0.0);
  Eigen::MatrixXd forward(m, 3), backward(m, 3), own(m, 3);
  for (int j = 0; j < 3; ++j) {
    forward.col(j) = (log_ppv(j, kFitStep) - centre) / kFitStep;
    backward.col(j) = (centre - log_ppv(j, -kFitStep)) / kFitStep;
    own.col(j) = (log_ppv(j, kOwnStep) - log_ppv(j, -kOwnStep)) / (2.0 * kOwnStep);
  }
  const double scale = check.jacobian.cwiseAbs().maxCoeff();
  const Eigen::MatrixXd jump = (forward - backward).cwiseAbs();
  const double identity_difference = (check.jacobian - 0.5 * (forward + backward)).cwiseAbs().maxCoeff();
  double own_difference = 0.0, checker_difference = 0.0, checker_relative = 0.0, largest_smooth_jump = 0.0;
  Eigen::Index kinks = 0;
  std::printf(
      "columns E1, h1, E2; each: J (fit) J (own, step %.0e) J (GradientChecker) |D+ - D-| (step %.0e)\n",
      kOwnStep, kFitStep);
  for (Eigen::Index i = 0; i < m; ++i) {
    const PpvObservation& o = rows[static_cast<std::size_t>(i)];
    std::printf("  %c r %5.1f m:", ppv_component_code(o.component), o.distance_m);
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double fit = check.jacobian(i, j), ridders = check.numeric_jacobian(i, j);
      const bool kink = jump(i, j) > kKinkJump * scale;
      std::printf("  %+8.4f %+8.4f %+8.4f %6.3f%s|", fit, own(i, j), ridders, jump(i, j),
                  kink ? " KINK " : " ");
      if (kink) {
        ++kinks;
        const double lo = std::min(forward(i, j), backward(i, j)),
                     hi = std::max(forward(i, j), backward(i, j));
        EXPECT_GE(fit, lo - kScaledTolerance * scale) << "row " << i << ", column " << j;
        EXPECT_LE(fit, hi + kScaledTolerance * scale) << "row " << i << ", column " << j;
        continue;
      }
      largest_smooth_jump = std::max(largest_smooth_jump, jump(i, j));
      own_difference = std::max(own_difference, std::abs(fit - own(i, j)));
      checker_difference = std::max(checker_difference, std::abs(fit - ridders));
      checker_relative =
          std::max(checker_relative, std::abs(fit - ridders) / std::max(std::abs(fit), std::abs(ridders)));
    }
    std::printf("\n");
  }
  std::printf(
      "max |J_fit - (D+ + D-)/2| = %.2e of max |J| %.3f; %ld kink(s) (|D+ - D-| > %.2f of max |J|); on the "
      "smooth entries: max |J_fit - J_own| = %.2e, max |J_fit - J_Ridders| = %.2e of max |J|, largest "
      "entry-wise relative difference from Ridders %.3f, largest |D+ - D-| %.3f of max |J|\n",
      identity_difference / scale, scale, static_cast<long>(kinks), kKinkJump, own_difference / scale,
      checker_difference / scale, checker_relative, largest_smooth_jump / scale);
  EXPECT_LT(identity_difference, kIdentityTolerance * scale);
  EXPECT_LE(kinks, kMaxKinks);
  EXPECT_LT(own_difference, kScaledTolerance * scale);
  EXPECT_LT(checker_difference, kScaledTolerance * scale);
  EXPECT_LT(checker_relative, kCheckerPrecision);
}

TEST(SoilFit, ReportsParametersTheDataCannotDetermine) {
  // (1) Only 3 distances close to the drop (2, 3, 4 m), σ known: the near field hardly sees the
  // halfspace, and the three parameters come out correlated beyond 0.95 (measured 0.99–1.00) with
  // σ(E₂)/E₂ = 169 % at the minimum.
  // (2) A 60 m thick top layer and distances up to 30 m: fitting E₁ and h₁, the data do not see
  // the bottom of the layer (measured σ(h₁)/h₁ = 173 % at the minimum, 202 % over the secant); E₁
  // stays identifiable (σ 2.4 %).
  const FallingWeightLoad load;
  {
    const std::vector<double> near = {2.0, 3.0, 4.0};
    SoilFitOptions options = fit_options();
    options.noise_sigma_ln = kNoise;
    const auto data = synthetic_ppv(paper_site(), load, near, kNoise, 1u, band_options());
    const SoilFitResult r = fit_soil(start_profile(), load, near, data, options);
    print_fit("3 distances near the drop:", r);
    EXPECT_FALSE(r.identifiable[0] && r.identifiable[1] && r.identifiable[2]);
    EXPECT_FALSE(r.identifiable[2]) << "E2 from 2-4 m";
    EXPECT_NE(r.identifiability_message.find("not identifiable"), std::string::npos);
  }
  {
    std::vector<SoilLayer> truth = paper_site(), start = paper_site();
    truth[0].thickness_m = 60.0;
    start[0].thickness_m = 42.0;
    start[0].youngs_modulus_pa *= 1.4;
    SoilFitOptions options = fit_options();
    options.parameters = {SoilParameter::top_youngs_modulus, SoilParameter::top_thickness};
    // From the start itself: the search's rivals find a second minimum at h₁ = 11.1 m that fits
    // these data better (Σr² 0.0152 against 0.0199 in the flat region; the limit of soil_fit.hpp),
    // and this case is about the report of a flat direction.
    options.initial_search = false;
    const auto data = synthetic_ppv(truth, load, kDistances_m, kNoise, 1u, band_options());
    const SoilFitResult r = fit_soil(start, load, kDistances_m, data, options);
    print_fit("a 60 m top layer, fitting E1 and h1:", r);
    EXPECT_TRUE(r.identifiable[0]) << r.identifiability_message;
    EXPECT_FALSE(r.identifiable[1]) << "h1 of a 60 m layer from 30 m";
    EXPECT_NE(r.identifiability_message.find("top_thickness_m"), std::string::npos);
  }
}

TEST(SoilFit, ControlDataOfAThreeLayerSoilGiveAPoorFit) {
  // Control: PPV of a three-layer soil (the top layer of the site over a 3 m stiff layer,
  // E = 2 GPa, ρ = 2200 kg/m³, over a soft halfspace, E = 100 MPa, ρ = 1800 kg/m³), 5 % noise,
  // fitted with the two-layer model and σ known: the χ² test flags it. The same noise on data of
  // the two-layer site is not flagged. Vertical PPV only, measured (seed 1): RMS 0.133 (1.15 dB),
  // χ² = 49.3 for 4 degrees of freedom (p = 5e-10) against RMS 0.042, χ² = 4.9; seeds 2 and 3 of
  // the three-layer data gave χ² = 21.4 and 26.3 (p = 3e-4, 3e-5), also flagged. Without noise the
  // best two-layer fit of these three-layer data leaves an RMS of 0.097 (0.84 dB), and other
  // three-layer soils (a stiff crust, a soft interlayer) 0.03–0.08: seven PPV values say little
  // about the layering, so the test needs σ, and the RMS threshold of an unknown σ (0.2) would not
  // flag them. With the vertical and the radial PPV (seed 1): RMS 0.150, χ² = 125.3 for 11
  // degrees of freedom (p = 2e-21) against RMS 0.056, χ² = 17.8 (p = 0.09).
  const FallingWeightLoad load;
  SoilFitOptions options = fit_options();
  options.noise_sigma_ln = kNoise;
  std::vector<SoilLayer> three = paper_site();
  SoilLayer stiff = three[0];
  stiff.thickness_m = 3.0;
  stiff.youngs_modulus_pa = 2e9;
  stiff.density_kg_per_m3 = 2200.0;
  SoilLayer soft = three[1];
  soft.youngs_modulus_pa = 100e6;
  soft.density_kg_per_m3 = 1800.0;
  three = {three[0], stiff, soft};
  const auto wrong = fit_soil(start_profile(), load, kDistances_m,
                              synthetic_ppv(three, load, kDistances_m, kNoise, 1u, band_options()), options);
  print_fit("three-layer data, two-layer model (z):", wrong);
  EXPECT_TRUE(wrong.poor_fit);
  EXPECT_NE(wrong.poor_fit_reason.find("χ²"), std::string::npos) << wrong.poor_fit_reason;
  const auto right =
      fit_soil(start_profile(), load, kDistances_m,
               synthetic_ppv(paper_site(), load, kDistances_m, kNoise, 1u, band_options()), options);
  print_fit("two-layer data, two-layer model (z):", right);
  EXPECT_FALSE(right.poor_fit) << right.poor_fit_reason;
  EXPECT_GT(wrong.rms_residual_ln, 2.0 * right.rms_residual_ln);
  // The same with the vertical and the radial PPV (14 rows, 11 degrees of freedom).
  const auto rows = vertical_and_radial(kDistances_m);
  const auto wrong_zx = fit_soil(start_profile(), load, rows,
                                 synthetic_ppv(three, load, rows, kNoise, 1u, band_options()), options);
  print_fit("three-layer data, two-layer model (z and x):", wrong_zx);
  EXPECT_TRUE(wrong_zx.poor_fit);
  EXPECT_NE(wrong_zx.poor_fit_reason.find("χ²"), std::string::npos) << wrong_zx.poor_fit_reason;
  const auto right_zx =
      fit_soil(start_profile(), load, rows,
               synthetic_ppv(paper_site(), load, rows, kNoise, 1u, band_options()), options);
  print_fit("two-layer data, two-layer model (z and x):", right_zx);
  EXPECT_FALSE(right_zx.poor_fit) << right_zx.poor_fit_reason;
  EXPECT_GT(wrong_zx.rms_residual_ln, 2.0 * right_zx.rms_residual_ln);
}

TEST(SoilFit, FitsTheDampingOneFactorOrEachLayer) {
  // Noise-free data of a site whose damping differs (β₁ = 0.05 in the layer, β₂ = 0.01 in the
  // halfspace), the vertical and the radial PPV at the 7 distances, fitted from the true moduli
  // and thickness with the damping off (no initial search: this checks the parameters' plumbing,
  // not the search). (1) per layer: β₁ and β₂ start at 1.5 β₁ and 0.6 β₂ and come back within
  // 2 %; (2) one factor on both: the start is the truth's ratios times 1.4, and the factor comes
  // back as 1/1.4 within 2 % (the ratios of the layers kept). Measured: β₁ 0.050001, β₂ 0.01000,
  // the factor 0.71428 (1/1.4 = 0.714286), 218 and 83 forward evaluations.
  constexpr double kTolerance = 0.02;
  const FallingWeightLoad load;
  std::vector<SoilLayer> truth = paper_site();
  truth[0].damping_ratio = 0.05;
  truth[1].damping_ratio = 0.01;
  const auto rows = vertical_and_radial(kDistances_m);
  const auto data = synthetic_ppv(truth, load, rows, 0.0, 1u, band_options());
  {
    std::vector<SoilLayer> start = truth;
    start[0].damping_ratio *= 1.5;
    start[1].damping_ratio *= 0.6;
    SoilFitOptions options = fit_options();
    options.initial_search = false;
    options.parameters.push_back(SoilParameter::top_damping_ratio);
    options.parameters.push_back(SoilParameter::halfspace_damping_ratio);
    const SoilFitResult r = fit_soil(start, load, rows, data, options);
    print_fit("per-layer damping:", r);
    ASSERT_EQ(r.value.size(), 5u);
    EXPECT_EQ(r.names[3], "top_damping_ratio");
    EXPECT_EQ(r.names[4], "halfspace_damping_ratio");
    EXPECT_NEAR(r.value[3] / 0.05, 1.0, kTolerance);
    EXPECT_NEAR(r.value[4] / 0.01, 1.0, kTolerance);
    EXPECT_NEAR(r.profile[0].damping_ratio / 0.05, 1.0, kTolerance);
    EXPECT_NEAR(r.profile[1].damping_ratio / 0.01, 1.0, kTolerance);
    EXPECT_NEAR(r.value[0] / 120e6, 1.0, kTolerance);
  }
  {
    std::vector<SoilLayer> start = truth;
    for (SoilLayer& l : start) l.damping_ratio *= 1.4;
    SoilFitOptions options = fit_options();
    options.initial_search = false;
    options.parameters.push_back(SoilParameter::damping_factor);
    const SoilFitResult r = fit_soil(start, load, rows, data, options);
    print_fit("one damping factor:", r);
    ASSERT_EQ(r.value.size(), 4u);
    EXPECT_EQ(r.names[3], "damping_factor");
    EXPECT_NEAR(r.value[3] * 1.4, 1.0, kTolerance);
    EXPECT_NEAR(r.profile[0].damping_ratio / 0.05, 1.0, kTolerance);
    EXPECT_NEAR(r.profile[1].damping_ratio / 0.01, 1.0, kTolerance);
  }
}

TEST(SoilFit, RejectsBadDataNamingTheRule) {
  const FallingWeightLoad load;
  const std::vector<double> d = {2.0, 4.0, 7.0, 11.0};
  const std::vector<double> v = {5e-3, 2.6e-3, 2.4e-3, 1.5e-3};
  const SoilFitOptions options = fit_options();
  const auto fit = [&](const std::vector<SoilLayer>& start, const std::vector<double>& dd,
                       const std::vector<double>& vv,
                       const SoilFitOptions& o) { (void)fit_soil(start, load, dd, vv, o); };
  expect_invalid(
      [&] {
        fit(paper_site(), {2.0, 4.0, 7.0}, {5e-3, 2.6e-3, 2.4e-3}, options);
      },
      "too few points");
  SoilFitOptions known = options;
  known.noise_sigma_ln = kNoise;
  expect_invalid([&] { fit(paper_site(), {2.0, 4.0}, {5e-3, 2.6e-3}, known); }, "too few points");
  expect_invalid(
      [&] {
        fit(paper_site(), {2.0, -4.0, 7.0, 11.0}, v, options);
      },
      "distances_m[1] = -4: every distance must be a finite number > 0 m");
  expect_invalid([&] { fit(paper_site(), {2.0, 0.0, 7.0, 11.0}, v, options); }, "distances_m[1] = 0");
  expect_invalid(
      [&] {
        fit(paper_site(), d, {5e-3, 2.6e-3, 0.0, 1.5e-3}, options);
      },
      "ppv_m_per_s[2] = 0: every PPV must be a finite number > 0 m/s");
  expect_invalid(
      [&] {
        fit(paper_site(), d, {5e-3, 2.6e-3, -1e-3, 1.5e-3}, options);
      },
      "ppv_m_per_s[2] = -0.001");
  expect_invalid(
      [&] {
        fit(paper_site(), d, {5e-3, 2.6e-3, 2.4e-3}, options);
      },
      "distances_m has 4 values but ppv_m_per_s has 3: one PPV per distance");
  SoilFitOptions twice = options;
  twice.parameters = {SoilParameter::top_thickness, SoilParameter::top_thickness};
  expect_invalid([&] { fit(paper_site(), d, v, twice); }, "top_thickness_m appears twice");
  std::vector<SoilLayer> undamped = paper_site();
  undamped[1].damping_ratio = 0.0;
  expect_invalid([&] { fit(undamped, d, v, options); }, "the halfspace needs damping > 0");
  std::vector<SoilLayer> homogeneous = {paper_site()[1]};
  expect_invalid([&] { fit(homogeneous, d, v, options); }, "needs a top layer over the halfspace");
  std::vector<SoilLayer> thin = paper_site();
  thin[0].thickness_m = 0.01;
  expect_invalid([&] { fit(thin, d, v, options); },
                 "start value of top_thickness_m = 0.01: outside the bounds");
  expect_invalid([&] { (void)falling_weight_ppv(paper_site(), load, {2.0, 0.0}); }, "distances_m[1] = 0");
  // The same rules for observations (rows of any component).
  const std::vector<PpvObservation> rows = {{2.0, PpvComponent::vertical},
                                            {2.0, PpvComponent::radial},
                                            {7.0, PpvComponent::vertical},
                                            {7.0, PpvComponent::radial}};
  const auto fit_rows = [&](const std::vector<PpvObservation>& oo, const std::vector<double>& vv) {
    (void)fit_soil(paper_site(), load, oo, vv, options);
  };
  expect_invalid(
      [&] {
        fit_rows(rows, {5e-3, 2.6e-3, 2.4e-3});
      },
      "observations has 4 rows but ppv_m_per_s has 3: one PPV per observation");
  expect_invalid(
      [&] {
        fit_rows({{2.0, PpvComponent::vertical}, {2.0, PpvComponent::radial}, {7.0, PpvComponent::vertical}},
                 {5e-3, 2.6e-3, 2.4e-3});
      },
      "too few points: 3 PPV values for 3 parameters");
  std::vector<PpvObservation> bad = rows;
  bad[3].distance_m = -7.0;
  expect_invalid([&] { fit_rows(bad, v); },
                 "observations[3].distance_m = -7: every distance must be a finite number > 0 m");
  expect_invalid([&] { (void)falling_weight_ppv(paper_site(), load, std::vector<PpvObservation>{}); },
                 "observations: empty");
  FallingWeightLoad no_plate;
  no_plate.plate_radius_m = 0.0;
  expect_invalid([&] { (void)falling_weight_ppv(paper_site(), no_plate, d); }, "plate_radius_m = 0");
}

}  // namespace
}  // namespace railvib::identification
