// Hexahedral soil meshes: nodes, 8-node elements with their layer, and the faces of the
// truncation boundary that carry the absorbing dashpots. Axes as in DESIGN.md: x along the
// track, y across, z up; the ground surface is z = 0 and the soil is z < 0.
//
// Element node order (VTK_HEXAHEDRON, the same as the usual hex8 reference element):
// nodes 0–3 on the face ζ = −1 counter-clockwise seen from +ζ, nodes 4–7 above them on ζ = +1.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "railvib/common/shared_blocks.hpp"

namespace railvib::soil {

/// A quadrilateral face on the truncation boundary (sides and bottom of the soil domain).
struct BoundaryFace {
  std::array<std::int32_t, 4> nodes{};
  Eigen::Vector3d outward_normal = Eigen::Vector3d::Zero();
  double area_m2 = 0.0;
  std::int32_t layer = 0;  ///< the layer of the element behind the face
};

struct Mesh {
  std::vector<Eigen::Vector3d> nodes;                 ///< coordinates [m]
  std::vector<std::array<std::int32_t, 8>> elements;  ///< hex8 connectivity
  std::vector<std::int32_t> element_layer;            ///< index into the soil profile
  std::vector<BoundaryFace> absorbing_faces;          ///< truncation boundary (not the free surface)
  bool symmetric_x = false;                           ///< the plane x = 0 is a symmetry plane
  bool symmetric_y = false;                           ///< the plane y = 0 is a symmetry plane

  [[nodiscard]] std::size_t node_count() const { return nodes.size(); }
  [[nodiscard]] std::size_t element_count() const { return elements.size(); }
};

/// A box x ∈ [−half_length, half_length], y ∈ [−half_width, half_width], z ∈ [−depth, 0] on
/// tensor-product grid lines. In x and y the spacing is `element_size_m` within `core` of the
/// origin (the loaded zone) and then grows geometrically by `grading_ratio` per element up to
/// `max_element_size_m`; in z every layer interface of the profile is a grid line (no element
/// straddles an interface) and each layer is divided into equal elements no taller than the
/// local horizontal size allows (`element_size_m` at the top, growing with depth like x, y).
struct BoxMeshSpec {
  double half_length_m = 10.0;
  double half_width_m = 10.0;
  double depth_m = 10.0;
  double element_size_m = 0.25;     ///< size in the loaded zone
  double core_half_size_m = 2.0;    ///< half size of the loaded zone (uniform elements)
  double grading_ratio = 1.0;       ///< growth per element outside the core; >= 1
  double max_element_size_m = 1e9;  ///< cap of the graded size
  /// Symmetric loads: mesh only x >= 0 (and/or y >= 0); the plane x = 0 (y = 0) is then a
  /// symmetry plane with rollers (symmetry_constraints), not an absorbing boundary.
  bool symmetric_x = false;
  bool symmetric_y = false;
};

/// The box mesh of `spec` over `profile` (top to bottom; the last layer is the halfspace, cut at
/// the box depth). Throws InvalidInput naming the field for impossible specifications.
[[nodiscard]] Mesh box_mesh(const BoxMeshSpec& spec, const std::vector<SoilLayer>& profile);

/// The element faces on the ground surface z = 0 (every node exactly at z = 0), counter-clockwise
/// seen from above (outward). Any face of an element may lie there (shell elements of the
/// half-sphere touch the surface with a side face).
[[nodiscard]] std::vector<std::array<std::int32_t, 4>> ground_surface_faces(const Mesh& mesh);

/// The DOFs held at zero on the mesh's symmetry planes: u_x on x = 0, u_y on y = 0.
[[nodiscard]] std::vector<Eigen::Index> symmetry_constraints(const Mesh& mesh);

/// Grid lines on [0, half] (0 first). Uniform (ratio 1, or a core reaching `half`): equal
/// elements no larger than `size`. Graded: `size` within `core`, then growing by `ratio` per
/// element up to `max_size`, the last line exactly at `half`, the last one or two elements no
/// larger than the size there (and no smaller than half of it), so the resolution holds to the
/// boundary.
[[nodiscard]] std::vector<double> graded_lines(double half, double size, double core, double ratio,
                                               double max_size);

/// Mesh quality and size figures (the mesh report of the issue).
struct MeshReport {
  std::size_t nodes = 0, elements = 0, absorbing_faces = 0;
  double smallest_edge_m = 0.0, largest_edge_m = 0.0;
  double worst_jacobian_ratio = 1.0;  ///< min over elements of min/max det J at the corners
  /// Elements per shear wavelength at f_max, the least over elements (largest edge against
  /// the element's layer's c_S / f_max).
  double least_elements_per_wavelength = 0.0;
  /// The same over the elements whose centre lies within `zone_radius_m` of the origin (the
  /// loaded zone and the receivers; equal to the overall figure when no zone is given).
  double least_elements_per_wavelength_in_zone = 0.0;
};

[[nodiscard]] MeshReport mesh_report(const Mesh& mesh, const std::vector<SoilLayer>& profile, double fmax_hz,
                                     double zone_radius_m = INFINITY);

}  // namespace railvib::soil
