// The pieces of the suite's studies that read a case or print a table (suite.hpp): the
// domain-size study (domain_size_study.hpp) on the soil of CASE or on the paper's validation soil,
// and the dashpot border's absorbed energy against the angle of incidence (lysmer_absorption.hpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/validation/domain_size_study.hpp"
#include "railvib/validation/lysmer_absorption.hpp"
#include "railvib/validation/suite.hpp"

namespace railvib::validation {

namespace {

/// The study's set-up from CASE: [[soil.layers]] and the optional [domain_size] block (every other
/// block belongs to other commands and is left alone).
DomainSizeStudySpec read_domain_size_case(const std::string& case_file, bool quick) {
  DomainSizeStudySpec spec = quick ? DomainSizeStudySpec::quick() : DomainSizeStudySpec{};
  if (case_file.empty()) return spec;
  CaseDocument document = CaseDocument::parse_file(case_file);
  CaseTable root = document.root();
  const auto layers = read_soil_layers(root);
  read_domain_size_block(root, quick, spec);
  pipeline::skip_case_blocks(root, pipeline::CaseBlocks::soil | pipeline::CaseBlocks::domain_size);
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

DomainSizeStudySpec domain_size_spec(const std::string& case_file, bool quick) {
  return read_domain_size_case(case_file, quick);
}

CaseReport run_lysmer_absorption_case(const std::filesystem::path& suite_dir, bool quick) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "lysmer-absorption";
  report.title =
      "Lysmer-Kuhlemeyer dashpot border: absorbed energy against the angle of incidence (analytic, FE)";
  report.paper_figure = "Fig. 2";
  report.folder = "lysmer_absorption";
  const auto spec = quick ? LysmerAbsorptionSpec::quick() : LysmerAbsorptionSpec{};
  spdlog::info(
      "lysmer-absorption: analytic curves for {} Poisson's ratios, {} FE runs at {:g} elements per "
      "wavelength",
      spec.poisson_ratios.size(), spec.fe_waves.size() * spec.fe_angles_deg.size(),
      spec.fe.elements_per_wavelength);
  const auto study = run_lysmer_absorption_study(
      spec, [](const std::string& line) { spdlog::info("lysmer-absorption: {}", line); });
  const std::filesystem::path dir = suite_dir / report.folder;
  write_lysmer_absorption_study(study, dir);
  const auto verdict = judge_lysmer_absorption(study);
  std::printf(
      "absorbed / incident energy, nu = %g, a = b = 1: FE against the curve (averaged over each packet)\n",
      spec.fe.soil.poisson_ratio);
  std::printf("  wave  angle   FE        curve     plane     error      tolerance\n");
  for (const auto& r : study.fe) {
    std::printf("  %-4s  %5.1f  %.5f  %.5f  %.5f  %+.5f  %.5f%s\n", wave_name(r.wave), r.angle_deg,
                r.absorbed_fe, r.absorbed_packet(), r.absorbed_plane_wave(), r.error(),
                fe_tolerance(r.elements_per_wavelength), fe_run_passes(r) ? "" : "  FAIL");
  }
  std::printf("%s\n%s\n", verdict.conclusion.c_str(), verdict.claim.c_str());
  report.criteria.push_back(at_most("FE: worst |absorbed_FE - absorbed| over its tolerance",
                                    verdict.fe_worst_error_over_tolerance, 1.0));
  if (!study.convergence.empty()) {
    report.criteria.push_back(
        at_least("FE: observed order of the mesh error", verdict.observed_order, kMinimumObservedOrder));
  }
  if (!study.controls.empty()) {
    report.criteria.push_back(
        at_least("controls (impedances exchanged, free border): smallest miss of the a = b = 1 curve "
                 "over the tolerance",
                 verdict.controls_smallest_miss_over_tolerance, 1.0));
  }
  FigureSpec curve;
  curve.id = "lysmer_absorption_curve";
  curve.title = "Absorbed / incident energy against the angle of incidence, a = b = 1 (the paper's Fig. 2)";
  curve.csv = "lysmer_absorption/lysmer_absorption_analytic.csv";
  curve.x = "angle_deg";
  curve.y = {"absorbed_p", "absorbed_sv", "absorbed_p_nu_0_30", "absorbed_sv_nu_0_30"};
  curve.labels = {"P, nu = 0.25", "SV, nu = 0.25", "P, nu = 0.30", "SV, nu = 0.30"};
  curve.xlabel = "angle of incidence [deg]";
  curve.ylabel = "absorbed / incident energy";
  curve.hlines = {{verdict.claim_threshold, "98.5 % (the paper's claim)"}};
  report.figures.push_back(curve);
  FigureSpec fe;
  fe.id = "lysmer_absorption_fe";
  fe.title = "FE measurement (P and SV, nu = 0.25) against the curve averaged over each packet";
  fe.csv = "lysmer_absorption/lysmer_absorption_fe.csv";
  fe.x = "angle_deg";
  fe.y = {"absorbed_fe", "absorbed_analytic"};
  fe.labels = {"FE", "analytic"};
  fe.xlabel = "angle of incidence [deg]";
  fe.ylabel = "absorbed / incident energy";
  fe.kind = "scatter";
  report.figures.push_back(fe);
  report.summary = verdict.conclusion + " " + verdict.claim;
  report.wall_time_s = seconds_since(start);
  spdlog::info(
      "wrote lysmer_absorption.json, lysmer_absorption_analytic.csv and lysmer_absorption_fe.csv in {} "
      "({:.1f} s FE)",
      dir.string(), study.fe_seconds);
  return report;
}

void print_domain_size_tables(const DomainSizeStudySpec& spec, const DomainSizeStudy& study) {
  const std::size_t last = spec.receivers_m.size() - 1;
  std::printf("frequency domain: worst | |u_z|/|u_z,ref| - 1 | at %g m over the frequencies\n",
              spec.receivers_m[last]);
  std::printf("  T_d/λ_R");
  for (auto b : spec.frequency_borders) std::printf("  %18s", border_name(b));
  std::printf("\n");
  for (double n : spec.domain_sizes_in_rayleigh_wavelengths) {
    std::printf("  %7.2f", n);
    for (auto b : spec.frequency_borders) {
      const double e = worst_frequency_error(study, b, n, last);
      std::printf("  %18s", std::isnan(e) ? "outside" : fmt::format("{:.1f} %", 100.0 * e).c_str());
    }
    std::printf("\n");
  }
  if (!study.time.empty()) {
    std::printf("time domain at %g m: peak ratio, correlation, spectrum error\n", spec.receivers_m[last]);
    for (const auto& run : study.time) {
      if (!run.receiver_inside[last]) continue;
      std::printf("  %7.2f  %18s  %8.4f  %8.4f  %6.1f %%\n", run.domain_size_in_rayleigh_wavelengths,
                  border_name(run.border), run.peak_ratio[last], run.correlation[last],
                  100.0 * run.spectrum_error[last]);
    }
  }
  std::printf("%s\n", judge_domain_size_study(study).conclusion.c_str());
}

}  // namespace railvib::validation
