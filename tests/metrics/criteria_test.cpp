// Verdicts of DIN 4150-2, DIN 4150-3, the FTA manual and BS 6472-1, and the level references.
#include "railvib/metrics/criteria.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "railvib/metrics/levels.hpp"
#include "railvib_test.hpp"

namespace railvib::metrics {
namespace {

using test::is_close;
using ::testing::HasSubstr;

TEST(Din4150Part2, ResidentialNightUrbanSurfaceRailPassesOnAu) {
  // §4: KB_Fmax = 0.13, KB_FTr = 0.06, area 4 at night, tram: A_u = 0.1 × 1.5 = 0.15 → passes on A_u.
  const Verdict v = din4150_2_railway_verdict(0.13, 0.06, 4, AssessmentPeriod::night, true);
  EXPECT_TRUE(v.passes);
  EXPECT_EQ(v.quantity, "KB_Fmax");
  EXPECT_DOUBLE_EQ(v.limit, 0.15);
  EXPECT_DOUBLE_EQ(v.value, 0.13);
  EXPECT_THAT(v.reason, HasSubstr("passes on A_u"));
  // The guide values for criterion lines: after the factor 1.5, A_o left out (no verdict on rail).
  ASSERT_EQ(v.guide_values.size(), 2u);
  EXPECT_EQ(v.guide_values[0].first, "A_u");
  EXPECT_DOUBLE_EQ(v.guide_values[0].second, 0.15);
  EXPECT_EQ(v.guide_values[1].first, "A_r");
  EXPECT_DOUBLE_EQ(v.guide_values[1].second, 0.075);
}

TEST(Din4150Part2, RailwayRulesFallBackToArAndIgnoreAo) {
  // KB_Fmax above A_u: KB_FTr against A_r × 1.5 = 0.075.
  const Verdict on_ar = din4150_2_railway_verdict(0.2, 0.06, 4, AssessmentPeriod::night, true);
  EXPECT_TRUE(on_ar.passes);
  EXPECT_EQ(on_ar.quantity, "KB_FTr");
  EXPECT_DOUBLE_EQ(on_ar.limit, 1.5 * 0.05);
  EXPECT_FALSE(din4150_2_railway_verdict(0.2, 0.08, 4, AssessmentPeriod::night, true).passes);
  // Above A_o = 0.2 still judged on A_r (railways: A_o gives no verdict).
  EXPECT_TRUE(din4150_2_railway_verdict(0.5, 0.06, 4, AssessmentPeriod::night, true).passes);
  // Not urban surface rail: A_u = 0.1, A_r = 0.05.
  const Verdict main_line = din4150_2_railway_verdict(0.13, 0.06, 4, AssessmentPeriod::night, false);
  EXPECT_FALSE(main_line.passes);
  EXPECT_DOUBLE_EQ(main_line.limit, 0.05);
  // The night investigation note for a clock maximum above 0.6.
  EXPECT_THAT(din4150_2_railway_verdict(0.7, 0.06, 4, AssessmentPeriod::night, true, 0.7).reason,
              HasSubstr("investigating"));
}

TEST(Din4150Part2, GeneralRuleUsesAo) {
  const Verdict fails = din4150_2_verdict(3.5, 0.01, 4, AssessmentPeriod::day);  // A_o = 3
  EXPECT_FALSE(fails.passes);
  EXPECT_DOUBLE_EQ(fails.limit, 3.0);
  EXPECT_TRUE(din4150_2_verdict(0.1, 0.01, 4, AssessmentPeriod::day).passes);
  EXPECT_TRUE(din4150_2_verdict(1.0, 0.05, 4, AssessmentPeriod::day).passes);  // A_r = 0.07
  EXPECT_FALSE(din4150_2_verdict(1.0, 0.08, 4, AssessmentPeriod::day).passes);
  ASSERT_EQ(fails.guide_values.size(), 3u);  // A_u, A_o, A_r of area 4 by day
  EXPECT_DOUBLE_EQ(fails.guide_values[0].second, 0.15);
  EXPECT_DOUBLE_EQ(fails.guide_values[1].second, 3.0);
  EXPECT_DOUBLE_EQ(fails.guide_values[2].second, 0.07);
}

TEST(Din4150Part2, Table1GuideValues) {
  const auto industrial_day = din4150_2_guide_values(1, AssessmentPeriod::day);
  EXPECT_DOUBLE_EQ(industrial_day.a_u, 0.4);
  EXPECT_DOUBLE_EQ(industrial_day.a_o, 6.0);
  EXPECT_DOUBLE_EQ(industrial_day.a_r, 0.2);
  const auto mixed_night = din4150_2_guide_values(3, AssessmentPeriod::night);
  EXPECT_DOUBLE_EQ(mixed_night.a_u, 0.15);
  EXPECT_DOUBLE_EQ(mixed_night.a_o, 0.3);
  EXPECT_DOUBLE_EQ(mixed_night.a_r, 0.07);
  const auto sensitive_night = din4150_2_guide_values(5, AssessmentPeriod::night);
  EXPECT_DOUBLE_EQ(sensitive_night.a_o, 0.15);
  EXPECT_THROW((void)din4150_2_guide_values(6, AssessmentPeriod::day), std::invalid_argument);
}

TEST(Din4150Part3, Class2FoundationAt30HzIs10MmPerSecond) {
  // §4: 0.25 · 30 + 2.5 = 10 mm/s.
  EXPECT_DOUBLE_EQ(din4150_3_foundation_guideline_m_per_s(2, 30.0), 0.010);
}

TEST(Din4150Part3, FoundationGuidelinesAreContinuousAtTheirCorners) {
  const double corners[3][3] = {{20, 40, 50}, {5, 15, 20}, {3, 8, 10}};  // at 10, 50, 100 Hz [mm/s]
  for (int c = 1; c <= 3; ++c) {
    const auto& k = corners[c - 1];
    EXPECT_NEAR(din4150_3_foundation_guideline_m_per_s(c, 5.0), 1e-3 * k[0], 1e-15);
    EXPECT_NEAR(din4150_3_foundation_guideline_m_per_s(c, 10.0 + 1e-9), 1e-3 * k[0], 1e-12);
    EXPECT_NEAR(din4150_3_foundation_guideline_m_per_s(c, 50.0), 1e-3 * k[1], 1e-15);
    EXPECT_NEAR(din4150_3_foundation_guideline_m_per_s(c, 50.0 + 1e-9), 1e-3 * k[1], 1e-12);
    EXPECT_NEAR(din4150_3_foundation_guideline_m_per_s(c, 100.0), 1e-3 * k[2], 1e-15);
    EXPECT_NEAR(din4150_3_foundation_guideline_m_per_s(c, 250.0), 1e-3 * k[2], 1e-15);
  }
  EXPECT_DOUBLE_EQ(din4150_3_top_floor_guideline_m_per_s(1), 0.040);
  EXPECT_DOUBLE_EQ(din4150_3_top_floor_guideline_m_per_s(3), 0.008);
  EXPECT_DOUBLE_EQ(din4150_3_long_term_guideline_m_per_s(2), 0.005);
  EXPECT_DOUBLE_EQ(din4150_3_long_term_guideline_m_per_s(3), 0.0025);
}

TEST(Din4150Part3, FoundationVerdictJudgesTheWorstComponent) {
  // Class 2: x 4 mm/s at 8 Hz (limit 5), y 1 mm/s, z 9 mm/s at 20 Hz (limit 7.5): z fails.
  const Verdict v = din4150_3_foundation_verdict({4e-3, 1e-3, 9e-3}, {8.0, 12.0, 20.0}, 2);
  EXPECT_FALSE(v.passes);
  EXPECT_EQ(v.quantity, "PPV_z");
  EXPECT_DOUBLE_EQ(v.limit, 0.0075);
  EXPECT_TRUE(din4150_3_foundation_verdict({4e-3, 1e-3, 7e-3}, {8.0, 12.0, 20.0}, 2).passes);
  // The guideline as corner points for the PPV-f plot; linear between them it gives the limit.
  ASSERT_EQ(v.limit_curve.size(), 4u);
  const std::array<double, 4> corners_mm{5, 5, 15, 20};  // class 2 at 1, 10, 50, 100 Hz
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(v.limit_curve[i][1], 1e-3 * corners_mm[i], 1e-15);
  const auto& [f10, v10] = v.limit_curve[1];
  const auto& [f50, v50] = v.limit_curve[2];
  EXPECT_NEAR(v10 + (20.0 - f10) / (f50 - f10) * (v50 - v10), v.limit, 1e-15);
}

TEST(Fta, CriteriaByCategoryAndEventFrequency) {
  EXPECT_DOUBLE_EQ(fta_vibration_criterion_vdb(1, FtaEventFrequency::infrequent), 65.0);
  EXPECT_DOUBLE_EQ(fta_vibration_criterion_vdb(2, FtaEventFrequency::frequent), 72.0);
  EXPECT_DOUBLE_EQ(fta_vibration_criterion_vdb(2, FtaEventFrequency::infrequent), 80.0);
  EXPECT_DOUBLE_EQ(fta_vibration_criterion_vdb(3, FtaEventFrequency::frequent), 75.0);
  EXPECT_DOUBLE_EQ(fta_vibration_criterion_vdb(3, FtaEventFrequency::infrequent), 83.0);
  EXPECT_DOUBLE_EQ(fta_vibration_criterion_vdb(2, FtaEventFrequency::occasional), 75.0);
  // 72 VdB exactly passes category 2, frequent.
  const double v72 = velocity_from_level_m_per_s(72.0, kReferenceVelocityVdb_m_per_s);
  EXPECT_TRUE(fta_verdict(v72 * (1 - 1e-12), 2, FtaEventFrequency::frequent).passes);
  EXPECT_FALSE(fta_verdict(v72 * 1.01, 2, FtaEventFrequency::frequent).passes);
}

TEST(Fta, ConstructionVibrationAt50Feet) {
  // §4: 0.089 in/s at 25 ft → 0.089 · (25/50)^1.5 = 0.0315 in/s at 50 ft (FTA Eq 7-2).
  const double inch = 0.0254, foot = 0.3048;
  const double ppv_in_per_s = fta_construction_ppv_m_per_s(0.089 * inch, 50.0 * foot) / inch;
  EXPECT_TRUE(is_close(ppv_in_per_s, 0.089 * std::pow(0.5, 1.5), 1e-12, 0.0));
  EXPECT_NEAR(ppv_in_per_s, 0.0315, 5e-5);
  // Eq 7-3: −30 lg 2 = −9.03 dB at twice the distance.
  EXPECT_NEAR(fta_construction_level_db(100.0, 50.0 * foot), 100.0 - 30.0 * std::log10(2.0), 1e-12);
}

TEST(Bs6472Part1, VdvAgainstTheLowProbabilityRange) {
  EXPECT_TRUE(bs6472_1_verdict(0.3, AssessmentPeriod::day).passes);
  const Verdict night = bs6472_1_verdict(0.3, AssessmentPeriod::night);
  EXPECT_FALSE(night.passes);
  EXPECT_THAT(night.reason, HasSubstr("adverse comment possible"));
  EXPECT_THAT(bs6472_1_verdict(0.05, AssessmentPeriod::night).reason, HasSubstr("not expected"));
}

TEST(Levels, ReferencesOfIso1683Din45672AndFta) {
  // §4: 1 mm/s RMS → 120.0 dB re 1 nm/s, 86.0 dB re 5e-8 m/s, 91.9 VdB, within 0.01 dB. The second is
  // 86.02 (120 − 33.98, §1.3): the printed 86.0 is rounded to 0.1 dB, so it is checked at ±0.05.
  EXPECT_NEAR(velocity_level_db(1e-3, kReferenceVelocityIso1683_m_per_s), 120.0, 0.01);
  EXPECT_NEAR(velocity_level_db(1e-3, kReferenceVelocityDin45672_m_per_s), 120.0 - 33.98, 0.01);
  EXPECT_NEAR(velocity_level_db(1e-3, kReferenceVelocityDin45672_m_per_s), 86.0, 0.05);
  EXPECT_NEAR(velocity_level_db(1e-3, kReferenceVelocityVdb_m_per_s), 91.9, 0.01);
  // The offsets of §1.3 and the 5.88 dB between 5e-8 m/s and 1 µin/s.
  EXPECT_NEAR(20.0 * std::log10(kReferenceVelocityIso1683_m_per_s / kReferenceVelocityVdb_m_per_s), -28.10,
              0.005);
  EXPECT_NEAR(20.0 * std::log10(kReferenceVelocityDin45672_m_per_s / kReferenceVelocityVdb_m_per_s), 5.88,
              0.005);
  EXPECT_EQ(velocity_level_db(0.0, 1e-9), -INFINITY);
  EXPECT_TRUE(is_close(velocity_from_level_m_per_s(120.0, 1e-9), 1e-3, 1e-14, 0.0));
}

}  // namespace
}  // namespace railvib::metrics
