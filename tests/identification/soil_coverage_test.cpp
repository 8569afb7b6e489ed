// Coverage of the ±2σ intervals of the falling-weight soil calibration (identification/soil_fit.hpp)
// over 20 seeded noise draws (slow: 20 fits of 10–50 s each).
//
// The site, the drop, the distances, the start and the noise are those of soil_fit_test.cpp: the
// paper's layered soil (h₁ = 2.5 m, E₁ = 120 MPa over E₂ = 704 MPa, β = 0.02), PPV at 2, 4, 7, 11,
// 16, 22 and 30 m with multiplicative log-normal noise of σ = 0.05 in ln PPV, seeds 1–20, a start
// 40 % off in every parameter. The intervals are ln p̂ ± 2σ_ln p (the space of the fit; p̂ e^{±2σ}).
//
// Two variants of σ, from the same fits (scaling the residuals by 1/σ does not move the minimum):
//   - σ known (the fit is told 0.05): a correct Gaussian linearisation covers 95.4 % of the draws,
//     and P(≥ 17 of 20) = 0.988; this is the brief's criterion, asserted;
//   - σ estimated, s² = 2·cost/(m − n) with m − n = 4: the ratio is then Student-t with 4 degrees
//     of freedom, P(|t₄| ≤ 2) = 0.884, 17.7 of 20 expected and P(≥ 17) = 0.80 only; asserted at
//     ≥ 14 (P(≤ 13) = 0.55 % for a correct linearisation).
// Measured (two cores shared with other jobs; the secant covariance of soil_fit.hpp):
//   σ known:                      E₁ 19, h₁ 20, E₂ 20 of 20 (RMS of z = ln(p̂/p)/σ: 0.95, 0.55, 0.95:
//                                 σ(h₁) is about 1.8 times too large, σ(E₁), σ(E₂) are right);
//   σ estimated:                  E₁ 17, h₁ 18, E₂ 19;
//   σ known, without the secant:  E₁ 19, h₁ 20, E₂ 17 (the local σ of E₂ is too small);
// all three accuracy criteria of the brief (5 %, 10 %, 10 %) in 15 of the 20 draws (E₂ misses
// them, with errors up to +15 % against σ ≈ 7–10 %; E₁ once, +6.3 %); none flagged poor; 3212
// forward evaluations, 395 s in all (534 s in a second run; 10–50 s per fit as the load of the
// shared cores varied). See the printout for the table.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "railvib/identification/soil_fit.hpp"
#include "soil_site_fixture.hpp"

namespace railvib::identification {
namespace {

using test::paper_site;

TEST(SoilFitCoverage, TwoSigmaIntervalsContainTheTruthInAtLeast17Of20Draws) {
  constexpr int kDraws = 20;
  constexpr int kMinimumKnownSigma = 17;      // the brief's criterion
  constexpr int kMinimumEstimatedSigma = 14;  // t₄: P(≤ 13 of 20) = 0.55 %
  constexpr double kNoise = 0.05;
  const std::vector<double> distances_m = {2.0, 4.0, 7.0, 11.0, 16.0, 22.0, 30.0};
  const double truth[] = {120e6, 2.5, 704e6};
  const double tolerance[] = {0.05, 0.10, 0.10};
  const FallingWeightLoad load;
  std::vector<SoilLayer> start = paper_site();
  start[0].youngs_modulus_pa *= 1.4;
  start[0].thickness_m *= 1.4;
  start[1].youngs_modulus_pa *= 0.6;
  SoilFitOptions options;
  options.noise_sigma_ln = kNoise;

  int known[3] = {0, 0, 0}, estimated[3] = {0, 0, 0}, local[3] = {0, 0, 0};
  int accurate = 0, poor = 0, evaluations = 0;
  const auto clock_start = std::chrono::steady_clock::now();
  std::printf(
      "seed: error [%%] (σ [%%], z = ln(p̂/p)/σ, z with the estimated s²; σ without the secant) for E1, "
      "h1, E2\n");
  for (int seed = 1; seed <= kDraws; ++seed) {
    const auto data = synthetic_ppv(paper_site(), load, distances_m, kNoise, static_cast<unsigned>(seed));
    const SoilFitResult r = fit_soil(start, load, distances_m, data, options);
    ASSERT_EQ(r.value.size(), 3u);
    double sum_squares = 0.0;
    for (double v : r.residual_ln) sum_squares += v * v;
    const double s = std::sqrt(sum_squares / static_cast<double>(distances_m.size() - 3));
    bool all_accurate = true;
    std::printf("%4d:", seed);
    for (std::size_t j = 0; j < 3; ++j) {
      const double z = std::log(r.value[j] / truth[j]) / r.log_standard_deviation[j];
      const double z_estimated = z * kNoise / s;
      const double z_local = std::log(r.value[j] / truth[j]) / r.local_log_standard_deviation[j];
      local[j] += std::abs(z_local) <= 2.0 ? 1 : 0;
      known[j] += std::abs(z) <= 2.0 ? 1 : 0;
      estimated[j] += std::abs(z_estimated) <= 2.0 ? 1 : 0;
      all_accurate = all_accurate && std::abs(r.value[j] / truth[j] - 1.0) < tolerance[j];
      std::printf("  %+6.2f (%5.2f, %+5.2f, %+5.2f; local %5.2f)", 100.0 * (r.value[j] / truth[j] - 1.0),
                  100.0 * r.log_standard_deviation[j], z, z_estimated,
                  100.0 * r.local_log_standard_deviation[j]);
    }
    accurate += all_accurate ? 1 : 0;
    poor += r.poor_fit ? 1 : 0;
    evaluations += r.forward_evaluations;
    const bool all_identifiable = r.identifiable[0] && r.identifiable[1] && r.identifiable[2];
    std::printf("  RMS %.3f, %3d evaluations, %4.1f s%s%s\n", r.rms_residual_ln, r.forward_evaluations,
                r.wall_time_s, r.poor_fit ? ", POOR FIT" : "", all_identifiable ? "" : ", NOT IDENTIFIABLE");
    std::fflush(stdout);
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  std::printf(
      "±2σ coverage, σ known: E1 %d, h1 %d, E2 %d of %d; σ estimated: E1 %d, h1 %d, E2 %d; σ known "
      "without the secant (local_log_standard_deviation): E1 %d, h1 %d, E2 %d\n",
      known[0], known[1], known[2], kDraws, estimated[0], estimated[1], estimated[2], local[0], local[1],
      local[2]);
  std::printf(
      "all three within 5/10/10 %%: %d of %d; flagged poor: %d; %d forward evaluations; %.0f s in all, "
      "%.1f s per fit\n",
      accurate, kDraws, poor, evaluations, total_s, total_s / kDraws);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_GE(known[j], kMinimumKnownSigma) << "parameter " << j;
    EXPECT_GE(estimated[j], kMinimumEstimatedSigma) << "parameter " << j;
  }
}

}  // namespace
}  // namespace railvib::identification
