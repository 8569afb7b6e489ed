// Case-file reading (railvib/common/case_reader.hpp): every kind of bad input gives an error that
// names the file, the line, the full key, the offending value and the rule, and all problems of
// one file are reported together. The rules are exercised through a small block reader written
// with the CaseTable API, as the real block readers are.
#include "railvib/common/case_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

/// The file name the test documents are given in messages.
constexpr const char* kSource = "case.toml";

/// The values of the sample block; the rules are those of [track] and of a soil layer.
struct SampleCase {
  std::string title;
  std::int64_t sleeper_count = 0;
  double sleeper_spacing_m = 0.0;
  double poisson_ratio = 0.0;
  double damping_ratio = 0.0;
  bool quasi_static_start = false;
  std::string law;
  std::vector<double> layer_density_kg_per_m3;
};

/// Reads [track] (required) and [[layers]] (optional) the way the block readers do.
SampleCase read_sample(CaseDocument& document) {
  SampleCase c;
  CaseTable root = document.root();
  c.title = root.optional_string("title").value_or("");
  CaseTable track = root.required_table("track");
  c.sleeper_count = track.required_integer("sleeper_count", 5, 100000);
  c.sleeper_spacing_m = track.required_number("sleeper_spacing_m", Bounds::left_open(0.0, 5.0));
  c.poisson_ratio = track.number("poisson_ratio", 0.3, {0.0, 0.5, true, false});
  c.damping_ratio = track.number("damping_ratio", 0.0, Bounds::open(0.0, 1.0));
  c.quasi_static_start = track.boolean("quasi_static_start", true);
  c.law = track.choice("law", "linear", {"linear", "hertz"});
  track.skip("reserved_for_another_reader");
  track.reject_unknown_keys();
  for (CaseTable& layer : root.tables("layers")) {
    c.layer_density_kg_per_m3.push_back(layer.required_number("density_kg_per_m3", Bounds::positive()));
    layer.reject_unknown_keys();
  }
  root.reject_unknown_keys();
  return c;
}

/// A valid document; line numbers in the tests below refer to this layout.
constexpr std::string_view kValidCase = R"(title = "sample"
[track]
sleeper_count = 100
sleeper_spacing_m = 0.6
poisson_ratio = 0.25
damping_ratio = 0.1
quasi_static_start = false
law = "hertz"
[[layers]]
density_kg_per_m3 = 1600.0
[[layers]]
density_kg_per_m3 = 3500
)";

/// The error text of reading `text` with read_sample; a failed test when it reads without error.
std::string errors_of(std::string_view text) {
  CaseDocument document = CaseDocument::parse_string(text, kSource);
  (void)read_sample(document);
  try {
    document.throw_if_errors();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

/// The number of errors recorded when reading `text`.
std::size_t error_count(std::string_view text) {
  CaseDocument document = CaseDocument::parse_string(text, kSource);
  (void)read_sample(document);
  return document.errors().size();
}

/// `kValidCase` with its line `old_line` replaced by `new_line` (which may be empty or several
/// lines); a failed test when `old_line` is not in it.
std::string with_line(std::string_view old_line, std::string_view new_line) {
  std::string text(kValidCase);
  const std::string needle = std::string(old_line) + "\n";
  const auto at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "line not found: " << old_line;
    return text;
  }
  const std::string replacement = new_line.empty() ? "" : std::string(new_line) + "\n";
  return text.replace(at, needle.size(), replacement);
}

TEST(CaseReader, ValidDocumentReadsEveryValueWithoutError) {
  CaseDocument document = CaseDocument::parse_string(kValidCase, kSource);
  const SampleCase c = read_sample(document);
  EXPECT_TRUE(document.errors().empty());
  EXPECT_NO_THROW(document.throw_if_errors());
  EXPECT_EQ(c.title, "sample");
  EXPECT_EQ(c.sleeper_count, 100);
  EXPECT_DOUBLE_EQ(c.sleeper_spacing_m, 0.6);
  EXPECT_DOUBLE_EQ(c.poisson_ratio, 0.25);
  EXPECT_DOUBLE_EQ(c.damping_ratio, 0.1);
  EXPECT_FALSE(c.quasi_static_start);
  EXPECT_EQ(c.law, "hertz");
  ASSERT_EQ(c.layer_density_kg_per_m3.size(), 2u);
  EXPECT_DOUBLE_EQ(c.layer_density_kg_per_m3[0], 1600.0);
  EXPECT_DOUBLE_EQ(c.layer_density_kg_per_m3[1], 3500.0);  // a TOML integer is a number
}

TEST(CaseReader, OptionalKeysTakeTheirDefaults) {
  const std::string text = "[track]\nsleeper_count = 5\nsleeper_spacing_m = 5\n";
  CaseDocument document = CaseDocument::parse_string(text, kSource);
  const SampleCase c = read_sample(document);
  EXPECT_TRUE(document.errors().empty());
  EXPECT_DOUBLE_EQ(c.poisson_ratio, 0.3);
  EXPECT_DOUBLE_EQ(c.damping_ratio, 0.0);
  EXPECT_TRUE(c.quasi_static_start);
  EXPECT_EQ(c.law, "linear");
  EXPECT_TRUE(c.layer_density_kg_per_m3.empty());
}

TEST(CaseReader, UnknownKeyNamesFileLineKeyAndSuggestsANearMiss) {
  const std::string message = errors_of(with_line("sleeper_count = 100", "sleeper_cont = 100"));
  EXPECT_THAT(message, HasSubstr("case.toml:3: unknown key 'track.sleeper_cont'; did you mean "
                                 "'sleeper_count'?"));
  // The misspelt key leaves the real one missing: reported as well, on the [track] line.
  EXPECT_THAT(message, HasSubstr("case.toml:2: missing required key 'track.sleeper_count'"));
}

TEST(CaseReader, UnknownKeyFarFromEveryKnownKeyHasNoHint) {
  const std::string message = errors_of(with_line("law = \"hertz\"", "law = \"hertz\"\ncolour = 3"));
  EXPECT_THAT(message, HasSubstr("case.toml:9: unknown key 'track.colour'"));
  EXPECT_THAT(message, Not(HasSubstr("did you mean")));
}

TEST(CaseReader, UnknownBlockIsReportedWithAHint) {
  std::string text(kValidCase);
  text.replace(text.find("[track]"), 7, "[trak]");
  const std::string message = errors_of(text);
  EXPECT_THAT(message, HasSubstr("case.toml:2: unknown key 'trak'; did you mean 'track'?"));
  EXPECT_THAT(message, HasSubstr("case.toml: missing required block [track]"));
}

TEST(CaseReader, SkippedKeyIsNotUnknown) {
  const std::string text = with_line("law = \"hertz\"", "law = \"hertz\"\nreserved_for_another_reader = 1");
  EXPECT_EQ(error_count(text), 0u);
}

TEST(CaseReader, MissingRequiredKeyNamesTheBlockLineAndTheRule) {
  const std::string message = errors_of(with_line("sleeper_spacing_m = 0.6", ""));
  EXPECT_THAT(message, HasSubstr("case.toml:2: missing required key 'track.sleeper_spacing_m' "
                                 "(must be a finite number in (0, 5])"));
  const std::string integer_message = errors_of(with_line("sleeper_count = 100", ""));
  EXPECT_THAT(integer_message, HasSubstr("case.toml:2: missing required key "
                                         "'track.sleeper_count' (an integer in [5, 100000])"));
}

TEST(CaseReader, MissingKeyInAnArrayOfTablesNamesTheEntry) {
  const std::string message = errors_of(with_line("density_kg_per_m3 = 3500", "other = 1"));
  EXPECT_THAT(message, HasSubstr("case.toml:11: missing required key "
                                 "'layers[1].density_kg_per_m3' (must be a finite number > 0)"));
  EXPECT_THAT(message, HasSubstr("case.toml:12: unknown key 'layers[1].other'"));
}

TEST(CaseReader, StringGivenForANumberNamesTypeAndValue) {
  const std::string message = errors_of(with_line("sleeper_spacing_m = 0.6", "sleeper_spacing_m = \"0.6\""));
  EXPECT_THAT(message, HasSubstr("case.toml:4: 'track.sleeper_spacing_m' = \"0.6\": must be a "
                                 "number, not a string"));
}

TEST(CaseReader, FloatGivenForAnIntegerIsShownAsAFloat) {
  const std::string message = errors_of(with_line("sleeper_count = 100", "sleeper_count = 100.0"));
  EXPECT_THAT(message, HasSubstr("case.toml:3: 'track.sleeper_count' = 100.0: must be an "
                                 "integer, not a float"));
}

TEST(CaseReader, OtherWrongTypesNameTheExpectedType) {
  EXPECT_THAT(errors_of(with_line("quasi_static_start = false", "quasi_static_start = \"no\"")),
              HasSubstr("case.toml:7: 'track.quasi_static_start' = \"no\": must be true or "
                        "false, not a string"));
  EXPECT_THAT(errors_of(with_line("sleeper_count = 100", "sleeper_count = true")),
              HasSubstr("case.toml:3: 'track.sleeper_count' = true: must be an integer, not a "
                        "boolean"));
  EXPECT_THAT(errors_of(with_line("poisson_ratio = 0.25", "poisson_ratio = [0.25]")),
              HasSubstr("case.toml:5: 'track.poisson_ratio' = an array: must be a number, not "
                        "an array"));
  EXPECT_THAT(errors_of(with_line("title = \"sample\"", "title = 7")),
              HasSubstr("case.toml:1: 'title' = 7: must be a non-empty string"));
  EXPECT_THAT(errors_of(with_line("title = \"sample\"", "title = \"\"")),
              HasSubstr("case.toml:1: 'title' = \"\": must be a non-empty string"));
}

TEST(CaseReader, ChoiceOutsideTheListNamesTheChoices) {
  EXPECT_THAT(errors_of(with_line("law = \"hertz\"", "law = \"Hertz\"")),
              HasSubstr("case.toml:8: 'track.law' = \"Hertz\": must be one of \"linear\", "
                        "\"hertz\""));
  EXPECT_THAT(errors_of(with_line("law = \"hertz\"", "law = 1")),
              HasSubstr("case.toml:8: 'track.law' = 1: must be one of \"linear\", \"hertz\""));
}

TEST(CaseReader, NumberOutOfRangeAtEitherEndNamesTheInterval) {
  // (0, 5]: the open lower end rejects 0, the closed upper end accepts 5 and rejects above.
  EXPECT_THAT(errors_of(with_line("sleeper_spacing_m = 0.6", "sleeper_spacing_m = 0.0")),
              HasSubstr("case.toml:4: 'track.sleeper_spacing_m' = 0.0: must be a finite number "
                        "in (0, 5]"));
  EXPECT_THAT(errors_of(with_line("sleeper_spacing_m = 0.6", "sleeper_spacing_m = 5.5")),
              HasSubstr("case.toml:4: 'track.sleeper_spacing_m' = 5.5: must be a finite number "
                        "in (0, 5]"));
  EXPECT_EQ(error_count(with_line("sleeper_spacing_m = 0.6", "sleeper_spacing_m = 5.0")), 0u);
  // [0, 0.5): the closed lower end accepts 0, the open upper end rejects 0.5.
  EXPECT_EQ(error_count(with_line("poisson_ratio = 0.25", "poisson_ratio = 0.0")), 0u);
  EXPECT_THAT(errors_of(with_line("poisson_ratio = 0.25", "poisson_ratio = 0.5")),
              HasSubstr("case.toml:5: 'track.poisson_ratio' = 0.5: must be a finite number in "
                        "[0, 0.5)"));
  EXPECT_THAT(errors_of(with_line("poisson_ratio = 0.25", "poisson_ratio = -0.1")),
              HasSubstr("case.toml:5: 'track.poisson_ratio' = -0.1: must be a finite number in "
                        "[0, 0.5)"));
  // (0, 1): both ends open.
  EXPECT_THAT(errors_of(with_line("damping_ratio = 0.1", "damping_ratio = 0")),
              HasSubstr("case.toml:6: 'track.damping_ratio' = 0: must be a finite number in "
                        "(0, 1)"));
  EXPECT_THAT(errors_of(with_line("damping_ratio = 0.1", "damping_ratio = 1")),
              HasSubstr("case.toml:6: 'track.damping_ratio' = 1: must be a finite number in "
                        "(0, 1)"));
}

TEST(CaseReader, IntegerOutOfRangeAtEitherEndNamesTheInterval) {
  EXPECT_THAT(errors_of(with_line("sleeper_count = 100", "sleeper_count = 4")),
              HasSubstr("case.toml:3: 'track.sleeper_count' = 4: must be an integer in "
                        "[5, 100000]"));
  EXPECT_THAT(errors_of(with_line("sleeper_count = 100", "sleeper_count = 100001")),
              HasSubstr("case.toml:3: 'track.sleeper_count' = 100001: must be an integer in "
                        "[5, 100000]"));
  EXPECT_EQ(error_count(with_line("sleeper_count = 100", "sleeper_count = 5")), 0u);
  EXPECT_EQ(error_count(with_line("sleeper_count = 100", "sleeper_count = 100000")), 0u);
}

TEST(CaseReader, NonFiniteNumbersAreRejected) {
  EXPECT_THAT(errors_of(with_line("sleeper_spacing_m = 0.6", "sleeper_spacing_m = nan")),
              HasSubstr("case.toml:4: 'track.sleeper_spacing_m' = nan: must be a finite number"));
  EXPECT_THAT(errors_of(with_line("density_kg_per_m3 = 3500", "density_kg_per_m3 = inf")),
              HasSubstr("case.toml:12: 'layers[1].density_kg_per_m3' = inf: must be a finite "
                        "number > 0"));
}

TEST(CaseReader, BlockGivenAsAValueIsReported) {
  const std::string message = errors_of("track = 5\n");
  EXPECT_THAT(message, HasSubstr("case.toml:1: 'track' is an integer: must be a table [track]"));
  // Reported once as a wrong type, not again as a missing block.
  EXPECT_THAT(message, Not(HasSubstr("missing required block")));
}

TEST(CaseReader, TableGivenForAnArrayOfTablesIsReported) {
  std::string text = with_line("[[layers]]\ndensity_kg_per_m3 = 1600.0", "");
  text.replace(text.find("[[layers]]"), 10, "[layers]");
  EXPECT_THAT(errors_of(text), HasSubstr("case.toml:9: 'layers' is a table: must be an array of "
                                         "tables [[layers]]"));
}

TEST(CaseReader, ValueGivenAsABlockIsReported) {
  const std::string text = with_line("sleeper_count = 100", "sleeper_count = { value = 100 }");
  EXPECT_THAT(errors_of(text), HasSubstr("case.toml:3: 'track.sleeper_count' = a table: must be "
                                         "an integer, not a table"));
}

TEST(CaseReader, InvalidTomlNamesTheLineOfTheSyntaxError) {
  const std::string text = with_line("sleeper_spacing_m = 0.6", "sleeper_spacing_m = = 0.6");
  try {
    (void)CaseDocument::parse_string(text, kSource);
    FAIL() << "no error for invalid TOML";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("case.toml:4: not valid TOML"));
  }
  // A key given twice is a TOML error too, on the line of the second one.
  const std::string twice = with_line("law = \"hertz\"", "law = \"hertz\"\nsleeper_count = 7");
  try {
    (void)CaseDocument::parse_string(twice, kSource);
    FAIL() << "no error for a duplicated key";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("case.toml:9: not valid TOML"));
  }
}

TEST(CaseReader, AllErrorsOfOneFileAreReportedTogether) {
  const std::string text = R"(title = "sample"
[track]
sleeper_count = 2.5
sleeper_spacing_m = -1
poisson_ratio = 0.7
law = "quadratic"
unknown_thing = 1
[[layers]]
density_kg_per_m3 = "heavy"
)";
  CaseDocument document = CaseDocument::parse_string(text, kSource);
  (void)read_sample(document);
  ASSERT_EQ(document.errors().size(), 6u);
  try {
    document.throw_if_errors();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, AllOf(HasSubstr("case.toml:3: 'track.sleeper_count' = 2.5"),
                               HasSubstr("case.toml:4: 'track.sleeper_spacing_m' = -1"),
                               HasSubstr("case.toml:5: 'track.poisson_ratio' = 0.7"),
                               HasSubstr("case.toml:6: 'track.law' = \"quadratic\""),
                               HasSubstr("case.toml:7: unknown key 'track.unknown_thing'"),
                               HasSubstr("case.toml:9: 'layers[0].density_kg_per_m3' = \"heavy\"")));
    // One problem per line.
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 5);
  }
}

TEST(CaseReader, BoundsDescribeAndContainTheirEnds) {
  EXPECT_EQ(Bounds::positive().describe(), "must be a finite number > 0");
  EXPECT_EQ(Bounds::non_negative().describe(), "must be a finite number >= 0");
  EXPECT_EQ(Bounds::closed(-1.0, 2.0).describe(), "must be a finite number in [-1, 2]");
  EXPECT_EQ(Bounds::open(0.0, 1.0).describe(), "must be a finite number in (0, 1)");
  EXPECT_EQ(Bounds{}.describe(), "must be a finite number");
  EXPECT_FALSE(Bounds::positive().contains(0.0));
  EXPECT_TRUE(Bounds::non_negative().contains(0.0));
  EXPECT_TRUE(Bounds::at_least(2.0).contains(2.0));
  EXPECT_FALSE(Bounds::greater_than(2.0).contains(2.0));
  EXPECT_TRUE(Bounds::left_open(0.0, 1.0).contains(1.0));
  EXPECT_FALSE(Bounds::left_open(0.0, 1.0).contains(0.0));
  EXPECT_FALSE(Bounds{}.contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Bounds{}.contains(std::numeric_limits<double>::quiet_NaN()));
}

TEST(CaseReader, RelativePathsResolveAgainstTheCaseFolder) {
  const CaseDocument document = CaseDocument::parse_string("", kSource, "/data/site");
  EXPECT_EQ(document.resolve("profile.csv"), std::filesystem::path("/data/site/profile.csv"));
  EXPECT_EQ(document.resolve("/abs/profile.csv"), std::filesystem::path("/abs/profile.csv"));
}

TEST(CaseReader, ParseFileUsesTheFileNameAndItsFolder) {
  const auto dir = test::temporary_folder("case_reader_parse_file");
  const auto path = dir / "site.toml";
  {
    std::ofstream out(path);
    out << "[track]\nsleeper_count = 3\nsleeper_spacing_m = 0.6\n";
  }
  CaseDocument document = CaseDocument::parse_file(path);
  EXPECT_EQ(document.base_directory(), dir);
  EXPECT_EQ(document.resolve("p.csv"), dir / "p.csv");
  (void)read_sample(document);
  ASSERT_EQ(document.errors().size(), 1u);
  EXPECT_THAT(document.errors()[0],
              HasSubstr(path.string() + ":2: 'track.sleeper_count' = 3: must be an integer in "
                                        "[5, 100000]"));
  std::filesystem::remove_all(dir);
}

TEST(CaseReader, MissingFileNamesTheFile) {
  const auto path = test::temporary_folder("case_reader_missing") / "absent.toml";
  try {
    (void)CaseDocument::parse_file(path);
    FAIL() << "no error for a missing file";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(path.string() + ": cannot open the case file"));
  }
}

}  // namespace
}  // namespace railvib
