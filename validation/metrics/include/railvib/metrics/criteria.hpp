// Verdicts against the criteria of DIN 4150-2:1999-06 (people in buildings), DIN 4150-3:2016-12
// (structures; the values of the 1999-02 edition, which 2016 keeps), the FTA Transit Noise and
// Vibration Impact Assessment Manual (2006; the "occasional" row from FTA Report 0123, 2018) and
// BS 6472-1:2008 (metrics-and-formats §1.6, §1.8–§1.10). Each verdict carries the value, the limit,
// pass/fail and a one-line reason. Values are SI (m/s) except where the criterion is a level (dB)
// or dimensionless (KB).
//
// DIN 4150-2, Table 1 guide values A_u, A_o, A_r by area (BauNVO) and period:
//   area                       day A_u  A_o  A_r    night A_u  A_o   A_r
//   1 industrial               0.4      6    0.2    0.3        0.6   0.15
//   2 commercial               0.3      6    0.15   0.2        0.4   0.1
//   3 mixed / core / village   0.2      5    0.1    0.15       0.3   0.07
//   4 residential              0.15     3    0.07   0.1        0.2   0.05
//   5 sensitive (hospitals …)  0.1      3    0.05   0.1        0.15  0.05
//  General rule (Clause 6.2): KB_Fmax <= A_u passes; KB_Fmax > A_o fails; otherwise KB_FTr <= A_r.
//  Railway rules of 1999 (6.5.3): judged on A_u and A_r only (A_o gives no verdict); for urban
//  surface rail (tram, light rail, S-Bahn) A_u and A_r are multiplied by 1.5. At night a single
//  KB_FTi > 0.6 on a surface line calls for investigating the cause (e.g. wheel flats).
//
// DIN 4150-3 Table 1 (short-term, mm/s): at the foundation, per component, against its dominant
// frequency, rising linearly between the corners (1–10 Hz, 50 Hz, 100 Hz; the 100 Hz value above):
//   class 1 commercial/industrial  20; 0.5 f + 15 (10–50 Hz); 0.2 f + 30 (50–100 Hz); 50
//   class 2 dwellings               5; 0.25 f + 2.5;          0.1 f + 10;            20
//   class 3 sensitive/listed        3; 0.125 f + 1.75;        0.04 f + 6;            10
//  top floor, larger horizontal component, any f: 40 / 15 / 8; long term (Table 3), top floor,
//  horizontal: 10 / 5 / 2.5. Below 1 Hz the 1–10 Hz value is used. railvib's receivers are in the
//  free field, so these verdicts are indicators for a building there, not measurements at one.
//
// FTA ground-borne vibration criteria (VdB re 1 µin/s):
//   category                                   frequent (>70/day)  occasional (30–70)  infrequent
//   1 vibration-sensitive equipment            65                  65                  65
//   2 residences, where people sleep           72                  75                  80
//   3 institutional, daytime use               75                  78                  83
//  The 2006 manual has two event classes (above/below 70 per day); the occasional row is the 2018
//  edition's (to be checked against FTA Report 0123, Table 6-3).
//  Construction (FTA 2018 Eqs 7-2, 7-3): PPV(D) = PPV_ref (25 ft / D)^1.5, L_v(D) = L_v(25 ft) − 30 lg(D / 25
//  ft).
//
// BS 6472-1 Table 1 (residential, VDV m/s^1.75): low probability of adverse comment 0.2–0.4 by day
// (16 h), 0.1–0.2 by night (8 h); adverse comment possible 0.4–0.8 / 0.2–0.4; probable 0.8–1.6 /
// 0.4–0.8. Passes at or below the top of the low-probability range.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "railvib/metrics/kb.hpp"

namespace railvib::metrics {

/// One verdict of one criterion.
struct Verdict {
  std::string id;        ///< short identifier, e.g. "din4150_2"
  std::string standard;  ///< standard and edition, e.g. "DIN 4150-2:1999-06"
  std::string quantity;  ///< the judged quantity, e.g. "KB_Fmax"
  double value = 0.0;    ///< its value [unit]
  double limit = 0.0;    ///< the limit it is compared with [unit]
  std::string unit;      ///< "-", "m/s", "dB re 1 µin/s", "m/s^1.75"
  bool passes = false;
  std::string reason;  ///< one line: the comparison and the rule applied
  /// The rule's guide values by name [unit], e.g. DIN 4150-2 {"A_u", 0.3}, {"A_o", 6}, {"A_r", 0.15}
  /// (after the urban surface rail factor) for criterion lines in plots.
  std::vector<std::pair<std::string, double>> guide_values;
  /// A frequency-dependent limit as corner points (frequency [Hz], limit [unit]), linear between
  /// them and constant beyond the last (DIN 4150-3 foundation); empty for a single limit.
  std::vector<std::array<double, 2>> limit_curve;
};

// --- DIN 4150-2 -------------------------------------------------------------------------------

struct Din4150Part2GuideValues {
  double a_u = 0.0, a_o = 0.0, a_r = 0.0;
};
/// Table 1 for area 1–5 (std::invalid_argument otherwise).
[[nodiscard]] Din4150Part2GuideValues din4150_2_guide_values(int area, AssessmentPeriod period);

/// The general rule of Clause 6.2.
[[nodiscard]] Verdict din4150_2_verdict(double kb_fmax, double kb_ftr, int area, AssessmentPeriod period);
/// The railway rules of the 1999 edition (6.5.3); `largest_clock_maximum` (max KB_FTi) adds the night
/// investigation note when above 0.6.
[[nodiscard]] Verdict din4150_2_railway_verdict(double kb_fmax, double kb_ftr, int area,
                                                AssessmentPeriod period, bool urban_surface_rail,
                                                double largest_clock_maximum = 0.0);

// --- DIN 4150-3 -------------------------------------------------------------------------------

/// Short-term guideline at the foundation for building class 1–3 at frequency f [m/s].
[[nodiscard]] double din4150_3_foundation_guideline_m_per_s(int building_class, double frequency_hz);
/// Short-term guideline in the top floor, horizontal, any frequency [m/s].
[[nodiscard]] double din4150_3_top_floor_guideline_m_per_s(int building_class);
/// Long-term guideline in the top floor, horizontal (Table 3) [m/s].
[[nodiscard]] double din4150_3_long_term_guideline_m_per_s(int building_class);

/// Foundation check of the three components, each against the guideline at its dominant frequency
/// (NaN frequency: the 1–10 Hz value); the worst ratio PPV/guideline decides.
[[nodiscard]] Verdict din4150_3_foundation_verdict(const std::array<double, 3>& ppv_m_per_s,
                                                   const std::array<double, 3>& dominant_frequency_hz,
                                                   int building_class);
/// The larger horizontal PPV against the top-floor short-term guideline.
[[nodiscard]] Verdict din4150_3_top_floor_verdict(double horizontal_ppv_m_per_s, int building_class);
/// The larger horizontal PPV against the long-term guideline.
[[nodiscard]] Verdict din4150_3_long_term_verdict(double horizontal_ppv_m_per_s, int building_class);

// --- FTA ----------------------------------------------------------------------------------------

enum class FtaEventFrequency { frequent, occasional, infrequent };
[[nodiscard]] const char* to_string(FtaEventFrequency frequency);
/// The ground-borne vibration criterion of land-use category 1–3 [VdB re 1 µin/s].
[[nodiscard]] double fta_vibration_criterion_vdb(int category, FtaEventFrequency frequency);
/// The largest 1 s running-RMS velocity [m/s] as VdB against the criterion.
[[nodiscard]] Verdict fta_verdict(double max_1s_rms_m_per_s, int category, FtaEventFrequency frequency);
/// Construction vibration at distance D: PPV_ref (25 ft / D)^1.5 [m/s] (25 ft = 7.62 m).
[[nodiscard]] double fta_construction_ppv_m_per_s(double reference_ppv_m_per_s, double distance_m);
/// Construction level at distance D: L_v(25 ft) − 30 lg(D / 25 ft) [dB].
[[nodiscard]] double fta_construction_level_db(double reference_level_db, double distance_m);

// --- BS 6472-1 ----------------------------------------------------------------------------------

/// The VDV of the period [m/s^1.75] against the top of the low-probability range (0.4 day, 0.2 night).
[[nodiscard]] Verdict bs6472_1_verdict(double period_vdv_m_per_s1_75, AssessmentPeriod period);

}  // namespace railvib::metrics
