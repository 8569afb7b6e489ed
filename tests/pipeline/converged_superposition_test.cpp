// The band chosen by convergence (pipeline/converged_superposition.hpp) on a small case with a
// known character: a 20 ms Hann pulse on a 0.3 m disc of a homogeneous soil, receivers at 5 and
// 10 m. Its spectrum falls as f⁻³ beyond the pulse's main lobe, so the PPV converges within a
// few raises; a rule too strict to be met must end at the ceiling, say so and name the receivers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/metrics/third_octave.hpp"
#include "railvib/pipeline/converged_superposition.hpp"
#include "railvib_test.hpp"

namespace railvib::pipeline {
namespace {

SoilLayer homogeneous_soil() {
  SoilLayer s;
  s.youngs_modulus_pa = 120e6;
  s.poisson_ratio = 0.3;
  s.density_kg_per_m3 = 1800.0;
  s.damping_ratio = 0.02;
  return s;
}

halfspace::VerticalLoads pulse_on_a_disc() {
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = 2.5e-4;  // Nyquist 2 kHz
  loads.centres_m = {Eigen::Vector2d::Zero()};
  std::vector<double> force(400, 0.0);
  const double duration = 0.02;
  for (std::size_t i = 0; i < force.size(); ++i) {
    const double t = static_cast<double>(i) * loads.dt_s;
    if (t < duration) force[i] = 1e4 * std::pow(std::sin(std::numbers::pi * t / duration), 2);
  }
  loads.forces_n = {force};
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = 0.3;
  return loads;
}

std::vector<Receiver> two_receivers() {
  Receiver near, far;
  near.name = "R5";
  near.x_m = 5.0;
  far.name = "R10";
  far.x_m = 10.0;
  return {near, far};
}

/// Bands of 1 to 100 Hz: the sequence starts at f₂(100 Hz)/0.8 = 140.3 Hz.
BandConvergenceOptions rule() {
  BandConvergenceOptions o;
  o.first_band_number = 0;
  o.last_band_number = 20;
  o.ceiling_hz = 1000.0;
  return o;
}

TEST(ConvergedSuperposition, StopsAtTheFirstBandWhoseRaiseMovesNoPpvOrLevelBeyondTheRule) {
  const BandConvergenceOptions o = rule();
  const auto result = converged_superposition({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), o);
  ASSERT_TRUE(result.converged);
  EXPECT_TRUE(result.unconverged_receivers.empty());
  // The sequence: f₀ = f₂(100 Hz band)/0.8, then × 1.5; the band used is the one before the last.
  ASSERT_GE(result.sequence.size(), 2u);
  const double f0 = metrics::third_octave_band(20).upper_hz / 0.8;
  EXPECT_TRUE(test::is_close(first_band_limit_hz(o), f0, 1e-14, 0.0));
  for (std::size_t n = 0; n < result.sequence.size(); ++n) {
    EXPECT_TRUE(test::is_close(result.sequence[n].band_limit_hz, f0 * std::pow(1.5, n), 1e-12, 0.0)) << n;
  }
  const std::size_t used = result.sequence.size() - 2;
  EXPECT_DOUBLE_EQ(result.band_limit_hz, result.sequence[used].band_limit_hz);
  // The last raise passed: every PPV within 1 % and every level within 0.2 dB, as recorded and
  // as recomputed from the recorded PPVs.
  const BandStep& check = result.sequence.back();
  EXPECT_LT(check.largest_ppv_change, o.ppv_tolerance);
  EXPECT_LT(check.largest_level_change_db, o.level_tolerance_db);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_LT(std::abs(check.ppv_m_per_s[j] / result.sequence[used].ppv_m_per_s[j] - 1.0), o.ppv_tolerance);
  }
  // Every raise before it failed (it is the first that passed); the start does fail here.
  ASSERT_GE(result.sequence.size(), 3u) << "the case must need at least one raise to test the stop";
  for (std::size_t n = 1; n + 1 < result.sequence.size(); ++n) {
    const BandStep& s = result.sequence[n];
    EXPECT_TRUE(s.largest_ppv_change >= o.ppv_tolerance || s.largest_level_change_db >= o.level_tolerance_db)
        << "raise to " << s.band_limit_hz << " Hz passed but the sequence went on";
  }
  // The velocities returned are those of a direct superposition at the band used.
  const auto direct = halfspace::receiver_velocities({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(),
                                                     result.band_limit_hz);
  ASSERT_EQ(direct.velocity_m_per_s[0][2].size(), result.velocities.velocity_m_per_s[0][2].size());
  double worst = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < direct.velocity_m_per_s[0][2].size(); ++i) {
    worst = std::max(
        worst, std::abs(direct.velocity_m_per_s[0][2][i] - result.velocities.velocity_m_per_s[0][2][i]));
    peak = std::max(peak, std::abs(direct.velocity_m_per_s[0][2][i]));
  }
  EXPECT_LT(worst, 1e-12 * peak);
}

TEST(ConvergedSuperposition, ARuleThatCannotBeMetEndsAtTheCeilingNamingTheReceivers) {
  BandConvergenceOptions o = rule();
  o.ppv_tolerance = 1e-9;  // below the synthesis' own error: no raise can pass
  o.ceiling_hz = 500.0;
  const auto result = converged_superposition({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), o);
  EXPECT_FALSE(result.converged);
  EXPECT_DOUBLE_EQ(result.band_limit_hz, 500.0);
  EXPECT_DOUBLE_EQ(result.sequence.back().band_limit_hz, 500.0);
  EXPECT_EQ(result.unconverged_receivers, (std::vector<std::string>{"R5", "R10"}));
  // The ceiling is capped at the loads' Nyquist frequency.
  o.ceiling_hz = 1e5;
  o.ppv_tolerance = 0.5;
  const auto capped = converged_superposition({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), o);
  EXPECT_DOUBLE_EQ(capped.ceiling_hz, 2000.0);
}

TEST(ConvergedSuperposition, BadRulesAreRejectedNamingTheField) {
  auto message = [](BandConvergenceOptions o) {
    try {
      o.validate();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BandConvergenceOptions o = rule();
  EXPECT_EQ(message(o), "");
  o.ppv_tolerance = 0.0;
  EXPECT_NE(message(o).find("ppv_tolerance = 0"), std::string::npos) << message(o);
  o = rule();
  o.raise_factor = 1.0;
  EXPECT_NE(message(o).find("raise_factor = 1"), std::string::npos) << message(o);
  o = rule();
  o.level_tolerance_db = -0.2;
  EXPECT_NE(message(o).find("level_tolerance_db"), std::string::npos) << message(o);
  o = rule();
  o.first_band_number = 21;
  EXPECT_NE(message(o).find("band range"), std::string::npos) << message(o);
}

TEST(SuperpositionSpectra, RaisingTheBandInStepsEqualsOneEvaluationAtEachBand) {
  halfspace::SuperpositionSpectra spectra({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), 400.0);
  spectra.extend_to(200.0);
  const auto v200 = spectra.velocities(200.0);
  spectra.extend_to(400.0);
  const auto v400 = spectra.velocities(400.0);
  const auto again200 = spectra.velocities(200.0);
  const auto direct200 =
      halfspace::receiver_velocities({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), 200.0);
  const auto direct400 =
      halfspace::receiver_velocities({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), 400.0);
  auto difference = [](const halfspace::ReceiverVelocities& a, const halfspace::ReceiverVelocities& b) {
    double worst = 0.0, peak = 0.0;
    for (std::size_t j = 0; j < a.velocity_m_per_s.size(); ++j) {
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t i = 0; i < a.velocity_m_per_s[j][c].size(); ++i) {
          worst = std::max(worst, std::abs(a.velocity_m_per_s[j][c][i] - b.velocity_m_per_s[j][c][i]));
          peak = std::max(peak, std::abs(b.velocity_m_per_s[j][c][i]));
        }
      }
    }
    return worst / peak;
  };
  EXPECT_LT(difference(v200, direct200), 1e-12);
  EXPECT_LT(difference(again200, direct200), 1e-12);
  EXPECT_LT(difference(v400, direct400), 1e-12);
  // Control: the band matters at this level (the pulse has content above 200 Hz).
  EXPECT_GT(difference(v200, direct400), 1e-4);
  // A band above the ceiling, or velocities above the bins evaluated, are refused.
  EXPECT_THROW(spectra.extend_to(401.0), InvalidInput);
  halfspace::SuperpositionSpectra fresh({homogeneous_soil()}, pulse_on_a_disc(), two_receivers(), 400.0);
  EXPECT_THROW((void)fresh.velocities(100.0), InvalidInput);
}

}  // namespace
}  // namespace railvib::pipeline
