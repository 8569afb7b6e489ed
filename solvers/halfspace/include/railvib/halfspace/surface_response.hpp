// Surface flexibilities of a layered halfspace for point, disc and rectangular loads, and their
// frequency sweeps (OpenMP over frequencies).
//
// A rectangle (a sleeper footprint) has no axisymmetric shape factor. Its response is split as
//   F_rect(d) = Σ_q w_q F_reg(d − p_q) + F⁰_rect(d) / μ*,
// where F_reg is the point-load flexibility without the top layer's static part (bounded and
// smooth: it varies on the scale of the shortest shear wavelength λ), tabulated in r at λ/24
// (interpolation error 6e-5 at λ/16, 4e-7 at λ/32, measured) and interpolated by 6-point
// Lagrange, integrated over the footprint by a tensor Gauss–Legendre rule of order 2.2 L/λ + 8
// per side (or, for a receiver on the footprint or within a tenth of its size, by a Duffy fan
// rule around the nearest footprint point, since F_reg has a cone-like kink k|x − x'| at the
// receiver); and F⁰_rect is the exact static solution of a uniform rectangle
// (static_closed_form.hpp), which carries the 1/r singularity of the near field.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/wavenumber_integration.hpp"

namespace railvib::halfspace {

/// A uniform surface traction of 1 N in total, centred at the origin.
struct SurfaceLoad {
  enum class Shape { point, disc, rectangle };
  Shape shape = Shape::point;
  double radius_m = 0.0;  ///< disc
  double length_m = 0.0;  ///< rectangle: side along the direction at angle_rad from x
  double width_m = 0.0;   ///< rectangle: the other side
  double angle_rad = 0.0;

  bool operator==(const SurfaceLoad&) const = default;
};

/// The load of a [halfspace] block.
[[nodiscard]] SurfaceLoad surface_load(const HalfspaceBlock& block);

/// The surface flexibilities of one load at fixed offsets, evaluated at any number of frequencies
/// (surface_flexibilities for each): what does not depend on the frequency, the static solution of
/// a rectangle at every offset and the footprint's geometry, is computed once. Thread-safe `at`.
/// For a rectangle under vertical loads alone (components.horizontal false) only the vertical
/// column's dynamic part is summed over the footprint (the other columns hold the static part).
class SurfaceFlexibilities {
 public:
  SurfaceFlexibilities(const std::vector<SoilLayer>& profile, const SurfaceLoad& load,
                       std::vector<Eigen::Vector2d> offsets_m, RingComponents components,
                       const WavenumberIntegrationOptions& options = {});

  /// 3×3 flexibilities [m/N] at every offset at the complex angular frequency [rad/s].
  [[nodiscard]] std::vector<Eigen::Matrix3cd> at(ComplexFrequency angular_frequency_rad_per_s) const;

 private:
  struct Rectangle;
  [[nodiscard]] std::vector<Eigen::Matrix3cd> rectangle_at(
      ComplexFrequency angular_frequency_rad_per_s) const;

  std::vector<SoilLayer> profile_;
  SurfaceLoad load_;
  std::vector<Eigen::Vector2d> offsets_;
  RingComponents components_;
  WavenumberIntegrationOptions options_;
  std::shared_ptr<const Rectangle> rectangle_;
};

/// 3×3 flexibilities [m/N] (u_x, u_y, u_z down per unit load along x, y, z down) at the offsets
/// (receiver − load centre) [m], at one complex angular frequency [rad/s]. Offsets at a point
/// load itself are an error (the response is singular).
[[nodiscard]] std::vector<Eigen::Matrix3cd> surface_flexibilities(
    const std::vector<SoilLayer>& profile, ComplexFrequency angular_frequency_rad_per_s,
    const SurfaceLoad& load, const std::vector<Eigen::Vector2d>& offsets_m, RingComponents components,
    const WavenumberIntegrationOptions& options = {});

/// surface_flexibilities at every frequency, in parallel over frequencies:
/// result[frequency][offset].
[[nodiscard]] std::vector<std::vector<Eigen::Matrix3cd>> frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<ComplexFrequency>& angular_frequencies_rad_per_s,
    const SurfaceLoad& load, const std::vector<Eigen::Vector2d>& offsets_m, RingComponents components,
    const WavenumberIntegrationOptions& options = {});

}  // namespace railvib::halfspace
