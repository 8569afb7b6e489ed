// Accuracy tests of the broadband falling-weight calibration (identification/falling_weight_model.hpp,
// soil_fit.hpp): the converged model against the independent reference, the recorder's low-pass
// filter, and the fit of broadband data of the reference on two sites, with the control of a
// model cut at 100 Hz. The statistical claim (±2σ coverage over 20 noise draws of broadband data)
// is soil_coverage_test.cpp's.
//
// The measurement: a 15 ms half-sine pulse (50 kg from 1 m, k_c = m (π/0.015)² = 2.19 MN/m) on a
// plate of radius 0.15 m, the vertical PPV at 8 distances between 2 and 30 m (2, 3, 4.5, 6.5,
// 9.5, 14, 20, 30 m), the data made by reference_falling_weight_ppv at the record's band
// (2500 Hz: the modelled drop is sampled at 0.15 ms) with 5 % log-normal noise. The reference
// shares the physics with the fit's model but none of its numerical choices (the exact disc,
// k_max = 8 ω/c_S, twice the density of the wavenumber integration at half its
// tolerance, the real-frequency FFT over three settling times, the whole record band): so the
// test sees the band, the cubature, the integration and the window of the fit's model.
// The sites (two layers, ν = 0.3):
//   A: the paper's layered site (parameters.md §3b): h₁ = 2.5 m, E₁ = 120 MPa, ρ 1600 over
//      E₂ = 704 MPa, ρ 3500, β = 0.03 in both (the paper's 0.0003 leaves a misfit too rugged to
//      search: the basin of h₁ is then only ±2.5 % wide);
//   B: the same moduli and thickness, ρ 1600 over ρ 2100, and damping that differs: β₁ = 0.05 in
//      the layer, β₂ = 0.01 in the halfspace.
// The fits start 30 % off (E₁ × 1.3, h₁ × 0.7, E₂ × 1.3) and are not told σ (s² from the
// residuals, as with a real record).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "railvib/identification/soil_fit.hpp"
#include "soil_site_fixture.hpp"

namespace railvib::identification {
namespace {

using test::broadband_drop;
using test::broadband_site_a;
using test::broadband_site_b;

const std::vector<double>& kDistances_m = test::kBroadbandDistances_m;

std::vector<PpvObservation> vertical() { return ppv_observations(kDistances_m, PpvComponent::vertical); }

/// The bounds on E₁, h₁, E₂.
constexpr double kBounds[3] = {0.05, 0.10, 0.10};
constexpr double kNoise = 0.05;

std::vector<SoilLayer> start_of(std::vector<SoilLayer> s) {
  s[0].youngs_modulus_pa *= 1.3;
  s[0].thickness_m *= 0.7;
  s[1].youngs_modulus_pa *= 1.3;
  return s;
}

/// The outcome of a fit against the truth: within the bounds, truth inside ±2σ (in ln p).
struct Verdict {
  bool within_bounds = true;
  bool truth_inside = true;
};

Verdict judge(const char* title, const std::vector<SoilLayer>& truth, const SoilFitResult& r) {
  const double t[3] = {truth[0].youngs_modulus_pa, truth[0].thickness_m, truth[1].youngs_modulus_pa};
  Verdict v;
  std::printf(
      "%s\n%s  search: %s\n  band %.0f Hz (automatic %d, converged %d, record %.0f Hz, check %.4f, raised "
      "%d)\n",
      title, r.brief_report().c_str(), r.search_log.c_str(), r.band_limit_hz, r.band_automatic,
      r.band_converged, r.record_band_hz, r.band_check_change, r.band_raised);
  for (std::size_t j = 0; j < 3; ++j) {
    const double error = r.value[j] / t[j] - 1.0;
    const double z = std::log(r.value[j] / t[j]) / r.log_standard_deviation[j];
    std::printf("  %-28s error %+7.2f %% (bound %.0f %%), ±σ %.2f %%, z %+.2f\n", r.names[j].c_str(),
                100.0 * error, 100.0 * kBounds[j], 100.0 * r.log_standard_deviation[j], z);
    v.within_bounds = v.within_bounds && std::abs(error) < kBounds[j];
    v.truth_inside = v.truth_inside && std::abs(z) <= 2.0;
  }
  return v;
}

TEST(BroadbandPpv, ConvergedModelAgreesWithTheIndependentReferenceAndTheHundredHertzModelDoesNot) {
  // The model's band converges (a 1.5× raise moves every PPV < 1 %) well below the record's band,
  // and there it agrees with the reference at the record's band within kAgreement, the bound of
  // the default prediction (2 % of a run at twice the band: the rest of the sequence adds to the
  // last step's change). Measured: f_0 = 160 Hz, converged at 540 Hz on both sites (the step to
  // 810 Hz moved the PPV by 0.59 % and 0.34 %), largest difference −0.96 % (A) and −0.46 % (B),
  // both at 2 m, below 0.1 % from 4.5 m on. The control: the model cut at 100 Hz is 28.5 % (A) and
  // 24.2 % (B) low at 2 m; bound 10 %. With the recorder's 4th-order low-pass at 100 Hz applied to
  // both, the model converges at 240 Hz and agrees within 0.17 %.
  constexpr double kAgreement = 0.02;
  constexpr double kControlDeficit = 0.10;
  const FallingWeightLoad load = broadband_drop();
  for (const auto& [name, site] : {std::pair{"A", broadband_site_a()}, std::pair{"B", broadband_site_b()}}) {
    const PpvBand band = falling_weight_band(site, load, vertical());
    const std::vector<double> reference = reference_falling_weight_ppv(site, load, vertical());
    PpvModelOptions cut;
    cut.band_limit_hz = 100.0;
    const std::vector<double> cut_ppv = falling_weight_ppv(site, load, vertical(), cut);
    std::printf("site %s: band %.0f Hz (converged %d, record's band %.0f Hz), sequence:", name,
                band.band_limit_hz, band.converged, band.record_band_hz);
    for (const PpvBandStep& s : band.sequence) std::printf(" %.0f (%.4f)", s.band_limit_hz, s.largest_change);
    std::printf("\n");
    EXPECT_TRUE(band.converged) << name;
    EXPECT_LT(band.band_limit_hz, band.record_band_hz) << name;
    for (std::size_t i = 0; i < kDistances_m.size(); ++i) {
      const double difference = band.ppv_m_per_s[i] / reference[i] - 1.0;
      std::printf("  r %5.1f m: reference %.5e m/s, model %+.3f %%, 100 Hz model %+.2f %%\n", kDistances_m[i],
                  reference[i], 100.0 * difference, 100.0 * (cut_ppv[i] / reference[i] - 1.0));
      EXPECT_LT(std::abs(difference), kAgreement) << name << ", r " << kDistances_m[i];
    }
    EXPECT_LT(cut_ppv[0], (1.0 - kControlDeficit) * reference[0]) << name << ": the 100 Hz control";
  }
  PpvModelOptions filtered;
  filtered.lowpass_hz = 100.0;
  const PpvBand band = falling_weight_band(broadband_site_a(), load, vertical(), filtered);
  const std::vector<double> reference =
      reference_falling_weight_ppv(broadband_site_a(), load, vertical(), filtered);
  std::printf("site A, 100 Hz low-pass: band %.0f Hz (converged %d)\n", band.band_limit_hz, band.converged);
  EXPECT_TRUE(band.converged);
  EXPECT_LT(band.band_limit_hz, 540.0);
  for (std::size_t i = 0; i < kDistances_m.size(); ++i) {
    std::printf("  r %5.1f m: reference %.5e m/s, model %+.3f %%\n", kDistances_m[i], reference[i],
                100.0 * (band.ppv_m_per_s[i] / reference[i] - 1.0));
    EXPECT_LT(std::abs(band.ppv_m_per_s[i] / reference[i] - 1.0), kAgreement)
        << "low-pass, r " << kDistances_m[i];
  }
}

/// The fit of one site's broadband data (seed), its verdict, and the control at 100 Hz.
void check_site(const char* name, const std::vector<SoilLayer>& truth, unsigned seed) {
  const FallingWeightLoad load = broadband_drop();
  const std::vector<double> data =
      with_lognormal_noise(reference_falling_weight_ppv(truth, load, vertical()), kNoise, seed);
  const SoilFitResult r = fit_soil(start_of(truth), load, vertical(), data, {});
  const Verdict v = judge(name, truth, r);
  EXPECT_TRUE(v.within_bounds) << name;
  EXPECT_TRUE(v.truth_inside) << name;
  EXPECT_TRUE(r.converged) << r.ceres_message;
  EXPECT_FALSE(r.poor_fit) << r.poor_fit_reason;
  EXPECT_TRUE(r.band_automatic);
  EXPECT_TRUE(r.band_converged);
  EXPECT_GT(r.band_limit_hz, 300.0);
  EXPECT_LT(r.band_limit_hz, r.record_band_hz);
  ASSERT_GE(r.band_sequence_hz.size(), 2u);
  EXPECT_EQ(r.band_sequence_hz.front(), ppv_band_limit_hz(load));
  EXPECT_LT(r.band_check_change, 0.01 * 1.5);  // the fitted profile's check of a further raise
  // The control: the same data, the model cut at 100 Hz.
  SoilFitOptions cut;
  cut.model.band_limit_hz = 100.0;
  const SoilFitResult c = fit_soil(start_of(truth), load, vertical(), data, cut);
  const Verdict vc = judge((std::string(name) + ", the control at 100 Hz").c_str(), truth, c);
  EXPECT_FALSE(vc.within_bounds) << name << ": the 100 Hz model must fail the bounds";
  EXPECT_FALSE(c.band_automatic);
  EXPECT_EQ(c.band_limit_hz, 100.0);
}

TEST(BroadbandSoilFit, RecoversThePaperSiteFromBroadbandReferenceDataAndTheHundredHertzModelFails) {
  // Measured (seed 4, 2026-12-25): E₁ −1.2 % ± 1.9 %, h₁ −0.2 % ± 3.1 % (the profile's; the
  // covariance's 2.6 %), E₂ −0.3 % ± 4.7 % (σ estimated, RMS 0.037); 187 forward evaluations (125
  // in the search, 33 in the profile). The control: E₁ −22.5 %, E₂ +429 %.
  check_site("site A (the paper's site, β 0.03), seed 4", broadband_site_a(), 4u);
}

TEST(BroadbandSoilFit, RecoversASiteWhoseLayerAndHalfspaceDampingDiffer) {
  // Measured (seed 2, 2026-12-25): E₁ +1.4 % ± 2.8 %, h₁ +1.3 % ± 2.2 %, E₂ −1.2 % ± 3.1 %; 257
  // evaluations (119 in the search, 22 in the profile). The control: E₁ −13.0 % (h₁ −5.6 %, E₂
  // −8.4 %).
  check_site("site B (β 0.05 over 0.01), seed 2", broadband_site_b(), 2u);
}

}  // namespace
}  // namespace railvib::identification
