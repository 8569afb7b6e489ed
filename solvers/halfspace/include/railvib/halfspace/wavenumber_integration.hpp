// Surface Green's functions of a layered halfspace by wavenumber (Hankel) integration.
//
// A unit surface load centred at the origin, axisymmetric shape factor S(k) (1 for a point
// load, 2 J₁(ka)/(ka) for a uniform disc of radius a). At distance r (Kausel 2006,
// "Fundamental solutions in elastodynamics", §§ 8–10; conventions of stiffness_matrices.hpp):
//   vertical load:            u_z = 1/(2π) ∫ G_zz S J₀(kr) k dk,   u_r = −i/(2π) ∫ G_xz S J₁(kr) k dk
//   horizontal load along x:  u_x = Σ − Δ cos 2θ,   u_y = −Δ sin 2θ,   u_z = Z cos θ   (θ from x)
//     Σ = 1/(2π) ∫ ½(G_xx + G_yy) S J₀ k dk,   Δ = 1/(2π) ∫ ½(G_xx − G_yy) S J₂ k dk,
//     Z = −i/(2π) ∫ G_zx S J₁ k dk.
// The integrals are evaluated as (docs/theory.md, "Wavenumber integration"):
//   1. the static kernel of the top layer, G⁰ ∝ 1/(μ* k), is subtracted and added back in
//      closed form (Boussinesq and Cerruti, or the static disc solution);
//   2. for a point load, a tail term B/(k² + κ²)^{3/2} (J₀), B k/(k² + κ²)² (J₁) or
//      B k²/(k² + κ²)^{5/2} (J₂), matched to the remainder at k_max, is subtracted and added
//      back through its closed-form transform (e^{−κr}/κ, r K₀(κr)/2, r e^{−κr}/3), so that
//      truncating at k_max leaves an O(k⁻⁵) tail;
//   3. the rest is integrated on [0, k_max] by globally adaptive Gauss–Kronrod (7–15) panels, with
//      breakpoints at the branch points k_P, k_S of every layer and around the surface-wave
//      poles, located by a scan of |G| and a secant fit of 1/G;
//   4. each panel then gets as many Gauss–Legendre nodes as the oscillation of J(k r_max)
//      needs. The nodes depend on the frequency only, so every receiver reuses them.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/bessel_sums.hpp"
#include "railvib/halfspace/stiffness_matrices.hpp"

namespace railvib::halfspace {

/// Integration parameters; the defaults give about 1e-7 relative accuracy (tests double them).
struct WavenumberIntegrationOptions {
  /// Target of the Kronrod error estimate, relative to ∫|kernel| k dk; in (0, 1e-2].
  double relative_tolerance = 1e-7;
  /// k_max = this × ω / c_S of the slowest layer (at least 12 / top-layer thickness); >= 2.
  double kmax_factor = 8.0;
  /// Scales the node count of the receiver quadrature (Gauss–Legendre of order 2.2 P + 12 on a
  /// panel spanning P periods of J(k r_max)); >= 1.
  double oscillation_oversampling = 1.0;
  /// Samples of the pole scan between ω / c_S,max and ω / (0.85 c_R,min); >= 16.
  int pole_scan_samples = 256;
  /// Scales the density of a rectangle's radial table (λ/24) and its footprint Gauss order
  /// (2.2 L/λ + 8 per side); >= 1 (surface_response.hpp).
  double footprint_oversampling = 1.0;
  /// Budget of Gauss–Kronrod panels per frequency; beyond it a NumericalError names the key.
  int max_panels = 50000;
  /// For a disc of radius a, k_max >= this / a: the disc's shape factor 2J₁(ka)/(ka) and the
  /// near field of a receiver on the disc need it; >= 1.
  double disc_kmax_radii = 60.0;

  bool operator==(const WavenumberIntegrationOptions&) const = default;
};

enum class AxisymmetricShape { point, disc };

/// Which integrals to evaluate (the others stay zero).
struct RingComponents {
  bool vertical = true;     ///< u_z under a vertical load
  bool radial = true;       ///< u_r under a vertical load
  bool horizontal = false;  ///< Σ, Δ, Z under a horizontal load
};

/// The ring integrals at one distance [m/N] (see the file comment); u_z positive down, u_r
/// positive away from the load.
struct RingResponse {
  std::complex<double> vertical_z, vertical_r, horizontal_sum, horizontal_difference, horizontal_z;
};

/// What the adaptive integration did at one frequency.
struct IntegrationSummary {
  double kmax_rad_per_m = 0.0;
  int panels = 0;                                    ///< adaptive Gauss–Kronrod panels
  int nodes = 0;                                     ///< quadrature nodes of the receiver sums
  std::vector<std::complex<double>> rayleigh_poles;  ///< sharp P–SV poles k_p (Im k_p < 0) found
  std::vector<std::complex<double>> love_poles;      ///< sharp SH poles (horizontal loads only)
  double error_estimate = 0.0;                       ///< Kronrod estimate relative to ∫|kernel| k dk
};

namespace detail {
struct Panel;  // a Gauss–Kronrod panel of the adaptive integration (wavenumber_integration.cpp)
}  // namespace detail

/// The panels and kernel values of one frequency; `at` evaluates any distance up to r_max.
class RingIntegrator {
 public:
  RingIntegrator(const std::vector<SoilLayer>& profile, ComplexFrequency angular_frequency_rad_per_s,
                 double max_distance_m, AxisymmetricShape shape, double disc_radius_m,
                 RingComponents components, const WavenumberIntegrationOptions& options = {});

  /// The ring integrals at distance r (0 < r <= r_max; r = 0 allowed for a disc). Without
  /// `include_static`, the top-layer static part is left out: the rest is bounded and smooth
  /// at r = 0 (used by the rectangle quadrature).
  [[nodiscard]] RingResponse at(double distance_m, bool include_static = true) const;

  /// The same at r_j = j · spacing_m for j = 0 … count − 1 (all <= r_max; r = 0 needs a disc or
  /// include_static = false), with the Bessel functions of uniform_bessel_sums
  /// (bessel_sums.hpp): within about 1e-13 of `at` relative to Σ|weight × kernel × k|, and
  /// 30–60 times faster when the grid is long.
  [[nodiscard]] std::vector<RingResponse> on_grid(double spacing_m, std::size_t count,
                                                  bool include_static = true) const;

  /// The static part that `at` adds: the top layer's static solution for the same load.
  [[nodiscard]] RingResponse static_part(double distance_m) const;

  [[nodiscard]] const IntegrationSummary& summary() const { return summary_; }

 private:
  /// The nodes of the sums over k from the converged panels (see the source for the rules).
  void build_receiver_quadrature(const std::vector<detail::Panel>& panels,
                                 const WavenumberIntegrationOptions& options);
  /// The tail and static terms that `at` adds to the quadrature sums at r.
  void add_closed_forms(RingResponse& ring, double distance_m, bool include_static) const;

  std::shared_ptr<const PointBesselSums> sums_;  ///< the nodes (ascending k) and the sums asked for
  std::vector<int> sum_components_;              ///< the component (0 … 4) of each sum
  std::size_t node_count_ = 0;
  RingComponents components_;
  AxisymmetricShape shape_;
  double disc_radius_m_ = 0.0, max_distance_m_ = 0.0, poisson_ratio_ = 0.0;
  std::complex<double> mu_;       ///< μ* of the top layer
  double kappa_ = 0.0;            ///< κ of the tail terms
  std::complex<double> tail_[5];  ///< B of the tail terms (point load)
  IntegrationSummary summary_;
};

/// The upper limit k_max of the wavenumber integral [rad/m]: kmax_factor × |ω| / c_S of the
/// slowest layer, at least 12 / top-layer thickness (layered) and 60 / a (disc of radius a).
[[nodiscard]] double wavenumber_limit_rad_per_m(const std::vector<SoilLayer>& profile,
                                                ComplexFrequency angular_frequency_rad_per_s,
                                                AxisymmetricShape shape, double disc_radius_m,
                                                const WavenumberIntegrationOptions& options = {});

/// The 3×3 flexibility (u_x, u_y, u_z down per unit load along x, y, z down) at the offset
/// (dx, dy) from the load centre, from the ring integrals at r = √(dx² + dy²).
[[nodiscard]] Eigen::Matrix3cd ring_flexibility(const RingResponse& ring, double dx_m, double dy_m);

}  // namespace railvib::halfspace
