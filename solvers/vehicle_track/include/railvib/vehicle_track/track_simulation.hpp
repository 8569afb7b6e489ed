// `railvib track`: the vehicle running over the defect, from static equilibrium, and what the
// soil and the engineer need from it (sleeper forces on the soil, vehicle response, summary).
#pragma once

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "railvib/vehicle_track/model.hpp"
#include "railvib/vehicle_track/time_integration.hpp"

namespace railvib::vehicle_track {

/// Names of the vehicle DOFs in outputs, in VehicleDof order.
inline constexpr std::array<const char*, 5> kVehicleBodyNames = {"carbody", "bogie", "bogie_pitch",
                                                                 "front_wheel", "rear_wheel"};

struct TrackSummary {
  std::vector<double> vehicle_modes_hz;                     ///< wheels held by a rigid rail
  std::vector<double> vehicle_modes_on_contact_springs_hz;  ///< wheels on k_H springs
  std::array<double, 2> defect_times_s{};                   ///< {front, rear} wheel reaches defect.x_m
  std::array<double, 2> static_wheel_load_n{};              ///< P_0 on the modelled rail {front, rear}
  std::array<double, 2> contact_stiffness_n_per_m{};        ///< k_H of the linear law {front, rear}
  std::array<double, 2> peak_contact_force_n{};
  std::array<double, 2> min_contact_force_n{};
  std::array<bool, 2> contact_lost{};  ///< F reached 0 (Hertz law) or below (linear)
  std::vector<double> motor_acceleration_dominant_frequencies_hz;  ///< the front (motor) wheel
  std::vector<double> bogie_pitch_acceleration_dominant_frequencies_hz;
  double static_sleeper_force_sum_n = 0.0;  ///< Σ f_k at t = 0
  double static_vehicle_load_n = 0.0;       ///< the whole bogie's weight (both rails)
  double end_deflection_ratio = 0.0;        ///< rail end deflection / peak, worst of start and end
  double peak_sleeper_force_n = 0.0;
  int peak_sleeper_index = 0;
};

struct TrackResult {
  std::vector<double> time_s;
  std::vector<double> sleeper_x_m;
  std::vector<std::vector<double>> sleeper_force_n;    ///< [sleeper][sample], on the soil, downward
  std::array<std::vector<double>, 5> displacement;     ///< [dof][sample] m (rad for pitch)
  std::array<std::vector<double>, 5> velocity;         ///< [dof][sample] m/s (rad/s for pitch)
  std::array<std::vector<double>, 5> acceleration;     ///< [dof][sample] m/s² (rad/s² for pitch)
  std::array<std::vector<double>, 2> contact_force_n;  ///< [wheel][sample], compression positive
  std::array<std::vector<double>, 2> rail_deflection_under_wheel_m;  ///< [wheel][sample], z up
  TrackSummary summary;
  IntegrationSummary integration;
};

/// Largest static rail deflection at the rail ends relative to the peak, for the vehicle at its
/// first and last positions; the ends disturb the result when this exceeds 1e-2.
[[nodiscard]] double end_deflection_ratio(const TrackCase& track_case);

/// Runs the vehicle–track simulation. Throws InvalidInput when the track is too short for the
/// run (end_deflection_ratio > 1e-2) and NumericalError when the integration fails.
[[nodiscard]] TrackResult simulate_track(const TrackCase& track_case);

/// What makes a run folder self-describing (run.json, DESIGN.md).
struct RunInfo {
  std::string program_version;
  std::string git_revision;
  std::string command;       ///< e.g. "railvib track"
  std::string case_source;   ///< the case file, or the embedded case's name
  double wall_time_s = 0.0;  ///< of the whole command up to writing
  int threads = 1;
};

/// Every value the run used, block by block, under the case-file key names (run.json's
/// resolved_case).
[[nodiscard]] nlohmann::json resolved_track_case(const TrackCase& track_case);

/// Writes sleeper_forces.csv, sleepers.csv, vehicle.csv, summary.json and run.json (version,
/// revision, the resolved case with every value used, wall time, threads) into `directory`,
/// all staged and renamed together (earlier files stay intact on failure).
void write_track_outputs(const TrackResult& result, const TrackCase& track_case, const RunInfo& run,
                         const std::filesystem::path& directory);

}  // namespace railvib::vehicle_track
