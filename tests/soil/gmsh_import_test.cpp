// Gmsh MSH 4.1 import: a hand-written golden file, a round trip of box meshes, the truncation
// faces, and the error messages (file, line, offending text, rule).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "railvib/common/errors.hpp"
#include "railvib/soil/gmsh_import.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

using railvib::test::is_close;

/// tests/soil/data/two_layer_box.msh: x ∈ [−1, 1], y ∈ [−0.5, 0.5], z ∈ [−2, 0] in 2 × 1 × 2
/// hexahedra of 1 m (tags 1001–1004; 1002 has its top face first, so a negative Jacobian), sparse
/// node tags 100 k + 10 j + i + 1 in four entity blocks (one parametric), an extra point node
/// (tag 999) of a point element only, and point, line and quadrangle elements to be ignored.
std::filesystem::path golden_file() {
  return railvib::test::source_dir() / "tests" / "soil" / "data" / "two_layer_box.msh";
}

/// 1 m of the soft layer over the halfspace: the interface z = −1 is the middle grid plane.
std::vector<SoilLayer> one_metre_over_halfspace() {
  return {test::layer(120e6, 0.3, 1600.0, 1.0), test::layer(704e6, 0.3, 3500.0)};
}

/// `text` contains `part`, with both in the failure message.
::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The 1-based number of the first line beginning with `prefix`.
std::size_t line_of(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.starts_with(prefix)) return n;
  }
  ADD_FAILURE() << "no line begins with '" << prefix << "'";
  return 0;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The InvalidInput of reading `text` written to the file `name`: its message and the file path.
struct ImportError {
  std::string message, path;
};

ImportError import_error(const std::string& name, const std::string& text,
                         const std::vector<SoilLayer>& profile) {
  const auto file = railvib::test::temporary_folder("gmsh_import_" + name) / name;
  std::ofstream(file) << text;
  try {
    (void)read_gmsh_mesh(file, profile);
  } catch (const InvalidInput& e) {
    return {e.what(), file.string()};
  }
  ADD_FAILURE() << name << ": no InvalidInput";
  return {"", file.string()};
}

/// A writer of MSH 4.1 ASCII: one volume block of all nodes (tags 10 n + 7) and one of hexahedra.
void write_msh(const Mesh& mesh, const std::filesystem::path& file) {
  std::ofstream out(file);
  const std::size_t n = mesh.node_count(), e = mesh.element_count();
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n"
      << fmt::format("1 {} {} {}\n3 1 0 {}\n", n, 7, 10 * (n - 1) + 7, n);
  for (std::size_t i = 0; i < n; ++i) out << 10 * i + 7 << "\n";
  for (const auto& p : mesh.nodes) out << fmt::format("{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  out << "$EndNodes\n$Elements\n" << fmt::format("1 {} 1 {}\n3 1 5 {}\n", e, e, e);
  for (std::size_t i = 0; i < e; ++i) {
    out << i + 1;
    for (auto node : mesh.elements[i]) out << " " << 10 * node + 7;
    out << "\n";
  }
  out << "$EndElements\n";
}

/// Per outward axis (−x, +x, −y, +y, −z, +z as 0..5) the count and total area of the faces.
std::map<int, std::pair<int, double>> faces_by_direction(const std::vector<BoundaryFace>& faces) {
  std::map<int, std::pair<int, double>> out;
  for (const auto& f : faces) {
    Eigen::Index axis = 0;
    f.outward_normal.cwiseAbs().maxCoeff(&axis);
    auto& [count, area] = out[static_cast<int>(2 * axis) + (f.outward_normal[axis] > 0.0 ? 1 : 0)];
    ++count;
    area += f.area_m2;
  }
  return out;
}

std::array<std::int32_t, 4> sorted_nodes(std::array<std::int32_t, 4> nodes) {
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

/// Every element lies within the depth range of its layer (the check of the control case).
bool layers_follow_profile(const Mesh& mesh, const std::vector<SoilLayer>& profile) {
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto layer = static_cast<std::size_t>(mesh.element_layer[e]);
    double top = 0.0;
    for (std::size_t l = 0; l < layer; ++l) top += profile[l].thickness_m;
    const double bottom = layer + 1 < profile.size() ? top + profile[layer].thickness_m
                                                     : std::numeric_limits<double>::infinity();
    for (auto n : mesh.elements[e]) {
      const double depth = -mesh.nodes[static_cast<std::size_t>(n)].z();
      if (depth < top - 1e-12 || depth > bottom + 1e-12) return false;
    }
  }
  return true;
}

TEST(GmshImport, GoldenFileNodesElementsLayersAndTheTurnedElement) {
  GmshImportSummary summary;
  const auto profile = one_metre_over_halfspace();
  const Mesh mesh = read_gmsh_mesh(golden_file(), profile, {}, summary);
  // 19 nodes in the file, the point node 999 of no hexahedron dropped; 4 hexahedra, 5 lower-
  // dimensional elements ignored, element 1002 turned.
  EXPECT_EQ(mesh.node_count(), 18u);
  EXPECT_EQ(mesh.element_count(), 4u);
  EXPECT_EQ(summary.nodes_in_file, 19u);
  EXPECT_EQ(summary.unused_nodes, 1u);
  EXPECT_EQ(summary.ignored_elements, 5u);
  EXPECT_EQ(summary.reoriented_elements, 1u);
  EXPECT_TRUE(is_close(summary.tolerance_m, 1e-6 * std::sqrt(4.0 + 1.0 + 4.0), 1e-12, 0.0));
  // Nodes in file order: the parametric block first (x = −1, 0, 1 at y = −0.5, z = −2).
  EXPECT_EQ(mesh.nodes[1], Eigen::Vector3d(0.0, -0.5, -2.0));
  // Layers: the upper elements (1001, 1002) in the 1 m layer, the lower ones in the halfspace.
  EXPECT_EQ(mesh.element_layer, (std::vector<std::int32_t>{0, 0, 1, 1}));
  EXPECT_TRUE(layers_follow_profile(mesh, profile));
  // Element 1002 (x ∈ [0, 1], z ∈ [−1, 0]) now starts with its bottom face, counter-clockwise
  // seen from above: the corners of the reference hexahedron in order.
  const Eigen::Vector3d origin(0.0, -0.5, -1.0);
  const double corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (std::size_t a = 0; a < 8; ++a) {
    const Eigen::Vector3d expected = origin + Eigen::Vector3d(corner[a][0], corner[a][1], corner[a][2]);
    EXPECT_EQ(mesh.nodes[static_cast<std::size_t>(mesh.elements[1][a])], expected) << "node " << a;
  }
  // Element 1001 was right already: its first node is (−1, −0.5, −1) as in the file (tag 101).
  EXPECT_EQ(mesh.nodes[static_cast<std::size_t>(mesh.elements[0][0])], Eigen::Vector3d(-1.0, -0.5, -1.0));
}

TEST(GmshImport, GoldenFileTruncationFacesCoverTheSidesAndTheBottom) {
  // 14 unit faces: x = ±1 two each, y = ±0.5 four each, the bottom two; 14 m² in all. Six faces
  // belong to the upper layer, eight to the halfspace. Each normal is the outward axis and agrees
  // with (x₁ − x₀) × (x₃ − x₀) of its nodes.
  const Mesh mesh = read_gmsh_mesh(golden_file(), one_metre_over_halfspace());
  ASSERT_EQ(mesh.absorbing_faces.size(), 14u);
  double area = 0.0;
  int upper = 0;
  for (const auto& f : mesh.absorbing_faces) {
    area += f.area_m2;
    upper += f.layer == 0 ? 1 : 0;
    EXPECT_TRUE(is_close(f.area_m2, 1.0, 1e-14, 0.0));
    EXPECT_TRUE(is_close(f.outward_normal.cwiseAbs().maxCoeff(), 1.0, 1e-15, 0.0));
    auto x = [&](std::size_t a) { return mesh.nodes[static_cast<std::size_t>(f.nodes[a])]; };
    const Eigen::Vector3d corner_normal = (x(1) - x(0)).cross(x(3) - x(0));
    EXPECT_TRUE(is_close(corner_normal.dot(f.outward_normal), 1.0, 1e-14, 0.0));
    const Eigen::Vector3d centre = 0.25 * (x(0) + x(1) + x(2) + x(3));
    EXPECT_GT((centre - Eigen::Vector3d(0.0, 0.0, -1.0)).dot(f.outward_normal), 0.0);
  }
  EXPECT_TRUE(is_close(area, 14.0, 1e-14, 0.0));
  EXPECT_EQ(upper, 6);
  const auto by_direction = faces_by_direction(mesh.absorbing_faces);
  const std::map<int, std::pair<int, double>> expected{
      {0, {2, 2.0}}, {1, {2, 2.0}}, {2, {4, 4.0}}, {3, {4, 4.0}}, {4, {2, 2.0}}};
  EXPECT_EQ(by_direction, expected);
}

TEST(GmshImport, ScaleFactorAndSymmetryPlanes) {
  // In units of 2 m the box is 4 × 2 × 4 m: faces of 4 m², 56 m² in all. With symmetric_x the
  // mesh must lie in x >= 0, which this one does not: an error naming the node.
  GmshImportOptions options;
  options.scale_to_m = 2.0;
  const Mesh mesh = read_gmsh_mesh(
      golden_file(), {test::layer(120e6, 0.3, 1600.0, 2.0), test::layer(704e6, 0.3, 3500.0)}, options);
  double area = 0.0;
  for (const auto& f : mesh.absorbing_faces) area += f.area_m2;
  EXPECT_TRUE(is_close(area, 56.0, 1e-14, 0.0));
  EXPECT_EQ(mesh.nodes[1], Eigen::Vector3d(0.0, -1.0, -4.0));
  EXPECT_EQ(mesh.element_layer, (std::vector<std::int32_t>{0, 0, 1, 1}));

  options.symmetric_x = true;
  try {
    (void)read_gmsh_mesh(golden_file(), one_metre_over_halfspace(), options);
    ADD_FAILURE() << "no InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(contains(e.what(), golden_file().string() + ":"));
    EXPECT_TRUE(contains(e.what(), "node 1: x = -2 m < 0 with symmetric_x"));
  }
}

TEST(GmshImport, RoundTripOfAGradedTwoLayerBoxMesh) {
  // box_mesh → MSH 4.1 → read: the same nodes, elements and layers, and truncation_faces finds
  // box_mesh's own absorbing faces (the same node sets, count, layers and area per direction).
  BoxMeshSpec spec;
  spec.half_length_m = 3.0;
  spec.half_width_m = 2.0;
  spec.depth_m = 4.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 1.0;
  spec.grading_ratio = 1.3;
  const auto profile = test::paper_layered();
  for (bool symmetric : {false, true}) {
    SCOPED_TRACE(symmetric ? "symmetric_y" : "full");
    spec.symmetric_y = symmetric;
    const Mesh box = box_mesh(spec, profile);
    const auto file = railvib::test::temporary_folder("gmsh_round_trip") / "box.msh";
    write_msh(box, file);
    GmshImportOptions options;
    options.symmetric_y = symmetric;
    const Mesh mesh = read_gmsh_mesh(file, profile, options);
    ASSERT_EQ(mesh.node_count(), box.node_count());
    EXPECT_EQ(mesh.nodes, box.nodes);
    EXPECT_EQ(mesh.elements, box.elements);
    EXPECT_EQ(mesh.element_layer, box.element_layer);
    EXPECT_EQ(mesh.symmetric_y, symmetric);

    ASSERT_EQ(mesh.absorbing_faces.size(), box.absorbing_faces.size());
    std::map<std::array<std::int32_t, 4>, std::int32_t> box_faces;
    for (const auto& f : box.absorbing_faces) box_faces[sorted_nodes(f.nodes)] = f.layer;
    for (const auto& f : mesh.absorbing_faces) {
      const auto it = box_faces.find(sorted_nodes(f.nodes));
      ASSERT_NE(it, box_faces.end());
      EXPECT_EQ(f.layer, it->second);
    }
    const auto ours = faces_by_direction(mesh.absorbing_faces),
               theirs = faces_by_direction(box.absorbing_faces);
    ASSERT_EQ(ours.size(), symmetric ? 4u : 5u);
    for (const auto& [direction, count_area] : theirs) {
      EXPECT_EQ(ours.at(direction).first, count_area.first) << direction;
      EXPECT_TRUE(is_close(ours.at(direction).second, count_area.second, 1e-12, 0.0)) << direction;
    }
    // The generic function on box_mesh's mesh itself gives the same faces.
    EXPECT_EQ(truncation_faces(box, 1e-9).size(), box.absorbing_faces.size());
  }
}

TEST(TruncationFaces, NonPlanarFacesOfADistortedMesh) {
  // A sheared and warped box: the faces are bilinear, not flat. Their 2 × 2 Gauss areas sum to
  // the surface of the domain minus its top; the normals are unit and point away from the element.
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = 1.0;
  spec.depth_m = 1.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 5.0;
  Mesh mesh = box_mesh(spec, test::homogeneous());
  // x' = x + 0.2 z: the sides x = ±1 become parallelograms of area 2 × √(1 + 0.2²) each.
  for (auto& p : mesh.nodes) p.x() += 0.2 * p.z();
  const auto faces = truncation_faces(mesh, 1e-9);
  ASSERT_EQ(faces.size(), mesh.absorbing_faces.size());
  double area = 0.0;
  for (const auto& f : faces) {
    area += f.area_m2;
    EXPECT_TRUE(is_close(f.outward_normal.norm(), 1.0, 1e-14, 0.0));
  }
  EXPECT_TRUE(is_close(area, 2.0 * 2.0 * std::sqrt(1.04) + 2.0 * 2.0 + 4.0, 1e-13, 0.0));
  // A warped face: lift one bottom corner node by 0.1 m; the bottom face there is a hyperbolic
  // paraboloid whose area exceeds that of its flat projection.
  Mesh warped = box_mesh(spec, test::homogeneous());
  const auto corner = std::find_if(warped.nodes.begin(), warped.nodes.end(), [](const Eigen::Vector3d& p) {
    return p == Eigen::Vector3d(-1.0, -1.0, -1.0);
  });
  ASSERT_NE(corner, warped.nodes.end());
  corner->z() += 0.1;
  double bottom = 0.0;
  for (const auto& f : truncation_faces(warped, 1e-9)) {
    if (f.outward_normal.z() < -0.9) bottom += f.area_m2;
  }
  EXPECT_GT(bottom, 4.0);
  EXPECT_LT(bottom, 4.0 + 0.01);
}

TEST(GmshImport, StraddlingElementNamesItsTagRangeAndTheInterface) {
  // With a 0.5 m layer the upper elements (z ∈ [−1, 0]) cross z = −0.5.
  const std::string text = read_text(golden_file());
  const auto e = import_error("straddle.msh", text,
                              {test::layer(120e6, 0.3, 1600.0, 0.5), test::layer(704e6, 0.3, 3500.0)});
  EXPECT_TRUE(contains(e.message, fmt::format("{}:{}: element 1001 spans z = [-1, 0] m across the layer "
                                              "interface z = -0.5 m (depth 0.5 m): no element may straddle a "
                                              "layer interface: put the interface into the mesh",
                                              e.path, line_of(text, "1001 "))));
}

TEST(GmshImport, OtherVolumeElementsAreRejected) {
  const auto profile = one_metre_over_halfspace();
  const std::string tetra = replaced(read_text(golden_file()), "3 1 5 4\n", "3 1 4 4\n");
  const auto e = import_error("tetra.msh", tetra, profile);
  EXPECT_TRUE(contains(e.message, fmt::format("{}:{}: '3 1 4 4': element type 4 (4-node tetrahedron): only "
                                              "8-node hexahedra (type 5) are supported",
                                              e.path, line_of(tetra, "3 1 4 4"))));
  const std::string hex20 = replaced(read_text(golden_file()), "3 1 5 4\n", "3 1 17 4\n");
  EXPECT_TRUE(contains(import_error("hex20.msh", hex20, profile).message,
                       "'3 1 17 4': element type 17 (20-node hexahedron): only 8-node hexahedra (type 5) are "
                       "supported"));
}

TEST(GmshImport, BinaryAndOtherVersionsAreRejected) {
  const auto profile = one_metre_over_halfspace();
  const auto binary =
      import_error("binary.msh", replaced(read_text(golden_file()), "4.1 0 8", "4.1 1 8"), profile);
  EXPECT_TRUE(contains(binary.message, binary.path + ":2: '4.1 1 8': binary MSH files are not supported"));
  const auto old = import_error("old.msh", replaced(read_text(golden_file()), "4.1 0 8", "2.2 0 8"), profile);
  EXPECT_TRUE(contains(old.message, old.path +
                                        ":2: '2.2 0 8': MSH version 2.2 is not supported: export MSH 4.1 "
                                        "ASCII"));
  const auto other = import_error("not_msh.msh", "solid cube\n", profile);
  EXPECT_TRUE(
      contains(other.message, other.path + ":1: 'solid cube': a Gmsh MSH file begins with $MeshFormat"));
}

TEST(GmshImport, MalformedLinesNameFileLineTextAndRule) {
  const std::string text = read_text(golden_file());
  const auto profile = one_metre_over_halfspace();
  auto expect_error = [&](const std::string& name, const std::string& bad_text, std::size_t line,
                          const std::string& rest) {
    const auto e = import_error(name, bad_text, profile);
    EXPECT_TRUE(contains(e.message, fmt::format("{}:{}: {}", e.path, line, rest))) << name;
  };
  // A non-numeric coordinate.
  expect_error("bad_number.msh", replaced(text, "0 -0.5 -2 0.5\n", "0 -0.5x -2 0.5\n"),
               line_of(text, "0 -0.5 -2 0.5"), "'0 -0.5x -2 0.5': y = '-0.5x' must be a finite number");
  // A node of a parametric block without its parametric coordinate.
  expect_error("short_line.msh", replaced(text, "0 -0.5 -2 0.5\n", "0 -0.5 -2\n"),
               line_of(text, "0 -0.5 -2 0.5"),
               "'0 -0.5 -2': expected 4 numbers (x y z and the parametric coordinates)");
  // A hexahedron with an unknown node tag.
  expect_error("unknown_node.msh", replaced(text, "1003 1 2 12 11", "1003 1 2 12 14"), line_of(text, "1003 "),
               "'1003 1 2 12 14 101 102 112 111': element 1003: node tag 14 is not in $Nodes");
  // A hexahedron of 7 nodes.
  expect_error(
      "seven_nodes.msh", replaced(text, "102 103 113 112\n$End", "102 103 113\n$End"), line_of(text, "1004 "),
      "'1004 2 3 13 12 102 103 113': expected 9 integers (elementTag and 8 node tags) for a hexahedron, "
      "found 8");
  // A node count in the header that the blocks do not hold.
  expect_error("count.msh", replaced(text, "4 19 1 999", "4 20 1 999"), line_of(text, "4 19 1 999"),
               "'4 20 1 999': numNodes = 20, but the 4 entity blocks hold 19 nodes");
  // A missing section, and a section cut short.
  expect_error("no_elements.msh", text.substr(0, text.find("$Elements")), line_of(text, "$EndNodes"),
               "the file ends without a $Elements section");
  expect_error("cut.msh", text.substr(0, text.find("1004 ")), line_of(text, "1003 "),
               "the file ends inside $Elements (no $EndElements)");
}

TEST(GmshImport, GeometryErrorsNameTheNodeOrElement) {
  const std::string text = read_text(golden_file());
  const auto profile = one_metre_over_halfspace();
  // A node above the ground surface (tag 213, the last of the surface block).
  const auto above =
      import_error("above.msh", replaced(text, "1 0.5 0\n3 1 0 9", "1 0.5 0.25\n3 1 0 9"), profile);
  EXPECT_TRUE(
      contains(above.message, fmt::format("{}:{}: node 213: z = 0.25 m is above the ground surface z = 0",
                                          above.path, line_of(text, "1 0.5 0"))));
  // A tangled element (two nodes of its top face swapped): corner Jacobians of both signs.
  const auto tangled = import_error(
      "tangled.msh", replaced(text, "1004 2 3 13 12 102 103 113 112", "1004 2 3 13 12 103 102 113 112"),
      profile);
  EXPECT_TRUE(
      contains(tangled.message, fmt::format("{}:{}: element 1004: its scaled corner Jacobians range from",
                                            tangled.path, line_of(text, "1004 "))));
  EXPECT_TRUE(contains(tangled.message, "mixed signs or a collapsed corner"));
}

TEST(GmshImport, ControlAWrongLayerLabelIsDetected) {
  // The check used above is not vacuous: the imported mesh passes it, the same mesh with the
  // layers of two elements swapped fails it, and so does the labelling of a different profile.
  const auto profile = one_metre_over_halfspace();
  Mesh mesh = read_gmsh_mesh(golden_file(), profile);
  ASSERT_TRUE(layers_follow_profile(mesh, profile));
  std::swap(mesh.element_layer[0], mesh.element_layer[2]);
  EXPECT_FALSE(layers_follow_profile(mesh, profile));
  const Mesh deep =
      read_gmsh_mesh(golden_file(), {test::layer(120e6, 0.3, 1600.0, 2.0), test::layer(704e6, 0.3, 3500.0)});
  EXPECT_EQ(deep.element_layer, (std::vector<std::int32_t>{0, 0, 0, 0}));
  EXPECT_FALSE(layers_follow_profile(deep, profile));
}

}  // namespace
}  // namespace railvib::soil
