// The band-limit check: the energy share of a record in a frequency interval and the roll-off
// share per receiver.
#include "railvib/metrics/band_limit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace railvib::metrics {
namespace {

/// a sin(2π f1 t) + b sin(2π f2 t) over a whole number of periods of both (no leakage).
std::vector<double> two_tones(double a, double f1_hz, double b, double f2_hz, double dt_s, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt_s;
    v[i] = a * std::sin(2 * std::numbers::pi * f1_hz * t) + b * std::sin(2 * std::numbers::pi * f2_hz * t);
  }
  return v;
}

TEST(BandLimit, EnergyShareOfTwoTonesIsTheirPowerShare) {
  // 1 s at 1 kHz: tones at 20 Hz (amplitude 2) and 90 Hz (amplitude 1) fall on DFT lines; their
  // energies are as a²: the 80–100 Hz share is 1 / (4 + 1) = 0.2.
  const auto v = two_tones(2.0, 20.0, 1.0, 90.0, 1e-3, 1000);
  EXPECT_NEAR(energy_share_between(v, 1e-3, 80.0, 100.0), 0.2, 1e-12);
  EXPECT_NEAR(energy_share_between(v, 1e-3, 0.0, 500.0), 1.0, 1e-12);
  EXPECT_NEAR(energy_share_between(v, 1e-3, 25.0, 85.0), 0.0, 1e-12);
  EXPECT_EQ(energy_share_between(std::vector<double>(100, 0.0), 1e-3, 0.0, 500.0), 0.0);
}

TEST(BandLimit, RolloffShareFlagsTheComponentCutByTheFilter) {
  // z has a quarter of its energy at 90 Hz, in the roll-off [80, 100] Hz of f_B = 100 Hz: flagged.
  // Control: with f_B = 300 Hz the same records hold nothing in [240, 300] Hz.
  ReceiverRecord r{"R2", 0.0, 2.0, 0.0, 1e-3, {}, {}, {}, 0.0};
  r.vx_m_per_s = two_tones(1.0, 10.0, 0.0, 90.0, 1e-3, 1000);
  r.vy_m_per_s = two_tones(1.0, 10.0, 0.1, 90.0, 1e-3, 1000);
  r.vz_m_per_s = two_tones(std::sqrt(3.0), 30.0, 1.0, 90.0, 1e-3, 1000);
  const auto at_100 = rolloff_shares({r}, 100.0);
  ASSERT_EQ(at_100.size(), 1u);
  EXPECT_EQ(at_100[0].receiver, "R2");
  EXPECT_EQ(at_100[0].component, 'z');
  EXPECT_NEAR(at_100[0].share, 0.25, 1e-12);
  EXPECT_GT(at_100[0].share, kBandLimitedRolloffShare);
  const auto at_300 = rolloff_shares({r}, 300.0);
  EXPECT_LT(at_300[0].share, 1e-20);
}

}  // namespace
}  // namespace railvib::metrics
