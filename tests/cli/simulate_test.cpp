// `railvib simulate` run as a user runs it: the whole chain into one run folder (track/, soil/,
// metrics, run.json), the case checked before the first stage, and a failing stage that keeps
// the outputs of the stages before it and says so in run.json.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"
#include "railvib/common/csv.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

namespace fs = std::filesystem;
using namespace cli_test;  // NOLINT(google-build-using-namespace): the test helpers
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::IsSupersetOf;

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_text(path)); }

TEST(Simulate, TheEmbeddedCaseRunsTheWholeChainIntoOneFolder) {
  const fs::path dir = test::temporary_folder("cli_simulate_default");
  const RunResult r = run("simulate --out " + quoted(dir / "run"), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(r.out + r.err,
              AllOf(HasSubstr("stage 1/"), HasSubstr("stage 2/"), HasSubstr("simulation complete")));
  EXPECT_THAT(entries(dir / "run"), IsSupersetOf({"run.json", "track", "soil"}));
  EXPECT_THAT(entries(dir / "run" / "track"),
              IsSupersetOf({"sleeper_forces.csv", "vehicle.csv", "summary.json"}));
  const nlohmann::json run_json = read_json(dir / "run" / "run.json");
  EXPECT_TRUE(run_json["complete"].get<bool>());
  EXPECT_EQ(run_json["soil_method"], "halfspace");
  for (const auto& stage : run_json["stages"]) EXPECT_EQ(stage["status"], "done") << stage.dump();
  EXPECT_GT(run_json["threads"].get<int>(), 0);
  EXPECT_FALSE(run_json["git_revision"].get<std::string>().empty());
  // The resolved case: the values the stages used, and the case text.
  EXPECT_NEAR(run_json["resolved_case"]["vehicle_track"]["vehicle"]["speed_m_per_s"].get<double>(),
              30.0 / 3.6,
              1e-4);  // 30 km/h, as the case writes it (8.3333 m/s)
  EXPECT_EQ(run_json["resolved_case"]["soil"]["receivers"].size(), 4u);
  EXPECT_THAT(run_json["case_text"].get<std::string>(), HasSubstr("[[soil.layers]]"));
  // The shipped case chooses its band (halfspace.fmax_hz = "auto"): from 443.5 Hz (the 315 Hz
  // band's upper edge / 0.8) up by 1.5 until a raise moves no PPV by 1 % or more; run.json states
  // the band, the sequence and each receiver's last two PPVs, and the roll-off holds little.
  const auto& band = run_json["band_limit"];
  const auto& convergence = band["convergence"];
  EXPECT_TRUE(convergence["automatic"].get<bool>());
  EXPECT_TRUE(convergence["converged"].get<bool>());
  EXPECT_GE(band["band_limit_hz"].get<double>(), 443.0);
  EXPECT_DOUBLE_EQ(band["band_limit_hz"].get<double>(), convergence["band_limit_hz"].get<double>());
  const auto& limits = convergence["sequence_hz"];
  ASSERT_GE(limits.size(), 2u);
  EXPECT_DOUBLE_EQ(limits[limits.size() - 2].get<double>(), band["band_limit_hz"].get<double>());
  EXPECT_NEAR(limits.back().get<double>() / limits[limits.size() - 2].get<double>(), 1.5, 1e-12);
  for (const char* name : {"R2", "R4", "R8", "R12"}) {
    const auto& pair = convergence["last_two_ppv_m_per_s"][name];
    EXPECT_LT(std::abs(pair[1].get<double>() / pair[0].get<double>() - 1.0), 0.01) << name;
  }
  EXPECT_FALSE(band["band_limited"].get<bool>());
  EXPECT_TRUE(fs::exists(dir / "run" / "soil" / "convergence.json"));
  // The ground velocity at every receiver of the case, z up.
  const CsvTable v =
      read_csv(dir / "run" / "soil" / "receivers.csv",
               {"time_s", "R2_vz_m_per_s", "R4_vz_m_per_s", "R8_vz_m_per_s", "R12_vz_m_per_s"});
  EXPECT_GT(v.row_count(), 1000u);
}

TEST(Simulate, AFixedBandIsCheckedForItsRollOffAndWarnedAbout) {
  // halfspace.fmax_hz = 100 Hz cuts the shipped case's response (25-41 % of the energy in the
  // 80-100 Hz roll-off; converged runs hold < 0.2 %): flagged in run.json and warned about.
  const fs::path dir = test::temporary_folder("cli_simulate_fixed_band");
  std::string text = shipped_case();
  const std::string automatic = "fmax_hz = \"auto\"";
  ASSERT_NE(text.find(automatic), std::string::npos);
  text.replace(text.find(automatic), automatic.size(), "fmax_hz = 100.0");
  write_text(dir / "case.toml", text);
  const RunResult r = run("simulate " + quoted(dir / "case.toml") + " --out " + quoted(dir / "run"), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  const nlohmann::json run_json = read_json(dir / "run" / "run.json");
  const auto& band = run_json["band_limit"];
  EXPECT_DOUBLE_EQ(band["band_limit_hz"].get<double>(), 100.0);
  EXPECT_FALSE(band["convergence"]["automatic"].get<bool>());
  EXPECT_TRUE(band["band_limited"].get<bool>());
  EXPECT_GT(band["rolloff_energy_share"]["R2"]["share"].get<double>(), 0.15);
  EXPECT_THAT(r.out + r.err, HasSubstr("band-limited"));
  EXPECT_FALSE(fs::exists(dir / "run" / "soil" / "convergence.json"));
}

TEST(Simulate, ABadCaseFailsBeforeTheFirstStageAndAFailingStageKeepsTheEarlierOnes) {
  const fs::path dir = test::temporary_folder("cli_simulate_failures");
  // A misspelt key of the FE block fails at once: no stage has run.
  write_text(dir / "typo.toml", shipped_case() + "\n[soil_fe]\nradius_mm = 20.0\n");
  const RunResult typo = run(
      "simulate " + quoted(dir / "typo.toml") + " --soil-method fe --out " + quoted(dir / "typo_run"), dir);
  EXPECT_EQ(typo.exit_code, kBadInput);
  EXPECT_THAT(typo.err, HasSubstr("radius_mm"));
  EXPECT_FALSE(fs::exists(dir / "typo_run" / "track"));
  // A half-sphere too small for the receiver at 12 m: the soil stage fails (exit 2, naming the
  // receiver), the vehicle–track outputs stay, and run.json records which stage failed.
  write_text(dir / "small.toml", shipped_case() + "\n[soil_fe]\nradius_m = 10.0\nfmax_hz = 20.0\n");
  const RunResult small =
      run("simulate " + quoted(dir / "small.toml") + " --soil-method fe --out " + quoted(dir / "run"), dir);
  EXPECT_EQ(small.exit_code, kBadInput);
  EXPECT_THAT(small.err, HasSubstr("R12"));
  EXPECT_TRUE(fs::exists(dir / "run" / "track" / "sleeper_forces.csv"));
  const nlohmann::json run_json = read_json(dir / "run" / "run.json");
  EXPECT_FALSE(run_json["complete"].get<bool>());
  EXPECT_EQ(run_json["stages"][0]["status"], "done");
  EXPECT_EQ(run_json["stages"][1]["status"], "failed");
  EXPECT_THAT(run_json["stages"][1]["message"].get<std::string>(), HasSubstr("R12"));
}

TEST(Simulate, ACalibratedCaseRunsWithItsFittedValues) {
  // `railvib calibrate track` writes the case with the fitted support; `railvib simulate` on it
  // runs with those values (run.json's resolved case), not with the start's.
  const fs::path dir = test::temporary_folder("cli_simulate_calibrated");
  ASSERT_EQ(run("synthesize track --seed 1 --out " + quoted(dir / "data"), dir).exit_code, kSuccess);
  write_text(dir / "start.toml", with_key(shipped_case(), "railpad_stiffness_n_per_m", "9.75e7"));
  const RunResult cal =
      run("calibrate track " + quoted(dir / "start.toml") + " --receptance " +
              quoted(dir / "data" / "receptance.csv") + " --out " + quoted(dir / "cal.toml"),
          dir);
  ASSERT_EQ(cal.exit_code, kSuccess) << cal.err;
  const nlohmann::json fit = read_json(dir / "fit.json");
  double fitted = 0.0;
  for (const auto& p : fit["parameters"]) {
    if (p["name"] == "railpad_stiffness_n_per_m") fitted = p["fitted"].get<double>();
  }
  ASSERT_GT(fitted, 0.0);
  EXPECT_NEAR(fitted / 6.5e7, 1.0, 0.03) << "the fit recovers the synthetic truth";
  const RunResult r = run("simulate " + quoted(dir / "cal.toml") + " --out " + quoted(dir / "run"), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  const nlohmann::json run_json = read_json(dir / "run" / "run.json");
  const double used =
      run_json["resolved_case"]["vehicle_track"]["track"]["railpad_stiffness_n_per_m"].get<double>();
  EXPECT_NEAR(used / fitted, 1.0, 1e-9) << "simulate uses the calibrated value (10 digits in the case)";
  EXPECT_GT(std::abs(used / 9.75e7 - 1.0), 0.2) << "not the start's";
  EXPECT_THAT(run_json["case_text"].get<std::string>(), HasSubstr("[calibration.track]"));
}

}  // namespace
}  // namespace railvib
