// Accuracy tests of the falling-weight soil calibration (identification/soil_fit.hpp): the modelled
// drop, the forward model (the disc cubature against the exact disc, the components, a measured
// force record), the synthetic-data generator, the fit of the paper's layered site from noisy PPV
// (accuracy, speed), its Jacobian against finite differences and ceres::GradientChecker, the report
// of parameters the data cannot determine, a control with data of another model structure, and
// the input rules. The statistical claim (±2σ coverage over 20 noise draws) is in
// soil_coverage_test.cpp.
//
// The site: the paper's layered soil (parameters.md §3b): a top layer h₁ = 2.5 m, E₁ = 120 MPa,
// ν = 0.3, ρ = 1600 kg/m³ over a halfspace E₂ = 704 MPa, ν = 0.3, ρ = 3500 kg/m³, both with a
// hysteretic damping ratio β = 0.02 (the paper's 0.0003 is not used: the halfspace needs damping
// and 0.02 is typical of soil at small strain). The drop: 50 kg from 1 m on a plate of radius
// 0.15 m with a 25 ms half-sine pulse (parameters.md §4); band limit 100 Hz.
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

/// σ of ln PPV of the synthetic measurements ("5 % noise").
constexpr double kNoise = 0.05;

double seconds_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  PpvModelOptions exact;
  exact.disc_by_cubature = false;
  std::vector<double> cubature_ppv, exact_ppv;
  const double cubature_s =
      seconds_of([&] { cubature_ppv = falling_weight_ppv(paper_site(), load, kDistances_m); });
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
  PpvModelOptions radial, vector_sum;
  radial.component = PpvComponent::radial;
  vector_sum.component = PpvComponent::vector_sum;
  const auto z = falling_weight_ppv(paper_site(), load, kDistances_m);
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
  // The modelled pulse given as a measured record: the same computation, the same PPV.
  const ForceHistory f = drop_force_history(load);
  FallingWeightLoad measured;
  measured.dt_s = f.dt_s;
  measured.force_n = f.force_n;
  const auto m = falling_weight_ppv(paper_site(), measured, kDistances_m);
  for (std::size_t i = 0; i < z.size(); ++i) EXPECT_EQ(m[i], z[i]);
}

TEST(SyntheticPpv, IsTheModelTimesSeededLogNormalNoise) {
  const FallingWeightLoad load;
  const auto clean = falling_weight_ppv(paper_site(), load, kDistances_m);
  const auto noisy = synthetic_ppv(paper_site(), load, kDistances_m, kNoise, 7u);
  std::mt19937 generator(7u);
  std::normal_distribution<double> normal(0.0, kNoise);
  for (std::size_t i = 0; i < clean.size(); ++i)
    EXPECT_DOUBLE_EQ(noisy[i], clean[i] * std::exp(normal(generator)));
  EXPECT_EQ(synthetic_ppv(paper_site(), load, kDistances_m, 0.0, 7u), clean);
  expect_invalid([&] { (void)synthetic_ppv(paper_site(), load, kDistances_m, -0.1, 7u); }, "noise = -0.1");
}

TEST(SoilFit, RecoversThePaperSiteFromNoisyPpvStartingFortyPercentOff) {
  // The brief's criteria: E₁ within 5 %, h₁ within 10 %, E₂ within 10 %, in at most 60 s on two
  // cores. With 5 % noise the fitted σ are about 2–3 %, 3–4 % and 7–10 % (E₂): the E₂ criterion is
  // about 1–1.5σ, and over the 20 draws of soil_coverage_test.cpp all three criteria hold in 15.
  // This test uses seed 3, one of those; the statistical claim is the coverage test's.
  // Measured (seed 3, σ estimated, s² = 2·cost/(m − n) = 5.8e-4): E₁ +1.40 % ± 1.1 %, h₁ +1.27 %
  // ± 1.3 %, E₂ +1.98 % ± 4.1 %, correlations 0.66, 0.52, 0.62; RMS residual 0.018 (0.16 dB);
  // 5 iterations after the search, 132 forward evaluations (112 in the search) of 0.077 s: 10.2 s
  // on two cores (17 s when they were shared with other jobs).
  constexpr double kTopModulusTolerance = 0.05, kThicknessTolerance = 0.10, kHalfspaceModulusTolerance = 0.10;
  constexpr double kMaxWallTime_s = 60.0;
  const FallingWeightLoad load;
  const auto data = synthetic_ppv(paper_site(), load, kDistances_m, kNoise, 3u);
  const SoilFitResult r = fit_soil(start_profile(), load, kDistances_m, data, {});
  print_fit("paper site, 7 distances, 5 % noise (seed 3):", r);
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

TEST(SoilFit, JacobianAgreesWithFiniteDifferencesAndGradientChecker) {
  // The fit's Jacobian ∂r_i/∂ln p_j (central differences of step 1e-2) at the truth, against
  // (1) this test's own central differences of falling_weight_ppv with a step of 3e-3, and
  // (2) ceres::GradientChecker (Ridders' extrapolation from 0.1 % of |ln p| down).
  // Measured: the largest differences are 4.3e-3 (1) and 6.9e-3 (2) of max |J| = 2.09; the worst
  // entry is ∂r/∂ln h₁ at 22 m (−0.081 against −0.090 and −0.095), small and on a rugged stretch of
  // the PPV, where a step of 1e-2 averages over a ripple. Bound: 2e-2 of max |J|, three times the
  // measured. GradientChecker's own test is entry-wise relative, which that small entry fails at
  // 0.15 (measured 0.151): it gets 0.3, which still catches a wrong sign, factor or column.
  // A step of 1e-3 would be worse, not better: the model jumps by up to 3e-5 in ln PPV where the
  // FFT length of receiver_velocities changes with the slowest Rayleigh speed (E₁), and the fit's
  // E₁ column then differed from Ridders' by 1.4 % (measured).
  constexpr double kOwnStep = 3e-3;
  constexpr double kScaledTolerance = 2e-2;
  constexpr double kCheckerPrecision = 0.3;
  const FallingWeightLoad load;
  const auto data = synthetic_ppv(paper_site(), load, kDistances_m, kNoise, 3u);
  const SoilFitOptions options;
  const SoilJacobianCheck check =
      check_soil_jacobian(paper_site(), load, kDistances_m, data, options, kCheckerPrecision);
  Eigen::MatrixXd own(static_cast<Eigen::Index>(kDistances_m.size()), 3);
  for (int j = 0; j < 3; ++j) {
    std::vector<SoilLayer> plus = paper_site(), minus = paper_site();
    const auto scale = [&](std::vector<SoilLayer>& p, double f) {
      if (j == 0) p[0].youngs_modulus_pa *= f;
      if (j == 1) p[0].thickness_m *= f;
      if (j == 2) p[1].youngs_modulus_pa *= f;
    };
    scale(plus, std::exp(kOwnStep));
    scale(minus, std::exp(-kOwnStep));
    const auto vp = falling_weight_ppv(plus, load, kDistances_m),
               vm = falling_weight_ppv(minus, load, kDistances_m);
    for (std::size_t i = 0; i < kDistances_m.size(); ++i) {
      own(static_cast<Eigen::Index>(i), j) = (std::log(vp[i]) - std::log(vm[i])) / (2.0 * kOwnStep);
    }
  }
  const double scale = check.jacobian.cwiseAbs().maxCoeff();
  const double own_difference = (check.jacobian - own).cwiseAbs().maxCoeff();
  const double checker_difference = (check.jacobian - check.numeric_jacobian).cwiseAbs().maxCoeff();
  std::printf("columns E1, h1, E2; each: J (fit) J (own, step %.0e) J (GradientChecker)\n", kOwnStep);
  for (Eigen::Index i = 0; i < own.rows(); ++i) {
    std::printf("  r %5.1f m:", kDistances_m[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < 3; ++j) {
      std::printf("  %+8.4f %+8.4f %+8.4f |", check.jacobian(i, j), own(i, j), check.numeric_jacobian(i, j));
    }
    std::printf("\n");
  }
  std::printf(
      "max |J_fit − J_own| = %.2e, max |J_fit − J_Ridders| = %.2e of max |J| %.3f; GradientChecker's "
      "worst entry-wise relative error %.3f\n",
      own_difference / scale, checker_difference / scale, scale, check.max_relative_error);
  EXPECT_LT(own_difference, kScaledTolerance * scale);
  EXPECT_LT(checker_difference, kScaledTolerance * scale);
  EXPECT_TRUE(check.passed) << check.error_log;
}

TEST(SoilFit, ReportsParametersTheDataCannotDetermine) {
  // (1) Only 3 distances close to the drop (2, 3, 4 m), σ known: the near field hardly sees the
  // halfspace, and the three parameters come out correlated beyond 0.95 (measured 0.99–1.00) with
  // σ(E₂)/E₂ = 169 % at the minimum.
  // (2) A 60 m thick top layer and distances up to 30 m: fitting E₁ and h₁, the data do not see
  // the bottom of the layer (measured σ(h₁)/h₁ = 192 % at the minimum, 50 % over ±25 %); E₁ stays
  // identifiable (σ 2.4 %).
  const FallingWeightLoad load;
  {
    const std::vector<double> near = {2.0, 3.0, 4.0};
    SoilFitOptions options;
    options.noise_sigma_ln = kNoise;
    const auto data = synthetic_ppv(paper_site(), load, near, kNoise, 1u);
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
    SoilFitOptions options;
    options.parameters = {SoilParameter::top_youngs_modulus, SoilParameter::top_thickness};
    const auto data = synthetic_ppv(truth, load, kDistances_m, kNoise, 1u);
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
  // the two-layer site is not flagged. Measured (seed 1): RMS 0.133 (1.15 dB), χ² = 49.3 for 4
  // degrees of freedom (p = 5e-10) against RMS 0.042, χ² = 4.9; seeds 2 and 3 of the three-layer
  // data gave χ² = 21.4 and 26.3 (p = 3e-4, 3e-5), also flagged. Without noise the best two-layer
  // fit of these three-layer data leaves an RMS of 0.097 (0.84 dB), and other three-layer soils
  // (a stiff crust, a soft interlayer) 0.03–0.08: seven PPV values say little about the layering,
  // so the test needs σ, and the RMS threshold of an unknown σ (0.2) would not flag them.
  const FallingWeightLoad load;
  SoilFitOptions options;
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
                              synthetic_ppv(three, load, kDistances_m, kNoise, 1u), options);
  print_fit("three-layer data, two-layer model:", wrong);
  EXPECT_TRUE(wrong.poor_fit);
  EXPECT_NE(wrong.poor_fit_reason.find("χ²"), std::string::npos) << wrong.poor_fit_reason;
  const auto right = fit_soil(start_profile(), load, kDistances_m,
                              synthetic_ppv(paper_site(), load, kDistances_m, kNoise, 1u), options);
  print_fit("two-layer data, two-layer model:", right);
  EXPECT_FALSE(right.poor_fit) << right.poor_fit_reason;
  EXPECT_GT(wrong.rms_residual_ln, 2.0 * right.rms_residual_ln);
}

TEST(SoilFit, RejectsBadDataNamingTheRule) {
  const FallingWeightLoad load;
  const std::vector<double> d = {2.0, 4.0, 7.0, 11.0};
  const std::vector<double> v = {5e-3, 2.6e-3, 2.4e-3, 1.5e-3};
  const SoilFitOptions options;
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
  FallingWeightLoad no_plate;
  no_plate.plate_radius_m = 0.0;
  expect_invalid([&] { (void)falling_weight_ppv(paper_site(), no_plate, d); }, "plate_radius_m = 0");
}

}  // namespace
}  // namespace railvib::identification
