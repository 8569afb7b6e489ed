// The soil stage in memory: the ground motion at the case's receivers under the sleeper forces of
// the track stage (or the [halfspace] block's force history), by the analytical layered
// halfspace (halfspace/, at a fixed or converged band limit) or by the 3D FE soil (soil/), and the
// folder it writes (soil/: receivers.csv, frf.csv, convergence.json; FE: summary.json, the
// displacement and acceleration records, VTU snapshots).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "railvib/halfspace/site_response.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/converged_superposition.hpp"
#include "railvib/pipeline/track_stage.hpp"
#include "railvib/soil/fe_simulation.hpp"

namespace railvib::pipeline {

/// The surface flexibilities of the [halfspace] load at the origin, at every receiver (frf.csv).
struct FrequencyResponse {
  std::vector<double> frequency_hz;        ///< fmin_hz to the band limit every df_hz, without 0 Hz
  std::vector<Eigen::Vector2d> offsets_m;  ///< receiver positions (x, y) [m]
  /// [frequency][receiver]: u_x, u_y, u_z (z down) per unit load along x, y, z (z down) [m/N];
  /// the horizontal loads' columns only with `components`.
  std::vector<std::vector<Eigen::Matrix3cd>> flexibility_m_per_n;
  bool components = false;
};

/// The band of the frequency response alone (no loads): halfspace.fmax_hz, or with fmax_hz =
/// "auto" the upper edge of the assessment's highest one-third-octave band [Hz].
[[nodiscard]] double frequency_response_band_hz(const Case& c);

/// The frequency response of the case's [halfspace] load up to `fmax_hz` (every receiver);
/// `components` adds the horizontal loads (frf_matrix.csv). Needs check_halfspace_inputs.
[[nodiscard]] FrequencyResponse halfspace_frf(
    const Case& c, double fmax_hz, bool components,
    const halfspace::WavenumberIntegrationOptions& integration = {});

/// The ground motion at the receivers, z up.
struct SoilResponse {
  std::string method;  ///< "halfspace" or "fe"
  std::vector<Receiver> receivers;
  double dt_s = 0.0, time_origin_s = 0.0;  ///< sample i at time_origin_s + i dt_s [s]
  /// [receiver][x, y, z][sample] [m/s]; empty when the run had no loads (frequency response only).
  std::vector<std::array<std::vector<double>, 3>> velocity_m_per_s;
  /// The band limit f_B of the response [Hz]: the halfspace synthesis' (fixed or converged), the
  /// FE load filter's 1.25 soil_fe.fmax_hz.
  double band_limit_hz = 0.0;
  /// Halfspace: the frequency response over [fmin, f_B] (when asked for), the convergence of the
  /// band (fmax_hz = "auto") and its rules.
  std::optional<FrequencyResponse> frf;
  std::optional<ConvergedSuperposition> converged;
  BandConvergenceOptions convergence_rules;
  /// FE: the run (displacement and acceleration records, mesh, snapshots) and summary.json.
  std::optional<soil::FeRunResult> fe;
  nlohmann::json fe_summary;
};

/// Which loads the soil stage takes: the sleeper forces of a track run (the soil preloaded by
/// their first sample, sleeper footprints of the [halfspace] block) or the [halfspace] block's
/// force history at the origin (from rest, the block's load footprint).
struct SoilLoads {
  std::optional<SleeperLoads> sleepers;
  bool force_history = false;
};

struct HalfspaceStageOptions {
  bool automatic_band = false;     ///< as if halfspace.fmax_hz = "auto"
  bool frequency_response = true;  ///< also the [halfspace] load's frequency response (frf.csv)
  bool components = false;         ///< the frequency response for all three load directions
  /// Green's functions kept across runs on the same soil, receivers and time grid (a study over
  /// the vehicle or the track); nullptr: none kept.
  std::shared_ptr<halfspace::SuperpositionGreensCache> greens;
};

/// The halfspace method (halfspace/site_response.hpp): the loads' superposition at the band
/// limit (halfspace.fmax_hz, or the converged band of converged_superposition), logged with its
/// cost; with no loads the frequency response alone. Checks check_halfspace_inputs first.
[[nodiscard]] SoilResponse halfspace_stage(const Case& c, const SoilLoads& loads,
                                           const HalfspaceStageOptions& options = {});

struct FeStageOptions {
  /// Surface snapshots every this long when the case's [soil_fe] asks for none [s]; 0: none.
  double default_snapshot_interval_s = 0.0;
  /// Receives each volume snapshot as the run makes it (the folder writer stages the VTU files).
  soil::VolumeSnapshotSink volume_snapshot;
  /// `who` in messages about missing blocks ("the FE soil", "`soil`").
  std::string who = "the FE soil";
};

/// The 3D FE soil (soil/fe_simulation.hpp), with progress logged; summary.json's values in
/// fe_summary.
[[nodiscard]] SoilResponse fe_stage(const Case& c, const SoilLoads& loads,
                                    const FeStageOptions& options = {});

/// The halfspace stage's folder: frf.csv (frf_matrix.csv), receivers.csv, convergence.json,
/// staged and renamed together.
void write_halfspace_folder(const Case& c, const SoilResponse& response, const std::filesystem::path& dir);

/// The FE stage's folder: receivers.csv, receivers_displacement.csv, receivers_acceleration.csv,
/// summary.json, surface snapshots (surface_NNNNN.vtu, surface.pvd), staged in `out` (which may
/// already hold the volume snapshots) and committed; stale snapshots of an earlier run removed.
void write_fe_folder(const SoilResponse& response, std::size_t volume_snapshots, StagedOutput& out,
                     const std::filesystem::path& dir);

/// convergence.json of a converged band: the band limits tried, each receiver's PPV at each, the
/// changes, the verdict and the rules.
[[nodiscard]] nlohmann::json convergence_json(const ConvergedSuperposition& c,
                                              const std::vector<Receiver>& receivers,
                                              const BandConvergenceOptions& rules);

/// Writes receivers.csv: time_s,<name>_vx_m_per_s,<name>_vy_m_per_s,<name>_vz_m_per_s,...
void write_receivers_csv(std::ostream& o, const SoilResponse& response);

}  // namespace railvib::pipeline
