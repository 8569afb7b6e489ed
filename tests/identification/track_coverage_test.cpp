// Coverage of the track fit's ±2σ intervals (identification/track_fit.hpp), label slow.
//
// Over kDraws = 20 seeded noise draws (2 % magnitude, 2° phase, 20–2000 Hz every 5 Hz,
// midspan, the Brussels T2000 support as the truth, start ×1.5), the interval
// value ± 2 σ must contain the truth at least kMinimumHits = 17 times for each of k_p, c_p, k_b,
// c_b. For an honest σ the hit probability is 0.954, so the count is Binomial(20, 0.954): mean
// 19.1, P(count <= 16) = 0.014 per parameter. The fit uses the maximum-likelihood weights
// w = 1/σ (the two noise levels differ, 0.02 against 0.035 rad, and the covariance
// s² (JᵀJ)⁻¹ assumes equal variances of the weighted residuals).
//
// Measured on the 2-core build machine (Release, other builds running), seeds 1000–1019:
// k_p 20, c_p 18, k_b 19, c_b 18 of 20; mean reduced χ² 1.001; 0.44 s per fit (max 0.63 s),
// all 6 multi-start runs at the best cost for every draw. (With the default unit weights the
// counts were 20, 19, 20, 20: the pooled s² then slightly overstates σ.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "railvib/identification/track_fit.hpp"

namespace railvib::identification {
namespace {

constexpr int kDraws = 20;
constexpr int kMinimumHits = 17;
constexpr unsigned kFirstSeed = 1000;
constexpr double kIntervalHalfWidthInSigma = 2.0;

TEST(TrackFitCoverage, TwoSigmaIntervalsContainTheTruth) {
  const vehicle_track::TrackModel truth;
  vehicle_track::TrackModel start = truth;
  start.railpad_stiffness_n_per_m *= 1.5;
  start.railpad_damping_n_s_per_m *= 1.5;
  start.ballast_stiffness_n_per_m *= 1.5;
  start.ballast_damping_n_s_per_m *= 1.5;
  std::vector<double> f;
  for (double x = 20.0; x <= 2000.0 + 1e-9; x += 5.0) f.push_back(x);
  const std::vector<double> expected = {truth.railpad_stiffness_n_per_m, truth.railpad_damping_n_s_per_m,
                                        truth.ballast_stiffness_n_per_m, truth.ballast_damping_n_s_per_m};

  TrackFitOptions options;
  options.magnitude_noise = kTypicalReceptanceMagnitudeNoise;
  options.phase_noise_rad = kTypicalReceptancePhaseNoiseRad;
  options.magnitude_weight = 1.0 / kTypicalReceptanceMagnitudeNoise;
  options.phase_weight = 1.0 / kTypicalReceptancePhaseNoiseRad;

  std::vector<int> hits(expected.size(), 0);
  double chi_square_sum = 0.0, slowest_s = 0.0, total_s = 0.0;
  for (int draw = 0; draw < kDraws; ++draw) {
    const unsigned seed = kFirstSeed + static_cast<unsigned>(draw);
    const std::vector<std::complex<double>> data =
        synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                             kTypicalReceptancePhaseNoiseRad, seed);
    const TrackFitResult r = fit_track(start, f, data, options);
    ASSERT_TRUE(r.covariance_ok) << "seed " << seed;
    EXPECT_FALSE(r.poor_fit) << "seed " << seed << ": " << r.poor_fit_reason;
    chi_square_sum += r.reduced_chi_square;
    slowest_s = std::max(slowest_s, r.wall_time_s);
    total_s += r.wall_time_s;
    std::printf("seed %u:", seed);
    for (std::size_t j = 0; j < expected.size(); ++j) {
      const double z = (r.final_values[j] - expected[j]) / r.standard_deviations[j];
      if (std::abs(z) <= kIntervalHalfWidthInSigma) ++hits[j];
      std::printf("  %s %+5.2f sigma", r.parameter_names[j].substr(0, 13).c_str(), z);
    }
    std::printf("  (chi2 %.3f, %d/%d runs at best, %.2f s)\n", r.reduced_chi_square, r.runs_at_best, r.runs,
                r.wall_time_s);
  }
  std::printf(
      "coverage of ±2 sigma over %d draws: k_p %d, c_p %d, k_b %d, c_b %d; mean reduced chi-square %.3f; "
      "fit time mean %.2f s, max %.2f s\n",
      kDraws, hits[0], hits[1], hits[2], hits[3], chi_square_sum / kDraws, total_s / kDraws, slowest_s);
  for (std::size_t j = 0; j < expected.size(); ++j) {
    EXPECT_GE(hits[j], kMinimumHits) << "parameter " << j;
  }
}

}  // namespace
}  // namespace railvib::identification
