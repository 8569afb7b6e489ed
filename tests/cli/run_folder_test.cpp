// The run folder of `railvib simulate` (the chain in memory, pipeline/simulate.hpp) against the
// same stages run as separate verbs that hand their results on through files (track → halfspace
// --loads or soil --loads → assess): every CSV value the same to 1e-12 relative (the files hold
// each double exactly, so in practice bit for bit) and every JSON file with the same keys, for
// both soil methods. A control: a run at another speed differs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_support.hpp"
#include "railvib/common/csv.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

namespace fs = std::filesystem;
using namespace cli_test;  // NOLINT(google-build-using-namespace): the test helpers

constexpr double kRelativeTolerance = 1e-12;

/// The largest |a − b| / max(|a|, |b|) over two CSV files with the same header and rows (0 for
/// equal values, 1 when a row or column is missing).
double largest_relative_difference(const fs::path& a, const fs::path& b) {
  if (read_text(a) == read_text(b)) return 0.0;  // also frf.csv, whose receiver column is text
  const CsvTable x = read_csv(a, {}), y = read_csv(b, {});
  if (x.header != y.header || x.row_count() != y.row_count()) return 1.0;
  double worst = 0.0;
  for (std::size_t j = 0; j < x.columns.size(); ++j) {
    for (std::size_t i = 0; i < x.columns[j].size(); ++i) {
      const double u = x.columns[j][i], v = y.columns[j][i];
      if (u == v) continue;
      worst = std::max(worst, std::abs(u - v) / std::max(std::abs(u), std::abs(v)));
    }
  }
  return worst;
}

/// Every key path of a JSON document ("/a/b", arrays by index).
void key_paths(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      out.insert(prefix + "/" + k);
      key_paths(v, prefix + "/" + k, out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) key_paths(j[i], prefix + "[" + std::to_string(i) + "]", out);
  }
}

std::set<std::string> key_paths(const fs::path& file) {
  std::set<std::string> out;
  key_paths(nlohmann::json::parse(read_text(file)), "", out);
  return out;
}

/// Compares the files of `reference` with those of the same names in `run` (only the CSV files of
/// the metrics' own 10-digit format hold rounded values: every value must still agree).
void expect_same_files(const fs::path& run, const fs::path& reference,
                       const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(fs::exists(run / f));
    ASSERT_TRUE(fs::exists(reference / f));
    if (f.ends_with(".csv")) {
      EXPECT_LE(largest_relative_difference(run / f, reference / f), kRelativeTolerance);
    } else {
      EXPECT_EQ(key_paths(run / f), key_paths(reference / f));
    }
  }
}

/// The largest relative difference of the numbers at the same key paths of two JSON documents,
/// leaving out wall times (the runs' own) and strings.
void largest_number_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                               double& worst, std::string& where) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (k == "wall_time_s" || !b.contains(k)) continue;
      largest_number_difference(v, b[k], path + "/" + k, worst, where);
    }
  } else if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      largest_number_difference(a[i], b[i], path + "[" + std::to_string(i) + "]", worst, where);
  } else if (a.is_number() && b.is_number()) {
    const double u = a.get<double>(), v = b.get<double>();
    const double d = u == v ? 0.0 : std::abs(u - v) / std::max(std::abs(u), std::abs(v));
    if (d > worst) {
      worst = d;
      where = path;
    }
  }
}

const std::vector<std::string> kTrackFiles{"track/sleeper_forces.csv", "track/sleepers.csv",
                                           "track/vehicle.csv", "track/summary.json", "track/run.json"};
const std::vector<std::string> kMetricsFiles{"metrics.json", "third_octave.csv", "spectra.csv", "kb_f.csv",
                                             "running_rms_wm.csv"};

TEST(RunFolder, TheHalfspaceRunInMemoryEqualsTheStagesRunThroughFiles) {
  const fs::path dir = test::temporary_folder("cli_run_folder_halfspace");
  ASSERT_EQ(run("-q simulate --out " + quoted(dir / "memory"), dir).exit_code, kSuccess);
  const fs::path chain = dir / "files";
  ASSERT_EQ(run("-q track --out " + quoted(chain / "track"), dir).exit_code, kSuccess);
  ASSERT_EQ(run("-q halfspace --loads " + quoted(chain / "track") + " --out " + quoted(chain / "soil"), dir)
                .exit_code,
            kSuccess);
  ASSERT_EQ(run("-q assess " + quoted(chain), dir).exit_code, kSuccess);
  expect_same_files(dir / "memory", chain, kTrackFiles);
  expect_same_files(dir / "memory", chain, {"soil/receivers.csv", "soil/frf.csv", "soil/convergence.json"});
  expect_same_files(dir / "memory", chain, kMetricsFiles);
  // run.json: the keys of the run record.
  const auto keys = key_paths(dir / "memory" / "run.json");
  for (const char* key :
       {"/program", "/version", "/git_revision", "/command", "/case_source", "/soil_method", "/threads",
        "/wall_time_s", "/complete", "/stages", "/resolved_case/vehicle_track", "/resolved_case/soil/layers",
        "/resolved_case/soil/receivers", "/resolved_case/soil/fe_summary", "/band_limit/band_limit_hz",
        "/band_limit/convergence/sequence_hz", "/case_text"}) {
    EXPECT_TRUE(keys.count(key)) << key;
  }
  // Today's run against the JSON files of the last run folder made by the stages' file hand-off
  // (tests/cli/reference_run/README.md): the same keys, the numbers to 1e-7 relative.
  const fs::path reference = fs::path(RAILVIB_SOURCE_DIR) / "tests" / "cli" / "reference_run";
  for (const char* f :
       {"metrics.json", "run.json", "track/summary.json", "track/run.json", "soil/convergence.json"}) {
    SCOPED_TRACE(f);
    EXPECT_EQ(key_paths(dir / "memory" / f), key_paths(reference / f));
    double worst = 0.0;
    std::string where;
    largest_number_difference(nlohmann::json::parse(read_text(dir / "memory" / f)),
                              nlohmann::json::parse(read_text(reference / f)), "", worst, where);
    if (std::string(f) == "run.json") continue;  // its numbers include the threads and the case's text
    EXPECT_LE(worst, 1e-7) << where;
  }
  // Control: another speed gives other velocities.
  write_text(dir / "fast.toml", with_key(shipped_case(), "speed_m_per_s", "11.0"));
  ASSERT_EQ(run("-q track " + quoted(dir / "fast.toml") + " --out " + quoted(dir / "fast"), dir).exit_code,
            kSuccess);
  EXPECT_GT(largest_relative_difference(dir / "memory" / "track" / "sleeper_forces.csv",
                                        dir / "fast" / "sleeper_forces.csv"),
            1e-3);
}

TEST(RunFolder, TheFeRunInMemoryEqualsTheStagesRunThroughFiles) {
  const fs::path dir = test::temporary_folder("cli_run_folder_fe");
  // A small domain at a low band: the chain's plumbing, not the FE's accuracy.
  write_text(dir / "small.toml", shipped_case() + "\n[soil_fe]\nradius_m = 14.0\nfmax_hz = 20.0\n");
  const std::string small = quoted(dir / "small.toml");
  ASSERT_EQ(run("-q simulate " + small + " --soil-method fe --out " + quoted(dir / "memory"), dir).exit_code,
            kSuccess);
  const fs::path chain = dir / "files";
  ASSERT_EQ(run("-q track " + small + " --out " + quoted(chain / "track"), dir).exit_code, kSuccess);
  ASSERT_EQ(
      run("-q soil " + small + " --loads " + quoted(chain / "track") + " --out " + quoted(chain / "soil"),
          dir)
          .exit_code,
      kSuccess);
  ASSERT_EQ(run("-q assess " + quoted(chain) + " --case " + small, dir).exit_code, kSuccess);
  expect_same_files(dir / "memory", chain, kTrackFiles);
  expect_same_files(dir / "memory", chain,
                    {"soil/receivers.csv", "soil/receivers_displacement.csv",
                     "soil/receivers_acceleration.csv", "soil/summary.json"});
  expect_same_files(dir / "memory", chain, kMetricsFiles);
  EXPECT_TRUE(fs::exists(dir / "memory" / "soil" / "halfspace_reference" / "receivers.csv"));
}

}  // namespace
}  // namespace railvib
