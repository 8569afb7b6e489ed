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
// (2 × 2 Gauss: exact for rectangles, whose integrand is a polynomial), the lumped mass
// m_a = ρ ∫ N_a r dA (the row sums of the consistent mass, positive for bilinear elements), the
// dashpots c_a = ρ c ∫ N_a r ds on border edges (c_P normal, c_S tangential), and a load of 1 N
// in total spread uniformly over r <= a: F_a = ∫_0^a N_a r dr / (π a²) per radian, whose ring
// total 2π Σ F_a is 1 N.
//
// Hysteretic damping enters the frequency domain as complex moduli, K* = Σ_layers (1 + 2iβ) K_l
// (the halfspace reference's convention). In the frequency domain an optional perfectly matched
// layer surrounds the domain (AxisymmetricMeshSpec::pml_thickness_m): at low damping the dashpots
// alone leave a steady-state error that no domain size removes (docs/theory.md).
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
  /// A perfectly matched layer of this thickness outside r = R and below z = −D (frequency
  /// domain only; 0: none): complex coordinate stretching s = 1 − iσ(x)/ω with the quadratic
  /// profile σ = σ₀ (x/L)², σ₀ = 3 c_P,max ln(1/R₀)/(2L), R₀ = `pml_reflection`, the plane-wave
  /// reflection of the continuous layer at normal incidence. Dashpots stay on its outer border.
  double pml_thickness_m = 0.0;
  double pml_reflection = 1e-4;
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

/// The assembled model: stiffness per layer (for complex moduli), lumped mass and dashpots
/// (diagonal, per DOF), the load vector of 1 N on the disc, and the DOFs held at zero.
struct AxisymmetricModel {
  AxisymmetricMesh mesh;
  AxisymmetricMeshSpec spec;
  /// Σ = K of the elements outside the PML (all of them without one).
  std::vector<Eigen::SparseMatrix<double>> stiffness_per_layer;
  /// Lumped mass of the elements outside the PML; dashpots; the disc load.
  Eigen::VectorXd mass_kg_per_rad, damping_n_s_per_m_per_rad, load_n_per_rad;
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

/// axisymmetric_vertical_flexibility at each of `frequencies_hz`, each on its own mesh
/// (`mesh_for(f)`: a domain and element size adapted to the wavelength), in parallel over the
/// frequencies (OpenMP, dynamic schedule): result[frequency][receiver].
[[nodiscard]] std::vector<std::vector<std::complex<double>>> axisymmetric_frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<double>& frequencies_hz,
    const std::function<AxisymmetricMeshSpec(double)>& mesh_for, const std::vector<double>& receivers_m);

/// The vertical surface velocity (z up) [m/s] at `receivers_m` under the downward disc force
/// `force_n` [N] (sampled every `force_dt_s`, linear between samples, zero after the record),
/// from rest, by explicit central differences with the lumped mass and the diagonal dashpots
/// averaged over the step; Δt = `time_step_factor` × 2/ω_max, ω_max² from a power iteration on
/// M⁻¹K. Material damping is not included (the paper's β = 0.0002 is negligible over a pulse).
struct AxisymmetricTimeResponse {
  std::vector<double> time_s;                         ///< of v^{n+½}
  std::vector<std::vector<double>> velocity_m_per_s;  ///< [receiver][step]
  double time_step_s = 0.0;
};

[[nodiscard]] AxisymmetricTimeResponse axisymmetric_time_response(
    const AxisymmetricModel& model, const std::vector<double>& force_n, double force_dt_s,
    const std::vector<double>& receivers_m, double duration_s, double time_step_factor = 0.9);

}  // namespace railvib::soil
