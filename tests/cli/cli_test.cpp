// The railvib program, run as a user runs it: help, exit codes (0 success, 2 bad usage or bad
// input), error messages on stderr naming the key, the receptance CSV contract, and the outputs
// of `railvib track`, which a later failed run must leave byte-identical.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "railvib/common/csv.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

namespace fs = std::filesystem;
using namespace cli_test;  // NOLINT(google-build-using-namespace): the test helpers
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

/// The shipped case cut to 0.05 s with the front axle starting 0.2 m before the 1 mm step at
/// x = 0, so that it crosses the step at 0.024 s: a run of a fraction of a second.
std::string short_case() {
  return with_key(with_key(shipped_case(), "duration_s", "0.05"), "front_axle_start_x_m", "-0.2");
}

TEST(Cli, HelpOfEveryCommandExitsZero) {
  const fs::path dir = test::temporary_folder("cli_help");
  const RunResult main_help = run("--help", dir);
  EXPECT_EQ(main_help.exit_code, kSuccess) << main_help.err;
  EXPECT_THAT(main_help.out, AllOf(HasSubstr("check"), HasSubstr("track"), HasSubstr("receptance")));
  for (const char* command : {"check", "track", "receptance"}) {
    const RunResult r = run(std::string(command) + " --help", dir);
    EXPECT_EQ(r.exit_code, kSuccess) << command << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("CASE")) << command;
  }
  EXPECT_THAT(run("track --help", dir).out, HasSubstr("--out"));
  EXPECT_THAT(run("receptance --help", dir).out,
              AllOf(HasSubstr("--fmin"), HasSubstr("--fmax"), HasSubstr("--df"), HasSubstr("--position")));
  EXPECT_THAT(run("check --help", dir).out, HasSubstr("--template"));
}

TEST(Cli, BadUsageExitsTwo) {
  const fs::path dir = test::temporary_folder("cli_usage");
  EXPECT_EQ(run("", dir).exit_code, kBadInput);            // no subcommand
  EXPECT_EQ(run("frobnicate", dir).exit_code, kBadInput);  // unknown subcommand
  EXPECT_EQ(run("track " + quoted(test::default_case_path()), dir).exit_code,
            kBadInput);  // --out is required
  EXPECT_EQ(run("check --no-such-flag", dir).exit_code, kBadInput);
}

TEST(Cli, CheckOfTheShippedCaseExitsZero) {
  const fs::path dir = test::temporary_folder("cli_check");
  const RunResult r = run("check " + quoted(test::default_case_path()), dir);
  EXPECT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(r.out,
              AllOf(HasSubstr("static wheel load"), HasSubstr("soil layer 0"), HasSubstr("receiver R2"),
                    HasSubstr(test::default_case_path().string() + ": valid")));
  EXPECT_THAT(r.err, IsEmpty());
}

TEST(Cli, TemplateIsTheShippedCaseAndAValidCase) {
  const fs::path dir = test::temporary_folder("cli_template");
  const RunResult t = run("check --template", dir);
  ASSERT_EQ(t.exit_code, kSuccess) << t.err;
  EXPECT_EQ(t.out, shipped_case());
  write_text(dir / "my_case.toml", t.out);
  const RunResult r = run("check " + quoted(dir / "my_case.toml"), dir);
  EXPECT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(r.out, HasSubstr((dir / "my_case.toml").string() + ": valid"));
}

TEST(Cli, UnknownKeyExitsTwoAndStderrNamesTheKey) {
  const fs::path dir = test::temporary_folder("cli_unknown_key");
  write_text(dir / "case.toml", with_key(shipped_case(), "sleeper_count", "100\nsleeper_spacng_m = 0.6"));
  const std::string check = "check " + quoted(dir / "case.toml");
  const std::string track = "track " + quoted(dir / "case.toml") + " --out " + quoted(dir / "out");
  for (const std::string& command : {check, track}) {
    const RunResult r = run(command, dir);
    EXPECT_EQ(r.exit_code, kBadInput) << command;
    EXPECT_THAT(r.err, AllOf(StartsWith("railvib: error: "),
                             HasSubstr("unknown key 'track.sleeper_spacng_m'; did you mean "
                                       "'sleeper_spacing_m'?")))
        << command;
  }
}

TEST(Cli, BadValueExitsTwoAndStderrNamesTheKeyAndAllProblems) {
  const fs::path dir = test::temporary_folder("cli_bad_value");
  const std::string text = with_key(with_key(shipped_case(), "sleeper_count", "2"), "poisson_ratio", "0.5");
  write_text(dir / "case.toml", text);
  const RunResult r = run("check " + quoted(dir / "case.toml"), dir);
  EXPECT_EQ(r.exit_code, kBadInput);
  EXPECT_THAT(r.err, AllOf(HasSubstr("case.toml:"),
                           HasSubstr("'track.sleeper_count' = 2: must be an integer in "
                                     "[5, 100000]"),
                           HasSubstr("'soil.layers[0].poisson_ratio' = 0.5: must be a finite "
                                     "number in [0, 0.5)")));
}

TEST(Cli, MissingCaseFileExitsTwo) {
  const fs::path dir = test::temporary_folder("cli_missing_case");
  const fs::path absent = dir / "absent.toml";
  const RunResult check = run("check " + quoted(absent), dir);
  EXPECT_EQ(check.exit_code, kBadInput);
  EXPECT_THAT(check.err, HasSubstr(absent.string()));
  EXPECT_EQ(run("track " + quoted(absent) + " --out " + quoted(dir / "out"), dir).exit_code, kBadInput);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, ReceptanceWithANegativeStepExitsTwo) {
  const fs::path dir = test::temporary_folder("cli_receptance_bad");
  const RunResult r =
      run("receptance " + quoted(test::default_case_path()) + " --df -1 --out " + quoted(dir / "r.csv"), dir);
  EXPECT_EQ(r.exit_code, kBadInput);
  EXPECT_THAT(r.err, HasSubstr("--df = -1: must be > 0 Hz"));
  EXPECT_FALSE(fs::exists(dir / "r.csv"));
  const RunResult inverted = run("receptance " + quoted(test::default_case_path()) +
                                     " --fmin 100 --fmax 50 --out " + quoted(dir / "r.csv"),
                                 dir);
  EXPECT_EQ(inverted.exit_code, kBadInput);
  EXPECT_THAT(inverted.err, HasSubstr("--fmax = 50: must be > fmin = 100 Hz"));
  const RunResult position = run(
      "receptance " + quoted(test::default_case_path()) + " --position rail --out " + quoted(dir / "r.csv"),
      dir);
  EXPECT_EQ(position.exit_code, kBadInput);
  EXPECT_THAT(position.err, HasSubstr("--position = \"rail\""));
}

TEST(Cli, ReceptanceWritesTheCsvContract) {
  const fs::path dir = test::temporary_folder("cli_receptance");
  const fs::path csv = dir / "receptance.csv";
  const RunResult r = run("receptance " + quoted(test::default_case_path()) +
                              " --fmin 10 --fmax 100 --df 10 --position sleeper --out " + quoted(csv),
                          dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  const std::string text = read_text(csv);
  EXPECT_THAT(text, StartsWith("frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n\n"));
  const CsvTable table = read_csv(csv, {});
  EXPECT_THAT(table.header, ElementsAre("frequency_hz", "receptance_re_m_per_n", "receptance_im_m_per_n"));
  ASSERT_EQ(table.row_count(), 10u);
  for (std::size_t i = 0; i < table.row_count(); ++i) {
    EXPECT_DOUBLE_EQ(table.columns[0][i], 10.0 * static_cast<double>(i + 1));
    // Below the track resonance the rail moves with the force: a positive real part.
    EXPECT_GT(table.columns[1][i], 0.0) << "row " << i;
  }
  EXPECT_THAT(entries(dir), ElementsAre("receptance.csv"));  // no temporary left
}

TEST(Cli, TrackWritesItsOutputsAndAFailedRunLeavesThemIntact) {
  const fs::path dir = test::temporary_folder("cli_track");
  const fs::path out = dir / "run";
  write_text(dir / "short.toml", short_case());
  const RunResult r = run("track " + quoted(dir / "short.toml") + " --out " + quoted(out), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;

  const std::vector<std::string> files{"run.json", "sleeper_forces.csv", "sleepers.csv", "summary.json",
                                       "vehicle.csv"};
  EXPECT_EQ(entries(out), files);  // the five outputs and no temporary

  // The file contracts: sleeper k at x_k = (k − 50) 0.6 m, one force column per sleeper.
  const CsvTable sleepers = read_csv(out / "sleepers.csv", {"index", "x_m"});
  ASSERT_EQ(sleepers.row_count(), 100u);
  EXPECT_DOUBLE_EQ(sleepers.column("x_m")[0], -30.0);
  EXPECT_DOUBLE_EQ(sleepers.column("x_m")[50], 0.0);
  const CsvTable forces = read_csv(out / "sleeper_forces.csv", {"time_s", "s000_n", "s099_n"});
  EXPECT_EQ(forces.header.size(), 101u);
  ASSERT_GT(forces.row_count(), 1u);
  EXPECT_TRUE(test::is_close(forces.column("time_s").back(), 0.05, kTenDigitTolerance, 0.0));
  EXPECT_THAT(read_text(out / "summary.json"), HasSubstr("\"peak_contact_force_n\""));
  EXPECT_THAT(read_text(out / "vehicle.csv"), StartsWith("time_s,"));

  std::vector<std::string> before;
  for (const auto& f : files) before.push_back(read_text(out / f));

  // A second run with bad input fails and leaves every earlier output as it was.
  write_text(dir / "bad.toml", with_key(short_case(), "duration_s", "-1.0"));
  const RunResult bad = run("track " + quoted(dir / "bad.toml") + " --out " + quoted(out), dir);
  EXPECT_EQ(bad.exit_code, kBadInput);
  EXPECT_THAT(bad.err, HasSubstr("'simulation.duration_s' = -1.0"));
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_TRUE(read_text(out / files[i]) == before[i]) << files[i] << " changed";
  }
  EXPECT_EQ(entries(out), files);
}

/// `text` with `key` set to `value` in its [halfspace] block (the key names of the frequency
/// grid also occur in [receptance], earlier in the file).
std::string with_halfspace_key(const std::string& text, const std::string& key, const std::string& value) {
  const std::size_t block = text.find("\n[halfspace]");
  if (block == std::string::npos) {
    ADD_FAILURE() << "no [halfspace] block";
    return text;
  }
  return text.substr(0, block) + with_key(text.substr(block), key, value);
}

/// The shipped case with a short [halfspace] grid, 1 to 20 Hz by 1 Hz: 20 frequencies.
std::string short_halfspace_case() {
  return with_halfspace_key(
      with_halfspace_key(with_halfspace_key(shipped_case(), "fmin_hz", "1.0"), "fmax_hz", "20.0"), "df_hz",
      "1.0");
}

TEST(Cli, HalfspaceWritesTheFrfContractAndAFailedRunLeavesItIntact) {
  const fs::path dir = test::temporary_folder("cli_halfspace");
  const fs::path out = dir / "run";
  write_text(dir / "case.toml", short_halfspace_case());
  const RunResult r = run("halfspace " + quoted(dir / "case.toml") + " --out " + quoted(out), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(entries(out), ElementsAre("frf.csv"));  // no temporary left
  const std::string before = read_text(out / "frf.csv");
  EXPECT_THAT(before, StartsWith("frequency_hz,receiver,r_m,uz_re_m_per_n,uz_im_m_per_n,ur_re_m_per_n,"
                                 "ur_im_m_per_n\n"));
  // 20 frequencies × the four receivers of the shipped case (R2, R4, R8, R12 at 2, 4, 8, 12 m).
  const std::size_t lines = static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  EXPECT_EQ(lines, 1u + 20u * 4u);
  std::istringstream text(before);
  std::string line;
  std::getline(text, line);  // header
  for (int k = 1; k <= 20; ++k) {
    for (const char* receiver : {"R2", "R4", "R8", "R12"}) {
      ASSERT_TRUE(std::getline(text, line));
      EXPECT_THAT(line, StartsWith(std::to_string(k) + "," + receiver + ","));
    }
  }

  // Failed runs into the same folder: an undamped soil, and --time without a force history.
  write_text(dir / "undamped.toml", with_key(short_halfspace_case(), "damping_ratio", "0.0"));
  const RunResult undamped = run("halfspace " + quoted(dir / "undamped.toml") + " --out " + quoted(out), dir);
  EXPECT_EQ(undamped.exit_code, kBadInput);
  EXPECT_THAT(undamped.err, AllOf(StartsWith("railvib: error: "), HasSubstr("damping_ratio")));
  const RunResult time = run("halfspace " + quoted(dir / "case.toml") + " --time --out " + quoted(out), dir);
  EXPECT_EQ(time.exit_code, kBadInput);
  EXPECT_THAT(time.err, HasSubstr("force_history"));
  EXPECT_TRUE(read_text(out / "frf.csv") == before) << "frf.csv changed";
  EXPECT_THAT(entries(out), ElementsAre("frf.csv"));
  // Control: a successful run with a different grid does change frf.csv (the comparison above
  // can see a change).
  write_text(dir / "other.toml", with_halfspace_key(short_halfspace_case(), "fmax_hz", "10.0"));
  const RunResult other = run("halfspace " + quoted(dir / "other.toml") + " --out " + quoted(out), dir);
  ASSERT_EQ(other.exit_code, kSuccess) << other.err;
  EXPECT_FALSE(read_text(out / "frf.csv") == before);
}

/// The fields of a CSV line.
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  return fields;
}

TEST(Cli, HalfspaceComponentsWritesTheFullFlexibilityInCaseAxes) {
  // frf_matrix.csv: u_i under f_j for i, j = x, y, z in the case's axes (z up). Its u_z under
  // f_z is frf.csv's uz (two sign flips); for receivers on the y axis the x displacement under
  // y and z loads vanishes by symmetry; an upward load pushes the surface away from it (the
  // opposite of Boussinesq's inward pull under a downward load), so uy_fz = −ur of frf.csv.
  const fs::path dir = test::temporary_folder("cli_halfspace_components");
  write_text(dir / "case.toml", short_halfspace_case());
  const RunResult r =
      run("halfspace " + quoted(dir / "case.toml") + " --components --out " + quoted(dir / "run"), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(entries(dir / "run"), ElementsAre("frf.csv", "frf_matrix.csv"));
  std::istringstream matrix(read_text(dir / "run" / "frf_matrix.csv"));
  std::istringstream frf(read_text(dir / "run" / "frf.csv"));
  std::string m_line, f_line;
  std::getline(matrix, m_line);
  std::getline(frf, f_line);
  const auto header = split_csv(m_line);
  ASSERT_EQ(header.size(), 3u + 18u);
  EXPECT_EQ(header[3], "ux_fx_re_m_per_n");
  EXPECT_EQ(header[20], "uz_fz_im_m_per_n");
  int rows = 0;
  while (std::getline(matrix, m_line) && std::getline(frf, f_line)) {
    const auto m = split_csv(m_line), f = split_csv(f_line);
    ASSERT_EQ(m.size(), 21u);
    ASSERT_EQ(f.size(), 7u);
    EXPECT_EQ(m[0], f[0]);
    EXPECT_EQ(m[1], f[1]);
    EXPECT_EQ(m[19], f[3]) << "uz_fz re";  // same 10 significant digits
    EXPECT_EQ(m[20], f[4]) << "uz_fz im";
    const double ur = std::stod(f[5]), uy_fz = std::stod(m[17]);
    EXPECT_NEAR(uy_fz, -ur, 1e-9 * std::abs(ur));
    EXPECT_EQ(std::stod(m[9]), 0.0) << "ux_fy";
    EXPECT_EQ(std::stod(m[15]), 0.0) << "ux_fz";
    EXPECT_NE(std::stod(m[11]), 0.0) << "uy_fy";
    ++rows;
  }
  EXPECT_EQ(rows, 20 * 4);  // 20 frequencies × four receivers
}

/// The short halfspace case reading its force history from force.csv.
std::string halfspace_case_with_force_history() {
  // fmax_hz, the band limit of the synthesis, covers the pulse (energy above 250 Hz ~1e-9).
  std::string text =
      with_halfspace_key(with_halfspace_key(short_halfspace_case(), "fmax_hz", "250.0"), "df_hz", "50.0");
  const std::size_t block = text.find("\n[halfspace]\n");
  text.insert(block + std::string("\n[halfspace]\n").size(), "force_history = \"force.csv\"\n");
  return text;
}

TEST(Cli, HalfspaceTimeWritesReceiverVelocitiesWithZUp) {
  // A downward Hann force pulse (20 ms, 10 kN) at the origin: receivers.csv has the contract's
  // columns and one row per force sample; integrating R2's vertical velocity (z up) gives a
  // displacement whose first excursion, while the pulse acts (t < 26 ms: 20 ms + the travel to
  // 2 m), is DOWNWARD: the settlement under the load (the lightly damped soft layer of the case
  // then rings at about c_S/4h ≈ 17 Hz). With the soil's z-down sign the same check fails. A
  // force history with a non-uniform time step is bad input (exit 2, file:line named).
  const fs::path dir = test::temporary_folder("cli_halfspace_time");
  write_text(dir / "case.toml", halfspace_case_with_force_history());
  std::string force = "time_s,force_n\n";
  const double dt = 1e-3, duration = 0.02;
  for (int i = 0; i <= 200; ++i) {
    const double t = i * dt;
    const double f = t <= duration ? 1e4 * std::pow(std::sin(std::numbers::pi * t / duration), 2) : 0.0;
    force += fmt::format("{:.6f},{:.10g}\n", t, f);
  }
  write_text(dir / "force.csv", force);
  const RunResult r =
      run("halfspace " + quoted(dir / "case.toml") + " --time --out " + quoted(dir / "run"), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  std::istringstream csv(read_text(dir / "run" / "receivers.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s,R4_vx_m_per_s,R4_vy_m_per_s,R4_vz_m_per_s,"
            "R8_vx_m_per_s,R8_vy_m_per_s,R8_vz_m_per_s,R12_vx_m_per_s,R12_vy_m_per_s,R12_vz_m_per_s");
  double uz_up = 0.0, lowest = 0.0, highest = 0.0, peak = 0.0, last = 0.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    const auto fields = split_csv(line);
    ASSERT_EQ(fields.size(), 13u);
    uz_up += std::stod(fields[3]) * dt;
    peak = std::max(peak, std::abs(std::stod(fields[9])));  // R8_vz
    last = std::abs(std::stod(fields[9]));
    if (std::stod(fields[0]) < 0.026) {
      lowest = std::min(lowest, uz_up);
      highest = std::max(highest, uz_up);
    }
    ++rows;
  }
  // The output runs on after the 0.2 s record until the waves have passed R8 (the force is zero
  // after its last sample): more rows than force samples, and R8 at rest at the end.
  EXPECT_GT(rows, 201);
  EXPECT_LT(last, 1e-2 * peak);
  EXPECT_LT(lowest, 0.0);
  EXPECT_GT(-lowest, 5.0 * highest) << "the settlement under a downward load points down (z up)";

  // A band limit below the pulse's content is reported (it rings at the band limit).
  write_text(dir / "low.toml", with_halfspace_key(halfspace_case_with_force_history(), "fmax_hz", "20.0"));
  const RunResult low =
      run("halfspace " + quoted(dir / "low.toml") + " --time --out " + quoted(dir / "low"), dir);
  ASSERT_EQ(low.exit_code, kSuccess) << low.err;
  EXPECT_THAT(low.out + low.err, HasSubstr("above halfspace.fmax_hz = 20 Hz"));
  EXPECT_THAT(r.out + r.err, Not(HasSubstr("above halfspace.fmax_hz")));

  // Bad input: a non-uniform time step names the file and the line.
  write_text(dir / "force.csv", "time_s,force_n\n0,0\n0.001,1\n0.003,2\n0.004,0\n");
  const RunResult bad =
      run("halfspace " + quoted(dir / "case.toml") + " --time --out " + quoted(dir / "run"), dir);
  EXPECT_EQ(bad.exit_code, kBadInput);
  EXPECT_THAT(bad.err, AllOf(HasSubstr("force.csv:4"), HasSubstr("uniformly spaced")));
}

TEST(Cli, HalfspaceLoadsReadsATrackRunAndNamesAMissingSleeperColumn) {
  // --loads DIR: sleepers.csv and sleeper_forces.csv of `railvib track` (here two sleepers with
  // a preload and a smooth bump). The output covers the record (preloaded loads: what follows
  // it is unknown), starts at rest (the loads are taken relative to their first sample), and a
  // force file without the column of a listed sleeper is bad input naming the column.
  const fs::path dir = test::temporary_folder("cli_halfspace_loads");
  write_text(dir / "case.toml", with_halfspace_key(short_halfspace_case(), "fmax_hz", "100.0"));
  fs::create_directories(dir / "track");
  write_text(dir / "track" / "sleepers.csv", "index,x_m\n0,-0.3\n1,0.3\n");
  std::string forces = "time_s,s000_n,s001_n\n";
  for (int i = 0; i <= 300; ++i) {
    const double t = i * 1e-3, bump = std::exp(-std::pow((t - 0.1) / 0.01, 2));
    forces += fmt::format("{:.6f},{:.10g},{:.10g}\n", t, 20000.0 + 5000.0 * bump, 18000.0 + 4000.0 * bump);
  }
  write_text(dir / "track" / "sleeper_forces.csv", forces);
  const RunResult r = run("halfspace " + quoted(dir / "case.toml") + " --loads " + quoted(dir / "track") +
                              " --out " + quoted(dir / "run"),
                          dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  std::istringstream csv(read_text(dir / "run" / "receivers.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  double first = 0.0, peak = 0.0;
  while (std::getline(csv, line)) {
    const double vz = std::stod(split_csv(line)[3]);
    if (rows == 0) first = std::abs(vz);
    peak = std::max(peak, std::abs(vz));
    ++rows;
  }
  EXPECT_EQ(rows, 301);
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(first, 1e-3 * peak) << "the 20 kN preload must not start a transient";

  write_text(dir / "track" / "sleeper_forces.csv", "time_s,s000_n\n0,1\n0.001,2\n");
  const RunResult bad = run("halfspace " + quoted(dir / "case.toml") + " --loads " + quoted(dir / "track") +
                                " --out " + quoted(dir / "run"),
                            dir);
  EXPECT_EQ(bad.exit_code, kBadInput);
  EXPECT_THAT(bad.err, AllOf(HasSubstr("sleeper_forces.csv"), HasSubstr("s001_n")));
}

TEST(Cli, SoilRunsTheFeModelOnTrackLoadsAndChecksItsBox) {
  // `railvib soil CASE --loads DIR`: a coarse [soil_fe] box (20 Hz, 4 elements per wavelength)
  // under two sleepers; receivers.csv has the contract's columns and one row per load sample,
  // starts near rest, and moves; summary.json reports the mesh and the time step. A receiver
  // outside the box, or at y < 0 with the default symmetric_y, is bad input (exit 2) naming the
  // key to change.
  const fs::path dir = test::temporary_folder("cli_soil");
  const std::string fe_block =
      "\n[soil_fe]\ngeometry = \"box\"\nfmax_hz = 20.0\nelements_per_wavelength = 4.0\nhalf_length_m = "
      "10.0\nhalf_width_m = 14.0\n"
      "depth_m = 6.0\n";
  write_text(dir / "case.toml", shipped_case() + fe_block);
  fs::create_directories(dir / "track");
  write_text(dir / "track" / "sleepers.csv", "index,x_m\n0,-0.3\n1,0.3\n");
  std::string forces = "time_s,s000_n,s001_n\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 1e-3, bump = std::exp(-std::pow((t - 0.05) / 0.01, 2));
    forces += fmt::format("{:.6f},{:.10g},{:.10g}\n", t, 20000.0 + 5000.0 * bump, 18000.0 + 4000.0 * bump);
  }
  write_text(dir / "track" / "sleeper_forces.csv", forces);
  const RunResult r = run("-q soil " + quoted(dir / "case.toml") + " --loads " + quoted(dir / "track") +
                              " --out " + quoted(dir / "run"),
                          dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(entries(dir / "run"), ElementsAre("receivers.csv", "receivers_acceleration.csv",
                                                "receivers_displacement.csv", "summary.json"));
  EXPECT_THAT(read_text(dir / "run" / "receivers_displacement.csv"),
              StartsWith("time_s,R2_ux_m,R2_uy_m,R2_uz_m,"));
  EXPECT_THAT(read_text(dir / "run" / "receivers_acceleration.csv"),
              StartsWith("time_s,R2_ax_m_per_s2,R2_ay_m_per_s2,R2_az_m_per_s2,"));
  std::istringstream csv(read_text(dir / "run" / "receivers.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "time_s,R2_vx_m_per_s,R2_vy_m_per_s,R2_vz_m_per_s,R4_vx_m_per_s,R4_vy_m_per_s,R4_vz_m_per_s,"
            "R8_vx_m_per_s,R8_vy_m_per_s,R8_vz_m_per_s,R12_vx_m_per_s,R12_vy_m_per_s,R12_vz_m_per_s");
  int rows = 0;
  double first = 1.0, peak = 0.0;
  while (std::getline(csv, line)) {
    const double vz = std::stod(split_csv(line)[3]);
    if (rows == 0) first = std::abs(vz);
    peak = std::max(peak, std::abs(vz));
    ++rows;
  }
  EXPECT_EQ(rows, 201);
  EXPECT_GT(peak, 0.0);
  // Near rest at t = 0, not exactly at it: the 20 ms bump has content above the load filter's
  // 25 Hz, so the zero-phase filter rings before it, and the FE applies that precursor from before
  // t = 0 (soil::band_limited_loads). Measured 0.5 % of the peak; 1 % allowed.
  EXPECT_LT(first, 1e-2 * peak);
  // The displacement file is the motion whose rate the velocity file holds: the central
  // difference of u on the 1 ms samples equals v to 25 % of the peak. (This coarse mesh steps at
  // Δt = 3 ms, longer than the sampling: u is interpolated between whole steps and v between
  // half steps, so they differ by about a Δt ≈ 20 % of the peak velocity; a sign error or a
  // wrong column would miss by 100 %.)
  {
    std::istringstream v_csv(read_text(dir / "run" / "receivers.csv"));
    std::istringstream u_csv(read_text(dir / "run" / "receivers_displacement.csv"));
    std::string v_line, u_line;
    std::getline(v_csv, v_line);
    std::getline(u_csv, u_line);
    std::vector<double> v, u;
    while (std::getline(v_csv, v_line) && std::getline(u_csv, u_line)) {
      v.push_back(std::stod(split_csv(v_line)[3]));
      u.push_back(std::stod(split_csv(u_line)[3]));
    }
    double worst = 0.0, largest = 0.0;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      worst = std::max(worst, std::abs((u[i + 1] - u[i - 1]) / 2e-3 - v[i]));
      largest = std::max(largest, std::abs(v[i]));
    }
    EXPECT_GT(largest, 0.0);
    EXPECT_LT(worst, 0.25 * largest);
  }
  const std::string summary = read_text(dir / "run" / "summary.json");
  EXPECT_THAT(summary, AllOf(HasSubstr("\"elements\""), HasSubstr("\"time_step_s\""), HasSubstr("\"steps\""),
                             HasSubstr("\"rayleigh_damping_per_layer\"")));

  // Surface snapshots every 0.1 s over the 0.2 s record: three VTU files and their collection.
  write_text(dir / "snap.toml", shipped_case() + fe_block + "snapshot_interval_s = 0.1\n");
  const RunResult snap = run("-q soil " + quoted(dir / "snap.toml") + " --loads " + quoted(dir / "track") +
                                 " --out " + quoted(dir / "snap"),
                             dir);
  ASSERT_EQ(snap.exit_code, kSuccess) << snap.err;
  EXPECT_THAT(
      entries(dir / "snap"),
      ElementsAre("receivers.csv", "receivers_acceleration.csv", "receivers_displacement.csv", "summary.json",
                  "surface.pvd", "surface_00000.vtu", "surface_00001.vtu", "surface_00002.vtu"));
  EXPECT_THAT(read_text(dir / "snap" / "surface.pvd"),
              AllOf(HasSubstr("file=\"surface_00002.vtu\""), HasSubstr("<Collection>")));
  EXPECT_THAT(read_text(dir / "snap" / "surface_00001.vtu"),
              AllOf(HasSubstr("UnstructuredGrid"), HasSubstr("Name=\"velocity_m_per_s\""),
                    HasSubstr("Name=\"connectivity\"")));

  write_text(dir / "small.toml", with_key(shipped_case() + fe_block, "half_width_m", "5.0"));
  const RunResult outside = run("soil " + quoted(dir / "small.toml") + " --loads " + quoted(dir / "track") +
                                    " --out " + quoted(dir / "run"),
                                dir);
  EXPECT_EQ(outside.exit_code, kBadInput);
  EXPECT_THAT(outside.err, AllOf(HasSubstr("R8"), HasSubstr("half_width_m")));
  EXPECT_TRUE(read_text(dir / "run" / "summary.json") == summary)
      << "a failed run must not touch earlier results";
}

TEST(Cli, SoilRunsValidationLoadsOnTheHalfSphereAndOnAGmshMesh) {
  // `railvib soil CASE --time`: the [halfspace] circle at the origin with a Hann pulse from rest,
  // on a coarse half-sphere (20 Hz, 4 elements per wavelength, R = 22 m), with a buried receiver
  // and volume snapshots. The surface receiver at 2 m moves before the one at 8 m (the pulse
  // travels outwards), and the buried one moves too. Then geometry = "file" on the Gmsh test
  // mesh. Neither --loads nor --time, or a receiver outside the file's mesh: bad input.
  const fs::path dir = test::temporary_folder("cli_soil_time");
  std::string pulse = "time_s,force_n\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 1e-3;
    pulse += fmt::format("{:.6f},{:.10g}\n", t,
                         t < 0.03 ? 1e4 * std::pow(std::sin(std::numbers::pi * t / 0.03), 2) : 0.0);
  }
  write_text(dir / "pulse.csv", pulse);
  const std::string buried = "\n[[receivers]]\nname = \"D3\"\nx_m = 0.0\ny_m = 2.0\nz_m = -3.0\n";
  const std::string fe_block =
      "\n[soil_fe]\nfmax_hz = 20.0\nelements_per_wavelength = 4.0\nradius_m = 22.0\nsnapshot_interval_s = "
      "0.1\nvolume_snapshots = true\n";
  write_text(
      dir / "case.toml",
      with_key(shipped_case(), "load_radius_m", "0.5\nforce_history = \"pulse.csv\"") + buried + fe_block);
  const RunResult r =
      run("-q soil " + quoted(dir / "case.toml") + " --time --out " + quoted(dir / "run"), dir);
  ASSERT_EQ(r.exit_code, kSuccess) << r.err;
  EXPECT_THAT(
      entries(dir / "run"),
      ElementsAre("receivers.csv", "receivers_acceleration.csv", "receivers_displacement.csv", "summary.json",
                  "surface.pvd", "surface_00000.vtu", "surface_00001.vtu", "surface_00002.vtu", "volume.pvd",
                  "volume_00000.vtu", "volume_00001.vtu", "volume_00002.vtu"));
  EXPECT_THAT(read_text(dir / "run" / "summary.json"), HasSubstr("\"geometry\": \"hemisphere\""));
  EXPECT_THAT(read_text(dir / "run" / "volume_00001.vtu"),
              AllOf(HasSubstr("UnstructuredGrid"), HasSubstr("Name=\"displacement_m\"")));
  const CsvTable csv =
      read_csv(dir / "run" / "receivers.csv", {"time_s", "R2_vz_m_per_s", "R8_vz_m_per_s", "D3_vz_m_per_s"});
  EXPECT_EQ(csv.header.size(), 1 + 3 * 5u)
      << "time and three components of the four shipped receivers and D3";
  const std::vector<double>& times = csv.column("time_s");
  const std::vector<std::vector<double>> vz{csv.column("R2_vz_m_per_s"), csv.column("R8_vz_m_per_s"),
                                            csv.column("D3_vz_m_per_s")};
  auto arrival = [&](const std::vector<double>& v) {
    double peak = 0.0;
    for (double x : v) peak = std::max(peak, std::abs(x));
    EXPECT_GT(peak, 0.0);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::abs(v[i]) >= 0.1 * peak) return times[i];
    return std::numeric_limits<double>::infinity();
  };
  EXPECT_LT(arrival(vz[0]), arrival(vz[1]));
  EXPECT_LT(arrival(vz[2]), 0.2);

  // A Gmsh mesh of the user's: the 2 × 1 × 2 m test block of 1 m over the halfspace.
  fs::copy_file(test::source_dir() / "tests" / "soil" / "data" / "two_layer_box.msh", dir / "block.msh");
  const std::string file_case = with_key(with_key(shipped_case(), "thickness_m", "1.0"), "load_radius_m",
                                         "0.2\nforce_history = \"pulse.csv\"");
  const std::string file_receiver = "\n[[receivers]]\nname = \"B\"\nx_m = 0.5\ny_m = 0.25\nz_m = -0.5\n";
  const std::string file_block =
      "\n[soil_fe]\ngeometry = \"file\"\nmesh_file = \"block.msh\"\nsymmetric_y = false\nfmax_hz = 20.0\n";
  // The shipped receivers at 2 and 8 m lie outside the block.
  write_text(dir / "outside.toml", file_case + file_receiver + file_block);
  const RunResult outside =
      run("soil " + quoted(dir / "outside.toml") + " --time --out " + quoted(dir / "file"), dir);
  EXPECT_EQ(outside.exit_code, kBadInput);
  EXPECT_THAT(outside.err, AllOf(HasSubstr("R2"), HasSubstr("outside the FE mesh")));
  std::string only_block = file_case;
  only_block = only_block.substr(0, only_block.find("[[receivers]]")) +
               only_block.substr(only_block.find("[halfspace]"));
  write_text(dir / "file.toml", only_block + file_receiver + file_block);
  const RunResult file =
      run("-q soil " + quoted(dir / "file.toml") + " --time --out " + quoted(dir / "file"), dir);
  ASSERT_EQ(file.exit_code, kSuccess) << file.err;
  EXPECT_THAT(read_text(dir / "file" / "summary.json"),
              AllOf(HasSubstr("\"geometry\": \"file\""), HasSubstr("\"elements\": 4")));

  const RunResult neither = run("soil " + quoted(dir / "case.toml") + " --out " + quoted(dir / "x"), dir);
  EXPECT_EQ(neither.exit_code, kBadInput);
  EXPECT_THAT(neither.err, AllOf(HasSubstr("--loads"), HasSubstr("--time")));

  // Keys of another geometry, volume snapshots without their instants, and a load the half
  // model cannot represent (a rectangle turned by 45° about y = 0): bad input naming the key.
  auto bad_soil = [&](const std::string& name, const std::string& text) {
    write_text(dir / name, text);
    return run("soil " + quoted(dir / name) + " --time --out " + quoted(dir / "x"), dir);
  };
  const std::string pulse_case =
      with_key(shipped_case(), "load_radius_m", "0.5\nforce_history = \"pulse.csv\"") + buried;
  const RunResult box_key = bad_soil("box_key.toml", pulse_case + "\n[soil_fe]\nhalf_length_m = 10.0\n");
  EXPECT_EQ(box_key.exit_code, kBadInput);
  EXPECT_THAT(box_key.err, AllOf(HasSubstr("soil_fe.half_length_m"), HasSubstr("geometry = \"hemisphere\"")));
  const RunResult volume = bad_soil("volume.toml", pulse_case + "\n[soil_fe]\nvolume_snapshots = true\n");
  EXPECT_EQ(volume.exit_code, kBadInput);
  EXPECT_THAT(volume.err, AllOf(HasSubstr("soil_fe.volume_snapshots"), HasSubstr("snapshot_interval_s")));
  std::string turned = with_key(with_key(shipped_case(), "load", "\"rectangle\""), "load_radius_m",
                                "0\nforce_history = \"pulse.csv\"\nload_length_m = 2.5\nload_width_m = "
                                "0.25\nload_angle_deg = 45");
  turned.erase(turned.find("load_radius_m = 0\n"), std::string("load_radius_m = 0\n").size());
  const RunResult asymmetric =
      bad_soil("turned.toml",
               turned + "\n[soil_fe]\nfmax_hz = 20.0\nelements_per_wavelength = 4.0\nradius_m = 22.0\n");
  EXPECT_EQ(asymmetric.exit_code, kBadInput);
  EXPECT_THAT(asymmetric.err, AllOf(HasSubstr("not symmetric about y = 0"), HasSubstr("symmetric_y")));
}

}  // namespace
}  // namespace railvib

namespace railvib {
namespace {

using namespace cli_test;  // NOLINT(google-build-using-namespace): the test helpers
using ::testing::AllOf;
using ::testing::HasSubstr;

/// A case with the paper's validation soil and a [domain_size] block of one frequency.
std::string domain_size_case(const std::string& extra_key) {
  return "[[soil.layers]]\nyoungs_modulus_pa = 250e6\npoisson_ratio = 0.3\ndensity_kg_per_m3 = 1500\n"
         "damping_ratio = 0.0002\n\n[domain_size]\nfmin_hz = 40\nfmax_hz = 40\ntime_domain = false\n" +
         extra_key;
}

TEST(Cli, ValidateDomainSizeWritesItsTablesAndABadKeyLeavesThemIntact) {
  const fs::path dir = test::temporary_folder("cli_validate");
  write_text(dir / "study.toml", domain_size_case(""));
  const fs::path out = dir / "run";
  const RunResult ok =
      run("validate --case domain-size " + quoted(dir / "study.toml") + " --out " + quoted(out), dir);
  ASSERT_EQ(ok.exit_code, kSuccess) << ok.err;
  EXPECT_THAT(ok.out, AllOf(HasSubstr("matched_layer"), HasSubstr("the paper's claim"),
                            HasSubstr("Time domain not run")));
  const fs::path study = out / "domain_size";
  for (const char* f : {"domain_size.json", "table_frequency.csv", "frequency_dashpots.csv",
                        "frequency_infinite_elements.csv", "frequency_matched_layer.csv"})
    EXPECT_TRUE(fs::exists(study / f)) << f;
  const CsvTable rows = read_csv(study / "frequency_matched_layer.csv", {"frequency_hz", "magnitude_ratio"});
  EXPECT_GT(rows.row_count(), 0u);
  for (double ratio : rows.column("magnitude_ratio")) EXPECT_NEAR(ratio, 1.0, 0.05);
  const std::string json = read_text(study / "domain_size.json");

  // A misspelt key of [domain_size] is named with its file and line; the earlier tables stay.
  write_text(dir / "bad.toml", domain_size_case("elements_per_wavelength = 12\n"));
  const RunResult bad =
      run("validate --case domain-size " + quoted(dir / "bad.toml") + " --out " + quoted(out), dir);
  EXPECT_EQ(bad.exit_code, kBadInput);
  EXPECT_THAT(bad.err, AllOf(HasSubstr("bad.toml"), HasSubstr("domain_size.elements_per_wavelength")));
  write_text(dir / "coarse.toml", domain_size_case("elements_per_rayleigh_wavelength = 1\n"));
  const RunResult coarse =
      run("validate --case domain-size " + quoted(dir / "coarse.toml") + " --out " + quoted(out), dir);
  EXPECT_EQ(coarse.exit_code, kBadInput);
  EXPECT_THAT(coarse.err, AllOf(HasSubstr("elements_per_rayleigh_wavelength"), HasSubstr(">= 2")));
  EXPECT_EQ(read_text(study / "domain_size.json"), json);
  // An unknown study is bad usage.
  EXPECT_EQ(run("validate --case no-such-study --out " + quoted(out), dir).exit_code, kBadInput);
}

TEST(Cli, SynthesizeReadsOnlyTheBlocksOfWhatItSynthesizes) {
  // datasets/synthetic/soil_site.toml holds a soil and no vehicle: `synthesize soil` runs on it,
  // `synthesize track` needs the vehicle (the control).
  const fs::path dir = test::temporary_folder("cli_synthesize_blocks");
  const std::string site = quoted(fs::path(RAILVIB_SOURCE_DIR) / "datasets" / "synthetic" / "soil_site.toml");
  const RunResult soil = run("-q synthesize soil " + site + " --out " + quoted(dir / "soil"), dir);
  EXPECT_EQ(soil.exit_code, kSuccess) << soil.err;
  EXPECT_TRUE(fs::exists(dir / "soil" / "ppv.csv"));
  const RunResult track = run("-q synthesize track " + site + " --out " + quoted(dir / "track"), dir);
  EXPECT_EQ(track.exit_code, kBadInput);
  EXPECT_THAT(track.err, HasSubstr("[vehicle]"));
}

}  // namespace
}  // namespace railvib
