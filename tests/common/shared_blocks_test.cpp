// The shared case blocks (railvib/common/shared_blocks.hpp): [[soil.layers]], [[receivers]] and
// [halfspace] are read with their values, every bad input names its full key and rule, and the
// wave speeds derived from (E, ν, ρ) match independently computed values.
#include "railvib/common/shared_blocks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib_test.hpp"

namespace railvib {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

/// The reference values of /work/shared/reference/parameters.md §3a/§3b are rounded to four
/// significant digits, i.e. to within 5e-4 relative; 1e-3 relative leaves a factor two.
constexpr double kFourDigitTolerance = 1e-3;

/// The shared blocks read from one document, and the problems found.
struct SharedBlocks {
  std::vector<SoilLayer> layers;
  std::vector<Receiver> receivers;
  std::optional<HalfspaceBlock> halfspace;
  std::vector<std::string> errors;
  /// Every error, one per line (empty when there is none).
  [[nodiscard]] std::string message() const {
    std::string all;
    for (const auto& e : errors) all += e + "\n";
    return all;
  }
};

SharedBlocks read_shared(std::string_view text) {
  CaseDocument document = CaseDocument::parse_string(text, "case.toml");
  CaseTable root = document.root();
  SharedBlocks blocks;
  blocks.layers = read_soil_layers(root);
  blocks.receivers = read_receivers(root);
  blocks.halfspace = read_halfspace_block(root);
  root.reject_unknown_keys();
  blocks.errors = document.errors();
  return blocks;
}

/// The layered site of the shipped case (lines 1–11).
constexpr std::string_view kTwoLayers = R"([[soil.layers]]
thickness_m = 2.5
youngs_modulus_pa = 120e6
poisson_ratio = 0.3
density_kg_per_m3 = 1600
damping_ratio = 0.0003
[[soil.layers]]
youngs_modulus_pa = 704e6
poisson_ratio = 0.3
density_kg_per_m3 = 3500
damping_ratio = 0.0003
)";

/// `text` with its first occurrence of `old_text` replaced; a failed test when it is absent.
std::string replaced(std::string_view text, std::string_view old_text, std::string_view new_text) {
  std::string result(text);
  const auto at = result.find(old_text);
  if (at == std::string::npos) {
    ADD_FAILURE() << "not found: " << old_text;
    return result;
  }
  return result.replace(at, old_text.size(), new_text);
}

// ---- soil layers --------------------------------------------------------------------------

TEST(SoilLayers, ReadTheValuesAndMakeTheLastLayerTheHalfspace) {
  const SharedBlocks b = read_shared(kTwoLayers);
  EXPECT_THAT(b.errors, IsEmpty());
  ASSERT_EQ(b.layers.size(), 2u);
  EXPECT_DOUBLE_EQ(b.layers[0].thickness_m, 2.5);
  EXPECT_DOUBLE_EQ(b.layers[0].youngs_modulus_pa, 120e6);
  EXPECT_DOUBLE_EQ(b.layers[0].poisson_ratio, 0.3);
  EXPECT_DOUBLE_EQ(b.layers[0].density_kg_per_m3, 1600.0);
  EXPECT_DOUBLE_EQ(b.layers[0].damping_ratio, 0.0003);
  EXPECT_TRUE(std::isinf(b.layers[1].thickness_m));
  EXPECT_DOUBLE_EQ(b.layers[1].youngs_modulus_pa, 704e6);
  EXPECT_DOUBLE_EQ(b.layers[1].density_kg_per_m3, 3500.0);
}

TEST(SoilLayers, NoSoilBlockGivesNoLayerAndNoError) {
  const SharedBlocks b = read_shared("");
  EXPECT_TRUE(b.layers.empty());
  EXPECT_THAT(b.errors, IsEmpty());
}

TEST(SoilLayers, SoilBlockWithoutLayersIsAnError) {
  const SharedBlocks b = read_shared("[soil]\n");
  EXPECT_THAT(b.message(), HasSubstr("'soil.layers' is missing: [soil] needs at least one "
                                     "[[soil.layers]]"));
}

TEST(SoilLayers, LastLayerWithAThicknessIsAnError) {
  const SharedBlocks b = read_shared(replaced(kTwoLayers, "youngs_modulus_pa = 704e6",
                                              "thickness_m = 10.0\n"
                                              "youngs_modulus_pa = 704e6"));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:8: 'soil.layers[1].thickness_m' is given for the "
                                     "last layer: the last layer is the halfspace"));
}

TEST(SoilLayers, MiddleLayerWithoutAThicknessIsAnError) {
  const SharedBlocks b = read_shared(replaced(kTwoLayers, "thickness_m = 2.5\n", ""));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:1: missing required key "
                                     "'soil.layers[0].thickness_m' (must be a finite number > 0)"));
}

TEST(SoilLayers, PoissonRatioOfOneHalfIsRejected) {
  const std::string half = replaced(kTwoLayers, "poisson_ratio = 0.3\ndensity_kg_per_m3 = 3500",
                                    "poisson_ratio = 0.5\ndensity_kg_per_m3 = 3500");
  const SharedBlocks b = read_shared(half);
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:9: 'soil.layers[1].poisson_ratio' = 0.5: must be "
                                     "a finite number in [0, 0.5)"));
  // Just below the open end is accepted.
  const std::string nearly = replaced(kTwoLayers, "poisson_ratio = 0.3\ndensity_kg_per_m3 = 3500",
                                      "poisson_ratio = 0.499\ndensity_kg_per_m3 = 3500");
  EXPECT_THAT(read_shared(nearly).errors, IsEmpty());
}

TEST(SoilLayers, OtherBadValuesNameTheirKeys) {
  std::string text = replaced(kTwoLayers, "youngs_modulus_pa = 120e6", "youngs_modulus_pa = 0");
  text = replaced(text, "damping_ratio = 0.0003", "damping_ratio = 2.0");
  text = replaced(text, "density_kg_per_m3 = 3500", "density = 3500");
  const SharedBlocks b = read_shared(text);
  EXPECT_THAT(b.message(), AllOf(HasSubstr("case.toml:3: 'soil.layers[0].youngs_modulus_pa' = 0: must be a "
                                           "finite number > 0"),
                                 HasSubstr("case.toml:6: 'soil.layers[0].damping_ratio' = 2.0: must be a "
                                           "finite number in [0, 0.5)"),
                                 HasSubstr("case.toml:7: missing required key "
                                           "'soil.layers[1].density_kg_per_m3'"),
                                 HasSubstr("case.toml:10: unknown key 'soil.layers[1].density'")));
  EXPECT_EQ(b.errors.size(), 4u) << b.message();
}

TEST(SoilLayers, DampingRatioDefaultsToZero) {
  const SharedBlocks b = read_shared(replaced(kTwoLayers, "damping_ratio = 0.0003\n", ""));
  EXPECT_THAT(b.errors, IsEmpty());
  ASSERT_EQ(b.layers.size(), 2u);
  EXPECT_EQ(b.layers[0].damping_ratio, 0.0);
}

TEST(SoilLayers, WaveSpeedsOfTheValidationHalfspace) {
  // parameters.md §3a: E = 250 MPa, ν = 0.3, ρ = 1500 kg/m³ → G 96.15 MPa, c_P 473.7 m/s,
  // c_S 253.2 m/s.
  SoilLayer layer;
  layer.youngs_modulus_pa = 250e6;
  layer.poisson_ratio = 0.3;
  layer.density_kg_per_m3 = 1500.0;
  EXPECT_TRUE(test::is_close(layer.shear_modulus_pa(), 96.15e6, kFourDigitTolerance, 0.0));
  EXPECT_TRUE(test::is_close(layer.compression_wave_speed_m_per_s(), 473.7, kFourDigitTolerance, 0.0));
  EXPECT_TRUE(test::is_close(layer.shear_wave_speed_m_per_s(), 253.2, kFourDigitTolerance, 0.0));
}

TEST(SoilLayers, WaveSpeedsOfTheLayerOfTheLayeredSite) {
  // parameters.md §3b: E = 120 MPa, ν = 0.3, ρ = 1600 kg/m³ → c_P 317.7 m/s, c_S 169.8 m/s.
  const SharedBlocks b = read_shared(kTwoLayers);
  ASSERT_EQ(b.layers.size(), 2u);
  EXPECT_TRUE(test::is_close(b.layers[0].compression_wave_speed_m_per_s(), 317.7, kFourDigitTolerance, 0.0));
  EXPECT_TRUE(test::is_close(b.layers[0].shear_wave_speed_m_per_s(), 169.8, kFourDigitTolerance, 0.0));
}

// ---- receivers ----------------------------------------------------------------------------

constexpr std::string_view kTwoReceivers = R"([[receivers]]
name = "R2"
x_m = 0.0
y_m = 2.0
z_m = 0.0
[[receivers]]
name = "R_8"
x_m = 1.5
y_m = 8
)";

TEST(Receivers, ReadTheValuesWithZeroDepthByDefault) {
  const SharedBlocks b = read_shared(kTwoReceivers);
  EXPECT_THAT(b.errors, IsEmpty());
  ASSERT_EQ(b.receivers.size(), 2u);
  EXPECT_EQ(b.receivers[0].name, "R2");
  EXPECT_DOUBLE_EQ(b.receivers[0].y_m, 2.0);
  EXPECT_EQ(b.receivers[1].name, "R_8");
  EXPECT_DOUBLE_EQ(b.receivers[1].x_m, 1.5);
  EXPECT_DOUBLE_EQ(b.receivers[1].y_m, 8.0);
  EXPECT_EQ(b.receivers[1].z_m, 0.0);
}

TEST(Receivers, DuplicateNameIsAnError) {
  const SharedBlocks b = read_shared(replaced(kTwoReceivers, "\"R_8\"", "\"R2\""));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:7: 'receivers[1].name' = \"R2\": must be unique "
                                     "among [[receivers]]"));
}

TEST(Receivers, NameWithOtherCharactersIsAnError) {
  for (const char* bad : {"\"R 8\"", "\"R-8\"", "\"R8,vz\"", "\"é\""}) {
    const SharedBlocks b = read_shared(replaced(kTwoReceivers, "\"R_8\"", bad));
    ASSERT_EQ(b.errors.size(), 1u) << bad << "\n" << b.message();
    EXPECT_THAT(b.errors[0], AllOf(HasSubstr("case.toml:7: 'receivers[1].name' = " + std::string(bad)),
                                   HasSubstr("must contain only letters, digits and '_'")));
  }
  const SharedBlocks empty = read_shared(replaced(kTwoReceivers, "\"R_8\"", "\"\""));
  EXPECT_THAT(empty.message(), HasSubstr("'receivers[1].name' = \"\": must be a non-empty string"));
}

TEST(Receivers, PointAboveTheGroundIsAnError) {
  const SharedBlocks b = read_shared(replaced(kTwoReceivers, "z_m = 0.0", "z_m = 0.5"));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:5: 'receivers[0].z_m' = 0.5: must be a finite number <= 0"));
  EXPECT_THAT(read_shared(replaced(kTwoReceivers, "z_m = 0.0", "z_m = -3.0")).errors, IsEmpty());
}

TEST(Receivers, MissingCoordinateAndUnknownKeyAreErrors) {
  const SharedBlocks b = read_shared(replaced(kTwoReceivers, "y_m = 8", "ym = 8"));
  EXPECT_THAT(b.message(), AllOf(HasSubstr("case.toml:6: missing required key 'receivers[1].y_m'"),
                                 HasSubstr("case.toml:9: unknown key 'receivers[1].ym'; did you "
                                           "mean 'y_m'?")));
}

// ---- halfspace ----------------------------------------------------------------------------

constexpr std::string_view kHalfspace = R"([halfspace]
fmin_hz = 0.5
fmax_hz = 100.0
df_hz = 0.5
load = "circle"
load_radius_m = 0.5
)";

TEST(HalfspaceBlock, AbsentBlockGivesNothing) {
  const SharedBlocks b = read_shared("");
  EXPECT_FALSE(b.halfspace.has_value());
  EXPECT_THAT(b.errors, IsEmpty());
}

TEST(HalfspaceBlock, ReadsACircularLoad) {
  const SharedBlocks b = read_shared(std::string(kHalfspace) + "force_history = \"force.csv\"\n");
  EXPECT_THAT(b.errors, IsEmpty());
  ASSERT_TRUE(b.halfspace.has_value());
  EXPECT_DOUBLE_EQ(b.halfspace->fmin_hz, 0.5);
  EXPECT_DOUBLE_EQ(b.halfspace->fmax_hz, 100.0);
  EXPECT_DOUBLE_EQ(b.halfspace->df_hz, 0.5);
  EXPECT_EQ(b.halfspace->load, "circle");
  EXPECT_DOUBLE_EQ(b.halfspace->load_radius_m, 0.5);
  EXPECT_EQ(b.halfspace->force_history, "force.csv");
}

TEST(HalfspaceBlock, FmaxNotAboveFminIsAnError) {
  for (const char* fmax : {"fmax_hz = 0.5", "fmax_hz = 0.25"}) {
    const SharedBlocks b = read_shared(replaced(kHalfspace, "fmax_hz = 100.0", fmax));
    ASSERT_EQ(b.errors.size(), 1u) << b.message();
    EXPECT_THAT(b.errors[0], AllOf(HasSubstr("case.toml:3: 'halfspace.fmax_hz' = "),
                                   HasSubstr("must be > fmin_hz = 0.5")));
  }
}

TEST(HalfspaceBlock, FmaxAutoChoosesTheBandUpToItsCeiling) {
  const SharedBlocks a = read_shared(replaced(kHalfspace, "fmax_hz = 100.0", "fmax_hz = \"auto\""));
  EXPECT_THAT(a.errors, IsEmpty()) << a.message();
  ASSERT_TRUE(a.halfspace.has_value());
  EXPECT_TRUE(a.halfspace->fmax_auto);
  EXPECT_DOUBLE_EQ(a.halfspace->fmax_ceiling_hz, 2500.0);
  const SharedBlocks c =
      read_shared(replaced(kHalfspace, "fmax_hz = 100.0", "fmax_hz = \"auto\"\nfmax_ceiling_hz = 4000"));
  EXPECT_THAT(c.errors, IsEmpty()) << c.message();
  EXPECT_DOUBLE_EQ(c.halfspace->fmax_ceiling_hz, 4000.0);
  // A number keeps its meaning and rules; the ceiling is then an error (it would not be used).
  const SharedBlocks n = read_shared(std::string(kHalfspace) + "fmax_ceiling_hz = 4000\n");
  ASSERT_EQ(n.errors.size(), 1u) << n.message();
  EXPECT_THAT(n.errors[0], AllOf(HasSubstr("'halfspace.fmax_ceiling_hz'"), HasSubstr("fmax_hz is a number")));
  EXPECT_FALSE(n.halfspace->fmax_auto);
}

TEST(HalfspaceBlock, FmaxOtherThanAutoOrANumberIsAnError) {
  for (const char* fmax : {"fmax_hz = \"automatic\"", "fmax_hz = true", "fmax_hz = \"\""}) {
    const SharedBlocks b = read_shared(replaced(kHalfspace, "fmax_hz = 100.0", fmax));
    ASSERT_EQ(b.errors.size(), 1u) << fmax << ": " << b.message();
    EXPECT_THAT(b.errors[0],
                AllOf(HasSubstr("case.toml:3: 'halfspace.fmax_hz' = "), HasSubstr("\"auto\" or a number")))
        << fmax;
  }
  // Control: the accepted spelling gives no error.
  EXPECT_THAT(read_shared(replaced(kHalfspace, "fmax_hz = 100.0", "fmax_hz = \"auto\"")).errors, IsEmpty());
  const SharedBlocks ceiling =
      read_shared(replaced(kHalfspace, "fmax_hz = 100.0", "fmax_hz = \"auto\"\nfmax_ceiling_hz = 0.25"));
  ASSERT_EQ(ceiling.errors.size(), 1u) << ceiling.message();
  EXPECT_THAT(ceiling.errors[0], HasSubstr("'halfspace.fmax_ceiling_hz' = 0.25: must be > fmin_hz = 0.5"));
}

TEST(HalfspaceBlock, RejectedGridValuesGiveOneErrorEach) {
  // A rejected value must not trigger a second, derived complaint about the grid.
  const SharedBlocks b = read_shared(replaced(kHalfspace, "df_hz = 0.5", "df_hz = 0"));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:4: 'halfspace.df_hz' = 0: must be a finite number "
                                     "> 0"));
  const SharedBlocks f = read_shared(replaced(kHalfspace, "fmax_hz = 100.0", "fmax_hz = -1.0"));
  ASSERT_EQ(f.errors.size(), 1u) << f.message();
  EXPECT_THAT(f.errors[0], HasSubstr("case.toml:3: 'halfspace.fmax_hz' = -1.0: must be a finite "
                                     "number > 0"));
}

TEST(HalfspaceBlock, TooManyFrequenciesIsAnError) {
  const SharedBlocks b = read_shared(replaced(kHalfspace, "df_hz = 0.5", "df_hz = 1e-5"));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("'halfspace.df_hz' = 1e-05: gives more than 10^6 "
                                     "frequencies"));
}

TEST(HalfspaceBlock, CircleWithoutRadiusIsAnError) {
  const SharedBlocks b = read_shared(replaced(kHalfspace, "load_radius_m = 0.5\n", ""));
  ASSERT_EQ(b.errors.size(), 1u) << b.message();
  EXPECT_THAT(b.errors[0], HasSubstr("case.toml:1: missing required key 'halfspace.load_radius_m' "
                                     "(must be a finite number > 0)"));
}

TEST(HalfspaceBlock, RectangleNeedsLengthAndWidth) {
  const SharedBlocks b = read_shared(replaced(kHalfspace, "load = \"circle\"", "load = \"rectangle\""));
  EXPECT_THAT(b.message(),
              AllOf(HasSubstr("missing required key 'halfspace.load_length_m'"),
                    HasSubstr("missing required key 'halfspace.load_width_m'"),
                    // a key the rectangle does not use must not look as if it had an effect
                    HasSubstr("'halfspace.load_radius_m' is not used with load = \"rectangle\": remove it")));
  EXPECT_EQ(b.errors.size(), 3u) << b.message();
  const SharedBlocks ok = read_shared(
      replaced(kHalfspace, "load = \"circle\"",
               "load = \"rectangle\"\nload_length_m = 2.5\nload_width_m = 0.3\nload_angle_deg = 400"));
  ASSERT_EQ(ok.errors.size(), 2u) << ok.message();
  EXPECT_THAT(ok.errors[1], HasSubstr("'halfspace.load_angle_deg' = 400: must be a finite number "
                                      "in [-360, 360]"));
}

TEST(HalfspaceBlock, UnknownLoadShapeNamesTheChoices) {
  const SharedBlocks b = read_shared(replaced(kHalfspace, "\"circle\"", "\"square\""));
  EXPECT_THAT(b.message(), HasSubstr("case.toml:5: 'halfspace.load' = \"square\": must be one of "
                                     "\"point\", \"circle\", \"rectangle\""));
}

}  // namespace
}  // namespace railvib
