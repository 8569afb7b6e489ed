// Soil meshes from Gmsh: MSH 4.1 ASCII files of 8-node hexahedra, with the layer of every element
// taken from the soil profile and the truncation boundary found as the faces of one element only.
//
// Read: $MeshFormat (4.1, ASCII), $Nodes and $Elements in entity blocks; other sections
// ($Entities, $PhysicalNames, …) are skipped. Only element type 5 (8-node hexahedron) is kept;
// points, lines, triangles and quadrangles are ignored, and any other volume element is an error.
// Gmsh's hexahedron has the node order of VTK_HEXAHEDRON (mesh.hpp): reference corners
// (−1,−1,−1), (1,−1,−1), (1,1,−1), (−1,1,−1), then the same at ζ = +1, so the connectivity is
// taken as it is. Elements of negative Jacobian (mirrored node order) are turned by swapping their
// bottom and top faces, (0..3) ↔ (4..7). Nodes used by no hexahedron are dropped.
//
// Geometry checks with the tolerance δ (default 10⁻⁶ of the bounding-box diagonal): no node above
// z = δ; nodes within δ of z = 0 (and of the active symmetry planes x = 0, y = 0) are put exactly
// on the plane; no element extends more than δ to both sides of a layer interface
// z = −Σ_{i≤k} h_i. Every error is InvalidInput naming the file, the 1-based line, the offending
// text and the rule.
#pragma once

#include <cstddef>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

struct GmshImportOptions {
  double scale_to_m = 1.0;  ///< file length unit in m (0.001 for a file in mm); > 0
  /// The mesh covers x >= 0 (y >= 0) of a symmetric model; the plane x = 0 (y = 0) is then a
  /// symmetry plane, not a truncation boundary (Mesh::symmetric_x, symmetric_y).
  bool symmetric_x = false;
  bool symmetric_y = false;
  /// Geometric tolerance δ [m]; default 10⁻⁶ of the diagonal of the mesh's bounding box.
  std::optional<double> tolerance_m;
};

/// What the import found and changed.
struct GmshImportSummary {
  std::size_t nodes_in_file = 0;        ///< all nodes of $Nodes
  std::size_t unused_nodes = 0;         ///< nodes of no hexahedron (dropped)
  std::size_t ignored_elements = 0;     ///< points, lines, triangles, quadrangles
  std::size_t reoriented_elements = 0;  ///< negative Jacobian, bottom and top faces swapped
  double tolerance_m = 0.0;             ///< δ used
};

/// The hexahedral soil mesh of the MSH 4.1 ASCII file over `profile` (top to bottom; the last
/// layer is the halfspace), with mesh.absorbing_faces = truncation_faces(mesh, δ).
[[nodiscard]] Mesh read_gmsh_mesh(const std::filesystem::path& file, const std::vector<SoilLayer>& profile,
                                  const GmshImportOptions& options = {});
/// The same, also reporting what was found and changed.
[[nodiscard]] Mesh read_gmsh_mesh(const std::filesystem::path& file, const std::vector<SoilLayer>& profile,
                                  const GmshImportOptions& options, GmshImportSummary& summary);
/// From a stream; `source_name` is the file name in error messages.
[[nodiscard]] Mesh read_gmsh_mesh(std::istream& in, const std::string& source_name,
                                  const std::vector<SoilLayer>& profile, const GmshImportOptions& options,
                                  GmshImportSummary& summary);

/// The truncation boundary of any hex8 mesh: the element faces that belong to exactly one element,
/// except those on the ground surface (all four nodes within `tolerance_m` of z = 0) and on an
/// active symmetry plane (x = 0 with mesh.symmetric_x, y = 0 with mesh.symmetric_y). Each face has
/// its nodes ordered so that (x₁ − x₀) × (x₃ − x₀) points out of its element, the unit outward
/// normal (the mean normal ∫ x_ξ × x_η dA over |…|, turned away from the element's centroid), the
/// area ∫ |x_ξ × x_η| dξ dη (2 × 2 Gauss) and the element's layer. Faces in element order.
/// Throws InvalidInput if a face is shared by more than two elements.
[[nodiscard]] std::vector<BoundaryFace> truncation_faces(const Mesh& mesh, double tolerance_m);

}  // namespace railvib::soil
