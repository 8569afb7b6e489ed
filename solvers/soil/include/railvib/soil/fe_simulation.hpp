// A soil run of the FE model: the mesh of the [soil_fe] block (the paper's half-sphere, a box or
// a Gmsh file), vertical footprint loads (sleepers, or a validation point, disc or rectangle)
// with force histories, central differences, and the motion at the receivers (on the surface or
// buried, interpolated in their element) sampled at the load record's times.
//
// Sleeper loads are taken relative to their first sample (the soil is in equilibrium under the
// initial load); validation loads act from rest. Both are zero before t = 0 and are low-pass
// filtered there at 1.25 f_max (zero-phase FFT filter, raised-cosine taper over the top 20 %), the
// band the mesh resolves, as the halfspace synthesis band-limits them; the run starts early enough
// before t = 0 to apply the filter's precursor (band_limited_loads). The truncation carries Lysmer dashpots
// and, optionally, the condensed infinite elements that give it the far field's static stiffness (without
// them a held load creeps; reference/infinite-elements-and-boundaries.md §2.3, options c and b). Material
// damping is Rayleigh damping fitted to each layer's β on [f_max/10, f_max].
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/mesh.hpp"
#include "railvib/soil/surface.hpp"
#include "railvib/soil/vtu_output.hpp"

namespace railvib::soil {

/// The [soil_fe] block (docs/input.md).
struct FeSoilOptions {
  /// The soil domain: the paper's half-sphere (hemisphere_mesh.hpp), a box (box_mesh) or a Gmsh
  /// file of the user's (gmsh_import.hpp; its border faces carry the dashpots).
  enum class Geometry { hemisphere, box, file };
  Geometry geometry = Geometry::hemisphere;
  std::filesystem::path mesh_file;       ///< geometry = file: MSH 4.1 (relative to the case file)
  double mesh_scale_to_m = 1.0;          ///< geometry = file: the file's length unit in metres
  double fmax_hz = 80.0;                 ///< highest frequency to resolve
  double elements_per_wavelength = 8.0;  ///< at fmax in the slowest layer's shear wave
  double radius_m = 20.0;                ///< half-sphere radius
  double inner_box_half_size_m = 0.0;    ///< half-sphere: its box core's half size (0: 0.4 R)
  double inner_box_depth_m = 0.0;        ///< half-sphere: its box core's depth (0: automatic)
  double half_length_m = 20.0;           ///< box: x ∈ [−L, L] (along the track)
  double half_width_m = 20.0;            ///< y ∈ [−W, W], or [0, W] with symmetric_y
  double depth_m = 20.0;
  double core_half_size_m = 5.0;  ///< uniform elements within this distance of the origin
  double grading_ratio = 1.0;     ///< growth per element beyond it (box or inner box); 1 = uniform
  double time_step_factor = 0.9;  ///< Δt / stability limit; (0, 1)
  bool symmetric_y = true;        ///< mesh y >= 0 only; loads and receivers symmetric about y = 0
  /// The truncation's static stiffness: the condensed infinite elements (infinite_elements.hpp)
  /// on the border, treated implicitly (CentralDifference::set_implicit_boundary_stiffness), so
  /// they do not lower the stable step. Off by default, as in the paper's explicit runs (Abaqus
  /// holds the static boundary force constant during a dynamic step): loads are changes from
  /// an equilibrium, the dashpots absorb them, and on the paper's layered site the elements'
  /// spring adds a late 20–40 Hz disturbance to the tram response (docs/theory.md). On for
  /// sustained load changes (a held load creeps on dashpots alone) or static displacements.
  bool infinite_elements = false;
  /// An absorbing layer of graded mass-proportional damping inside the border (absorbing_layer.hpp),
  /// next to the dashpots: its thickness L (0: none; half-sphere or box only) and its damping on
  /// the border a_max [1/s]. Receivers and loaded footprints must lie deeper than L inside.
  double absorbing_layer_thickness_m = 0.0;
  double absorbing_layer_damping_per_s = 0.0;
  double duration_s = 0.0;           ///< 0: the duration of the load record
  double snapshot_interval_s = 0.0;  ///< ground-surface snapshots (VTU) every this long; 0: none
  bool volume_snapshots = false;     ///< also the whole soil volume at the same instants
};

/// The depth of a point inside the truncation of the half-sphere or box of `options` [m]: R − |x|,
/// or the distance to the nearest truncated face of the box (not the ground surface, nor the
/// symmetry plane y = 0 of a half model).
[[nodiscard]] double border_depth_m(const FeSoilOptions& options, const Eigen::Vector3d& x);

/// Reads [soil_fe]; its defaults when the block is absent. A relative mesh_file is taken
/// relative to `case_directory`.
[[nodiscard]] FeSoilOptions read_soil_fe_block(CaseTable& root,
                                               const std::filesystem::path& case_directory = ".");

/// The band limit of the FE's load filter [Hz]: the loads are kept flat up to fmax_hz and rolled off
/// by a raised cosine over the top 20 % of 1.25 fmax_hz (band_limited_loads), the
/// filter of the halfspace method (halfspace/site_response.hpp) with this band limit. The two soil
/// methods then compare without further filtering.
[[nodiscard]] double load_band_limit_hz(const FeSoilOptions& options);

/// The mesh of the [soil_fe] options: element size c_S,min/(f_max · elements per wavelength).
[[nodiscard]] Mesh fe_soil_mesh(const std::vector<SoilLayer>& profile, const FeSoilOptions& options);

/// Vertical loads (downward positive) sampled at Δt on footprints.
struct FeLoads {
  /// false: the soil is in equilibrium under the first sample and the run takes the loads
  /// relative to it (sleeper forces that include the static axle load); true: the soil starts
  /// unloaded at rest and the forces act as given (validation pulses).
  bool from_rest = false;
  double dt_s = 0.0;
  std::vector<Footprint> footprints;
  std::vector<std::vector<double>> forces_n;
};

/// The loads as run_fe_soil applies them: each history relative to its first sample (or to 0 from
/// rest), held at 0 before t = 0 (the soil at rest, or in equilibrium under the first sample, as
/// the halfspace method takes it), low-pass filtered by low_pass_filtered (common/fft.hpp) at
/// f_c = min(load_band_limit_hz, 1/(2Δt)). The filter is zero-phase, so it rings before the
/// load's onset; the run starts where that precursor first exceeds 1e-3 of the largest filtered
/// load (searched over 2/W = 10/f_c before t = 0, W = 0.2 f_c the filter's taper width), so that
/// the FE is driven by the load the halfspace synthesis band-limits, not by one cut at t = 0. A cut
/// onset is as broadband as the unfiltered load (the even extension of an earlier version hid the
/// onset of a Hann pulse in its mirror image: the FE still saw the pulse's curvature jump at
/// t = 0, half of the pulse's energy above f_c, and put 5–17 % of its velocity's energy there).
struct BandLimitedLoads {
  double dt_s = 0.0;
  std::size_t lead_samples = 0;               ///< forces_n[s][i] acts at t = (i − lead_samples) Δt
  std::vector<std::vector<double>> forces_n;  ///< [footprint][sample] [N], downward positive
  /// The run's start before t = 0 [s]: lead_samples Δt.
  [[nodiscard]] double lead_s() const { return static_cast<double>(lead_samples) * dt_s; }
};
[[nodiscard]] BandLimitedLoads band_limited_loads(const FeSoilOptions& options, const FeLoads& loads);

struct FeProgress {
  long step = 0, steps = 0;
  double time_s = 0.0;  ///< the run's time [s]; negative during the lead before t = 0
  double elapsed_s = 0.0, remaining_s = 0.0;
};

struct FeRunResult {
  std::vector<double> time_s;                                        ///< the record's sample times
  std::vector<std::array<std::vector<double>, 3>> velocity_m_per_s;  ///< [receiver][x, y, z up][sample]
  std::vector<std::array<std::vector<double>, 3>> displacement_m;    ///< the same layout (uⁿ interpolated)
  /// The same layout: central differences of the sampled velocity (one-sided at the ends).
  std::vector<std::array<std::vector<double>, 3>> acceleration_m_per_s2;
  MeshReport mesh;
  double time_step_s = 0.0, stability_limit_s = 0.0, wall_s = 0.0;
  std::vector<RayleighCoefficients> rayleigh;  ///< per layer
  std::vector<SurfaceSnapshot> snapshots;      ///< at snapshot_interval_s (empty: none asked)
  Mesh mesh_used;                              ///< the mesh (for writing the snapshots)
  long steps = 0;                              ///< time steps, the lead before t = 0 included
  double load_lead_s = 0.0;                    ///< the run's start before t = 0 (band_limited_loads)
};

/// The state of the whole mesh at a snapshot instant (volume_snapshots).
using VolumeSnapshotSink =
    std::function<void(const Mesh& mesh, double time_s, const Eigen::VectorXd& displacement_m,
                       const Eigen::VectorXd& velocity_m_per_s)>;

/// Runs the FE soil; `progress` (may be empty) is called about every 2 s of wall time and
/// `volume_snapshot` (may be empty) at each snapshot instant when options.volume_snapshots is set.
/// Receivers may lie anywhere in the soil (z <= 0); their motion is interpolated in their element.
[[nodiscard]] FeRunResult run_fe_soil(const std::vector<SoilLayer>& profile, const FeSoilOptions& options,
                                      const FeLoads& loads, const std::vector<Receiver>& receivers,
                                      const std::function<void(const FeProgress&)>& progress = {},
                                      const VolumeSnapshotSink& volume_snapshot = {});

}  // namespace railvib::soil
