// The receiver metrics, the [assessment] block, the receivers CSV reader and the metrics files.
#include "railvib/metrics/receiver_metrics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/metrics/kb.hpp"
#include "railvib/metrics/levels.hpp"
#include "railvib/metrics/receivers_csv.hpp"
#include "railvib/metrics/running_rms.hpp"
#include "railvib_test.hpp"

namespace railvib::metrics {
namespace {

namespace fs = std::filesystem;
using std::numbers::pi;
using test::is_close;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1.0 / 1024.0;  // Nyquist 512 Hz: bands up to 315 Hz (354.8 Hz)

/// A pass-like record: a 25 Hz vertical burst of 1 mm/s peak under a Hann envelope of 1 s, a
/// smaller 40 Hz horizontal one, 2 s in all.
ReceiverRecord pass_record(const std::string& name) {
  ReceiverRecord r;
  r.name = name;
  r.y_m = 8.0;
  r.dt_s = kDt;
  const auto n = static_cast<std::size_t>(2.0 / kDt);
  r.vx_m_per_s.assign(n, 0.0);
  r.vy_m_per_s.assign(n, 0.0);
  r.vz_m_per_s.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const double envelope = (t >= 0.5 && t < 1.5) ? std::pow(std::sin(pi * (t - 0.5)), 2) : 0.0;
    r.vz_m_per_s[i] = 1e-3 * envelope * std::sin(2.0 * pi * 25.0 * t);
    r.vy_m_per_s[i] = 3e-4 * envelope * std::sin(2.0 * pi * 40.0 * t);
    r.vx_m_per_s[i] = 1e-4 * envelope * std::cos(2.0 * pi * 40.0 * t);
  }
  return r;
}

TEST(ReceiverMetrics, ValuesAgreeWithTheBuildingBlocks) {
  const ReceiverRecord r = pass_record("R8");
  const AssessmentOptions o;
  const ReceiverMetrics m = compute_receiver_metrics(r, o);
  const auto& z = m.components[2];
  // The envelope peaks at 1 s, a zero of the 25 Hz carrier; the nearest carrier peaks (±10 ms) see
  // cos²(0.01 π) = 0.99901 of it, sampled at 41 samples per period (another 0.3 %).
  EXPECT_TRUE(is_close(z.ppv_m_per_s, 1e-3 * std::pow(std::cos(0.01 * pi), 2), 3e-3, 0.0));
  EXPECT_NEAR(z.dominant_frequency.spectrum_peak_hz, 25.0, 0.1);
  EXPECT_NEAR(z.dominant_frequency.zero_crossing_hz, 25.0, 0.05);
  EXPECT_DOUBLE_EQ(z.kb_fmax, kb_fmax(kb_f(kb_signal(r.vz_m_per_s, kDt), kDt)));
  ASSERT_EQ(z.kb_clock_maxima.size(), 1u);  // a 2 s pass: one clock, quiet beyond the record
  EXPECT_DOUBLE_EQ(z.kb_ftm, z.kb_fmax);
  EXPECT_TRUE(is_close(z.kb_ftr, z.kb_ftm * std::sqrt(100.0 * 30.0 / 28800.0), 1e-14, 0.0));
  EXPECT_EQ(m.governing_kb_component, 2u);
  EXPECT_DOUBLE_EQ(m.kb_fmax, z.kb_fmax);
  EXPECT_TRUE(is_close(z.rms_m_per_s, rms(r.vz_m_per_s, kDt, 2.0), 1e-14, 0.0));
  EXPECT_DOUBLE_EQ(m.averaging_duration_s, 2.0);
  // The bands hold the record's energy within the bank's leakage (third_octave_test).
  double band_energy = 0.0;
  for (double b : z.band_rms_m_per_s) band_energy += b * b;
  EXPECT_TRUE(is_close(std::sqrt(band_energy), z.rms_m_per_s, 0.04, 0.0));
  // The vertical VDV uses Wb, the horizontal ones Wd; the period's VDV is (100 VDV⁴)^¼.
  EXPECT_EQ(z.vdv_weighting, Weighting::wb);
  EXPECT_EQ(m.components[0].vdv_weighting, Weighting::wd);
  EXPECT_TRUE(is_close(z.vdv_period_m_per_s1_75, z.vdv_m_per_s1_75 * std::pow(100.0, 0.25), 1e-14, 0.0));
  ASSERT_EQ(m.verdicts.size(), 6u);
  const std::vector<std::string> ids{
      "din4150_2", "din4150_3_foundation", "din4150_3_top_floor", "din4150_3_long_term", "fta", "bs6472_1"};
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(m.verdicts[i].id, ids[i]);
  // 1 mm/s at 25 Hz: KB_Fmax ≈ 0.7 · 0.687 ≈ 0.4 fails A_u = 0.15 at night; KB_FTr decides.
  EXPECT_EQ(m.verdicts[0].quantity, "KB_FTr");
  EXPECT_EQ(m.bands.size(), 26u);
  EXPECT_EQ(m.series_stride, 1u);
  EXPECT_EQ(z.kb_f.size(), r.vz_m_per_s.size());
}

TEST(ReceiverMetrics, FftBandMethodConservesEnergyAndHasNoFastSpectrum) {
  AssessmentOptions o;
  o.band_method = BandMethod::fft;
  const ReceiverMetrics m = compute_receiver_metrics(pass_record("R2"), o);
  const auto& z = m.components[2];
  double band_energy = 0.0;
  for (double b : z.band_rms_m_per_s) band_energy += b * b;
  EXPECT_TRUE(is_close(std::sqrt(band_energy), z.rms_m_per_s, 1e-6, 0.0));
  EXPECT_TRUE(std::isnan(z.band_fast_max_rms_m_per_s.front()));
}

TEST(ReceiverMetrics, BadRecordsAreRefusedNamingTheReceiverAndTheRule) {
  const AssessmentOptions o;
  ReceiverRecord nan = pass_record("R2");
  nan.vy_m_per_s[10] = NAN;
  EXPECT_THAT([&] { (void)compute_receiver_metrics(nan, o); },
              ::testing::ThrowsMessage<InvalidInput>(AllOf(HasSubstr("receiver 'R2'"), HasSubstr("vy[10]"))));
  ReceiverRecord uneven = pass_record("R2");
  uneven.vx_m_per_s.pop_back();
  EXPECT_THROW((void)compute_receiver_metrics(uneven, o), InvalidInput);
  ReceiverRecord slow = pass_record("R2");
  slow.dt_s = 1.0 / 500.0;
  EXPECT_THAT([&] { (void)compute_receiver_metrics(slow, o); },
              ::testing::ThrowsMessage<InvalidInput>(AllOf(HasSubstr("band_max_hz"), HasSubstr("Nyquist"))));
  AssessmentOptions measured;
  measured.quiet_outside_record = false;
  EXPECT_THAT([&] { (void)compute_receiver_metrics(pass_record("R2"), measured); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("fills no 30 s clock")));
  AssessmentOptions bad;
  bad.area = 7;
  bad.running_rms_tau_s = -1.0;
  EXPECT_THAT([&] { (void)compute_receiver_metrics(pass_record("R2"), bad); },
              ::testing::ThrowsMessage<InvalidInput>(
                  AllOf(HasSubstr("area = 7"), HasSubstr("running_rms_tau_s = -1"))));
}

TEST(AssessmentBlock, DefaultsWhenAbsentAndEveryKeyRead) {
  {
    CaseDocument d = CaseDocument::parse_string("title = \"x\"\n", "case.toml");
    CaseTable root = d.root();
    const AssessmentOptions o = read_assessment_block(root);
    EXPECT_EQ(o.area, 4);
    EXPECT_EQ(o.period, AssessmentPeriod::night);
    EXPECT_TRUE(o.urban_surface_rail);
  }
  CaseDocument d = CaseDocument::parse_string(
      "[assessment]\narea = 2\nperiod = \"day\"\nurban_surface_rail = false\npasses_per_period = 300\n"
      "passes_in_rest_hours = 40\nbuilding_class = 3\nfta_category = 3\nfta_event_frequency = "
      "\"infrequent\"\n"
      "band_min_hz = 4\nband_max_hz = 250\nband_method = \"fft\"\nrunning_rms_tau_s = 0.125\n"
      "averaging_duration_s = 10\nquiet_outside_record = false\n",
      "case.toml");
  CaseTable root = d.root();
  const AssessmentOptions o = read_assessment_block(root);
  root.reject_unknown_keys();
  EXPECT_TRUE(d.errors().empty()) << ::testing::PrintToString(d.errors());
  EXPECT_EQ(o.area, 2);
  EXPECT_EQ(o.period, AssessmentPeriod::day);
  EXPECT_FALSE(o.urban_surface_rail);
  EXPECT_EQ(o.passes_per_period, 300);
  EXPECT_EQ(o.passes_in_rest_hours, 40);
  EXPECT_EQ(o.building_class, 3);
  EXPECT_EQ(o.fta_category, 3);
  EXPECT_EQ(o.fta_event_frequency, FtaEventFrequency::infrequent);
  EXPECT_EQ(o.first_band_number(), 6);
  EXPECT_EQ(o.last_band_number(), 24);
  EXPECT_EQ(o.band_method, BandMethod::fft);
  EXPECT_DOUBLE_EQ(o.running_rms_tau_s, 0.125);
  EXPECT_DOUBLE_EQ(o.averaging_duration_s, 10.0);
  EXPECT_FALSE(o.quiet_outside_record);
}

TEST(AssessmentBlock, ErrorsNameKeyValueAndRule) {
  CaseDocument d = CaseDocument::parse_string(
      "[assessment]\narea = 6\nperiod = \"evening\"\nband_min_hz = 7\npasses_in_rest_hours = 3\nspeed = 1\n",
      "case.toml");
  CaseTable root = d.root();
  (void)read_assessment_block(root);
  const std::string all = ::testing::PrintToString(d.errors());
  EXPECT_THAT(all, AllOf(HasSubstr("'assessment.area' = 6"), HasSubstr("'assessment.period'"),
                         HasSubstr("'assessment.band_min_hz' = 7"), HasSubstr("one-third-octave centre"),
                         HasSubstr("'assessment.passes_in_rest_hours' = 3"), HasSubstr("night"),
                         HasSubstr("assessment.speed")));
  EXPECT_THAT(all, HasSubstr("case.toml:"));
}

fs::path write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(ReceiversCsv, ReadsTripletsAndRefusesBadFiles) {
  const fs::path dir = test::temporary_folder("metrics_receivers_csv");
  const auto good = write_file(dir, "good.csv",
                               "time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s,R8_vz_m_per_s,R8_vx_m_per_s,"
                               "R8_vy_m_per_s\n0.5,1,2,3,4,5,6\n0.5001,0,0,0,0,0,0\n0.5002,0,0,-3,0,0,0\n");
  const auto records = read_receiver_records(good);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].name, "R2");
  EXPECT_EQ(records[1].name, "R8");
  EXPECT_DOUBLE_EQ(records[1].vz_m_per_s[0], 4.0);
  EXPECT_DOUBLE_EQ(records[1].vx_m_per_s[0], 5.0);
  EXPECT_TRUE(is_close(records[0].dt_s, 1e-4, 1e-9, 0.0));
  EXPECT_DOUBLE_EQ(records[0].start_time_s, 0.5);

  const auto expect_error = [&](const std::string& text, const std::vector<std::string>& parts) {
    const auto path = write_file(dir, "bad.csv", text);
    try {
      (void)read_receiver_records(path);
      ADD_FAILURE() << "no exception for " << text;
    } catch (const InvalidInput& e) {
      for (const auto& p : parts) EXPECT_THAT(e.what(), HasSubstr(p)) << text;
    }
  };
  expect_error("time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s\n0,1,2,3\n0.1,1,nan,3\n",
               {"bad.csv:3", "R2_vy_m_per_s", "finite"});
  expect_error("time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s\n0,1,2,3\n0.1,1,2\n",
               {"bad.csv:3", "fields"});
  expect_error("time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s\n0,1,2,3\n0.1,1,x,3\n",
               {"bad.csv:3", "\"x\""});
  expect_error(
      "time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s\n0,1,2,3\n0.1,1,2,3\n0.25,1,2,3\n0.3,0,0,0\n",
      {"bad.csv:4", "time_s = 0.25", "uniformly spaced"});
  expect_error("time_s,R2_vx_m_per_s,R2_vz_m_per_s\n0,1,3\n0.1,1,3\n",
               {"R2_vy_m_per_s", "needs vx, vy and vz"});
  expect_error("time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s,R2_ux_m\n0,1,2,3,4\n0.1,1,2,3,4\n",
               {"column 5", "R2_ux_m"});
  expect_error("t_s,R2_vx_m_per_s\n0,1\n", {"time_s"});
  expect_error("time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s\n0,1,2,3\n", {"at least two"});
  EXPECT_THAT([&] { (void)read_receiver_records(dir / "missing.csv"); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("missing.csv: no such file")));
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(MetricsFiles, WritesJsonAndCsvsWithReferencesInTheKeys) {
  const fs::path dir = test::temporary_folder("metrics_files");
  const AssessmentOptions o;
  const std::vector<ReceiverMetrics> metrics{compute_receiver_metrics(pass_record("R2"), o),
                                             compute_receiver_metrics(pass_record("R8"), o)};
  write_metrics(metrics, o, dir);
  const auto j = nlohmann::json::parse(read_text(dir / "metrics.json"));
  ASSERT_EQ(j["receivers"].size(), 2u);
  const auto& r = j["receivers"][1];
  EXPECT_EQ(r["name"], "R8");
  EXPECT_DOUBLE_EQ(r["y_m"].get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(r["ppv_m_per_s"]["z"].get<double>(), metrics[1].components[2].ppv_m_per_s);
  EXPECT_DOUBLE_EQ(r["KB_Fmax"]["max"].get<double>(), metrics[1].kb_fmax);
  for (const char* key :
       {"ppv_vector_sum_time_s", "f_dom_hz", "KB_FTm", "KB_FTr", "KB_FTi", "Lv_Fmax_dB_re_1e-9_m_per_s",
        "Lv_1s_max_VdB_re_1e-6_in_per_s", "MTVV_Wm_m_per_s2", "VDV_m_per_s1.75", "VDV_period_m_per_s1.75",
        "eVDV_m_per_s1.75", "crest_factor", "third_octave", "verdicts"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  const auto& bands = r["third_octave"];
  EXPECT_EQ(bands["band_nominal_hz"][15], "31.5");
  EXPECT_EQ(bands["Lv_dB_re_1e-9_m_per_s"]["z"].size(), 26u);
  EXPECT_FALSE(bands["Lv_dB_re_1e-9_m_per_s"]["z"][0].is_null());
  EXPECT_NEAR(r["Lv_Fmax_dB_re_1e-9_m_per_s"]["z"].get<double>(),
              velocity_level_db(metrics[1].components[2].fast_max_rms_m_per_s, 1e-9), 1e-9);
  EXPECT_EQ(j["options"]["period"], "night");
  EXPECT_TRUE(j["standards"].contains("people_in_buildings"));
  EXPECT_EQ(r["verdicts"][0]["id"], "din4150_2");
  EXPECT_TRUE(r["verdicts"][0].contains("reason"));
  // The guide values and the DIN 4150-3 curve, for the report's criterion lines.
  EXPECT_DOUBLE_EQ(r["verdicts"][0]["guide_values"]["A_u"].get<double>(),
                   metrics[1].verdicts[0].guide_values[0].second);
  const auto& foundation = r["verdicts"][1];
  EXPECT_EQ(foundation["id"], "din4150_3_foundation");
  EXPECT_EQ(foundation["limit_curve"]["frequency_hz"].size(), 4u);
  EXPECT_FALSE(r["verdicts"][2].contains("limit_curve"));

  const CsvTable third = read_csv(
      dir / "third_octave.csv",
      {"band_nominal_hz", "band_centre_hz", "band_lower_hz", "band_upper_hz", "R8_vz_Lv_dB_re_1e-9_m_per_s",
       "R8_vz_Lv_Fmax_dB_re_1e-9_m_per_s", "R2_vx_Lv_VdB_re_1e-6_in_per_s"});
  EXPECT_EQ(third.row_count(), 26u);
  EXPECT_DOUBLE_EQ(third.column("band_nominal_hz")[25], 315.0);
  const CsvTable kb = read_csv(dir / "kb_f.csv", {"time_s", "R2_kb_f_x", "R8_kb_f_z"});
  EXPECT_EQ(kb.row_count(), metrics[0].components[0].kb_f.size());
  (void)read_csv(dir / "running_rms_wm.csv", {"time_s", "R8_awm_rms_z_m_per_s2"});
  const CsvTable spectra =
      read_csv(dir / "spectra.csv", {"frequency_hz", "R8_vz_rms_m_per_s", "R8_vz_psd_m2_per_s2_per_hz"});
  EXPECT_DOUBLE_EQ(spectra.column("frequency_hz")[2], 2.5);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_THAT(e.path().filename().string(), ::testing::Not(HasSubstr(".tmp")))
        << "a staged file left behind";
  }
  const std::string table = summary_table(metrics, o);
  EXPECT_THAT(table, AllOf(HasSubstr("R2"), HasSubstr("R8"), HasSubstr("din4150_2"), HasSubstr("KB_Fmax")));
}

}  // namespace
}  // namespace railvib::metrics
