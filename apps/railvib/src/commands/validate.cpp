// `railvib validate [--case NAME] [CASE] --out DIR [--quick]`: the validation suite
// (validation/suite: railvib/validation/suite.hpp).
#include <fmt/format.h>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/validation/suite.hpp"

namespace railvib::app {

int run_validate(const ValidateArgs& args) {
  if (args.case_name == "lysmer-absorption" && !args.case_file.empty()) {
    throw InvalidInput(fmt::format(
        "{}: validate --case lysmer-absorption takes no case file (its medium is fixed: nu = 0.25, "
        "Lysmer & Kuhlemeyer's)",
        args.case_file));
  }
  return validation::run_validation_suite(args);
}

VerbAction define_validate(CLI::App& command) {
  auto args = std::make_shared<ValidateArgs>();
  command
      .add_option("--case", args->case_name,
                  "One case: lamb (halfspace vs Pekeris), fe-halfspace (3D FE vs halfspace, homogeneous "
                  "and layered), domain-size (Fig. 4), lysmer-absorption (Fig. 2), falling-weight (Fig. "
                  "5), tram (Figs. 6-9, both soil methods), calibration (synthesize and fit back); "
                  "default: every case")
      ->check(CLI::IsMember({"lamb", "fe-halfspace", "domain-size", "lysmer-absorption", "falling-weight",
                             "tram", "calibration"}));
  command
      .add_option("CASE", args->case_file,
                  "Case file (TOML): domain-size takes its soil ([[soil.layers]]) and [domain_size] block "
                  "(default: the paper's validation soil); tram runs it (default: the embedded T2000 case)")
      ->check(CLI::ExistingFile);
  command.add_flag(
      "--quick", args->quick,
      "The CI variant: coarser meshes, fewer frequencies, angles and domain sizes, shorter records");
  command.add_option("--out", args->out_dir, "Output folder")->required();
  return [args] { return run_validate(*args); };
}

}  // namespace railvib::app
