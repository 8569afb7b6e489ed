#include "commands/verb_table.hpp"

#include <fmt/format.h>

#include "railvib/common/errors.hpp"
#include "railvib/pipeline/calibration.hpp"

namespace railvib::app {

namespace {
using B = pipeline::CaseBlocks;
constexpr B kSoilForHalfspace = B::soil | B::receivers | B::halfspace | B::assessment;
constexpr B kSoilForFe = B::soil | B::receivers | B::halfspace | B::soil_fe;
}  // namespace

const std::vector<Verb>& verbs() {
  static const std::vector<Verb> table{
      {"check", "Validate a case file and print the derived quantities (modes, loads, stiffness)", B::all,
       define_check},
      {"track", "Run the vehicle-track model: sleeper forces on the soil, vehicle response", B::vehicle_track,
       define_track},
      {"receptance", "Compute the track's vertical receptance (rail displacement / force)", B::vehicle_track,
       define_receptance},
      {"halfspace", "Green's functions of the layered halfspace at the receivers (frf.csv); time responses",
       kSoilForHalfspace, define_halfspace},
      {"soil",
       "3D FE soil (explicit, Lysmer dashpots) under the sleeper forces of a track run, or under the "
       "[halfspace] validation load with --time",
       kSoilForFe, define_soil},
      {"simulate",
       "The whole chain: vehicle-track, sleeper forces on the soil, ground velocity at the receivers, "
       "metrics (run.json, track/, soil/, metrics.json)",
       B::all, define_simulate},
      {"calibrate track",
       "Railpad and ballast stiffness and damping from a measured vertical track receptance",
       pipeline::kCalibrateTrackBlocks, define_calibrate_track},
      {"calibrate soil",
       "Top-layer modulus and thickness and the halfspace modulus from falling-weight PPV against distance",
       pipeline::kCalibrateSoilBlocks, define_calibrate_soil},
      {"synthesize",
       "Write SYNTHETIC measurements (receptance or falling-weight PPV) of a case's known parameters, "
       "with seeded noise, and the truth",
       pipeline::kSynthesizeBlocks, define_synthesize},
      {"validate",
       "Run the validation suite (or one case): each case with its criteria and pass/fail, CSVs and "
       "validation.json for `railvib report`; exit 1 when a case fails",
       B::none, define_validate},
      {"report",
       "HTML report of a run or validation folder: DIR/report/index.html (self-contained, figures by "
       "python3-matplotlib)",
       B::none, define_report},
      {"assess",
       "Vibration metrics and verdicts of a run folder's receiver velocities: PPV, KB_F (DIN 4150-2), "
       "1/3-octave levels, Wm/VDV, DIN 4150-3 and FTA (metrics.json and CSVs in RUN_DIR)",
       B::receivers | B::assessment, define_assess},
  };
  return table;
}

const std::vector<VerbGroup>& verb_groups() {
  static const std::vector<VerbGroup> groups{
      {"calibrate",
       "Fit the track or the soil of a case to measurements (writes the calibrated case and fit.json)"}};
  return groups;
}

pipeline::CaseBlocks case_blocks_of(const std::string& path) {
  for (const Verb& v : verbs()) {
    if (path == v.path) return v.blocks;
  }
  throw InvalidInput(fmt::format("no verb '{}'", path));
}

}  // namespace railvib::app
