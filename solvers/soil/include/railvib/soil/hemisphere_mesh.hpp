// The half-sphere soil domain of Kouroussis, Verlinden & Conti (2009): finite elements inside a
// half-sphere of radius R centred at the origin of the ground surface, the spherical border
// carrying the dashpots and, optionally, infinite elements whose pole is the centre.
//
// Construction (an "O-grid"): a box core [−c, c]² × [−d, 0] on the tensor grid of box_mesh (the
// loaded zone, uniform or graded, layer interfaces as grid lines), and a shell between the
// core's sides and bottom and the sphere. Every core-surface node p casts a straight ray to a
// target s(p) on the sphere and the n shell nodes sit on it at
//   x_k = p + (a (q^k − 1)/(q − 1)) (s − p)/|s − p|,   k = 0..n,
// the first shell element of length a = min(h_p, |s − p|/n) (h_p the local core size) and the
// next growing by the ray's own ratio q >= 1 so that the n steps reach the sphere. n is the
// maximum over the rays of ln β / ln(1 + h_p (β − 1)/|s − p|), β = R/|p|: the count for which a
// ray through the origin grows like its tangential spacing, so shell elements stay roughly
// cubic. The target is the projection from (0, 0, c − d) (the centre of the cube that the core
// is a flattened half of: rays leave the core's bottom edges at 45° and its bottom corners along
// the cube diagonal), except on the core's sides within the layered depth, where the ray is
// horizontal, s = (√(R² − z²) p_h/|p_h|, z): every shell node there keeps the depth of its core
// node, so the layer interfaces stay exact planes through the shell. Between the deepest
// interface and the core bottom the two targets are blended with a smoothstep (and normalised
// back onto the sphere).
#pragma once

#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

struct HemisphereMeshSpec {
  double radius_m = 20.0;
  double element_size_m = 0.25;  ///< in the loaded zone of the core
  /// Half size c of the box core (0: 0.4 R). Its corners must lie well inside the sphere:
  /// √(2c² + d²) <= 0.9 R.
  double inner_box_half_size_m = 0.0;
  /// Depth d of the core (0: the larger of 0.6 c and the deepest interface + max(0.1 R, 2 h)). It must
  /// exceed the deepest layer interface inside the sphere by at least two elements.
  double inner_box_depth_m = 0.0;
  double core_half_size_m = 2.0;    ///< uniform elements within this distance (box_mesh core)
  double grading_ratio = 1.0;       ///< growth per element in the core beyond the loaded zone
  double max_element_size_m = 1e9;  ///< cap of the graded size in the core
  bool symmetric_x = false;         ///< mesh x >= 0 only (x = 0 a symmetry plane)
  bool symmetric_y = false;         ///< mesh y >= 0 only
};

/// The half-sphere mesh of `spec` over `profile`; the spherical border is mesh.absorbing_faces.
/// Throws InvalidInput naming the field for impossible specifications.
[[nodiscard]] Mesh hemisphere_mesh(const HemisphereMeshSpec& spec, const std::vector<SoilLayer>& profile);

/// The layer (index into `profile`) at `depth_m` below the surface (the last layer continues
/// downwards).
[[nodiscard]] std::size_t layer_at_depth(const std::vector<SoilLayer>& profile, double depth_m);

}  // namespace railvib::soil
