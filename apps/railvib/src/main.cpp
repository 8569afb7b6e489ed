// railvib: ground vibration from railway vehicles crossing track defects.
// Exit codes: 0 success, 1 runtime or numerical error, 2 bad usage or bad input.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "railvib/common/errors.hpp"

int main(int argc, char** argv) {
  using namespace railvib::app;
  CLI::App app{
      "railvib: ground vibration from railway vehicles crossing track defects.\n"
      "Without CASE, a command uses the embedded Brussels T2000 case."};
  app.set_version_flag("--version", std::string("railvib ") + RAILVIB_VERSION);
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "Print only warnings and errors");

  CheckArgs check;
  auto* check_cmd = app.add_subcommand(
      "check", "Validate a case file and print the derived quantities (modes, loads, stiffness)");
  check_cmd->add_option("CASE", check.case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  check_cmd->add_flag("--template", check.print_template,
                      "Print a commented template of a case file and exit");

  TrackArgs track;
  auto* track_cmd = app.add_subcommand(
      "track", "Run the vehicle-track model: sleeper forces on the soil, vehicle response");
  track_cmd->add_option("CASE", track.case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  track_cmd->add_option("--out", track.out_dir, "Output folder")->required();

  ReceptanceArgs receptance;
  auto* receptance_cmd =
      app.add_subcommand("receptance", "Compute the track's vertical receptance (rail displacement / force)");
  receptance_cmd->add_option("CASE", receptance.case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  receptance_cmd->add_option("--fmin", receptance.fmin_hz, "Lowest frequency [Hz] (default: case)");
  receptance_cmd->add_option("--fmax", receptance.fmax_hz, "Highest frequency [Hz] (default: case)");
  receptance_cmd->add_option("--df", receptance.df_hz, "Frequency step [Hz] (default: case)");
  receptance_cmd->add_option("--position", receptance.position, "midspan | sleeper (default: case)");
  receptance_cmd->add_option("--out", receptance.out_file, "Output CSV file")->required();

  HalfspaceArgs halfspace;
  auto* halfspace_cmd = app.add_subcommand(
      "halfspace", "Green's functions of the layered halfspace at the receivers (frf.csv); time responses");
  halfspace_cmd->add_option("CASE", halfspace.case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  halfspace_cmd->add_option("--out", halfspace.out_dir, "Output folder")->required();
  halfspace_cmd->add_flag(
      "--components", halfspace.components,
      "Also frf_matrix.csv: displacements along x, y, z under loads along x, y, z (z up)");
  auto* time_flag = halfspace_cmd->add_flag(
      "--time", halfspace.time, "Also receivers.csv: the velocities under halfspace.force_history");
  halfspace_cmd
      ->add_option("--loads", halfspace.loads_dir,
                   "A `railvib track` output folder: receivers.csv from its sleeper forces")
      ->check(CLI::ExistingDirectory)
      ->excludes(time_flag);

  SoilArgs soil;
  auto* soil_cmd = app.add_subcommand(
      "soil",
      "3D FE soil (explicit, Lysmer dashpots) under the sleeper forces of a track run, or under the "
      "[halfspace] validation load with --time");
  soil_cmd->add_option("CASE", soil.case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  auto* soil_loads = soil_cmd
                         ->add_option("--loads", soil.loads_dir,
                                      "A `railvib track` output folder (sleepers.csv, sleeper_forces.csv)")
                         ->check(CLI::ExistingDirectory);
  soil_cmd
      ->add_flag("--time", soil.time,
                 "Validation load instead: the [halfspace] load (point, circle or rectangle) at the origin "
                 "with halfspace.force_history, from rest")
      ->excludes(soil_loads);
  soil_cmd->add_option("--out", soil.out_dir, "Output folder")->required();

  ValidateArgs validate;
  auto* validate_cmd = app.add_subcommand(
      "validate", "Run a validation study of the paper against this suite's references (CSV and JSON)");
  validate_cmd
      ->add_option("--case", validate.case_name,
                   "The study: domain-size (the axisymmetric FE/IE model against the halfspace for domain "
                   "sizes 0.5-4 Rayleigh wavelengths, frequency and time domain; the paper's Fig. 4)")
      ->required()
      ->check(CLI::IsMember({"domain-size"}));
  validate_cmd
      ->add_option(
          "CASE", validate.case_file,
          "Case file (TOML) giving the soil ([[soil.layers]]) and a [domain_size] block; default: the "
          "paper's validation soil")
      ->check(CLI::ExistingFile);
  validate_cmd->add_flag("--quick", validate.quick, "Fewer frequencies and domain sizes (for CI)");
  validate_cmd->add_option("--out", validate.out_dir, "Output folder")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  spdlog::set_pattern("railvib: %v");
  spdlog::set_level(quiet ? spdlog::level::warn : spdlog::level::info);
  try {
    if (*check_cmd) return run_check(check);
    if (*track_cmd) return run_track(track);
    if (*receptance_cmd) return run_receptance(receptance);
    if (*halfspace_cmd) return run_halfspace(halfspace);
    if (*soil_cmd) return run_soil(soil);
    if (*validate_cmd) return run_validate(validate);
  } catch (const railvib::InvalidInput& e) {
    std::fprintf(stderr, "railvib: error: %s\n", e.what());
    return 2;
  } catch (const railvib::NumericalError& e) {
    std::fprintf(stderr, "railvib: numerical failure: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "railvib: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
