// The validation suite's runner in-process (validation/suite): one quick case run through
// run_validation_suite writes validation.json with its criteria and passes; a control: a case
// file whose soil is undamped is refused before the case runs (InvalidInput, not a failed case).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/validation/suite.hpp"
#include "railvib_test.hpp"

namespace railvib::validation {
namespace {

namespace fs = std::filesystem;

TEST(ValidationSuite, AQuickCaseRunsInProcessAndRecordsItsCriteria) {
  const fs::path dir = test::temporary_folder("validation_suite_in_process");
  SuiteOptions options;
  options.case_name = "domain-size";
  options.out_dir = (dir / "suite").string();
  options.quick = true;
  EXPECT_EQ(run_validation_suite(options), 0);
  const nlohmann::json record = nlohmann::json::parse(read_text_file(dir / "suite" / "validation.json"));
  ASSERT_EQ(record["cases"].size(), 1u);
  const auto& only = record["cases"][0];
  EXPECT_EQ(only["name"], "domain-size");
  EXPECT_TRUE(only["passed"].get<bool>());
  EXPECT_GE(only["criteria"].size(), 2u);

  // Control: an undamped soil is the user's to fix, raised before the study runs.
  const fs::path undamped = dir / "undamped.toml";
  write_file_atomically(undamped, [](std::ostream& o) {
    o << "[[soil.layers]]\nyoungs_modulus_pa = 1e8\npoisson_ratio = 0.3\ndensity_kg_per_m3 = 1800\n"
         "damping_ratio = 0.0\n";
  });
  options.case_file = undamped.string();
  EXPECT_THROW((void)run_validation_suite(options), InvalidInput);
  EXPECT_EQ(validation_case_names().size(), 7u);
}

}  // namespace
}  // namespace railvib::validation
