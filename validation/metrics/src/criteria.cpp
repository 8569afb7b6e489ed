#include "railvib/metrics/criteria.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "railvib/common/errors.hpp"
#include "railvib/metrics/levels.hpp"

namespace railvib::metrics {

namespace {

constexpr const char* kDin4150Part2 = "DIN 4150-2:1999-06";
constexpr const char* kDin4150Part3 = "DIN 4150-3:2016-12 (values of 1999-02)";
constexpr const char* kFta = "FTA Transit Noise and Vibration Impact Assessment Manual (2006; 2018)";
constexpr const char* kBs6472 = "BS 6472-1:2008";

/// 25 ft [m], the reference distance of the FTA construction formulae.
constexpr double kFtaReferenceDistance_m = 25.0 * 0.3048;
/// Urban surface rail factor on A_u and A_r (DIN 4150-2:1999 6.5.3).
constexpr double kUrbanSurfaceRailFactor = 1.5;
/// A single KB_FTi above this at night on a surface line calls for investigating the cause.
constexpr double kNightInvestigationClockMaximum = 0.6;

void require_class(int building_class) {
  if (building_class < 1 || building_class > 3) {
    throw std::invalid_argument(
        fmt::format("DIN 4150-3 building class {}: must be 1, 2 or 3", building_class));
  }
}

double mm_per_s(double v_m_per_s) { return 1e3 * v_m_per_s; }

}  // namespace

Din4150Part2GuideValues din4150_2_guide_values(int area, AssessmentPeriod period) {
  // Table 1: {A_u, A_o, A_r} by day and by night.
  static constexpr Din4150Part2GuideValues kDay[5] = {
      {0.4, 6.0, 0.2}, {0.3, 6.0, 0.15}, {0.2, 5.0, 0.1}, {0.15, 3.0, 0.07}, {0.1, 3.0, 0.05}};
  static constexpr Din4150Part2GuideValues kNight[5] = {
      {0.3, 0.6, 0.15}, {0.2, 0.4, 0.1}, {0.15, 0.3, 0.07}, {0.1, 0.2, 0.05}, {0.1, 0.15, 0.05}};
  if (area < 1 || area > 5)
    throw std::invalid_argument(fmt::format("DIN 4150-2 area {}: must be 1 to 5", area));
  const auto i = static_cast<std::size_t>(area - 1);
  return period == AssessmentPeriod::day ? kDay[i] : kNight[i];
}

Verdict din4150_2_verdict(double kb_fmax, double kb_ftr, int area, AssessmentPeriod period) {
  const auto g = din4150_2_guide_values(area, period);
  Verdict v{"din4150_2", kDin4150Part2, "KB_Fmax", kb_fmax, g.a_u, "-", true, "", {}, {}};
  v.guide_values = {{"A_u", g.a_u}, {"A_o", g.a_o}, {"A_r", g.a_r}};
  const std::string where = fmt::format("area {}, {}", area, to_string(period));
  if (kb_fmax <= g.a_u) {
    v.reason = fmt::format("KB_Fmax = {:.3g} <= A_u = {:.3g} ({}): passes on A_u", kb_fmax, g.a_u, where);
  } else if (kb_fmax > g.a_o) {
    v.limit = g.a_o;
    v.passes = false;
    v.reason = fmt::format("KB_Fmax = {:.3g} > A_o = {:.3g} ({}): fails", kb_fmax, g.a_o, where);
  } else {
    v.quantity = "KB_FTr";
    v.value = kb_ftr;
    v.limit = g.a_r;
    v.passes = kb_ftr <= g.a_r;
    v.reason = fmt::format(
        "A_u = {:.3g} < KB_Fmax = {:.3g} <= A_o = {:.3g}, KB_FTr = {:.3g} {} A_r = {:.3g} ({}): {}", g.a_u,
        kb_fmax, g.a_o, kb_ftr, v.passes ? "<=" : ">", g.a_r, where,
        v.passes ? "passes on A_r" : "fails on A_r");
  }
  return v;
}

Verdict din4150_2_railway_verdict(double kb_fmax, double kb_ftr, int area, AssessmentPeriod period,
                                  bool urban_surface_rail, double largest_clock_maximum) {
  const auto g = din4150_2_guide_values(area, period);
  const double factor = urban_surface_rail ? kUrbanSurfaceRailFactor : 1.0;
  const double a_u = factor * g.a_u, a_r = factor * g.a_r;
  const std::string where =
      fmt::format("area {}, {}, railway rules{}", area, to_string(period),
                  urban_surface_rail
                      ? fmt::format(", urban surface rail: A_u {:.3g} x 1.5, A_r {:.3g} x 1.5", g.a_u, g.a_r)
                      : std::string());
  Verdict v{"din4150_2", kDin4150Part2, "KB_Fmax", kb_fmax, a_u, "-", true, "", {}, {}};
  v.guide_values = {{"A_u", a_u}, {"A_r", a_r}};  // A_o gives no verdict under the railway rules
  if (kb_fmax <= a_u) {
    v.reason = fmt::format("KB_Fmax = {:.3g} <= A_u = {:.3g} ({}): passes on A_u", kb_fmax, a_u, where);
  } else {
    v.quantity = "KB_FTr";
    v.value = kb_ftr;
    v.limit = a_r;
    v.passes = kb_ftr <= a_r;
    v.reason = fmt::format(
        "KB_Fmax = {:.3g} > A_u = {:.3g}, KB_FTr = {:.3g} {} A_r = {:.3g} ({}; A_o gives no verdict): {}",
        kb_fmax, a_u, kb_ftr, v.passes ? "<=" : ">", a_r, where, v.passes ? "passes on A_r" : "fails on A_r");
  }
  if (period == AssessmentPeriod::night && largest_clock_maximum > kNightInvestigationClockMaximum) {
    v.reason +=
        fmt::format("; a clock maximum KB_FTi = {:.3g} > 0.6 at night calls for investigating the cause",
                    largest_clock_maximum);
  }
  return v;
}

double din4150_3_foundation_guideline_m_per_s(int building_class, double frequency_hz) {
  require_class(building_class);
  // {value 1–10 Hz, slope and intercept 10–50 Hz, slope and intercept 50–100 Hz, value above 100 Hz} [mm/s].
  struct Line {
    double low, slope1, intercept1, slope2, intercept2, high;
  };
  static constexpr Line kLines[3] = {{20.0, 0.5, 15.0, 0.2, 30.0, 50.0},
                                     {5.0, 0.25, 2.5, 0.1, 10.0, 20.0},
                                     {3.0, 0.125, 1.75, 0.04, 6.0, 10.0}};
  const Line& l = kLines[building_class - 1];
  double mm = l.low;
  if (std::isnan(frequency_hz) || frequency_hz <= 10.0) {
    mm = l.low;
  } else if (frequency_hz <= 50.0) {
    mm = l.slope1 * frequency_hz + l.intercept1;
  } else if (frequency_hz <= 100.0) {
    mm = l.slope2 * frequency_hz + l.intercept2;
  } else {
    mm = l.high;
  }
  return 1e-3 * mm;
}

double din4150_3_top_floor_guideline_m_per_s(int building_class) {
  require_class(building_class);
  static constexpr double kTopFloor_mm_per_s[3] = {40.0, 15.0, 8.0};
  return 1e-3 * kTopFloor_mm_per_s[building_class - 1];
}

double din4150_3_long_term_guideline_m_per_s(int building_class) {
  require_class(building_class);
  static constexpr double kLongTerm_mm_per_s[3] = {10.0, 5.0, 2.5};
  return 1e-3 * kLongTerm_mm_per_s[building_class - 1];
}

Verdict din4150_3_foundation_verdict(const std::array<double, 3>& ppv_m_per_s,
                                     const std::array<double, 3>& dominant_frequency_hz, int building_class) {
  std::size_t worst = 0;
  double worst_ratio = -1.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double ratio =
        ppv_m_per_s[c] / din4150_3_foundation_guideline_m_per_s(building_class, dominant_frequency_hz[c]);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = c;
    }
  }
  const double limit = din4150_3_foundation_guideline_m_per_s(building_class, dominant_frequency_hz[worst]);
  Verdict v{"din4150_3_foundation",
            kDin4150Part3,
            fmt::format("PPV_{}", "xyz"[worst]),
            ppv_m_per_s[worst],
            limit,
            "m/s",
            ppv_m_per_s[worst] <= limit,
            "",
            {},
            {}};
  for (const double f_hz : {1.0, 10.0, 50.0, 100.0})
    v.limit_curve.push_back({f_hz, din4150_3_foundation_guideline_m_per_s(building_class, f_hz)});
  v.reason = fmt::format(
      "PPV_{} = {:.3g} mm/s {} {:.3g} mm/s, the short-term foundation guideline of class {} at f_dom = "
      "{:.3g} Hz "
      "(the worst of the three components; free-field value): {}",
      "xyz"[worst], mm_per_s(ppv_m_per_s[worst]), v.passes ? "<=" : ">", mm_per_s(limit), building_class,
      dominant_frequency_hz[worst], v.passes ? "passes" : "fails");
  return v;
}

Verdict din4150_3_top_floor_verdict(double horizontal_ppv_m_per_s, int building_class) {
  const double limit = din4150_3_top_floor_guideline_m_per_s(building_class);
  Verdict v{"din4150_3_top_floor",
            kDin4150Part3,
            "PPV_horizontal",
            horizontal_ppv_m_per_s,
            limit,
            "m/s",
            horizontal_ppv_m_per_s <= limit,
            "",
            {},
            {}};
  v.reason = fmt::format(
      "larger horizontal PPV = {:.3g} mm/s {} {:.3g} mm/s, the short-term top-floor guideline of class {} "
      "(free-field value as an indicator): {}",
      mm_per_s(horizontal_ppv_m_per_s), v.passes ? "<=" : ">", mm_per_s(limit), building_class,
      v.passes ? "passes" : "fails");
  return v;
}

Verdict din4150_3_long_term_verdict(double horizontal_ppv_m_per_s, int building_class) {
  const double limit = din4150_3_long_term_guideline_m_per_s(building_class);
  Verdict v{"din4150_3_long_term",
            kDin4150Part3,
            "PPV_horizontal",
            horizontal_ppv_m_per_s,
            limit,
            "m/s",
            horizontal_ppv_m_per_s <= limit,
            "",
            {},
            {}};
  v.reason = fmt::format(
      "larger horizontal PPV = {:.3g} mm/s {} {:.3g} mm/s, the long-term top-floor guideline of class {} "
      "(Table 3; free-field value as an indicator): {}",
      mm_per_s(horizontal_ppv_m_per_s), v.passes ? "<=" : ">", mm_per_s(limit), building_class,
      v.passes ? "passes" : "fails");
  return v;
}

const char* to_string(FtaEventFrequency frequency) {
  switch (frequency) {
    case FtaEventFrequency::frequent:
      return "frequent";
    case FtaEventFrequency::occasional:
      return "occasional";
    case FtaEventFrequency::infrequent:
      return "infrequent";
  }
  throw NotImplemented("to_string(FtaEventFrequency)");
}

double fta_vibration_criterion_vdb(int category, FtaEventFrequency frequency) {
  if (category < 1 || category > 3) {
    throw std::invalid_argument(fmt::format("FTA land-use category {}: must be 1, 2 or 3", category));
  }
  static constexpr double kCriteria[3][3] = {{65.0, 65.0, 65.0}, {72.0, 75.0, 80.0}, {75.0, 78.0, 83.0}};
  return kCriteria[category - 1][static_cast<int>(frequency)];
}

Verdict fta_verdict(double max_1s_rms_m_per_s, int category, FtaEventFrequency frequency) {
  const double level = velocity_level_db(max_1s_rms_m_per_s, kReferenceVelocityVdb_m_per_s);
  const double limit = fta_vibration_criterion_vdb(category, frequency);
  Verdict v{"fta", kFta, "Lv_1s_max", level, limit, "VdB re 1 micro-in/s", level <= limit, "", {}, {}};
  v.reason = fmt::format(
      "largest 1 s running-RMS level {:.1f} VdB {} {:.0f} VdB, the ground-borne vibration criterion "
      "of category {} for {} events{}: {}",
      level, v.passes ? "<=" : ">", limit, category, to_string(frequency),
      frequency == FtaEventFrequency::occasional ? " (2018 edition)" : "", v.passes ? "passes" : "fails");
  return v;
}

double fta_construction_ppv_m_per_s(double reference_ppv_m_per_s, double distance_m) {
  if (!(distance_m > 0.0))
    throw std::invalid_argument("fta_construction_ppv_m_per_s: distance must be > 0 m");
  return reference_ppv_m_per_s * std::pow(kFtaReferenceDistance_m / distance_m, 1.5);
}

double fta_construction_level_db(double reference_level_db, double distance_m) {
  if (!(distance_m > 0.0)) throw std::invalid_argument("fta_construction_level_db: distance must be > 0 m");
  return reference_level_db - 30.0 * std::log10(distance_m / kFtaReferenceDistance_m);
}

Verdict bs6472_1_verdict(double period_vdv_m_per_s1_75, AssessmentPeriod period) {
  // Table 1, residential: {top of "low probability", top of "possible", top of "probable"}.
  const bool day = period == AssessmentPeriod::day;
  const double low = day ? 0.4 : 0.2, possible = day ? 0.8 : 0.4, probable = day ? 1.6 : 0.8;
  const double lowest = day ? 0.2 : 0.1;
  const double x = period_vdv_m_per_s1_75;
  const char* category = x < lowest      ? "adverse comment not expected"
                         : x <= low      ? "low probability of adverse comment"
                         : x <= possible ? "adverse comment possible"
                         : x <= probable ? "adverse comment probable"
                                         : "adverse comment very likely";
  Verdict v{"bs6472_1", kBs6472, "VDV_period", x, low, "m/s^1.75", x <= low, "", {}, {}};
  v.reason = fmt::format(
      "VDV over the {} ({} h) = {:.3g} m/s^1.75 {} {:.3g}, the top of the low-probability range: {}; {}",
      to_string(period), day ? 16 : 8, x, v.passes ? "<=" : ">", low, category,
      v.passes ? "passes" : "fails");
  return v;
}

}  // namespace railvib::metrics
