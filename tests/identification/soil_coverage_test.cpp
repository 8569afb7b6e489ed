// Coverage of the ±2σ intervals of the falling-weight soil calibration (identification/soil_fit.hpp)
// over 20 seeded noise draws (slow: minutes each):
//   1. SoilFitCoverage.TwoSigmaIntervals…: the fit's mechanics at soil_fit_test.cpp's fixed band
//      of 100 Hz, data of the same model, from the vertical PPV alone and from the vertical and
//      the radial PPV together;
//   2. SoilFitCoverage.BroadbandData…: the broadband fit (the converged band) of data of the
//      independent reference, soil_broadband_test.cpp's sites and measurement.
//
// 1. The site, the drop, the distances, the start and the noise are those of soil_fit_test.cpp: the
// paper's layered soil (h₁ = 2.5 m, E₁ = 120 MPa over E₂ = 704 MPa, β = 0.02), PPV at 2, 4, 7, 11,
// 16, 22 and 30 m with multiplicative log-normal noise of σ = 0.05 in ln PPV, seeds 1–20, a start
// 40 % off in every parameter. Per seed, two fits: "z" of the 7 vertical values, "z+x" of those
// and the 7 radial ones (the rows of `railvib synthesize soil`: the vertical draws first, so the
// vertical data of both fits are the same). The intervals are ln p̂ ± 2σ_ln p (the space of the
// fit; p̂ e^{±2σ}).
//
// Two variants of σ, from the same fits (scaling the residuals by 1/σ does not move the minimum):
//   - σ known (the fit is told 0.05): a correct Gaussian linearisation covers 95.4 % of the draws,
//     and P(≥ 17 of 20) = 0.988; this is the criterion, asserted for both;
//   - σ estimated, s² = 2·cost/(m − n): the ratio is then Student-t with m − n degrees of freedom:
//     z, m − n = 4: P(|t₄| ≤ 2) = 0.884, P(≥ 17 of 20) = 0.80 only; asserted at ≥ 14 (P(≤ 13) =
//     0.55 % for a correct linearisation); z+x, m − n = 11: P(|t₁₁| ≤ 2) = 0.929; asserted at
//     ≥ 15 (P(≤ 14) = 0.2 %).
// Also counted: the draws in which all three accuracy criteria of the issue hold (E₁ within 5 %,
// h₁ within 10 %, E₂ within 10 %). Asserted for z+x at ≥ 17 of 20 (the pass rate).
// Measured (two cores shared with other jobs; the secant covariance of soil_fit.hpp, before the
// profile of the cost widened σ and the search took one-sided differences), z → z+x:
//   ±2σ coverage, σ known:         E₁ 19 → 20, h₁ 20 → 20, E₂ 20 → 17 of 20;
//   σ estimated:                   E₁ 17 → 17, h₁ 18 → 19, E₂ 19 → 18;
//   σ known, without the secant:   E₁ 19 → 20, h₁ 20 → 18, E₂ 17 → 16;
//   RMS of z = ln(p̂/p)/σ:          E₁ 0.94 → 1.17, h₁ 0.55 → 0.95, E₂ 0.98 → 1.23 (the joint σ of E₂
//                                 is about 20 % small, and Ê₂ is high on average: +2.0 → +2.7 %);
//   RMS error:                     E₁ 2.3 → 1.6 %, h₁ 1.9 → 1.9 %, E₂ 7.6 → 5.9 % (largest 15.1 → 10.0 %);
//   all three accuracy criteria:   15 → 19 of 20 (z: E₂ misses in 5 draws, by up to 15 %, E₁ in one
//                                 of them, +6.3 %; z+x: E₂ +10.04 % once);
// none flagged poor; 3212 → 2972 forward evaluations (132–243 → 126–171 per fit), 665 → 580 s;
// 1249 s in all. The E₂ coverage of z+x is at the criterion (17): see the printout for the table.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "railvib/common/timing.hpp"
#include "railvib/identification/soil_fit.hpp"
#include "soil_site_fixture.hpp"

namespace railvib::identification {
namespace {

using test::paper_site;

/// The counts of one variant (z or z+x) over the draws.
struct Tally {
  int known[3] = {0, 0, 0}, estimated[3] = {0, 0, 0}, local[3] = {0, 0, 0};
  int accurate = 0, poor = 0, evaluations = 0;
  double wall_s = 0.0;
};

TEST(SoilFitCoverage, TwoSigmaIntervalsContainTheTruthInAtLeast17Of20Draws) {
  constexpr int kDraws = 20;
  constexpr int kMinimumKnownSigma = 17;              // the criterion
  constexpr int kMinimumEstimatedSigmaVertical = 14;  // t₄: P(≤ 13 of 20) = 0.55 %
  constexpr int kMinimumEstimatedSigmaBoth = 15;      // t₁₁: P(≤ 14 of 20) = 0.2 %
  constexpr int kMinimumAccurateBoth = 17;            // the pass rate of the 5/10/10 % criteria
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
  options.model.band_limit_hz = 100.0;
  std::vector<PpvObservation> vertical = ppv_observations(distances_m, PpvComponent::vertical);
  std::vector<PpvObservation> both = vertical;
  for (const PpvObservation& o : ppv_observations(distances_m, PpvComponent::radial)) both.push_back(o);

  const char* names[2] = {"z", "z+x"};
  const std::vector<PpvObservation>* rows[2] = {&vertical, &both};
  Tally tally[2];
  const auto clock_start = std::chrono::steady_clock::now();
  std::printf(
      "seed variant: error [%%] (σ [%%], z = ln(p̂/p)/σ, z with the estimated s²; σ without the secant) for "
      "E1, h1, E2\n");
  for (int seed = 1; seed <= kDraws; ++seed) {
    // The vertical draws first: the z fit's data are the first rows of the z+x fit's.
    const auto data_both =
        synthetic_ppv(paper_site(), load, both, kNoise, static_cast<unsigned>(seed), options.model);
    for (int variant = 0; variant < 2; ++variant) {
      const std::vector<PpvObservation>& o = *rows[variant];
      const std::vector<double> data(data_both.begin(),
                                     data_both.begin() + static_cast<std::ptrdiff_t>(o.size()));
      const SoilFitResult r = fit_soil(start, load, o, data, options);
      ASSERT_EQ(r.value.size(), 3u);
      Tally& t = tally[variant];
      double sum_squares = 0.0;
      for (double v : r.residual_ln) sum_squares += v * v;
      const double s = std::sqrt(sum_squares / static_cast<double>(o.size() - 3));
      bool all_accurate = true;
      std::printf("%4d %-3s:", seed, names[variant]);
      for (std::size_t j = 0; j < 3; ++j) {
        const double z = std::log(r.value[j] / truth[j]) / r.log_standard_deviation[j];
        const double z_estimated = z * kNoise / s;
        const double z_local = std::log(r.value[j] / truth[j]) / r.local_log_standard_deviation[j];
        t.local[j] += std::abs(z_local) <= 2.0 ? 1 : 0;
        t.known[j] += std::abs(z) <= 2.0 ? 1 : 0;
        t.estimated[j] += std::abs(z_estimated) <= 2.0 ? 1 : 0;
        all_accurate = all_accurate && std::abs(r.value[j] / truth[j] - 1.0) < tolerance[j];
        std::printf("  %+6.2f (%5.2f, %+5.2f, %+5.2f; local %5.2f)", 100.0 * (r.value[j] / truth[j] - 1.0),
                    100.0 * r.log_standard_deviation[j], z, z_estimated,
                    100.0 * r.local_log_standard_deviation[j]);
      }
      t.accurate += all_accurate ? 1 : 0;
      t.poor += r.poor_fit ? 1 : 0;
      t.evaluations += r.forward_evaluations;
      t.wall_s += r.wall_time_s;
      const bool all_identifiable = r.identifiable[0] && r.identifiable[1] && r.identifiable[2];
      std::printf("  RMS %.3f, %3d evaluations, %4.1f s%s%s%s\n", r.rms_residual_ln, r.forward_evaluations,
                  r.wall_time_s, all_accurate ? "" : ", OUTSIDE 5/10/10 %", r.poor_fit ? ", POOR FIT" : "",
                  all_identifiable ? "" : ", NOT IDENTIFIABLE");
      std::fflush(stdout);
    }
  }
  const double total_s = seconds_since(clock_start);
  for (int variant = 0; variant < 2; ++variant) {
    const Tally& t = tally[variant];
    std::printf(
        "%s: ±2σ coverage, σ known: E1 %d, h1 %d, E2 %d of %d; σ estimated: E1 %d, h1 %d, E2 %d; σ known "
        "without the secant (local_log_standard_deviation): E1 %d, h1 %d, E2 %d\n",
        names[variant], t.known[0], t.known[1], t.known[2], kDraws, t.estimated[0], t.estimated[1],
        t.estimated[2], t.local[0], t.local[1], t.local[2]);
    std::printf(
        "%s: all three within 5/10/10 %%: %d of %d; flagged poor: %d; %d forward evaluations, %.0f s\n",
        names[variant], t.accurate, kDraws, t.poor, t.evaluations, t.wall_s);
  }
  std::printf("%.0f s in all, %.1f s per fit\n", total_s, total_s / (2 * kDraws));
  for (int variant = 0; variant < 2; ++variant) {
    const int minimum_estimated = variant == 0 ? kMinimumEstimatedSigmaVertical : kMinimumEstimatedSigmaBoth;
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GE(tally[variant].known[j], kMinimumKnownSigma) << names[variant] << ", parameter " << j;
      EXPECT_GE(tally[variant].estimated[j], minimum_estimated) << names[variant] << ", parameter " << j;
    }
  }
  EXPECT_GE(tally[1].accurate, kMinimumAccurateBoth) << "z+x: all three criteria";
}

/// One broadband site of soil_broadband_test.cpp.
struct BroadbandSite {
  const char* name;
  std::vector<SoilLayer> truth;
};

TEST(SoilFitCoverage, BroadbandDataOfTheReferenceTwoSigmaIntervalsContainTheTruthInAtLeast17Of20Draws) {
  // 2. The measurement of soil_broadband_test.cpp (15 ms pulse, 0.15 m plate, the vertical PPV at
  // 2, 3, 4.5, 6.5, 9.5, 14, 20, 30 m), its data by reference_falling_weight_ppv with 5 % noise,
  // seeds 1–20, the fit started 30 % off (E₁ × 1.3, h₁ × 0.7, E₂ × 1.3) and told σ = 0.05; the
  // coverage of the reported ±2σ (the covariance's widened to the profile of the cost,
  // soil_fit.hpp) asserted at ≥ 17 of 20 (the criterion); of σ estimated (σ rescaled by
  // s/0.05 from the same fit; t with m − n = 5: P(|t₅| ≤ 2) = 0.898) at ≥ 14 (P(≤ 13) = 0.27 % for
  // a correct linearisation); the 5/10/10 % bounds at ≥ 14: σ(E₂) is 3–10 %, so the 10 % bound is
  // 1–3.4σ and a correct estimator misses it in about 2 of 20 draws (P(≤ 13 of 20) = 0.7 % at a
  // pass rate of 0.88). Two sites: A, the paper's site with β = 0.03, and B, with β = 0.05 in the
  // layer over 0.01 in the halfspace.
  // Measured (2026-12-25, the profile): ±2σ holds the truth for E₁, h₁, E₂ in 18, 18, 18 (A) and
  // 19, 18, 17 (B) of 20 draws (2026-12-22, the covariance alone: 18, 16, 19 and 19, 17, 18);
  // with σ estimated 14, 15, 16 and 16, 17, 17; bounds 15 (A) and 18 (B); 171–351 (A) and 174–472 (B)
  // evaluations, 58–177 s per fit with two fits sharing the two cores (1713 s and 1917 s). The misses: A seed
  // 10 and B seed 18 end in a second basin of the h₁–E₂ valley (h₁ +13 % and +24 %, E₂ +60 % and +50 %); A
  // seeds 9, 19 and B seeds 6, 9 are minima 2.1–3.7 σ off with a profile no wider than the covariance
  // (docs/theory.md, "Broadband data of an independent model").
  constexpr int kDraws = 20;
  constexpr int kMinimumKnownSigma = 17;
  constexpr int kMinimumEstimatedSigma = 14;
  constexpr int kMinimumAccurate = 14;
  constexpr double kNoise = 0.05;
  const double tolerance[] = {0.05, 0.10, 0.10};
  const auto rows = ppv_observations(test::kBroadbandDistances_m, PpvComponent::vertical);
  const FallingWeightLoad load = test::broadband_drop();
  const BroadbandSite sites[] = {{"A", test::broadband_site_a()}, {"B", test::broadband_site_b()}};
  for (const BroadbandSite& site : sites) {
    const double truth[] = {site.truth[0].youngs_modulus_pa, site.truth[0].thickness_m,
                            site.truth[1].youngs_modulus_pa};
    std::vector<SoilLayer> start = site.truth;
    start[0].youngs_modulus_pa *= 1.3;
    start[0].thickness_m *= 0.7;
    start[1].youngs_modulus_pa *= 1.3;
    const std::vector<double> clean = reference_falling_weight_ppv(site.truth, load, rows);
    int known[3] = {0, 0, 0}, estimated[3] = {0, 0, 0}, accurate = 0, evaluations = 0;
    double wall_s = 0.0;
    for (int seed = 1; seed <= kDraws; ++seed) {
      SoilFitOptions options;
      options.noise_sigma_ln = kNoise;
      const SoilFitResult r = fit_soil(
          start, load, rows, with_lognormal_noise(clean, kNoise, static_cast<unsigned>(seed)), options);
      ASSERT_EQ(r.value.size(), 3u);
      const double s = r.rms_residual_ln *
                       std::sqrt(static_cast<double>(rows.size()) / (static_cast<double>(rows.size()) - 3.0));
      bool all_accurate = true;
      std::printf("site %s seed %2d:", site.name, seed);
      for (std::size_t j = 0; j < 3; ++j) {
        const double z = std::log(r.value[j] / truth[j]) / r.log_standard_deviation[j];
        known[j] += std::abs(z) <= 2.0 ? 1 : 0;
        estimated[j] += std::abs(z * kNoise / s) <= 2.0 ? 1 : 0;
        all_accurate = all_accurate && std::abs(r.value[j] / truth[j] - 1.0) < tolerance[j];
        std::printf("  %+6.2f %% ± %5.2f %% (z %+5.2f)", 100.0 * (r.value[j] / truth[j] - 1.0),
                    100.0 * r.log_standard_deviation[j], z);
      }
      accurate += all_accurate ? 1 : 0;
      evaluations += r.forward_evaluations;
      wall_s += r.wall_time_s;
      std::printf("  s %.3f, band %.0f Hz, %3d evaluations, %4.1f s%s%s\n", s, r.band_limit_hz,
                  r.forward_evaluations, r.wall_time_s, all_accurate ? "" : ", OUTSIDE 5/10/10 %",
                  r.poor_fit ? ", POOR FIT" : "");
      std::fflush(stdout);
    }
    std::printf(
        "site %s: ±2σ coverage, σ known: E1 %d, h1 %d, E2 %d of %d; σ estimated: E1 %d, h1 %d, E2 %d; within "
        "5/10/10 %%: %d; %d forward evaluations, %.0f s\n",
        site.name, known[0], known[1], known[2], kDraws, estimated[0], estimated[1], estimated[2], accurate,
        evaluations, wall_s);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GE(known[j], kMinimumKnownSigma) << "site " << site.name << ", parameter " << j;
      EXPECT_GE(estimated[j], kMinimumEstimatedSigma) << "site " << site.name << ", parameter " << j;
    }
    EXPECT_GE(accurate, kMinimumAccurate) << "site " << site.name;
  }
}

}  // namespace
}  // namespace railvib::identification
