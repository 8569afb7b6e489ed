// CSV reading and staged writing (railvib/common/csv.hpp): valid files with comments are read;
// every bad file gives an error naming the file, the line, the column and the value; a write
// that is not committed, or that fails, leaves the earlier file intact and no temporary behind.
#include "railvib/common/csv.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

/// Writes `text` to `path` as is.
void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The whole content of `path`.
std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// The names of the entries of `dir`, sorted.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The InvalidInput message of reading `text` as a CSV file with `required` columns; a failed
/// test when it reads without error.
std::string csv_error(const std::string& test_name, const std::string& text,
                      const std::vector<std::string>& required = {}) {
  const fs::path path = test::temporary_folder(test_name) / "data.csv";
  write_text(path, text);
  try {
    (void)read_csv(path, required);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

/// The path `data.csv` of the folder csv_error writes to, as it appears in messages.
std::string csv_path(const std::string& test_name) {
  return (fs::temp_directory_path() / ("railvib_test_" + test_name) / "data.csv").string();
}

TEST(ReadCsv, ReadsAValidFileWithCommentsAndBlankLines) {
  const fs::path path = test::temporary_folder("csv_valid") / "profile.csv";
  write_text(path,
             "# a measured rail profile\n"
             "\n"
             "x_m, height_m\n"
             "# the dip\n"
             "0.0, 0\n"
             "  0.5 ,-1.5e-4\r\n"
             "\n"
             "1.0,2E-3\n");
  const CsvTable table = read_csv(path, {"x_m", "height_m"});
  EXPECT_EQ(table.source, path.string());
  EXPECT_THAT(table.header, ElementsAre("x_m", "height_m"));
  ASSERT_EQ(table.row_count(), 3u);
  EXPECT_THAT(table.lines, ElementsAre(5u, 6u, 8u));
  EXPECT_THAT(table.column("x_m"), ElementsAre(0.0, 0.5, 1.0));
  EXPECT_THAT(table.column("height_m"), ElementsAre(0.0, -1.5e-4, 2e-3));
}

TEST(ReadCsv, HeaderOnlyGivesNoRows) {
  const fs::path path = test::temporary_folder("csv_header_only") / "data.csv";
  write_text(path, "time_s,force_n\n");
  const CsvTable table = read_csv(path, {"time_s"});
  EXPECT_EQ(table.row_count(), 0u);
  EXPECT_TRUE(table.column("force_n").empty());
}

TEST(ReadCsv, NonNumericValueNamesFileLineColumnAndValue) {
  const std::string message = csv_error("csv_text", "a,b\n1,2\n3,abc\n");
  EXPECT_THAT(message, HasSubstr(csv_path("csv_text") + ":3: column 'b' = \"abc\": must be a "
                                                        "number"));
  EXPECT_THAT(csv_error("csv_trailing", "a,b\n1,2.5x\n"),
              HasSubstr(csv_path("csv_trailing") + ":2: column 'b' = \"2.5x\": must be a number"));
  EXPECT_THAT(csv_error("csv_empty_field", "a,b\n1,\n"),
              HasSubstr(csv_path("csv_empty_field") + ":2: column 'b' = \"\": must be a number"));
}

TEST(ReadCsv, NonFiniteValueNamesFileLineColumnAndValue) {
  EXPECT_THAT(csv_error("csv_nan", "a,b\n1,2\nnan,4\n"),
              HasSubstr(csv_path("csv_nan") + ":3: column 'a' = nan: must be finite"));
  EXPECT_THAT(csv_error("csv_inf", "# c\na,b\n1,inf\n"),
              HasSubstr(csv_path("csv_inf") + ":3: column 'b' = inf: must be finite"));
  EXPECT_THAT(csv_error("csv_minus_inf", "a,b\n-inf,1\n"),
              HasSubstr(csv_path("csv_minus_inf") + ":2: column 'a' = -inf: must be finite"));
}

TEST(ReadCsv, WrongFieldCountNamesFileAndLine) {
  EXPECT_THAT(csv_error("csv_too_many", "a,b\n1,2\n3,4,5\n"),
              HasSubstr(csv_path("csv_too_many") + ":3: 3 fields, the header has 2 columns"));
  EXPECT_THAT(csv_error("csv_too_few", "a,b,c\n1,2\n"),
              HasSubstr(csv_path("csv_too_few") + ":2: 2 fields, the header has 3 columns"));
}

TEST(ReadCsv, MissingColumnNamesFileColumnAndHeader) {
  EXPECT_THAT(
      csv_error("csv_missing_column", "x_m,z_m\n0,0\n", {"x_m", "height_m"}),
      HasSubstr(csv_path("csv_missing_column") + ": no column 'height_m' (the header has: x_m, z_m)"));
}

TEST(ReadCsv, EmptyFileIsAnError) {
  EXPECT_THAT(csv_error("csv_empty", ""), HasSubstr(csv_path("csv_empty") + ": empty file, no header"));
  EXPECT_THAT(csv_error("csv_comments_only", "# nothing\n\n# here\n"),
              HasSubstr(csv_path("csv_comments_only") + ": empty file, no header"));
}

TEST(ReadCsv, MissingFileIsAnError) {
  const fs::path path = test::temporary_folder("csv_missing_file") / "absent.csv";
  try {
    (void)read_csv(path, {});
    FAIL() << "no error for a missing file";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(path.string() + ": cannot open the CSV file"));
  }
}

TEST(WriteCsv, WritesHeaderAndRowsThatReadBackExactly) {
  // The shortest text of each double that reads back to it (a stage reading another's file sees
  // the values held in memory); a control: ten significant digits would not.
  const std::vector<double> t{0.0, 1.0e-4, 2.0e-4};
  const std::vector<double> f{1.0 / 3.0, -123456.789012345, 6.02214076e23};
  std::ostringstream out;
  write_csv(out, {"time_s", "force_n"}, {&t, &f});
  EXPECT_EQ(out.str(),
            "time_s,force_n\n0,0.3333333333333333\n0.0001,-123456.789012345\n0.0002,6.02214076e+23\n");

  const fs::path path = test::temporary_folder("csv_round_trip") / "forces.csv";
  write_text(path, out.str());
  const CsvTable table = read_csv(path, {"time_s", "force_n"});
  ASSERT_EQ(table.row_count(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(table.column("force_n")[i], f[i]);
    EXPECT_EQ(table.column("time_s")[i], t[i]);
  }
  EXPECT_NE(std::stod(fmt::format("{:.10g}", f[0])), f[0]);
}

TEST(StagedOutput, CommitReplacesTheEarlierFiles) {
  const fs::path dir = test::temporary_folder("staged_commit");
  write_text(dir / "a.csv", "old a\n");
  {
    StagedOutput out(dir);
    out.add("a.csv", [](std::ostream& o) { o << "new a\n"; });
    out.add("b.json", [](std::ostream& o) { o << "{}\n"; });
    // Until commit, the earlier file is untouched and the new ones are not visible.
    EXPECT_EQ(read_text(dir / "a.csv"), "old a\n");
    EXPECT_FALSE(fs::exists(dir / "b.json"));
    out.commit();
  }
  EXPECT_EQ(read_text(dir / "a.csv"), "new a\n");
  EXPECT_EQ(read_text(dir / "b.json"), "{}\n");
  EXPECT_THAT(entries(dir), ElementsAre("a.csv", "b.json"));  // no temporary left
}

TEST(StagedOutput, UncommittedOutputLeavesTheEarlierFileAndRemovesItsTemporaries) {
  const fs::path dir = test::temporary_folder("staged_uncommitted");
  write_text(dir / "a.csv", "old a\n");
  {
    StagedOutput out(dir);
    out.add("a.csv", [](std::ostream& o) { o << "new a\n"; });
    out.add("b.csv", [](std::ostream& o) { o << "new b\n"; });
    EXPECT_EQ(entries(dir).size(), 3u);  // the earlier file and two temporaries
  }
  EXPECT_EQ(read_text(dir / "a.csv"), "old a\n");
  EXPECT_THAT(entries(dir), ElementsAre("a.csv"));
}

TEST(StagedOutput, FailingWriteLeavesTheEarlierFileAndRemovesItsTemporaries) {
  const fs::path dir = test::temporary_folder("staged_failing");
  write_text(dir / "a.csv", "old a\n");
  write_text(dir / "b.csv", "old b\n");
  {
    StagedOutput out(dir);
    out.add("a.csv", [](std::ostream& o) { o << "new a\n"; });
    EXPECT_THROW(out.add("b.csv",
                         [](std::ostream& o) {
                           o << "half of new b";
                           throw std::runtime_error("the writer failed");
                         }),
                 std::runtime_error);
  }
  EXPECT_EQ(read_text(dir / "a.csv"), "old a\n");
  EXPECT_EQ(read_text(dir / "b.csv"), "old b\n");
  EXPECT_THAT(entries(dir), ElementsAre("a.csv", "b.csv"));
}

TEST(WriteFileAtomically, ReplacesOnSuccessAndKeepsTheEarlierFileOnFailure) {
  const fs::path dir = test::temporary_folder("atomic_write");
  const fs::path path = dir / "receptance.csv";
  write_file_atomically(path, [](std::ostream& o) { o << "first\n"; });
  EXPECT_EQ(read_text(path), "first\n");
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& o) {
                                       o << "partial";
                                       throw std::runtime_error("the writer failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(path), "first\n");
  EXPECT_THAT(entries(dir), ElementsAre("receptance.csv"));
  write_file_atomically(path, [](std::ostream& o) { o << "second\n"; });
  EXPECT_EQ(read_text(path), "second\n");
  EXPECT_THAT(entries(dir), ElementsAre("receptance.csv"));
}

TEST(WriteFileAtomically, CreatesTheMissingFolder) {
  const fs::path dir = test::temporary_folder("atomic_write_folder");
  const fs::path path = dir / "sub" / "out.csv";
  write_file_atomically(path, [](std::ostream& o) { o << "x\n"; });
  EXPECT_EQ(read_text(path), "x\n");
}

}  // namespace
}  // namespace railvib
