// metrics.json, the CSVs and the printed table of receiver_metrics.hpp. The only place where the
// metrics become decibels and mm/s.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "railvib/common/csv.hpp"
#include "railvib/common/json_number.hpp"
#include "railvib/metrics/levels.hpp"
#include "railvib/metrics/receiver_metrics.hpp"

namespace railvib::metrics {

namespace {

using nlohmann::json;

constexpr const char* kAxes[3] = {"x", "y", "z"};

json level(double rms_m_per_s, double reference_m_per_s) {
  return finite_or_null(velocity_level_db(rms_m_per_s, reference_m_per_s));
}

/// {"x": f(x), "y": f(y), "z": f(z)} over the components.
template <class F>
json per_axis(const ReceiverMetrics& m, F f) {
  json o = json::object();
  for (std::size_t c = 0; c < 3; ++c) o[kAxes[c]] = f(m.components[c]);
  return o;
}

template <class F>
json band_levels(const ReceiverMetrics& m, F f) {
  return per_axis(m, [&](const ComponentMetrics& c) {
    json a = json::array();
    for (std::size_t b = 0; b < m.bands.size(); ++b) a.push_back(f(c, b));
    return a;
  });
}

json standards() {
  return {{"one_third_octave_bands", "IEC 61260-1:2014 (base 10, exact centres; labels ISO 266)"},
          {"human_vibration_weightings", "ISO 8041-1:2017 (Wm, Wd, Wb)"},
          {"whole_body", "ISO 2631-1:1997 (running RMS, MTVV, VDV); ISO 2631-2:2003 (Wm)"},
          {"kb", "DIN 45669-1:2010-09 (KB filter, building range 1-80 Hz, tau 0.125 s)"},
          {"people_in_buildings", "DIN 4150-2:1999-06 (Table 1; railway rules 6.5.3)"},
          {"structures", "DIN 4150-3:2016-12 (guideline values of the 1999-02 edition)"},
          {"fta",
           "FTA Transit Noise and Vibration Impact Assessment Manual 2006 (occasional events: 2018, "
           "FTA Report 0123)"},
          {"vdv", "BS 6472-1:2008 (Wb vertical, Wd horizontal)"},
          {"level_references",
           "ISO 1683:2015 (1e-9 m/s); DIN 45672-2 (5e-8 m/s); FTA VdB (1 micro-in/s = "
           "2.54e-8 m/s)"},
          {"narrow_band", "DIN 45672-2 (1.25 Hz lines)"}};
}

json options_json(const AssessmentOptions& o) {
  return {{"area", o.area},
          {"period", to_string(o.period)},
          {"assessment_duration_s", assessment_duration_s(o.period)},
          {"urban_surface_rail", o.urban_surface_rail},
          {"passes_per_period", o.passes_per_period},
          {"passes_in_rest_hours", o.passes_in_rest_hours},
          {"building_class", o.building_class},
          {"fta_category", o.fta_category},
          {"fta_event_frequency", to_string(o.fta_event_frequency)},
          {"band_min_hz", o.band_min_hz},
          {"band_max_hz", o.band_max_hz},
          {"band_method", to_string(o.band_method)},
          {"running_rms_tau_s", o.running_rms_tau_s},
          {"averaging_duration_s", o.averaging_duration_s},
          {"quiet_outside_record", o.quiet_outside_record},
          {"kb_tau_s", kKbFastTimeConstant_s},
          {"kb_clock_s", kKbClockInterval_s},
          {"kb_range_hz", {KbFilter{}.lower_hz, KbFilter{}.upper_hz}},
          {"fta_window_s", 1.0}};
}

json methods_json(const AssessmentOptions& o) {
  return {{"bands",
           o.band_method == BandMethod::filter_bank
               ? "3rd-order Butterworth band-pass bank (-3 dB at the band edges) applied in the frequency "
                 "domain, ring-out included; Lv over averaging_duration_s, Lv_Fmax = max of the band's "
                 "tau = 0.125 s running RMS"
               : "ideal bands summed from the lines of the zero-padded Fourier transform; Lv over "
                 "averaging_duration_s"},
          {"weighting",
           "exact analog responses applied in the frequency domain (no bilinear warping); the "
           "acceleration is the record differentiated in the same filter"},
          {"dominant_frequency",
           "spectrum_peak: largest |V(f)| of the zero-padded transform (0.05 Hz lines) within "
           "the band range; zero_crossing: 1/(2 T_half) around the peak sample; DIN 4150-3 uses "
           "the lower"},
          {"kb",
           "KB_FTr = KB_FTm sqrt(n m 30 s / T_r), m clocks per pass (per-train form); the largest component"},
          {"fta", "largest linear 1 s running RMS of the unweighted velocity, largest component"},
          {"spectra", "1.25 Hz lines of the record's transform, mean square over averaging_duration_s"},
          {"verdicts",
           "free-field receivers: the DIN 4150-3 values are indicators for a building at the receiver"}};
}

json receiver_json(const ReceiverMetrics& m) {
  json r;
  r["name"] = m.name;
  r["x_m"] = m.x_m;
  r["y_m"] = m.y_m;
  r["z_m"] = m.z_m;
  r["dt_s"] = m.dt_s;
  r["start_time_s"] = m.start_time_s;
  r["duration_s"] = m.duration_s;
  r["averaging_duration_s"] = m.averaging_duration_s;
  json ppv = per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.ppv_m_per_s); });
  ppv["vector_sum"] = m.ppv_vector_sum_m_per_s;
  r["ppv_m_per_s"] = ppv;
  r["ppv_vector_sum_time_s"] = m.ppv_vector_sum_time_s;
  r["f_dom_hz"] = per_axis(m, [](const ComponentMetrics& c) {
    return json{{"spectrum_peak", finite_or_null(c.dominant_frequency.spectrum_peak_hz)},
                {"zero_crossing", finite_or_null(c.dominant_frequency.zero_crossing_hz)}};
  });
  r["rms_m_per_s"] = per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.rms_m_per_s); });
  r["Lv_dB_re_1e-9_m_per_s"] = per_axis(
      m, [](const ComponentMetrics& c) { return level(c.rms_m_per_s, kReferenceVelocityIso1683_m_per_s); });
  r["Lv_Fmax_dB_re_1e-9_m_per_s"] = per_axis(m, [](const ComponentMetrics& c) {
    return level(c.fast_max_rms_m_per_s, kReferenceVelocityIso1683_m_per_s);
  });
  r["Lv_Fmax_dB_re_5e-8_m_per_s"] = per_axis(m, [](const ComponentMetrics& c) {
    return level(c.fast_max_rms_m_per_s, kReferenceVelocityDin45672_m_per_s);
  });
  json vdb = per_axis(m, [](const ComponentMetrics& c) {
    return level(c.max_1s_rms_m_per_s, kReferenceVelocityVdb_m_per_s);
  });
  double max_1s = 0.0;
  for (const auto& c : m.components) max_1s = std::max(max_1s, c.max_1s_rms_m_per_s);
  vdb["max"] = level(max_1s, kReferenceVelocityVdb_m_per_s);
  r["Lv_1s_max_VdB_re_1e-6_in_per_s"] = vdb;

  json fmax = per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.kb_fmax); });
  fmax["max"] = m.kb_fmax;
  json ftm = per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.kb_ftm); });
  ftm["max"] = m.kb_ftm;
  json ftr = per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.kb_ftr); });
  ftr["max"] = m.kb_ftr;
  r["KB_Fmax"] = fmax;
  r["KB_FTm"] = ftm;
  r["KB_FTr"] = ftr;
  r["KB_FTi"] = per_axis(m, [](const ComponentMetrics& c) { return c.kb_clock_maxima; });
  r["KB_governing_component"] = kAxes[m.governing_kb_component];

  r["MTVV_Wm_m_per_s2"] =
      per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.wm_mtvv_m_per_s2); });
  r["rms_Wm_m_per_s2"] =
      per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.wm_rms_m_per_s2); });
  r["VDV_weighting"] = per_axis(m, [](const ComponentMetrics& c) { return to_string(c.vdv_weighting); });
  r["VDV_m_per_s1.75"] =
      per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.vdv_m_per_s1_75); });
  r["VDV_period_m_per_s1.75"] =
      per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.vdv_period_m_per_s1_75); });
  r["eVDV_m_per_s1.75"] =
      per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.evdv_m_per_s1_75); });
  r["crest_factor"] = per_axis(m, [](const ComponentMetrics& c) { return finite_or_null(c.crest_factor); });

  json bands;
  for (const auto& b : m.bands) {
    bands["band_nominal_hz"].push_back(b.nominal_label);
    bands["band_centre_hz"].push_back(b.centre_hz);
    bands["band_lower_hz"].push_back(b.lower_hz);
    bands["band_upper_hz"].push_back(b.upper_hz);
  }
  bands["Lv_dB_re_1e-9_m_per_s"] = band_levels(m, [](const ComponentMetrics& c, std::size_t b) {
    return level(c.band_rms_m_per_s[b], kReferenceVelocityIso1683_m_per_s);
  });
  bands["Lv_Fmax_dB_re_1e-9_m_per_s"] = band_levels(m, [](const ComponentMetrics& c, std::size_t b) {
    const double v = c.band_fast_max_rms_m_per_s[b];
    return std::isnan(v) ? json(nullptr) : level(v, kReferenceVelocityIso1683_m_per_s);
  });
  bands["Lv_VdB_re_1e-6_in_per_s"] = band_levels(m, [](const ComponentMetrics& c, std::size_t b) {
    return level(c.band_rms_m_per_s[b], kReferenceVelocityVdb_m_per_s);
  });
  r["third_octave"] = bands;

  json verdicts = json::array();
  for (const auto& v : m.verdicts) {
    json entry = {{"id", v.id},
                  {"standard", v.standard},
                  {"quantity", v.quantity},
                  {"value", finite_or_null(v.value)},
                  {"limit", finite_or_null(v.limit)},
                  {"unit", v.unit},
                  {"passes", v.passes},
                  {"reason", v.reason}};
    if (!v.guide_values.empty()) {
      json guide = json::object();
      for (const auto& [name, value] : v.guide_values) guide[name] = finite_or_null(value);
      entry["guide_values"] = guide;
    }
    if (!v.limit_curve.empty()) {
      json frequency = json::array(), limit = json::array();
      for (const auto& [f_hz, value] : v.limit_curve) {
        frequency.push_back(f_hz);
        limit.push_back(finite_or_null(value));
      }
      entry["limit_curve"] = {{"frequency_hz", frequency}, {"limit", limit}};
    }
    verdicts.push_back(entry);
  }
  r["verdicts"] = verdicts;
  return r;
}

/// A CSV number: 10 significant digits, "-inf" for a level of zero, empty for NaN.
std::string csv_number(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  return fmt::format("{:.10g}", value + 0.0);  // + 0.0: no "-0"
}

/// Appends ",field" (piecewise: "," + std::string trips GCC 12's false -Wrestrict, PR 105329).
void append_field(std::string& row, const std::string& field) {
  row.push_back(',');
  row.append(field);
}

double level_or_inf(double rms_m_per_s, double reference_m_per_s) {
  return velocity_level_db(rms_m_per_s, reference_m_per_s);
}

void write_third_octave_csv(std::ostream& o, const std::vector<ReceiverMetrics>& metrics, BandMethod method) {
  std::vector<std::string> header{"band_nominal_hz", "band_centre_hz", "band_lower_hz", "band_upper_hz"};
  for (const auto& m : metrics) {
    for (std::size_t c = 0; c < 3; ++c) {
      header.push_back(fmt::format("{}_v{}_Lv_dB_re_1e-9_m_per_s", m.name, kAxes[c]));
      if (method == BandMethod::filter_bank) {
        header.push_back(fmt::format("{}_v{}_Lv_Fmax_dB_re_1e-9_m_per_s", m.name, kAxes[c]));
      }
      header.push_back(fmt::format("{}_v{}_Lv_VdB_re_1e-6_in_per_s", m.name, kAxes[c]));
    }
  }
  o << fmt::format("{}\n", fmt::join(header, ","));
  const auto& bands = metrics.front().bands;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    std::string row = fmt::format("{},{:.10g},{:.10g},{:.10g}", bands[b].nominal_label, bands[b].centre_hz,
                                  bands[b].lower_hz, bands[b].upper_hz);
    for (const auto& m : metrics) {
      for (const auto& c : m.components) {
        append_field(row, csv_number(level_or_inf(c.band_rms_m_per_s[b], kReferenceVelocityIso1683_m_per_s)));
        if (method == BandMethod::filter_bank) {
          append_field(row, csv_number(level_or_inf(c.band_fast_max_rms_m_per_s[b],
                                                    kReferenceVelocityIso1683_m_per_s)));
        }
        append_field(row, csv_number(level_or_inf(c.band_rms_m_per_s[b], kReferenceVelocityVdb_m_per_s)));
      }
    }
    o << row << '\n';
  }
}

void write_spectra_csv(std::ostream& o, const std::vector<ReceiverMetrics>& metrics) {
  std::vector<std::string> header{"frequency_hz"};
  std::size_t lines = std::numeric_limits<std::size_t>::max();
  for (const auto& m : metrics) {
    lines = std::min(lines, m.spectrum_grid.frequency_hz.size());
    for (std::size_t c = 0; c < 3; ++c) {
      header.push_back(fmt::format("{}_v{}_rms_m_per_s", m.name, kAxes[c]));
      header.push_back(fmt::format("{}_v{}_psd_m2_per_s2_per_hz", m.name, kAxes[c]));
    }
  }
  o << fmt::format("{}\n", fmt::join(header, ","));
  const auto& grid = metrics.front().spectrum_grid;
  for (std::size_t k = 0; k < lines; ++k) {
    std::string row = csv_number(grid.frequency_hz[k]);
    for (const auto& m : metrics) {
      for (const auto& c : m.components) {
        const double ms = c.spectrum_mean_square_m2_per_s2[k];
        append_field(row, csv_number(std::sqrt(ms)) + "," + csv_number(ms / m.spectrum_grid.line_spacing_hz));
      }
    }
    o << row << '\n';
  }
}

/// time_s and one column per receiver and component of `series`.
template <class Series>
void write_series_csv(std::ostream& o, const std::vector<ReceiverMetrics>& metrics, const char* pattern,
                      Series series) {
  std::vector<std::string> header{"time_s"};
  for (const auto& m : metrics) {
    for (std::size_t c = 0; c < 3; ++c)
      header.push_back(fmt::format(fmt::runtime(pattern), m.name, kAxes[c]));
  }
  o << fmt::format("{}\n", fmt::join(header, ","));
  const ReceiverMetrics& first = metrics.front();
  const std::size_t rows = series(first.components[0]).size();
  const double step = first.dt_s * static_cast<double>(first.series_stride);
  for (std::size_t i = 0; i < rows; ++i) {
    std::string row = csv_number(first.start_time_s + static_cast<double>(i) * step);
    for (const auto& m : metrics) {
      for (const auto& c : m.components) append_field(row, csv_number(series(c)[i]));
    }
    o << row << '\n';
  }
}

void check_common_grid(const std::vector<ReceiverMetrics>& metrics) {
  if (metrics.empty()) throw std::invalid_argument("write_metrics: no receiver");
  const auto& a = metrics.front();
  for (const auto& b : metrics) {
    if (b.dt_s != a.dt_s || b.start_time_s != a.start_time_s || b.series_stride != a.series_stride ||
        b.components[0].kb_f.size() != a.components[0].kb_f.size() || b.bands.size() != a.bands.size()) {
      throw std::invalid_argument(
          fmt::format("write_metrics: receiver '{}' is not on the time grid and bands of receiver '{}': the "
                      "receivers of one "
                      "metrics set must come from one run",
                      b.name, a.name));
    }
  }
}

}  // namespace

std::string metrics_json_text(const std::vector<ReceiverMetrics>& metrics, const AssessmentOptions& options) {
  check_common_grid(metrics);
  json root;
  root["standards"] = standards();
  root["options"] = options_json(options);
  root["methods"] = methods_json(options);
  json receivers = json::array();
  for (const auto& m : metrics) receivers.push_back(receiver_json(m));
  root["receivers"] = receivers;
  return root.dump(2);
}

void stage_metrics(StagedOutput& out, const std::vector<ReceiverMetrics>& metrics,
                   const AssessmentOptions& options) {
  const std::string text = metrics_json_text(metrics, options);
  out.add("metrics.json", [&](std::ostream& o) { o << text << "\n"; });
  out.add("third_octave.csv",
          [&](std::ostream& o) { write_third_octave_csv(o, metrics, options.band_method); });
  out.add("spectra.csv", [&](std::ostream& o) { write_spectra_csv(o, metrics); });
  out.add("kb_f.csv", [&](std::ostream& o) {
    write_series_csv(o, metrics, "{}_kb_f_{}",
                     [](const ComponentMetrics& c) -> const std::vector<double>& { return c.kb_f; });
  });
  out.add("running_rms_wm.csv", [&](std::ostream& o) {
    write_series_csv(
        o, metrics, "{}_awm_rms_{}_m_per_s2",
        [](const ComponentMetrics& c) -> const std::vector<double>& { return c.wm_running_rms_m_per_s2; });
  });
}

void write_metrics(const std::vector<ReceiverMetrics>& metrics, const AssessmentOptions& options,
                   const std::filesystem::path& dir) {
  StagedOutput out(dir);
  stage_metrics(out, metrics, options);
  out.commit();
}

std::string summary_table(const std::vector<ReceiverMetrics>& metrics, const AssessmentOptions& o) {
  std::string text = fmt::format(
      "assessment: DIN 4150-2 area {} {}{}, {} passes; DIN 4150-3 class {}; FTA category {} ({}); bands "
      "{}-{} Hz\n",
      o.area, to_string(o.period), o.urban_surface_rail ? ", urban surface rail (A_u, A_r x 1.5)" : "",
      o.passes_per_period, o.building_class, o.fta_category, to_string(o.fta_event_frequency), o.band_min_hz,
      o.band_max_hz);
  text += fmt::format("{:<10} {:>12} {:>15} {:>8} {:>8} {:>22}  {}\n", "receiver", "PPV |v| mm/s",
                      "f_dom Hz pk/zc", "KB_Fmax", "KB_FTr", "max 1/3-oct Lv dB*", "verdicts");
  for (const auto& m : metrics) {
    // f_dom of the component with the largest PPV.
    std::size_t c_ppv = 0;
    for (std::size_t c = 1; c < 3; ++c) {
      if (m.components[c].ppv_m_per_s > m.components[c_ppv].ppv_m_per_s) c_ppv = c;
    }
    const auto& f = m.components[c_ppv].dominant_frequency;
    const auto show = [](double x) { return std::isnan(x) ? std::string("-") : fmt::format("{:.1f}", x); };
    double best = -std::numeric_limits<double>::infinity();
    std::string where = "-";
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t b = 0; b < m.bands.size(); ++b) {
        const double l =
            velocity_level_db(m.components[c].band_rms_m_per_s[b], kReferenceVelocityIso1683_m_per_s);
        if (l > best) {
          best = l;
          where = fmt::format("{:.1f} ({} Hz, {})", l, m.bands[b].nominal_label, kAxes[c]);
        }
      }
    }
    std::vector<std::string> verdicts;
    for (const auto& v : m.verdicts)
      verdicts.push_back(fmt::format("{} {}", v.id, v.passes ? "pass" : "FAIL"));
    text +=
        fmt::format("{:<10} {:>12.4g} {:>15} {:>8.3g} {:>8.3g} {:>22}  {}\n", m.name,
                    1e3 * m.ppv_vector_sum_m_per_s, show(f.spectrum_peak_hz) + "/" + show(f.zero_crossing_hz),
                    m.kb_fmax, m.kb_ftr, where, fmt::join(verdicts, ", "));
  }
  text +=
      "* Lv re 1e-9 m/s over the averaging duration (band, component); details and reasons in metrics.json\n";
  return text;
}

}  // namespace railvib::metrics
