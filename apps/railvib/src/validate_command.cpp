// `railvib validate --case domain-size [CASE] --out DIR [--quick]`: the paper's domain-size study
// (validation/domain_size_study.hpp) on the soil of CASE or on the paper's validation soil.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/validation/domain_size_study.hpp"

namespace railvib::app {

namespace {

using validation::DomainSizeStudySpec;

/// The study's set-up from CASE: [[soil.layers]] and the optional [domain_size] block (every other
/// block belongs to other commands and is left alone).
DomainSizeStudySpec read_domain_size_case(const std::string& case_file, bool quick) {
  DomainSizeStudySpec spec = quick ? DomainSizeStudySpec::quick() : DomainSizeStudySpec{};
  if (case_file.empty()) return spec;
  CaseDocument document = CaseDocument::parse_file(case_file);
  CaseTable root = document.root();
  const auto layers = read_soil_layers(root);
  validation::read_domain_size_block(root, quick, spec);
  skip_case_blocks(root);
  root.reject_unknown_keys();
  document.throw_if_errors();
  if (layers.empty()) {
    throw InvalidInput(document.source_name() +
                       ": [[soil.layers]] is missing: the domain-size study needs the soil");
  }
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (!(layers[i].damping_ratio > 0.0)) {
      throw InvalidInput(fmt::format(
          "{}: soil.layers[{}].damping_ratio = {}: must be > 0 for the domain-size study (the halfspace "
          "reference is singular on the real frequency axis without damping)",
          document.source_name(), i, layers[i].damping_ratio));
    }
  }
  spec.profile = layers;
  return spec;
}

}  // namespace

int run_validate(const ValidateArgs& args) {
  const DomainSizeStudySpec spec = read_domain_size_case(args.case_file, args.quick);
  const std::filesystem::path dir = std::filesystem::path(args.out_dir) / "domain_size";
  spdlog::info(
      "domain-size study: {} frequencies × {} domain sizes × {} borders in the frequency domain, {} "
      "time-domain models",
      spec.frequencies_hz.size(), spec.domain_sizes_in_rayleigh_wavelengths.size(),
      spec.frequency_borders.size(), spec.time_domain ? spec.domain_sizes_in_rayleigh_wavelengths.size() : 0);
  const auto study =
      validation::run_domain_size_study(spec, [](const std::string& line) { spdlog::info("{}", line); });
  validation::write_domain_size_study(study, dir);
  const auto verdict = validation::judge_domain_size_study(study);
  const std::size_t last = spec.receivers_m.size() - 1;
  std::printf("frequency domain: worst | |u_z|/|u_z,ref| - 1 | at %g m over the frequencies\n",
              spec.receivers_m[last]);
  std::printf("  T_d/λ_R");
  for (auto b : spec.frequency_borders) std::printf("  %18s", validation::border_name(b));
  std::printf("\n");
  for (double n : spec.domain_sizes_in_rayleigh_wavelengths) {
    std::printf("  %7.2f", n);
    for (auto b : spec.frequency_borders) {
      const double e = validation::worst_frequency_error(study, b, n, last);
      std::printf("  %18s", std::isnan(e) ? "outside" : fmt::format("{:.1f} %", 100.0 * e).c_str());
    }
    std::printf("\n");
  }
  if (!study.time.empty()) {
    std::printf("time domain at %g m: peak ratio, correlation, spectrum error\n", spec.receivers_m[last]);
    for (const auto& run : study.time) {
      if (!run.receiver_inside[last]) continue;
      std::printf("  %7.2f  %18s  %8.4f  %8.4f  %6.1f %%\n", run.domain_size_in_rayleigh_wavelengths,
                  validation::border_name(run.border), run.peak_ratio[last], run.correlation[last],
                  100.0 * run.spectrum_error[last]);
    }
  }
  std::printf("%s\n", verdict.conclusion.c_str());
  spdlog::info(
      "wrote domain_size.json, table_frequency.csv, table_time_*.csv, frequency_*.csv and "
      "time_response_*.csv "
      "in {} ({:.1f} s frequency domain, {:.1f} s time domain)",
      dir.string(), study.frequency_seconds, study.time_seconds);
  return 0;
}

}  // namespace railvib::app
