// Reading the vehicle–track blocks of a case (railvib/vehicle_track/case_blocks.hpp): the
// shipped Brussels T2000 case reads without error and gives the values written in it; every bad
// input of every block names its full key, value and rule; the cross-block layout rules name
// their block; a measured defect profile is read from a CSV relative to the case file, and its
// errors name the key, the CSV file and the line.
#include "railvib/vehicle_track/case_blocks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

/// The name the tests give the case text in messages.
constexpr const char* kSource = "case.toml";

/// A case file as lines, edited key by key. Keys are found in their block: from the line
/// "[block]" to the next line that starts with '['. Every edit of a key or block that is not
/// there fails the test, so an edit cannot silently test nothing.
class CaseText {
 public:
  explicit CaseText(const std::string& text) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }

  /// The shipped case file.
  static CaseText shipped() {
    std::ifstream in(test::default_case_path());
    std::stringstream buffer;
    buffer << in.rdbuf();
    return CaseText(buffer.str());
  }

  /// Replaces the line of `key` in `block` by "key = value".
  CaseText& set(std::string_view block, std::string_view key, std::string_view value) {
    const std::size_t i = key_index(block, key);
    if (i != kNone) lines_[i] = std::string(key) + " = " + std::string(value);
    return *this;
  }
  /// Inserts `line` right after the header of `block`.
  CaseText& add(std::string_view block, std::string_view line) {
    const std::size_t h = header_index(block);
    if (h != kNone) lines_.insert(lines_.begin() + static_cast<long>(h) + 1, std::string(line));
    return *this;
  }
  /// Removes the line of `key` in `block`.
  CaseText& remove(std::string_view block, std::string_view key) {
    const std::size_t i = key_index(block, key);
    if (i != kNone) lines_.erase(lines_.begin() + static_cast<long>(i));
    return *this;
  }
  /// Removes `block`: its header and every line up to the next header.
  CaseText& remove_block(std::string_view block) {
    const std::size_t h = header_index(block);
    if (h == kNone) return *this;
    std::size_t end = h + 1;
    while (end < lines_.size() && !is_header(lines_[end])) ++end;
    lines_.erase(lines_.begin() + static_cast<long>(h), lines_.begin() + static_cast<long>(end));
    return *this;
  }

  /// 1-based line of the header of `block`.
  [[nodiscard]] std::size_t header_line(std::string_view block) const { return header_index(block) + 1; }
  /// 1-based line of `key` in `block`.
  [[nodiscard]] std::size_t line(std::string_view block, std::string_view key) const {
    return key_index(block, key) + 1;
  }
  /// The number written for `key` in `block` (the text between '=' and a comment).
  [[nodiscard]] double number(std::string_view block, std::string_view key) const {
    const std::size_t i = key_index(block, key);
    if (i == kNone) return 0.0;
    std::string value = lines_[i].substr(lines_[i].find('=') + 1);
    value = value.substr(0, value.find('#'));
    return std::stod(value);
  }
  /// The string written for `key` in `block` (between the first two double quotes).
  [[nodiscard]] std::string string(std::string_view block, std::string_view key) const {
    const std::size_t i = key_index(block, key);
    if (i == kNone) return {};
    const std::string& l = lines_[i];
    const auto open = l.find('"');
    return l.substr(open + 1, l.find('"', open + 1) - open - 1);
  }

  [[nodiscard]] std::string str() const {
    std::string text;
    for (const auto& l : lines_) text += l + "\n";
    return text;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  static bool is_header(const std::string& l) { return !l.empty() && l.front() == '['; }

  [[nodiscard]] std::size_t header_index(std::string_view block) const {
    // Appended piecewise: "[" + std::string(...) trips GCC 12's false -Wrestrict (PR 105329).
    std::string header(1, '[');
    header.append(block).push_back(']');
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      if (lines_[i].rfind(header, 0) == 0) return i;
    }
    ADD_FAILURE() << "no block " << header;
    return kNone;
  }

  [[nodiscard]] std::size_t key_index(std::string_view block, std::string_view key) const {
    const std::size_t h = header_index(block);
    if (h == kNone) return kNone;
    for (std::size_t i = h + 1; i < lines_.size() && !is_header(lines_[i]); ++i) {
      const std::string& l = lines_[i];
      if (l.rfind(key, 0) != 0) continue;
      const auto rest = l.find_first_not_of(' ', key.size());
      if (rest != std::string::npos && l[rest] == '=') return i;
    }
    ADD_FAILURE() << "no key " << key << " in [" << block << "]";
    return kNone;
  }

  std::vector<std::string> lines_;
};

/// A case read as `railvib track` reads it, and the problems found.
struct ReadResult {
  TrackCase c;
  std::vector<std::string> errors;
  [[nodiscard]] std::string message() const {
    std::string all;
    for (const auto& e : errors) all += e + "\n";
    return all;
  }
};

ReadResult read_document(CaseDocument& document) {
  CaseTable root = document.root();
  ReadResult r;
  r.c = read_track_case(document, root);
  for (const char* soil_block : {"soil", "receivers", "halfspace"}) root.skip(soil_block);
  root.reject_unknown_keys();
  r.errors = document.errors();
  return r;
}

ReadResult read(const std::string& text, const fs::path& base_directory = ".") {
  CaseDocument document = CaseDocument::parse_string(text, kSource, base_directory);
  return read_document(document);
}

/// "case.toml:<line>: " as every message of the case starts.
std::string at_line(std::size_t line) { return std::string(kSource) + ":" + std::to_string(line) + ": "; }

// ---- the shipped case ---------------------------------------------------------------------

TEST(TrackCaseBlocks, ShippedCaseReadsWithoutErrorAndGivesTheValuesOfTheFile) {
  const CaseText file = CaseText::shipped();
  const ReadResult r = read(file.str());
  ASSERT_THAT(r.errors, IsEmpty()) << r.message();
  const TrackCase& c = r.c;
  EXPECT_EQ(c.title, "Brussels T2000, 1 mm rail step at 30 km/h");

  const VehicleModel& v = c.vehicle;
  EXPECT_DOUBLE_EQ(v.speed_m_per_s, file.number("vehicle", "speed_m_per_s"));
  EXPECT_DOUBLE_EQ(v.carbody_mass_kg, file.number("vehicle", "carbody_mass_kg"));
  EXPECT_DOUBLE_EQ(v.bogie_mass_kg, file.number("vehicle", "bogie_mass_kg"));
  EXPECT_DOUBLE_EQ(v.bogie_pitch_inertia_kg_m2, file.number("vehicle", "bogie_pitch_inertia_kg_m2"));
  EXPECT_DOUBLE_EQ(v.wheelbase_m, file.number("vehicle", "wheelbase_m"));
  EXPECT_DOUBLE_EQ(v.front_axle_mass_kg, file.number("vehicle", "front_axle_mass_kg"));
  EXPECT_DOUBLE_EQ(v.rear_axle_mass_kg, file.number("vehicle", "rear_axle_mass_kg"));
  EXPECT_DOUBLE_EQ(v.motor_mass_kg, file.number("vehicle", "motor_mass_kg"));
  EXPECT_DOUBLE_EQ(v.primary_stiffness_n_per_m, file.number("vehicle", "primary_stiffness_n_per_m"));
  EXPECT_DOUBLE_EQ(v.primary_damping_n_s_per_m, file.number("vehicle", "primary_damping_n_s_per_m"));
  EXPECT_DOUBLE_EQ(v.secondary_stiffness_n_per_m, file.number("vehicle", "secondary_stiffness_n_per_m"));
  EXPECT_DOUBLE_EQ(v.secondary_damping_n_s_per_m, file.number("vehicle", "secondary_damping_n_s_per_m"));
  EXPECT_DOUBLE_EQ(v.wheel_radius_m, file.number("vehicle", "wheel_radius_m"));
  EXPECT_DOUBLE_EQ(v.front_axle_start_x_m, file.number("vehicle", "front_axle_start_x_m"));
  EXPECT_DOUBLE_EQ(v.gravity_m_per_s2, 9.81);  // commented out in the file: the default

  const TrackModel& t = c.track;
  EXPECT_EQ(t.sleeper_count, static_cast<int>(file.number("track", "sleeper_count")));
  EXPECT_DOUBLE_EQ(t.sleeper_spacing_m, file.number("track", "sleeper_spacing_m"));
  EXPECT_EQ(t.elements_per_span, static_cast<int>(file.number("track", "elements_per_span")));
  EXPECT_DOUBLE_EQ(t.rail_youngs_modulus_pa, file.number("track", "rail_youngs_modulus_pa"));
  EXPECT_DOUBLE_EQ(t.rail_second_moment_m4, file.number("track", "rail_second_moment_m4"));
  EXPECT_DOUBLE_EQ(t.rail_mass_per_length_kg_per_m, file.number("track", "rail_mass_per_length_kg_per_m"));
  EXPECT_DOUBLE_EQ(t.sleeper_mass_kg, file.number("track", "sleeper_mass_kg"));
  EXPECT_DOUBLE_EQ(t.railpad_stiffness_n_per_m, file.number("track", "railpad_stiffness_n_per_m"));
  EXPECT_DOUBLE_EQ(t.railpad_damping_n_s_per_m, file.number("track", "railpad_damping_n_s_per_m"));
  EXPECT_DOUBLE_EQ(t.ballast_stiffness_n_per_m, file.number("track", "ballast_stiffness_n_per_m"));
  EXPECT_DOUBLE_EQ(t.ballast_damping_n_s_per_m, file.number("track", "ballast_damping_n_s_per_m"));
  EXPECT_DOUBLE_EQ(t.rail_damping_ratio, file.number("track", "rail_damping_ratio"));
  EXPECT_EQ(t.rails_per_sleeper, 2);  // commented out in the file: the default

  EXPECT_EQ(c.contact.law, ContactLaw::linear);
  EXPECT_EQ(file.string("contact", "law"), "linear");
  EXPECT_DOUBLE_EQ(c.contact.hertz_constant_n_per_m1p5, file.number("contact", "hertz_constant_n_per_m1p5"));
  EXPECT_EQ(c.contact.linear_stiffness_n_per_m, 0.0);  // commented out: the default

  EXPECT_EQ(file.string("defect", "kind"), "step");
  EXPECT_EQ(c.defect.kind, DefectKind::step);
  EXPECT_DOUBLE_EQ(c.defect.x_m, file.number("defect", "x_m"));
  EXPECT_DOUBLE_EQ(c.defect.height_m, file.number("defect", "height_m"));
  EXPECT_DOUBLE_EQ(c.defect.length_m, file.number("defect", "length_m"));
  EXPECT_TRUE(c.defect.wheel_radius_filter);
  EXPECT_TRUE(c.defect.profile_x_m.empty());

  const IntegrationOptions& o = c.integration;
  EXPECT_DOUBLE_EQ(o.duration_s, file.number("simulation", "duration_s"));
  EXPECT_DOUBLE_EQ(o.output_step_s, file.number("simulation", "output_step_s"));
  EXPECT_DOUBLE_EQ(o.relative_tolerance, file.number("simulation", "relative_tolerance"));
  EXPECT_DOUBLE_EQ(o.displacement_tolerance_m, file.number("simulation", "displacement_tolerance_m"));
  EXPECT_DOUBLE_EQ(o.velocity_tolerance_m_per_s, file.number("simulation", "velocity_tolerance_m_per_s"));
  EXPECT_DOUBLE_EQ(o.max_step_s, file.number("simulation", "max_step_s"));
  EXPECT_EQ(o.max_steps, static_cast<long>(file.number("simulation", "max_steps")));
  EXPECT_EQ(o.max_order, static_cast<int>(file.number("simulation", "max_order")));
  EXPECT_TRUE(o.quasi_static_start);

  EXPECT_EQ(file.string("receptance", "position"), "midspan");
  EXPECT_EQ(c.receptance.position, ReceptancePosition::midspan);
  EXPECT_DOUBLE_EQ(c.receptance.fmin_hz, file.number("receptance", "fmin_hz"));
  EXPECT_DOUBLE_EQ(c.receptance.fmax_hz, file.number("receptance", "fmax_hz"));
  EXPECT_DOUBLE_EQ(c.receptance.df_hz, file.number("receptance", "df_hz"));
}

TEST(TrackCaseBlocks, OptionalKeysAndBlocksTakeTheirDefaults) {
  CaseText file = CaseText::shipped();
  file.remove_block("receptance")
      .remove("track", "elements_per_span")
      .remove("contact", "law")
      .remove("defect", "wheel_radius_filter")
      .remove("simulation", "output_step_s")
      .remove("simulation", "relative_tolerance")
      .remove("simulation", "max_order")
      .remove("simulation", "quasi_static_start");
  const ReadResult r = read(file.str());
  ASSERT_THAT(r.errors, IsEmpty()) << r.message();
  EXPECT_EQ(r.c.track.elements_per_span, 4);
  EXPECT_EQ(r.c.contact.law, ContactLaw::linear);
  EXPECT_FALSE(r.c.defect.wheel_radius_filter);
  EXPECT_DOUBLE_EQ(r.c.integration.output_step_s, 1e-4);
  EXPECT_DOUBLE_EQ(r.c.integration.relative_tolerance, 1e-4);
  EXPECT_EQ(r.c.integration.max_order, 2);
  EXPECT_TRUE(r.c.integration.quasi_static_start);
  EXPECT_EQ(r.c.receptance.position, ReceptancePosition::midspan);
  EXPECT_DOUBLE_EQ(r.c.receptance.fmin_hz, 10.0);
  EXPECT_DOUBLE_EQ(r.c.receptance.fmax_hz, 2000.0);
  EXPECT_DOUBLE_EQ(r.c.receptance.df_hz, 5.0);
}

TEST(TrackCaseBlocks, SleepersLieAtMultiplesOfTheSpacingAroundTheCentreSleeper) {
  // x_k = (k − ⌊N/2⌋) d: for N = 100 the rail runs from −30 m to 29.4 m, sleeper 50 at x = 0.
  const ReadResult r = read(CaseText::shipped().str());
  ASSERT_THAT(r.errors, IsEmpty()) << r.message();
  EXPECT_DOUBLE_EQ(r.c.track.sleeper_x_m(0), -30.0);
  EXPECT_DOUBLE_EQ(r.c.track.sleeper_x_m(50), 0.0);
  EXPECT_DOUBLE_EQ(r.c.track.sleeper_x_m(99), 29.4);
  TrackModel odd = r.c.track;
  odd.sleeper_count = 101;
  EXPECT_DOUBLE_EQ(odd.sleeper_x_m(0), -30.0);
  EXPECT_DOUBLE_EQ(odd.sleeper_x_m(100), 30.0);
}

TEST(TrackCaseBlocks, MissingBlockIsAnError) {
  for (const char* block : {"vehicle", "track", "contact", "defect", "simulation"}) {
    const ReadResult r = read(CaseText::shipped().remove_block(block).str());
    EXPECT_THAT(r.message(), HasSubstr(std::string("case.toml: missing required block [") + block + "]"))
        << block;
  }
}

TEST(TrackCaseBlocks, UnknownTopLevelKeyIsAnError) {
  const std::string text = "titel = \"x\"\n" + CaseText::shipped().str();
  EXPECT_THAT(read(text).message(), HasSubstr("case.toml:1: unknown key 'titel'; did you mean 'title'?"));
}

// ---- bad inputs of every block ------------------------------------------------------------

/// One bad input: `key` of `block` set to `value` (or removed when `value` is empty; or, when
/// `added` is set, the line "key = value" added to the block), and the error it must give.
struct BadInput {
  const char* name;  ///< test name
  const char* block;
  const char* key;
  const char* value;     ///< "" removes the key
  bool added;            ///< add "key = value" instead of replacing the key's line
  const char* expected;  ///< the message after "case.toml:<line>: "
  std::size_t errors;    ///< how many problems the input gives
};

class TrackCaseBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(TrackCaseBadInput, NamesFileLineKeyValueAndRule) {
  const BadInput& p = GetParam();
  CaseText file = CaseText::shipped();
  std::size_t line = 0;
  if (p.added) {
    file.add(p.block, std::string(p.key) + " = " + p.value);
    line = file.header_line(p.block) + 1;
  } else if (std::string_view(p.value).empty()) {
    file.remove(p.block, p.key);
    line = file.header_line(p.block);  // a missing key is reported on its block's line
  } else {
    file.set(p.block, p.key, p.value);
    line = file.line(p.block, p.key);
  }
  const ReadResult r = read(file.str());
  EXPECT_THAT(r.message(), HasSubstr(at_line(line) + p.expected));
  EXPECT_EQ(r.errors.size(), p.errors) << r.message();
}

const BadInput kBadInputs[] = {
    // [vehicle]
    {"VehicleSpeedMissing", "vehicle", "speed_m_per_s", "", false,
     "missing required key 'vehicle.speed_m_per_s' (must be a finite number in [0, 150])", 1},
    {"VehicleSpeedString", "vehicle", "speed_m_per_s", "\"30 km/h\"", false,
     "'vehicle.speed_m_per_s' = \"30 km/h\": must be a number, not a string", 1},
    {"VehicleSpeedTooHigh", "vehicle", "speed_m_per_s", "150.5", false,
     "'vehicle.speed_m_per_s' = 150.5: must be a finite number in [0, 150]", 1},
    {"VehicleSpeedNegative", "vehicle", "speed_m_per_s", "-1.0", false,
     "'vehicle.speed_m_per_s' = -1.0: must be a finite number in [0, 150]", 1},
    {"VehicleCarbodyMassZero", "vehicle", "carbody_mass_kg", "0.0", false,
     "'vehicle.carbody_mass_kg' = 0.0: must be a finite number > 0", 1},
    {"VehicleWheelbaseZero", "vehicle", "wheelbase_m", "0", false,
     "'vehicle.wheelbase_m' = 0: must be a finite number in (0, 20]", 1},
    {"VehicleMotorMassNegative", "vehicle", "motor_mass_kg", "-500.0", false,
     "'vehicle.motor_mass_kg' = -500.0: must be a finite number >= 0", 1},
    {"VehicleWheelRadiusTooLarge", "vehicle", "wheel_radius_m", "2.5", false,
     "'vehicle.wheel_radius_m' = 2.5: must be a finite number in (0, 2]", 1},
    {"VehicleGravityTooLarge", "vehicle", "gravity_m_per_s2", "101", true,
     "'vehicle.gravity_m_per_s2' = 101: must be a finite number in [0, 100]", 1},
    {"VehicleUnknownKey", "vehicle", "wheel_base_m", "1.7", true,
     "unknown key 'vehicle.wheel_base_m'; did you mean 'wheelbase_m'?", 1},
    // [track]
    {"TrackSleeperCountMissing", "track", "sleeper_count", "", false,
     "missing required key 'track.sleeper_count' (an integer in [5, 100000])", 1},
    {"TrackSleeperCountFloat", "track", "sleeper_count", "100.0", false,
     "'track.sleeper_count' = 100.0: must be an integer, not a float", 1},
    {"TrackSleeperCountTooSmall", "track", "sleeper_count", "2", false,
     "'track.sleeper_count' = 2: must be an integer in [5, 100000]", 1},
    {"TrackSpacingZero", "track", "sleeper_spacing_m", "0.0", false,
     "'track.sleeper_spacing_m' = 0.0: must be a finite number in (0, 5]", 1},
    {"TrackElementsPerSpanTooMany", "track", "elements_per_span", "65", false,
     "'track.elements_per_span' = 65: must be an integer in [1, 64]", 1},
    {"TrackRailModulusString", "track", "rail_youngs_modulus_pa", "\"210 GPa\"", false,
     "'track.rail_youngs_modulus_pa' = \"210 GPa\": must be a number, not a string", 1},
    {"TrackRailpadDampingNegative", "track", "railpad_damping_n_s_per_m", "-1.0", false,
     "'track.railpad_damping_n_s_per_m' = -1.0: must be a finite number >= 0", 1},
    {"TrackBallastStiffnessMissing", "track", "ballast_stiffness_n_per_m", "", false,
     "missing required key 'track.ballast_stiffness_n_per_m' (must be a finite number > 0)", 1},
    {"TrackRailsPerSleeperThree", "track", "rails_per_sleeper", "3", true,
     "'track.rails_per_sleeper' = 3: must be an integer in [1, 2]", 1},
    {"TrackUnknownKey", "track", "sleeper_mass", "125.5", true,
     "unknown key 'track.sleeper_mass'; did you mean 'sleeper_mass_kg'?", 1},
    // [contact]
    {"ContactLawUnknown", "contact", "law", "\"Hertz\"", false,
     "'contact.law' = \"Hertz\": must be one of \"linear\", \"hertz\"", 1},
    {"ContactHertzConstantMissing", "contact", "hertz_constant_n_per_m1p5", "", false,
     "missing required key 'contact.hertz_constant_n_per_m1p5' (must be a finite number > 0)", 1},
    {"ContactLinearStiffnessNegative", "contact", "linear_stiffness_n_per_m", "-1e9", true,
     "'contact.linear_stiffness_n_per_m' = -1000000000.0: must be a finite number >= 0", 1},
    {"ContactUnknownKey", "contact", "hertz_constant", "8.7e10", true, "unknown key 'contact.hertz_constant'",
     1},
    // [defect]
    {"DefectKindMissing", "defect", "kind", "", false,
     "missing required key 'defect.kind' (one of \"none\", \"step\", \"bump\", "
     "\"dipped_joint\", \"measured\")",
     1},
    {"DefectKindUnknown", "defect", "kind", "\"crack\"", false,
     "'defect.kind' = \"crack\": must be one of \"none\", \"step\", \"bump\", \"dipped_joint\", "
     "\"measured\"",
     1},
    {"DefectStepHeightZero", "defect", "height_m", "0.0", false,
     "'defect.height_m' = 0: a step must have a non-zero height (use kind = \"none\")", 1},
    {"DefectHeightTooLarge", "defect", "height_m", "0.06", false,
     "'defect.height_m' = 0.06: must be a finite number in [-0.05, 0.05]", 1},
    {"DefectLengthZero", "defect", "length_m", "0.0", false,
     "'defect.length_m' = 0.0: must be a finite number in (0, 10]", 1},
    {"DefectPositionMissing", "defect", "x_m", "", false,
     "missing required key 'defect.x_m' (must be a finite number)", 1},
    {"DefectFilterNotABoolean", "defect", "wheel_radius_filter", "1", false,
     "'defect.wheel_radius_filter' = 1: must be true or false, not an integer", 1},
    {"DefectProfileWithAStep", "defect", "profile_csv", "\"profile.csv\"", true,
     "'defect.profile_csv' is not used with kind = \"step\": remove it", 1},
    {"DefectUnknownKey", "defect", "heigth_m", "1e-3", true,
     "unknown key 'defect.heigth_m'; did you mean 'height_m'?", 1},
    // [simulation]
    {"SimulationDurationMissing", "simulation", "duration_s", "", false,
     "missing required key 'simulation.duration_s' (must be a finite number in (0, 100])", 1},
    {"SimulationDurationZero", "simulation", "duration_s", "0.0", false,
     "'simulation.duration_s' = 0.0: must be a finite number in (0, 100]", 1},
    {"SimulationOutputStepLongerThanRun", "simulation", "output_step_s", "0.7", false,
     "'simulation.output_step_s' = 0.7: must be <= duration_s = 0.6", 1},
    {"SimulationToleranceTooLoose", "simulation", "relative_tolerance", "0.1", false,
     "'simulation.relative_tolerance' = 0.1: must be a finite number in [1e-12, 0.01]", 1},
    {"SimulationMaxStepNegative", "simulation", "max_step_s", "-1e-3", false,
     "'simulation.max_step_s' = -0.001: must be a finite number >= 0", 1},
    {"SimulationMaxStepsTooFew", "simulation", "max_steps", "50", false,
     "'simulation.max_steps' = 50: must be an integer in [100, 1000000000]", 1},
    {"SimulationMaxOrderSix", "simulation", "max_order", "6", false,
     "'simulation.max_order' = 6: must be an integer in [1, 5]", 1},
    {"SimulationQuasiStaticString", "simulation", "quasi_static_start", "\"yes\"", false,
     "'simulation.quasi_static_start' = \"yes\": must be true or false, not a string", 1},
    {"SimulationUnknownKey", "simulation", "duration", "0.6", true,
     "unknown key 'simulation.duration'; did you mean 'duration_s'?", 1},
    // [receptance]
    {"ReceptancePositionUnknown", "receptance", "position", "\"rail\"", false,
     "'receptance.position' = \"rail\": must be one of \"midspan\", \"sleeper\"", 1},
    {"ReceptanceFmaxBelowFmin", "receptance", "fmax_hz", "5.0", false,
     "'receptance.fmax_hz' = 5: must be > fmin_hz = 10", 1},
    {"ReceptanceStepZero", "receptance", "df_hz", "0", false,
     "'receptance.df_hz' = 0: must be a finite number > 0", 1},
    {"ReceptanceUnknownKey", "receptance", "f_max_hz", "100.0", true,
     "unknown key 'receptance.f_max_hz'; did you mean 'fmax_hz'?", 1},
};

INSTANTIATE_TEST_SUITE_P(EveryBlock, TrackCaseBadInput, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(TrackCaseBlocks, KeysOfAnotherDefectKindAreNamedAsUnused) {
  CaseText file = CaseText::shipped();
  file.set("defect", "kind", "\"none\"");
  const ReadResult r = read(file.str());
  ASSERT_EQ(r.errors.size(), 3u) << r.message();
  EXPECT_THAT(r.message(), AllOf(HasSubstr(at_line(file.line("defect", "x_m")) +
                                           "'defect.x_m' is not used with kind = \"none\": remove it"),
                                 HasSubstr("'defect.height_m' is not used with kind = \"none\""),
                                 HasSubstr("'defect.length_m' is not used with kind = \"none\"")));
  file.remove("defect", "x_m").remove("defect", "height_m").remove("defect", "length_m");
  const ReadResult none = read(file.str());
  EXPECT_THAT(none.errors, IsEmpty()) << none.message();
  EXPECT_EQ(none.c.defect.kind, DefectKind::none);
}

TEST(TrackCaseBlocks, BumpAndDippedJointNeedAPositiveHeight) {
  for (const char* kind : {"\"bump\"", "\"dipped_joint\""}) {
    CaseText file = CaseText::shipped();
    file.set("defect", "kind", kind).set("defect", "height_m", "-1e-3");
    const ReadResult r = read(file.str());
    ASSERT_EQ(r.errors.size(), 1u) << kind << "\n" << r.message();
    EXPECT_THAT(r.errors[0], HasSubstr(at_line(file.line("defect", "height_m")) +
                                       "'defect.height_m' = -0.001: must be a finite number in "
                                       "(0, 0.05]"));
  }
}

TEST(TrackCaseBlocks, AllProblemsOfSeveralBlocksAreReportedTogether) {
  CaseText file = CaseText::shipped();
  file.set("vehicle", "speed_m_per_s", "-1.0")
      .set("track", "sleeper_count", "1")
      .set("contact", "law", "\"quadratic\"")
      .set("simulation", "max_order", "0");
  const ReadResult r = read(file.str());
  EXPECT_EQ(r.errors.size(), 4u) << r.message();
  EXPECT_THAT(r.message(),
              AllOf(HasSubstr("'vehicle.speed_m_per_s' = -1.0"), HasSubstr("'track.sleeper_count' = 1"),
                    HasSubstr("'contact.law' = \"quadratic\""), HasSubstr("'simulation.max_order' = 0")));
}

// ---- cross-block layout rules -------------------------------------------------------------

TEST(TrackCaseLayout, WheelsStartingTooCloseToTheRailEndNameTrack) {
  // N = 100, d = 0.6 m: the rail starts at −30 m; the rear axle (1.7 m behind the front one)
  // must start at or after −30 + 2 d = −28.8 m, i.e. the front axle at or after −27.1 m.
  CaseText file = CaseText::shipped();
  file.set("vehicle", "front_axle_start_x_m", "-27.2");
  const ReadResult r = read(file.str());
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0],
              AllOf(HasSubstr(at_line(file.header_line("track")) + "'track' has sleepers from x = "
                                                                   "-30.000 m to 29.400 m"),
                    HasSubstr("from x = -28.900 m (rear axle at t = 0)"),
                    HasSubstr("the wheels must stay two spans inside the rail")));
  file.set("vehicle", "front_axle_start_x_m", "-27.0");
  EXPECT_THAT(read(file.str()).errors, IsEmpty());
}

TEST(TrackCaseLayout, WheelsRunningOffTheRailNameTrack) {
  // At 8.3333 m/s from −0.8583 m, a 4 s run ends at 32.5 m, beyond the rail end 29.4 m.
  CaseText file = CaseText::shipped();
  file.set("simulation", "duration_s", "4.0");
  const ReadResult r = read(file.str());
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0],
              AllOf(HasSubstr("'track' has sleepers"), HasSubstr("to 32.475 m (front axle at the end)"),
                    HasSubstr("raise track.sleeper_count or move "
                              "vehicle.front_axle_start_x_m")));
  // More sleepers make the same run valid.
  file.set("track", "sleeper_count", "120");
  EXPECT_THAT(read(file.str()).errors, IsEmpty());
}

TEST(TrackCaseLayout, DefectOffTheRailNamesDefect) {
  CaseText file = CaseText::shipped();
  file.set("defect", "x_m", "40.0");
  const ReadResult r = read(file.str());
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0], AllOf(HasSubstr(at_line(file.header_line("defect")) + "'defect' from "
                                                                                 "x = 40 m"),
                                 HasSubstr("does not lie on the rail (-30.000 m to 29.400 m)")));
}

// ---- measured defect profiles -------------------------------------------------------------

/// The shipped case with a measured defect read from `profile_file`.
CaseText measured_case(const std::string& profile_file) {
  CaseText file = CaseText::shipped();
  file.set("defect", "kind", "\"measured\"")
      .remove("defect", "x_m")
      .remove("defect", "height_m")
      .remove("defect", "length_m")
      .add("defect", "profile_csv = \"" + profile_file + "\"");
  return file;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TEST(MeasuredProfile, ValidProfileIsReadRelativeToTheCaseFile) {
  const fs::path dir = test::temporary_folder("case_blocks_measured_valid");
  write_text(dir / "profile.csv",
             "# rail head height along the track\nx_m,height_m\n-0.01,0\n0.0,-2e-4\n0.02,1e-4\n");
  write_text(dir / "case.toml", measured_case("profile.csv").str());
  // Read from the file, as the program does: the profile is found next to the case file
  // whatever the working folder is.
  CaseDocument document = CaseDocument::parse_file(dir / "case.toml");
  const ReadResult r = read_document(document);
  ASSERT_THAT(r.errors, IsEmpty()) << r.message();
  EXPECT_EQ(r.c.defect.kind, DefectKind::measured);
  EXPECT_THAT(r.c.defect.profile_x_m, ElementsAre(-0.01, 0.0, 0.02));
  EXPECT_THAT(r.c.defect.profile_height_m, ElementsAre(0.0, -2e-4, 1e-4));
  // The defect starts where the profile starts and is as long as the profile.
  EXPECT_DOUBLE_EQ(r.c.defect.x_m, -0.01);
  EXPECT_DOUBLE_EQ(r.c.defect.length_m, 0.03);
}

TEST(MeasuredProfile, NonIncreasingPositionNamesTheKeyTheFileAndTheLine) {
  const fs::path dir = test::temporary_folder("case_blocks_measured_order");
  write_text(dir / "profile.csv", "x_m,height_m\n0.0,0\n0.01,1e-4\n# a comment\n0.01,2e-4\n");
  const CaseText file = measured_case("profile.csv");
  const ReadResult r = read(file.str(), dir);
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0], AllOf(HasSubstr(at_line(file.line("defect", "profile_csv")) +
                                           "'defect.profile_csv' = \"profile.csv\""),
                                 HasSubstr((dir / "profile.csv").string() +
                                           ":5: x_m = 0.01: must be greater than the previous x_m = 0.01")));
}

TEST(MeasuredProfile, MissingFileNamesTheKey) {
  const fs::path dir = test::temporary_folder("case_blocks_measured_missing");
  const CaseText file = measured_case("absent.csv");
  const ReadResult r = read(file.str(), dir);
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0], AllOf(HasSubstr(at_line(file.line("defect", "profile_csv")) +
                                           "'defect.profile_csv' = \"absent.csv\""),
                                 HasSubstr((dir / "absent.csv").string() + ": cannot open the CSV file")));
}

TEST(MeasuredProfile, MissingProfileKeyIsAnError) {
  CaseText file = CaseText::shipped();
  file.set("defect", "kind", "\"measured\"")
      .remove("defect", "x_m")
      .remove("defect", "height_m")
      .remove("defect", "length_m");
  const ReadResult r = read(file.str());
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0],
              HasSubstr(at_line(file.header_line("defect")) + "missing required key 'defect.profile_csv'"));
}

TEST(MeasuredProfile, BadProfileContentsNameTheKeyAndTheFile) {
  const fs::path dir = test::temporary_folder("case_blocks_measured_bad");
  struct Case {
    const char* csv;
    const char* expected;
  };
  const Case cases[] = {
      {"x_m,height_m\n0,0\n", "1 data rows: a profile needs at least 2"},
      {"x_m,z_m\n0,0\n1,0\n", "no column 'height_m'"},
      {"x_m,height_m\n0,0\n0.1,0.06\n", ":3: height_m = 0.06: must be within ±0.05 m"},
      {"x_m,height_m\n0,0\n0.1,abc\n", ":3: column 'height_m' = \"abc\": must be a number"},
  };
  for (const Case& c : cases) {
    write_text(dir / "profile.csv", c.csv);
    const ReadResult r = read(measured_case("profile.csv").str(), dir);
    ASSERT_EQ(r.errors.size(), 1u) << c.csv << "\n" << r.message();
    EXPECT_THAT(r.errors[0], AllOf(HasSubstr("'defect.profile_csv' = \"profile.csv\""),
                                   HasSubstr((dir / "profile.csv").string()), HasSubstr(c.expected)))
        << c.csv;
  }
}

TEST(MeasuredProfile, ProfileOffTheRailNamesDefect) {
  const fs::path dir = test::temporary_folder("case_blocks_measured_off_rail");
  write_text(dir / "profile.csv", "x_m,height_m\n29.0,0\n31.0,1e-4\n");
  const ReadResult r = read(measured_case("profile.csv").str(), dir);
  ASSERT_EQ(r.errors.size(), 1u) << r.message();
  EXPECT_THAT(r.errors[0],
              AllOf(HasSubstr("'defect' from x = 29 m to 31 m"), HasSubstr("does not lie on the rail")));
}

}  // namespace
}  // namespace railvib::vehicle_track
