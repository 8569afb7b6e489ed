// The validation suite of `railvib validate`: every case with its criteria and pass/fail, in a
// folder with validation.json for `railvib report` (case_report.hpp). The soil cases live in the
// validation library (soil_cases.hpp); the cases here run the whole chain through the pipeline
// (the tram case: simulate with both soil methods; the calibration round trip: synthesize, then
// calibrate), or read a case and print their tables (domain-size, lysmer-absorption). Each case
// is a function, testable without starting the program.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "railvib/validation/case_report.hpp"
#include "railvib/validation/domain_size_study.hpp"

namespace railvib::validation {

struct SuiteOptions {
  std::string case_name;  ///< one case (validation_case_names()); empty: every case
  std::string
      case_file;  ///< optional: the soil ([[soil.layers]]) and a [domain_size] block; the tram case's case
  std::string out_dir;
  bool quick = false;  ///< the CI variant: fewer frequencies and domain sizes
};

/// The cases of the suite in the order they run (the values of --case).
[[nodiscard]] const std::vector<std::string>& validation_case_names();

/// Runs the cases (every one, or options.case_name) into options.out_dir and writes
/// validation.json. Returns 0 when every case passed, 1 when one failed (its criteria say which).
int run_validation_suite(const SuiteOptions& options);

/// The tram over the rail step (Figs. 6-9): the case (`case_file`, or the embedded one) simulated
/// with both soil methods into suite_dir/tram/, the two compared.
[[nodiscard]] CaseReport run_tram_case(const std::string& case_file, const std::filesystem::path& suite_dir,
                                       bool quick);
/// The calibration round trip: synthetic measurements of the embedded case, fitted back.
[[nodiscard]] CaseReport run_calibration_case(const std::filesystem::path& suite_dir);
/// The domain-size study (Fig. 4) on the soil of `case_file` (the paper's validation soil without one).
[[nodiscard]] CaseReport run_domain_size_case(const std::string& case_file,
                                              const std::filesystem::path& suite_dir, bool quick);
/// The Lysmer–Kuhlemeyer study (Fig. 2) as a case of the suite.
[[nodiscard]] CaseReport run_lysmer_absorption_case(const std::filesystem::path& suite_dir, bool quick);

/// The domain-size study's set-up from CASE ([[soil.layers]] and [domain_size]; the paper's
/// validation soil without a case).
[[nodiscard]] DomainSizeStudySpec domain_size_spec(const std::string& case_file, bool quick);

/// The domain-size study's tables (frequency and time domain) and its conclusion, on stdout.
void print_domain_size_tables(const DomainSizeStudySpec& spec, const DomainSizeStudy& study);

}  // namespace railvib::validation
