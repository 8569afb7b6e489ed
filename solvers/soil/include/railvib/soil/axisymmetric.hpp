// The axisymmetric soil model of the paper's validation study (Kouroussis et al. 2009, Fig. 4):
// a vertical circular surface load on a layered soil, in the (r, z) half-plane, with 4-node
// elements and Lysmer–Kuhlemeyer dashpots on the truncation border, solved in the frequency
// domain (one sparse complex LU per frequency, UMFPACK) and in the time domain (explicit central
// differences).
//
// Unknowns (u_r, u_z) per node, z up, the axis r = 0 carrying u_r = 0. Strains of the torsionless
// axisymmetric field, ε = [ε_rr, ε_zz, ε_θθ, γ_rz] = [∂u_r/∂r, ∂u_z/∂z, u_r/r, ∂u_r/∂z + ∂u_z/∂r],
// with the isotropic D (λ + 2μ on the diagonal, λ between the normal strains, μ for γ_rz). Every
// integral is per radian of the ring, dV = r dr dz: the element stiffness K_e = ∫ Bᵀ D B r dA
// (2 × 2 Gauss: exact for rectangles but for the hoop–hoop term N_a N_b/r, which is rational in
// r), the lumped mass m_a = ρ ∫ N_a r dA (the row sums of the consistent mass, positive for
// bilinear elements), the dashpots c_a = ρ c ∫ N_a r ds on border edges (c_P normal, c_S
// tangential), and a load of 1 N in total spread uniformly over r <= a:
// F_a = ∫_0^a N_a r dr / (π a²) per radian, whose ring total 2π Σ F_a is 1 N.
//
// Hysteretic damping enters the frequency domain as complex moduli, K* = Σ_layers (1 + 2iβ) K_l
// (the halfspace reference's convention). In the frequency domain an optional perfectly matched
// layer surrounds the domain (AxisymmetricMeshSpec::pml_thickness_m): at low damping the dashpots
// alone leave a steady-state error that no domain size removes (docs/theory.md).
//
// Optionally (AxisymmetricMeshSpec::infinite_elements) each border edge also carries a mapped
// infinite element (the ring analogue of ABAQUS CIN3D8/CINAX4, Zienkiewicz, Emson & Bettess 1983),
// reduced onto the edge's two nodes by tying its outer nodes to the 1/r decay
// (tied_axisymmetric_infinite_element; the statically condensed variant is softer, see there): the
// far field's static stiffness, so that a static solve (axisymmetric_static_vertical_displacement)
// is regular and a held load settles instead of creeping. It has no mass; the dashpots stay.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <complex>
#include <cstdint>
#include <functional>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/soil/hex8.hpp"

namespace railvib::soil {

/// A border edge of the (r, z) mesh carrying dashpots.
struct AxisymmetricEdge {
  std::array<std::int32_t, 2> nodes{};
  Eigen::Vector2d outward_normal = Eigen::Vector2d::Zero();  ///< (n_r, n_z)
  std::int32_t layer = 0;
};

struct AxisymmetricMesh {
  std::vector<Eigen::Vector2d> nodes;                 ///< (r, z) [m]
  std::vector<std::array<std::int32_t, 4>> elements;  ///< counter-clockwise in (r, z)
  std::vector<std::int32_t> element_layer;
  std::vector<AxisymmetricEdge> absorbing_edges;  ///< r = R and z = −D
  std::vector<std::int32_t> surface_nodes;        ///< z = 0, by increasing r
};

/// The rectangle r ∈ [0, R], z ∈ [−D, 0] of elements no larger than `element_size_m`, with
/// grid lines at the load radius and at every layer interface (no element straddles one).
struct AxisymmetricMeshSpec {
  double radius_m = 20.0;  ///< R, the domain size T_d of the paper
  double depth_m = 20.0;   ///< D
  double element_size_m = 0.25;
  double load_radius_m = 0.5;
  /// Elements no larger than this in the load zone, r and depth up to 2 a (tensor grid: the
  /// zone's lines run through the whole mesh); 0: element_size_m. A uniform pressure resolved by
  /// one element misses the driving point by ~10 % (0.5 m disc on 1 m elements).
  double load_element_size_m = 0.0;
  /// A perfectly matched layer of this thickness outside r = R and below z = −D (frequency
  /// domain only; 0: none): complex coordinate stretching s = 1 − iσ(x)/ω with the quadratic
  /// profile σ = σ₀ (x/L)², σ₀ = 3 c_P,max ln(1/R₀)/(2L), R₀ = `pml_reflection`, the plane-wave
  /// reflection of the continuous layer at normal incidence. Dashpots stay on its outer border.
  double pml_thickness_m = 0.0;
  double pml_reflection = 1e-4;
  /// Add the infinite element of every border edge (tied_axisymmetric_infinite_element, pole at
  /// the load centre (0, 0), the edge's layer) to `stiffness_per_layer`, next to the dashpots:
  /// the far field's static stiffness plus Lysmer dashpots (a Kelvin–Voigt border). Excludes
  /// `pml_thickness_m` > 0. The time domain treats their stiffness implicitly (it would cut the
  /// explicit step about tenfold). Active in dynamics they reflect more than dashpots alone
  /// (docs/theory.md, the domain-size study): use them for static and held loads.
  bool infinite_elements = false;
};

[[nodiscard]] AxisymmetricMesh axisymmetric_mesh(const AxisymmetricMeshSpec& spec,
                                                 const std::vector<SoilLayer>& profile);

using AxisymmetricStiffness = Eigen::Matrix<double, 8, 8>;

/// K_e per radian of a 4-node ring element (nodes (r, z) counter-clockwise), DOFs node-major
/// (u_r, u_z).
[[nodiscard]] AxisymmetricStiffness axisymmetric_quad4_stiffness(const std::array<Eigen::Vector2d, 4>& x,
                                                                 const Elasticity& material);

/// ∫ N_a r dA of the element's four nodes [m³ per radian].
[[nodiscard]] std::array<double, 4> axisymmetric_quad4_ring_volumes(const std::array<Eigen::Vector2d, 4>& x);

/// The static stiffness of a ring-shaped mapped infinite element on the border edge x0–x1, per
/// radian [N/m per radian], statically condensed onto the edge's DOFs (u_r0, u_z0, u_r1, u_z1).
///
/// Reference element (ξ, ζ) ∈ [−1, 1] × [−1, 1), interface nodes x0, x1 at ζ = −1, outer nodes
/// x_{i+2} = 2 x_i − x_O at ζ = 0 (x_O = `pole`), ζ → 1 at infinity (Zienkiewicz, Emson & Bettess
/// 1983, IJNME 19:393; ABAQUS CINAX4):
///   x(ξ, ζ) = Σ_i L_i(ξ) [M_0(ζ) x_i + M_1(ζ) x_{i+2}],  M_0 = −2ζ/(1 − ζ),  M_1 = (1 + ζ)/(1 − ζ),
///   u(ξ, ζ) = Σ_i L_i(ξ) [N_a(ζ) u_i + N_b(ζ) u_{i+2}],  N_a = ζ(ζ − 1)/2,     N_b = 1 − ζ²,
/// with L_0 = (1 − ξ)/2, L_1 = (1 + ξ)/2; along each ray x − x_O = ρ (x̄(ξ) − x_O), ρ = 2/(1 − ζ),
/// and u is a combination of 1/ρ and 1/ρ² (u → 0 at infinity). K = ∫ Bᵀ D B r |det J| dξ dζ with
/// the axisymmetric B (hoop strain u_r/r at the Gauss point's r), 2 × 2 Gauss: exact along ζ
/// (the integrand is a quadratic in ζ), and along ξ exact except the hoop–hoop term of an edge
/// whose r varies (L_i L_j / r̄(ξ), rational, as in the ring element); then
/// K_b = K_ii − K_io K_oo⁻¹ K_oi. An interface node on the axis (r = 0) has its outer node on the
/// axis too: both u_r are held at 0 and left out of the condensation (their rows and columns of
/// K_b are zero). Units: K_b scales like s when the edge is scaled by s about the pole.
/// Limits: the outer nodes are the element's own, so alone a thin element (edge ≪ distance to
/// the pole) bends like a cantilever under motion across its rays and resists it little; an
/// assembled border of them is softer than the conforming FE/IE mesh (docs/theory.md).
///
/// Throws InvalidInput if the pole is off the axis (pole.x() != 0: in axisymmetry it would be a
/// ring, and the mapped element would cross the axis) or a node has r < 0; NumericalError if
/// the edge's line passes through the pole (det J = 0).
[[nodiscard]] Eigen::Matrix4d condensed_axisymmetric_infinite_element(const Eigen::Vector2d& x0,
                                                                      const Eigen::Vector2d& x1,
                                                                      const Eigen::Vector2d& pole,
                                                                      const Elasticity& material);

/// The same mapped element reduced onto the edge's DOFs by tying each outer node to its
/// interface node with the 1/r decay, u_{i+2} = u_i / 2 (then u = u_i (1 − ζ)/2 = u_i a/ρ along
/// each ray: exactly 1/r, the far field of a surface load): K_b = Tᵀ K T with T = [I; I/2]. The
/// tie makes neighbouring elements conforming along their shared rays, so it has none of the
/// condensed element's cantilever softness; this is the element `axisymmetric_model` uses. On
/// a 12 m square the static disc at 2 m and 8 m is within 0.06 % (the condensed one: +0.3 % and
/// +2.4 %; tests/soil/axisymmetric_static_test.cpp). An axis node's u_r row and column are zero.
[[nodiscard]] Eigen::Matrix4d tied_axisymmetric_infinite_element(const Eigen::Vector2d& x0,
                                                                 const Eigen::Vector2d& x1,
                                                                 const Eigen::Vector2d& pole,
                                                                 const Elasticity& material);

namespace detail {

/// Variants of the infinite element for the tests: other Gauss orders, and a deliberately wrong
/// mapping with the outer nodes at x_i + outer_node_factor (x_i − x_O) (1: the correct one).
struct AxisymmetricInfiniteElementRule {
  int xi_points = 2;    ///< Gauss points along the edge, in [1, 32]
  int zeta_points = 2;  ///< Gauss points along the rays, in [1, 32]
  double outer_node_factor = 1.0;
};

[[nodiscard]] Eigen::Matrix4d condensed_axisymmetric_infinite_element(
    const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const Eigen::Vector2d& pole,
    const Elasticity& material, const AxisymmetricInfiniteElementRule& rule);

/// The same element before the condensation (8 × 8, nodes x0, x1, then their outer nodes).
[[nodiscard]] Eigen::Matrix<double, 8, 8> axisymmetric_infinite_element(
    const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const Eigen::Vector2d& pole,
    const Elasticity& material, const AxisymmetricInfiniteElementRule& rule);

}  // namespace detail

/// The assembled model: stiffness per layer (for complex moduli), lumped mass and dashpots
/// (diagonal, per DOF), the load vector of 1 N on the disc, and the DOFs held at zero.
struct AxisymmetricModel {
  AxisymmetricMesh mesh;
  AxisymmetricMeshSpec spec;
  /// Σ = K of the elements outside the PML (all of them without one), plus the tied
  /// infinite elements of the border edges of each layer when spec.infinite_elements.
  std::vector<Eigen::SparseMatrix<double>> stiffness_per_layer;
  /// Lumped mass of the elements outside the PML; dashpots; the disc load.
  Eigen::VectorXd mass_kg_per_rad, damping_n_s_per_m_per_rad, load_n_per_rad;
  /// The infinite elements' part of Σ stiffness_per_layer (real moduli; empty without them): the
  /// time domain treats it implicitly.
  Eigen::SparseMatrix<double> infinite_element_stiffness;
  std::vector<Eigen::Index> fixed_dofs;    ///< u_r on the axis
  std::vector<std::int32_t> pml_elements;  ///< assembled at each frequency (they depend on ω)
  double pml_sigma0_per_s = 0.0;           ///< σ₀
};

[[nodiscard]] AxisymmetricModel axisymmetric_model(const AxisymmetricMeshSpec& spec,
                                                   const std::vector<SoilLayer>& profile);

/// u_z (positive down) per newton of the downward disc load, at the surface distances
/// `receivers_m` (linear between surface nodes), at angular frequency ω [rad/s] > 0:
/// (K* + iωC − ω²M) u = F.
[[nodiscard]] std::vector<std::complex<double>> axisymmetric_vertical_flexibility(
    const AxisymmetricModel& model, const std::vector<SoilLayer>& profile, double angular_frequency_rad_per_s,
    const std::vector<double>& receivers_m);

/// The static u_z (positive down) [m] per newton of the downward disc load at the surface
/// distances `receivers_m` (linear between surface nodes): K u = F with the real stiffness
/// Σ_l K_l (no damping factor), u = 0 on model.fixed_dofs, sparse Cholesky. Something must hold
/// the rigid vertical translation: the infinite elements (spec.infinite_elements) or u_z DOFs
/// added to model.fixed_dofs; without either K is singular (dashpots carry no static force) and
/// this throws NumericalError. A model with a PML (frequency domain only) throws InvalidInput.
[[nodiscard]] std::vector<double> axisymmetric_static_vertical_displacement(
    const AxisymmetricModel& model, const std::vector<double>& receivers_m);

/// Both surface components per newton of the downward disc load at the surface distances
/// `receivers_m` (linear between surface nodes), at ω [rad/s] > 0: (u_r outward, u_z positive
/// down) [m/N]; u_z is axisymmetric_vertical_flexibility's.
[[nodiscard]] std::vector<Eigen::Vector2cd> axisymmetric_surface_flexibility(
    const AxisymmetricModel& model, const std::vector<SoilLayer>& profile, double angular_frequency_rad_per_s,
    const std::vector<double>& receivers_m);
/// axisymmetric_vertical_flexibility at each of `frequencies_hz`, each on its own mesh
/// (`mesh_for(f)`: a domain and element size adapted to the wavelength), in parallel over the
/// frequencies (OpenMP, dynamic schedule): result[frequency][receiver].
[[nodiscard]] std::vector<std::vector<std::complex<double>>> axisymmetric_frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<double>& frequencies_hz,
    const std::function<AxisymmetricMeshSpec(double)>& mesh_for, const std::vector<double>& receivers_m);
/// The same sweep with both surface components (axisymmetric_surface_flexibility).
[[nodiscard]] std::vector<std::vector<Eigen::Vector2cd>> axisymmetric_surface_frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<double>& frequencies_hz,
    const std::function<AxisymmetricMeshSpec(double)>& mesh_for, const std::vector<double>& receivers_m);

/// The vertical surface velocity (z up) [m/s] at `receivers_m` under the downward disc force
/// `force_n` [N] (sampled every `force_dt_s`, linear between samples, zero after the record),
/// from rest, by explicit central differences with the lumped mass and the diagonal dashpots
/// averaged over the step; Δt = `time_step_factor` × 2/ω_max, ω_max² from a power iteration on
/// M⁻¹K of the finite elements. The infinite elements' stiffness K_b (when the model has them)
/// acts on u^{n+1} on the border DOFs, one sparse Cholesky solve per step: explicit, K_b would
/// cut Δt about tenfold (their stiffness to short patterns along the border), implicit it does
/// not lower it. Material damping is not included (the paper's β = 0.0002 is negligible over a
/// pulse).
struct AxisymmetricTimeResponse {
  std::vector<double> time_s;                         ///< of v^{n+½}
  std::vector<std::vector<double>> velocity_m_per_s;  ///< [receiver][step]
  double time_step_s = 0.0;
};

[[nodiscard]] AxisymmetricTimeResponse axisymmetric_time_response(
    const AxisymmetricModel& model, const std::vector<double>& force_n, double force_dt_s,
    const std::vector<double>& receivers_m, double duration_s, double time_step_factor = 0.9);

}  // namespace railvib::soil
