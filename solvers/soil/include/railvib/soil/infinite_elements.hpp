// The static far field of the truncated soil: mapped infinite elements on the truncation faces
// (ABAQUS CIN3D8 after Zienkiewicz, Emson & Bettess 1983; reference/infinite-elements-and-
// boundaries.md §2.2), statically condensed onto their interface nodes (§2.3, option c).
//
// On each truncation face (nodes x_1..x_4, ζ = −1) an element extends to infinity along the
// rays from the pole x_O (the origin of the ground surface, the load centre): outer nodes x_{i+4} = 2 x_i −
// x_O at ζ = 0, geometry x = Σ L_i(ξ, η) [M_0(ζ) x_i + M_1(ζ) x_{i+4}], M_0 = −2ζ/(1 − ζ), M_1 = (1 + ζ)/(1 −
// ζ), displacements u = Σ L_i [N_a(ζ) u_i + N_b(ζ) u_{i+4}], N_a = ζ(ζ − 1)/2, N_b = 1 − ζ², so that u ~ c₁/r
// + c₂/r² and u → 0 at infinity. Its stiffness (2 × 2 × 2 Gauss, finite: the strain energy of a 1/r field
// converges) is condensed onto the four interface nodes, K_b = K_ii − K_io K_oo⁻¹ K_oi (12 × 12), with no
// mass (the IE mass integral diverges). Next to the dashpots it gives the boundary the far field's static
// stiffness (a spring and dashpot, Kelvin–Voigt-like), so a held load settles instead of
// creeping; the soil run treats it implicitly on the boundary DOFs
// (CentralDifference::set_implicit_boundary_stiffness) so that it does not lower the stable step.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "railvib/soil/hex8.hpp"
#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

using FaceStiffness = Eigen::Matrix<double, 12, 12>;

/// Stiffness of one infinite element on the face `interface` (4 nodes, any order around the
/// face) with pole x_O, condensed onto the interface nodes (12 × 12, node-major).
[[nodiscard]] FaceStiffness condensed_infinite_element(const std::array<Eigen::Vector3d, 4>& interface,
                                                       const Eigen::Vector3d& pole,
                                                       const Elasticity& material);

/// K_b of every truncation face of the mesh, in the face order of mesh.absorbing_faces.
[[nodiscard]] std::vector<FaceStiffness> infinite_element_stiffness(const Mesh& mesh,
                                                                    const std::vector<Elasticity>& layers,
                                                                    const Eigen::Vector3d& pole);

}  // namespace railvib::soil
