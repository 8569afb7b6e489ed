// The case-file blocks shared by several subcommands (see DESIGN.md, "Case file: shared
// blocks"): [[soil.layers]], [[receivers]] and [halfspace]. All values SI.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "railvib/common/case_reader.hpp"

namespace railvib {

/// One horizontal soil layer; the last layer of a profile is the underlying halfspace.
struct SoilLayer {
  /// Thickness [m]; infinity for the halfspace (the last layer, which has no thickness key).
  double thickness_m = std::numeric_limits<double>::infinity();
  double youngs_modulus_pa = 250e6;   ///< E [Pa]; > 0
  double poisson_ratio = 0.3;         ///< ν [-]; in [0, 0.5)
  double density_kg_per_m3 = 1500.0;  ///< ρ [kg/m³]; > 0
  double damping_ratio = 0.0;         ///< hysteretic β [-] (a fraction); in [0, 0.5)

  /// Shear modulus G = E / (2 (1 + ν)) [Pa].
  [[nodiscard]] double shear_modulus_pa() const;
  /// Shear-wave speed c_S = √(G/ρ) [m/s].
  [[nodiscard]] double shear_wave_speed_m_per_s() const;
  /// Compression-wave speed c_P = √(E (1 − ν) / ((1 + ν)(1 − 2ν) ρ)) [m/s].
  [[nodiscard]] double compression_wave_speed_m_per_s() const;

  bool operator==(const SoilLayer&) const = default;
};

/// A point where the ground motion is wanted. Axes: x along the track, y across, z up.
struct Receiver {
  std::string name;  ///< letters, digits and '_' (it becomes part of CSV column names)
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;  ///< <= 0: the ground surface is z = 0
};

/// The frequency grid and load of `railvib halfspace`.
struct HalfspaceBlock {
  double fmin_hz = 0.5;
  /// The band limit: a number [Hz], or, with fmax_auto, the band the superposition converges at
  /// (the pipeline's converged_superposition; fmax_hz then holds the start of its sequence).
  double fmax_hz = 100.0;
  bool fmax_auto = false;
  /// The highest band limit fmax_hz = "auto" tries [Hz] (capped at the loads' Nyquist frequency).
  double fmax_ceiling_hz = 2500.0;
  double df_hz = 0.5;
  std::string load = "circle";  ///< "point" | "circle" | "rectangle"
  double load_radius_m = 0.5;
  double load_length_m = 2.5;
  double load_width_m = 0.3;
  double load_angle_deg = 0.0;
  std::optional<std::string> force_history;  ///< CSV time_s,force_n (downward positive)
  /// Footprint of one sleeper on the soil for the tram superposition (`--loads`): a uniform
  /// rectangle, its length across the track (y) [m] and its width along it (x) [m].
  double sleeper_length_m = 2.5;
  double sleeper_width_m = 0.25;
};

/// Reads [[soil.layers]] from the [soil] block; empty when the case has no [soil].
std::vector<SoilLayer> read_soil_layers(CaseTable& root);
/// Reads every [[receivers]] entry.
std::vector<Receiver> read_receivers(CaseTable& root);
/// Reads [halfspace]; nullopt when absent.
std::optional<HalfspaceBlock> read_halfspace_block(CaseTable& root);

}  // namespace railvib
