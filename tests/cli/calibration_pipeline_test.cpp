// The site calibration run as a user runs it: `railvib synthesize` makes SYNTHETIC measurements
// of the shipped case, `railvib calibrate` fits a case whose support (or soil) is off to them,
// and the calibrated case it writes is a valid case that carries the fitted values, their
// record and fit.json. Bad data exits 2 naming the file and the rule, and leaves earlier
// outputs intact.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

namespace fs = std::filesystem;
using namespace cli_test;  // NOLINT(google-build-using-namespace): the test helpers
using ::testing::AllOf;
using ::testing::HasSubstr;

/// The value of `key` in `table` of a case text (parsed, not searched).
double case_number(const std::string& text, const std::string& table, const std::string& key) {
  CaseDocument doc = CaseDocument::parse_string(text, "cal.toml");
  CaseTable root = doc.root();
  auto t = root.table(table);
  EXPECT_TRUE(t.has_value()) << table;
  return t ? t->required_number(key, Bounds::positive()) : 0.0;
}

TEST(CalibrationPipeline, TrackFromASyntheticReceptanceInCsvAndUff) {
  const fs::path dir = test::temporary_folder("cli_calibrate_track");
  // Truth: the shipped T2000 track; measurements with 2 % / 2° noise, seed 3.
  const RunResult synth = run("synthesize track --seed 3 --out " + quoted(dir / "data"), dir);
  ASSERT_EQ(synth.exit_code, kSuccess) << synth.err;
  for (const char* f : {"receptance.csv", "accelerance.uff", "truth.toml", "README.md"})
    EXPECT_TRUE(fs::exists(dir / "data" / f)) << f;
  EXPECT_THAT(read_text(dir / "data" / "receptance.csv"), HasSubstr("SYNTHETIC"));
  // The start: the shipped case with the railpad and the ballast 50 % too stiff and damped.
  std::string start = shipped_case();
  start = with_key(start, "railpad_stiffness_n_per_m", "9.75e7");
  start = with_key(start, "railpad_damping_n_s_per_m", "1.125e5");
  start = with_key(start, "ballast_stiffness_n_per_m", "2.06625e8");
  start = with_key(start, "ballast_damping_n_s_per_m", "8.82e4");
  write_text(dir / "start.toml", start);
  for (const char* measurement : {"receptance.csv", "accelerance.uff"}) {
    const fs::path cal = dir / (std::string("cal_") + measurement + ".toml");
    const RunResult r =
        run("calibrate track " + quoted(dir / "start.toml") + " --receptance " +
                quoted(dir / "data" / measurement) + " --fmin 20 --fmax 2000 --out " + quoted(cal),
            dir);
    ASSERT_EQ(r.exit_code, kSuccess) << measurement << ": " << r.err;
    const std::string text = read_text(cal);
    // Within the bounds of the truth (3 % for stiffness, 10 % for damping).
    EXPECT_NEAR(case_number(text, "track", "railpad_stiffness_n_per_m") / 6.5e7, 1.0, 0.03) << measurement;
    EXPECT_NEAR(case_number(text, "track", "ballast_stiffness_n_per_m") / 1.3775e8, 1.0, 0.03) << measurement;
    EXPECT_NEAR(case_number(text, "track", "railpad_damping_n_s_per_m") / 7.5e4, 1.0, 0.10) << measurement;
    EXPECT_NEAR(case_number(text, "track", "ballast_damping_n_s_per_m") / 5.88e4, 1.0, 0.10) << measurement;
    // The record, the comments of the user's case, and a case every command accepts.
    EXPECT_THAT(text, AllOf(HasSubstr("[calibration.track]"), HasSubstr("standard_deviation"),
                            HasSubstr("sleeper_mass_kg = 125.5                # m_s, half sleeper; > 0")));
    const RunResult check = run("check " + quoted(cal), dir);
    EXPECT_EQ(check.exit_code, kSuccess) << check.err;
    const auto fit = nlohmann::json::parse(read_text(dir / "fit.json"));
    EXPECT_EQ(fit["kind"], "track");
    const double in_json = fit["parameters"][0]["fitted"].get<double>();  // the case has 10 digits
    EXPECT_NEAR(case_number(text, "track", fit["parameters"][0]["name"].get<std::string>()) / in_json, 1.0,
                1e-9);
    EXPECT_FALSE(fit["poor_fit"].get<bool>());
  }
  // A recalibration of the calibrated case replaces its record instead of adding a second one.
  const fs::path cal = dir / "cal_receptance.csv.toml";
  const RunResult again =
      run("calibrate track " + quoted(cal) + " --receptance " + quoted(dir / "data" / "receptance.csv") +
              " --out " + quoted(dir / "cal2.toml"),
          dir);
  ASSERT_EQ(again.exit_code, kSuccess) << again.err;
  const std::string twice = read_text(dir / "cal2.toml");
  EXPECT_EQ(twice.find("[calibration.track]"), twice.rfind("[calibration.track]"));
}

TEST(CalibrationPipeline, BadMeasurementsExitTwoAndLeaveTheEarlierResultIntact) {
  const fs::path dir = test::temporary_folder("cli_calibrate_bad");
  ASSERT_EQ(run("synthesize track --seed 1 --out " + quoted(dir / "data"), dir).exit_code, kSuccess);
  const fs::path cal = dir / "cal.toml";
  ASSERT_EQ(
      run("calibrate track --receptance " + quoted(dir / "data" / "receptance.csv") + " --out " + quoted(cal),
          dir)
          .exit_code,
      kSuccess);
  const std::string before = read_text(cal);
  write_text(
      dir / "nan.csv",
      "frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n\n10,1e-9,0\n20,nan,0\n30,1e-9,0\n40,1e-9,0\n"
      "50,1e-9,0\n60,1e-9,0\n");
  const RunResult nan =
      run("calibrate track --receptance " + quoted(dir / "nan.csv") + " --out " + quoted(cal), dir);
  EXPECT_EQ(nan.exit_code, kBadInput);
  EXPECT_THAT(nan.err, AllOf(HasSubstr("nan.csv:3"), HasSubstr("finite")));
  write_text(dir / "few.csv",
             "frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n\n10,1e-9,0\n20,1e-9,0\n");
  const RunResult few =
      run("calibrate track --receptance " + quoted(dir / "few.csv") + " --out " + quoted(cal), dir);
  EXPECT_EQ(few.exit_code, kBadInput);
  EXPECT_THAT(few.err, HasSubstr("few.csv"));
  const RunResult band = run("calibrate track --receptance " + quoted(dir / "data" / "receptance.csv") +
                                 " --fmin 5000 --fmax 6000 --out " + quoted(cal),
                             dir);
  EXPECT_EQ(band.exit_code, kBadInput);
  EXPECT_THAT(band.err, HasSubstr("5000"));
  write_text(dir / "ppv.csv", "distance_m,ppv_m_per_s\n2,1e-3\n1,2e-3\n4,5e-4\n");
  const RunResult unsorted =
      run("calibrate soil --ppv " + quoted(dir / "ppv.csv") + " --out " + quoted(cal), dir);
  EXPECT_EQ(unsorted.exit_code, kBadInput);
  EXPECT_THAT(unsorted.err, AllOf(HasSubstr("ppv.csv:3"), HasSubstr("increasing")));
  EXPECT_EQ(read_text(cal), before);
}

/// The shipped case with every layer's damping ratio `ratio` (a falling-weight site at small
/// strain; the shipped 0.0003 is the paper's FE value, under which the model's band does not
/// converge below the record's, 2 kHz, and a fit takes minutes).
std::string with_soil_damping(std::string text, const std::string& ratio) {
  const std::string key = "damping_ratio = 0.0003";
  int replaced = 0;
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
    text.replace(at, key.size(), "damping_ratio = " + ratio);
    ++replaced;
  }
  EXPECT_EQ(replaced, 2) << "the two soil layers' damping ratios";
  return text;
}

TEST(CalibrationPipeline, SoilFromSyntheticFallingWeightPpv) {
  const fs::path dir = test::temporary_folder("cli_calibrate_soil");
  // Truth: the shipped layered site with β = 0.03; the vertical and the radial PPV at 7 distances
  // (a triaxial geophone at each) with 5 % noise on each, made by the independent reference
  // (broadband, to the record's band), fitted jointly by the converged model.
  write_text(dir / "truth.toml", with_soil_damping(shipped_case(), "0.03"));
  const RunResult synth =
      run("synthesize soil " + quoted(dir / "truth.toml") + " --seed 2 --out " + quoted(dir / "data"), dir);
  ASSERT_EQ(synth.exit_code, kSuccess) << synth.err;
  const std::string ppv_text = read_text(dir / "data" / "ppv.csv");
  EXPECT_THAT(ppv_text, AllOf(HasSubstr("SYNTHETIC"), HasSubstr("distance_m,ppv_m_per_s,component"),
                              HasSubstr(",z\n"), HasSubstr(",x\n")));
  EXPECT_THAT(read_text(dir / "data" / "README.md"),
              AllOf(HasSubstr("Draw order"), HasSubstr("independent reference"), HasSubstr("2000.55 Hz")));
  // The start: the top layer 40 % stiffer and 30 % thicker, the halfspace 30 % softer.
  std::string start = read_text(dir / "truth.toml");
  start = with_key(start, "thickness_m", "3.25");
  start = with_key(start, "youngs_modulus_pa", "168e6");  // the first layer's line
  const std::string halfspace = "youngs_modulus_pa = 704e6";
  const std::size_t at = start.find(halfspace);
  ASSERT_NE(at, std::string::npos) << "the halfspace's modulus line";
  start.replace(at, halfspace.size(), "youngs_modulus_pa = 492.8e6");
  write_text(dir / "start.toml", start);
  const fs::path cal = dir / "cal.toml";
  const RunResult r =
      run("calibrate soil " + quoted(dir / "start.toml") + " --ppv " + quoted(dir / "data" / "ppv.csv") +
              " --force " + quoted(dir / "data" / "force.csv") + " --out " + quoted(cal),
          dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  const std::string text = read_text(cal);
  CaseDocument doc = CaseDocument::parse_string(text, "cal.toml");
  CaseTable root = doc.root();
  const auto layers = read_soil_layers(root);
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_NEAR(layers[0].youngs_modulus_pa / 120e6, 1.0, 0.05);
  EXPECT_NEAR(layers[0].thickness_m / 2.5, 1.0, 0.10);
  EXPECT_NEAR(layers[1].youngs_modulus_pa / 704e6, 1.0, 0.10);
  EXPECT_THAT(text, HasSubstr("[calibration.soil]"));
  EXPECT_THAT(text, HasSubstr("component = \"z+x\""));
  EXPECT_THAT(text,
              AllOf(HasSubstr("band_limit_hz = "), HasSubstr("band = \"converged at the start profile")));
  EXPECT_EQ(run("check " + quoted(cal), dir).exit_code, kSuccess);
  const auto fit = nlohmann::json::parse(read_text(dir / "fit.json"));
  EXPECT_EQ(fit["kind"], "soil");
  // The band: converged above the 25 ms pulse's f_0 (100 Hz), below the record's (2000.55 Hz).
  EXPECT_GT(fit["band_limit_hz"].get<double>(), 300.0);
  EXPECT_LT(fit["band_limit_hz"].get<double>(), 2000.0);
  EXPECT_LT(fit["band_check_change"].get<double>(), 0.015);
  EXPECT_EQ(fit["band"], "converged at the start profile (record's band 2000.55 Hz)");
  const auto& curves = fit["curves"];
  ASSERT_EQ(curves["distance_m"].size(), 14u);
  ASSERT_EQ(curves["component"].size(), 14u);
  ASSERT_EQ(curves["fitted_ppv_m_per_s"].size(), 14u);
  for (std::size_t i = 0; i < 14; ++i) {
    EXPECT_EQ(curves["component"][i], i < 7 ? "z" : "x") << "point " << i;
    EXPECT_EQ(curves["distance_m"][i], curves["distance_m"][i % 7]) << "point " << i;
  }

  // The band's options: bad values exit 2 naming the option and the rule, and leave the
  // calibrated case intact.
  const std::string fit_cmd = "calibrate soil " + quoted(dir / "start.toml") + " --ppv " +
                              quoted(dir / "data" / "ppv.csv") + " --out " + quoted(cal);
  for (const auto& [options, rule] : std::vector<std::pair<std::string, std::string>>{
           {" --lowpass-hz -5", "--lowpass-hz = -5: must be a frequency >= 0 Hz"},
           {" --band-hz -1", "--band-hz = -1: must be a frequency >= 0 Hz"},
           {" --lowpass-hz 100 --highpass-hz 200", "--highpass-hz = 200: must be below --lowpass-hz = 100"},
           {" --fit-damping both", "--fit-damping = \"both\""}}) {
    const RunResult bad = run(fit_cmd + options, dir);
    EXPECT_EQ(bad.exit_code, kBadInput) << options << ": " << bad.err;
    EXPECT_THAT(bad.err, HasSubstr(rule)) << options;
  }
  EXPECT_EQ(read_text(cal), text);

  // Bad mixed-component files exit 2 naming the line, and leave the calibrated case intact.
  const std::string before = text;
  write_text(
      dir / "with_y.csv",
      "distance_m,ppv_m_per_s,component\n2,5e-3,z\n4,3e-3,z\n7,3e-3,z\n2,2e-3,x\n4,1e-3,y\n7,1e-3,x\n");
  const RunResult y = run("calibrate soil " + quoted(dir / "start.toml") + " --ppv " +
                              quoted(dir / "with_y.csv") + " --out " + quoted(cal),
                          dir);
  EXPECT_EQ(y.exit_code, kBadInput);
  EXPECT_THAT(y.err, AllOf(HasSubstr("with_y.csv:6"), HasSubstr("'y'")));
  write_text(
      dir / "unsorted.csv",
      "distance_m,ppv_m_per_s,component\n2,5e-3,z\n4,3e-3,z\n7,3e-3,z\n2,2e-3,x\n7,1e-3,x\n4,1e-3,x\n");
  const RunResult unsorted = run("calibrate soil " + quoted(dir / "start.toml") + " --ppv " +
                                     quoted(dir / "unsorted.csv") + " --out " + quoted(cal),
                                 dir);
  EXPECT_EQ(unsorted.exit_code, kBadInput);
  EXPECT_THAT(unsorted.err,
              AllOf(HasSubstr("unsorted.csv:7"), HasSubstr("component x"), HasSubstr("increasing")));
  EXPECT_EQ(read_text(cal), before);
}

}  // namespace
}  // namespace railvib
