// Editing a case's values in its text: comments and layout stay, values are replaced in place,
// absent keys and tables are added, and the result reads back with the new values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "railvib/common/case_editor.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/shared_blocks.hpp"

namespace railvib {
namespace {

using ::testing::HasSubstr;

constexpr const char* kCase = R"(# a case
title = "x"

[track]
railpad_stiffness_n_per_m = 6.5e7      # k_p per rail seat
ballast_stiffness_n_per_m = 137750000  # integer on purpose

[[soil.layers]]
thickness_m = 2.5
youngs_modulus_pa = 120e6

[[soil.layers]]
youngs_modulus_pa = 704e6   # the halfspace
)";

TEST(CaseEditor, ReplacesValuesInPlaceAndKeepsComments) {
  const std::string out = with_case_values(kCase, "case.toml",
                                           {{"track.railpad_stiffness_n_per_m", 7.25e7},
                                            {"track.ballast_stiffness_n_per_m", 1.5e8},
                                            {"soil.layers[0].thickness_m", 2.75},
                                            {"soil.layers[1].youngs_modulus_pa", 650e6}});
  EXPECT_THAT(out, HasSubstr("railpad_stiffness_n_per_m = 72500000.0      # k_p per rail seat\n"));
  EXPECT_THAT(out, HasSubstr("ballast_stiffness_n_per_m = 150000000.0  # integer on purpose\n"));
  EXPECT_THAT(out, HasSubstr("thickness_m = 2.75\n"));
  EXPECT_THAT(out, HasSubstr("youngs_modulus_pa = 650000000.0   # the halfspace\n"));
  EXPECT_THAT(out, HasSubstr("youngs_modulus_pa = 120e6\n"));  // untouched
  EXPECT_THAT(out, HasSubstr("# a case\ntitle = \"x\"\n"));
  // It reads back with the new values.
  CaseDocument doc = CaseDocument::parse_string(out, "out.toml");
  CaseTable root = doc.root();
  const auto layers = read_soil_layers(root);
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_DOUBLE_EQ(layers[0].thickness_m, 2.75);
  EXPECT_DOUBLE_EQ(layers[1].youngs_modulus_pa, 650e6);
}

TEST(CaseEditor, AddsAbsentKeysAfterTheHeaderAndAbsentTablesAtTheEnd) {
  const std::string out = with_case_values(kCase, "case.toml",
                                           {{"track.railpad_damping_n_s_per_m", 8e4},
                                            {"soil.layers[0].damping_ratio", 0.02},
                                            {"receptance.fmin_hz", 10.0}});
  EXPECT_THAT(out, HasSubstr("[track]\nrailpad_damping_n_s_per_m = 80000.0\nrailpad_stiffness_n_per_m"));
  EXPECT_THAT(out, HasSubstr("[[soil.layers]]\ndamping_ratio = 0.02\nthickness_m = 2.5"));
  EXPECT_THAT(out, HasSubstr("\n[receptance]\nfmin_hz = 10.0\n"));
}

TEST(CaseEditor, WritesAnIntegerWhereOneIsAsked) {
  // A count must stay a TOML integer (the reader rejects 204.0 for one); a float stays a float.
  const std::string out = with_case_values(
      kCase, "case.toml", {{"track.sleeper_count", 203.6, true}, {"track.ballast_stiffness_n_per_m", 2e8}});
  EXPECT_THAT(out, HasSubstr("sleeper_count = 204\n"));
  EXPECT_THAT(out, HasSubstr("ballast_stiffness_n_per_m = 200000000.0"));
}

TEST(CaseEditor, RejectsBadTextAndPathsItCannotEdit) {
  EXPECT_THROW((void)with_case_values("a = [", "bad.toml", {{"a", 1.0}}), InvalidInput);
  EXPECT_THROW((void)with_case_values(kCase, "case.toml", {{"soil.layers[5].thickness_m", 1.0}}),
               InvalidInput);
  EXPECT_THROW((void)with_case_values("track = { k = 1 }\n", "inline.toml", {{"track.k", 2.0}}),
               InvalidInput);
}

TEST(CaseEditor, RemovesOneTableAndKeepsTheOthers) {
  const std::string text = "[a]\nx = 1\n[calibration.track]\ny = 2\nz = 3\n\n[b]\nw = 4\n";
  EXPECT_EQ(without_table(text, "calibration.track"), "[a]\nx = 1\n[b]\nw = 4\n");
  EXPECT_EQ(without_table(text, "none"), text);
}

}  // namespace
}  // namespace railvib
