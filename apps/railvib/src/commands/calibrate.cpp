// `railvib calibrate track|soil` and `railvib synthesize track|soil`: the site calibrations and
// their synthetic measurements (pipeline/calibration.hpp), their command lines here.
#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/pipeline/calibration.hpp"

namespace railvib::app {

int run_calibrate_track(const CalibrateTrackArgs& args) { return pipeline::calibrate_track(args); }
int run_calibrate_soil(const CalibrateSoilArgs& args) { return pipeline::calibrate_soil(args); }
int run_synthesize(const SynthesizeArgs& args) { return pipeline::synthesize(args); }

VerbAction define_calibrate_track(CLI::App& command) {
  auto args = std::make_shared<CalibrateTrackArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  command
      .add_option(
          "--receptance", args->receptance_file,
          "Measured receptance: CSV (frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n) or UFF 58 "
          "(.uff/.unv: receptance, mobility or accelerance FRF)")
      ->required()
      ->check(CLI::ExistingFile);
  command.add_option("--uff-record", args->uff_record, "Which FRF record of a UFF file (0-based)");
  command.add_option("--fmin", args->fmin_hz, "Lower end of the fitted band [Hz] (default 20)");
  command.add_option("--fmax", args->fmax_hz, "Upper end of the fitted band [Hz] (default 2000)");
  command.add_option("--position", args->position, "sleeper | midspan (default: the case's [receptance])")
      ->check(CLI::IsMember({"sleeper", "midspan"}));
  command.add_flag("--fit-sleeper-mass", args->fit_sleeper_mass, "Also fit the sleeper mass");
  command.add_option("--magnitude-noise", args->magnitude_noise,
                     "σ of ln|α| of the measurement, if known (weights and χ²)");
  command.add_option("--phase-noise-deg", args->phase_noise_deg, "σ of its phase [deg], if known");
  command.add_option("--out", args->out_file, "Calibrated case file (fit.json is written beside it)")
      ->required();
  return [args] { return run_calibrate_track(*args); };
}

VerbAction define_calibrate_soil(CLI::App& command) {
  auto args = std::make_shared<CalibrateSoilArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  command.add_option("--ppv", args->ppv_file, "Measured PPV: CSV distance_m,ppv_m_per_s[,component (x|z)]")
      ->required()
      ->check(CLI::ExistingFile);
  command
      .add_option("--force", args->force_file,
                  "Measured drop force: CSV time_s,force_n (default: the modelled drop)")
      ->check(CLI::ExistingFile);
  command.add_option("--drop-mass", args->drop_mass_kg, "Modelled drop: mass [kg] (default 50)");
  command.add_option("--drop-height", args->drop_height_m, "Modelled drop: height [m] (default 1)");
  command.add_option("--contact-stiffness", args->contact_stiffness_n_per_m,
                     "Modelled drop: buffer stiffness [N/m] (default 7.9e5: a 25 ms pulse)");
  command.add_option("--plate-radius", args->plate_radius_m, "Loading plate radius [m] (default 0.15)");
  command
      .add_option("--fit-damping", args->fit_damping,
                  "Also fit the damping: alone (or 'common'), one factor on every layer's ratio; "
                  "'per-layer', the top layer's and the halfspace's ratios")
      ->expected(0, 1)
      ->default_str("common");
  command.add_option("--lowpass-hz", args->lowpass_hz,
                     "The recorder's low-pass filter [Hz]: the model passes the same 4th-order "
                     "Butterworth (default: none, the model's band converges up to the record's)");
  command.add_option("--highpass-hz", args->highpass_hz,
                     "The recorder's high-pass filter [Hz] (4th-order Butterworth; default: none)");
  command.add_option("--band-hz", args->band_hz,
                     "Fix the model's band limit [Hz] (default: converged at the start profile)");
  command.add_option("--noise", args->noise, "σ of ln PPV of the measurement, if known");
  command.add_option("--out", args->out_file, "Calibrated case file (fit.json is written beside it)")
      ->required();
  return [args] { return run_calibrate_soil(*args); };
}

VerbAction define_synthesize(CLI::App& command) {
  auto args = std::make_shared<SynthesizeArgs>();
  command.add_option("WHAT", args->what, "track | soil")->required()->check(CLI::IsMember({"track", "soil"}));
  command.add_option("CASE", args->case_file, "Case file (TOML; default: the embedded case)")
      ->check(CLI::ExistingFile);
  command.add_option("--seed", args->seed, "Seed of the noise (std::mt19937)");
  command.add_option("--out", args->out_dir, "Output folder")->required();
  return [args] { return run_synthesize(*args); };
}

}  // namespace railvib::app
