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

  SimulateArgs simulate;
  auto* simulate_cmd = app.add_subcommand(
      "simulate",
      "The whole chain: vehicle-track, sleeper forces on the soil, ground velocity at the receivers, "
      "metrics (run.json, track/, soil/, metrics.json)");
  simulate_cmd->add_option("CASE", simulate.case_file, "Case file (TOML; default: the embedded T2000 case)")
      ->check(CLI::ExistingFile);
  simulate_cmd->add_option("--out", simulate.out_dir, "Run folder")->required();
  simulate_cmd
      ->add_option("--soil-method", simulate.soil_method,
                   "halfspace: the analytical layered halfspace (seconds); fe: the paper's 3D FE soil "
                   "(minutes) (default halfspace)")
      ->check(CLI::IsMember({"halfspace", "fe"}));

  auto* calibrate_cmd = app.add_subcommand(
      "calibrate",
      "Fit the track or the soil of a case to measurements (writes the calibrated case and fit.json)");
  calibrate_cmd->require_subcommand(1);
  CalibrateTrackArgs cal_track;
  auto* cal_track_cmd = calibrate_cmd->add_subcommand(
      "track", "Railpad and ballast stiffness and damping from a measured vertical track receptance");
  cal_track_cmd->add_option("CASE", cal_track.case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  cal_track_cmd
      ->add_option(
          "--receptance", cal_track.receptance_file,
          "Measured receptance: CSV (frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n) or UFF 58 "
          "(.uff/.unv: receptance, mobility or accelerance FRF)")
      ->required()
      ->check(CLI::ExistingFile);
  cal_track_cmd->add_option("--uff-record", cal_track.uff_record, "Which FRF record of a UFF file (0-based)");
  cal_track_cmd->add_option("--fmin", cal_track.fmin_hz, "Lower end of the fitted band [Hz] (default 20)");
  cal_track_cmd->add_option("--fmax", cal_track.fmax_hz, "Upper end of the fitted band [Hz] (default 2000)");
  cal_track_cmd
      ->add_option("--position", cal_track.position, "sleeper | midspan (default: the case's [receptance])")
      ->check(CLI::IsMember({"sleeper", "midspan"}));
  cal_track_cmd->add_flag("--fit-sleeper-mass", cal_track.fit_sleeper_mass, "Also fit the sleeper mass");
  cal_track_cmd->add_option("--magnitude-noise", cal_track.magnitude_noise,
                            "σ of ln|α| of the measurement, if known (weights and χ²)");
  cal_track_cmd->add_option("--phase-noise-deg", cal_track.phase_noise_deg, "σ of its phase [deg], if known");
  cal_track_cmd
      ->add_option("--out", cal_track.out_file, "Calibrated case file (fit.json is written beside it)")
      ->required();
  CalibrateSoilArgs cal_soil;
  auto* cal_soil_cmd = calibrate_cmd->add_subcommand(
      "soil",
      "Top-layer modulus and thickness and the halfspace modulus from falling-weight PPV against distance");
  cal_soil_cmd->add_option("CASE", cal_soil.case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  cal_soil_cmd
      ->add_option("--ppv", cal_soil.ppv_file, "Measured PPV: CSV distance_m,ppv_m_per_s[,component (x|z)]")
      ->required()
      ->check(CLI::ExistingFile);
  cal_soil_cmd
      ->add_option("--force", cal_soil.force_file,
                   "Measured drop force: CSV time_s,force_n (default: the "
                   "modelled drop)")
      ->check(CLI::ExistingFile);
  cal_soil_cmd->add_option("--drop-mass", cal_soil.drop_mass_kg, "Modelled drop: mass [kg] (default 50)");
  cal_soil_cmd->add_option("--drop-height", cal_soil.drop_height_m, "Modelled drop: height [m] (default 1)");
  cal_soil_cmd->add_option("--contact-stiffness", cal_soil.contact_stiffness_n_per_m,
                           "Modelled drop: buffer stiffness [N/m] (default 7.9e5: a 25 ms pulse)");
  cal_soil_cmd->add_option("--plate-radius", cal_soil.plate_radius_m,
                           "Loading plate radius [m] (default 0.15)");
  cal_soil_cmd
      ->add_option("--fit-damping", cal_soil.fit_damping,
                   "Also fit the damping: alone (or 'common'), one factor on every layer's ratio; "
                   "'per-layer', the top layer's and the halfspace's ratios")
      ->expected(0, 1)
      ->default_str("common");
  cal_soil_cmd->add_option("--lowpass-hz", cal_soil.lowpass_hz,
                           "The recorder's low-pass filter [Hz]: the model passes the same 4th-order "
                           "Butterworth (default: none, the model's band converges up to the record's)");
  cal_soil_cmd->add_option("--highpass-hz", cal_soil.highpass_hz,
                           "The recorder's high-pass filter [Hz] (4th-order Butterworth; default: none)");
  cal_soil_cmd->add_option("--band-hz", cal_soil.band_hz,
                           "Fix the model's band limit [Hz] (default: converged at the start profile)");
  cal_soil_cmd->add_option("--noise", cal_soil.noise, "σ of ln PPV of the measurement, if known");
  cal_soil_cmd->add_option("--out", cal_soil.out_file, "Calibrated case file (fit.json is written beside it)")
      ->required();

  SynthesizeArgs synth;
  auto* synth_cmd = app.add_subcommand(
      "synthesize",
      "Write SYNTHETIC measurements (receptance or falling-weight PPV) of a case's known parameters, "
      "with seeded noise, and the truth");
  synth_cmd->add_option("WHAT", synth.what, "track | soil")
      ->required()
      ->check(CLI::IsMember({"track", "soil"}));
  synth_cmd->add_option("CASE", synth.case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  synth_cmd->add_option("--seed", synth.seed, "Seed of the noise (std::mt19937)");
  synth_cmd->add_option("--out", synth.out_dir, "Output folder")->required();

  ValidateArgs validate;
  auto* validate_cmd = app.add_subcommand(
      "validate",
      "Run the validation suite (or one case): each case with its criteria and pass/fail, CSVs and "
      "validation.json for `railvib report`; exit 1 when a case fails");
  validate_cmd
      ->add_option("--case", validate.case_name,
                   "One case: lamb (halfspace vs Pekeris), fe-halfspace (3D FE vs halfspace, homogeneous "
                   "and layered), domain-size (Fig. 4), lysmer-absorption (Fig. 2), falling-weight (Fig. "
                   "5), tram (Figs. 6-9, both soil methods), calibration (synthesize and fit back); "
                   "default: every case")
      ->check(CLI::IsMember({"lamb", "fe-halfspace", "domain-size", "lysmer-absorption", "falling-weight",
                             "tram", "calibration"}));
  validate_cmd
      ->add_option("CASE", validate.case_file,
                   "Case file (TOML): domain-size takes its soil ([[soil.layers]]) and [domain_size] block "
                   "(default: the paper's validation soil); tram runs it (default: the embedded T2000 case)")
      ->check(CLI::ExistingFile);
  validate_cmd->add_flag(
      "--quick", validate.quick,
      "The CI variant: coarser meshes, fewer frequencies, angles and domain sizes, shorter records");
  validate_cmd->add_option("--out", validate.out_dir, "Output folder")->required();

  ReportArgs report;
  auto* report_cmd = app.add_subcommand(
      "report",
      "HTML report of a run or validation folder: DIR/report/index.html (self-contained, figures by "
      "python3-matplotlib)");
  report_cmd
      ->add_option("DIR", report.dir,
                   "A `railvib simulate` run folder (run.json) and/or a `railvib validate` folder "
                   "(validation.json)")
      ->required();

  AssessArgs assess;
  auto* assess_cmd = app.add_subcommand(
      "assess",
      "Vibration metrics and verdicts of a run folder's receiver velocities: PPV, KB_F (DIN 4150-2), "
      "1/3-octave levels, Wm/VDV, DIN 4150-3 and FTA (metrics.json and CSVs in RUN_DIR)");
  assess_cmd
      ->add_option("RUN_DIR", assess.run_dir,
                   "A run folder with receivers.csv (`railvib halfspace --loads`, `railvib soil`) or "
                   "soil/receivers.csv (`railvib simulate`)")
      ->required()
      ->check(CLI::ExistingDirectory);
  assess_cmd
      ->add_option(
          "--case", assess.case_file,
          "The run's case: receiver positions and the [assessment] block (default: the embedded case)")
      ->check(CLI::ExistingFile);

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
    if (*simulate_cmd) return run_simulate(simulate);
    if (*receptance_cmd) return run_receptance(receptance);
    if (*halfspace_cmd) return run_halfspace(halfspace);
    if (*soil_cmd) return run_soil(soil);
    if (*validate_cmd) return run_validate(validate);
    if (*cal_track_cmd) return run_calibrate_track(cal_track);
    if (*cal_soil_cmd) return run_calibrate_soil(cal_soil);
    if (*synth_cmd) return run_synthesize(synth);
    if (*report_cmd) return run_report(report);
    if (*assess_cmd) return run_assess(assess);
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
