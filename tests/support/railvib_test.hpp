// Shared helpers of railvib's tests: a tolerance check that states both bounds, and access to
// the shipped Brussels T2000 case.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

namespace railvib::test {

/// |actual − expected| <= rel·|expected| + abs, with both values, the difference and the bound
/// in the failure message (Catch2's WithinRel || WithinAbs).
inline ::testing::AssertionResult is_close(double actual, double expected, double rel, double abs) {
  const double difference = std::abs(actual - expected);
  const double bound = rel * std::abs(expected) + abs;
  if (difference <= bound) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out.precision(17);
  out << "actual " << actual << ", expected " << expected << ", |difference| " << difference << " > bound "
      << bound << " (rel " << rel << ", abs " << abs << ")";
  return ::testing::AssertionFailure() << out.str();
}

/// The source tree (set by CMake).
inline std::filesystem::path source_dir() { return RAILVIB_SOURCE_DIR; }

/// The shipped case file of the paper.
inline std::filesystem::path default_case_path() {
  return source_dir() / "datasets" / "brussels_t2000" / "case.toml";
}

/// A fresh, empty temporary folder for one test.
inline std::filesystem::path temporary_folder(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("railvib_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace railvib::test
