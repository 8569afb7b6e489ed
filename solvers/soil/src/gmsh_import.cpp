#include "railvib/soil/gmsh_import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

namespace {

constexpr std::int64_t kHexahedron = 5;  // Gmsh element type of the 8-node hexahedron

/// The six faces of a hex8 (mesh.hpp node order), each with (x₁ − x₀) × (x₃ − x₀) pointing out of
/// an element of positive Jacobian: ζ = −1, ζ = +1, η = −1, ξ = +1, η = +1, ξ = −1.
constexpr std::array<std::array<int, 4>, 6> kHexFaces{
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};

/// At corner c the three corners next to it along ξ, η, ζ (a right-handed triple).
constexpr int kCornerNeighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                         {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

/// Gmsh's volume element types other than the hex8, by name (for the error message).
std::string_view volume_element_name(std::int64_t type) {
  switch (type) {
    case 4:
      return "4-node tetrahedron";
    case 6:
      return "6-node prism";
    case 7:
      return "5-node pyramid";
    case 11:
      return "10-node tetrahedron";
    case 12:
      return "27-node hexahedron";
    case 13:
      return "18-node prism";
    case 14:
      return "14-node pyramid";
    case 17:
      return "20-node hexahedron";
    case 18:
      return "15-node prism";
    case 19:
      return "13-node pyramid";
    default:
      return "";
  }
}

// ---------------------------------------------------------------------------------------------
// Reading lines and tokens with their position in the file

/// One line of the file, for error messages.
struct Line {
  std::size_t number = 0;  ///< 1-based
  std::string text;
};

[[noreturn]] void fail(const std::string& source, const Line& line, std::string_view rule) {
  throw InvalidInput(fmt::format("{}:{}: '{}': {}", source, line.number, line.text, rule));
}

/// An error found after reading: `what` names the node or element and its offending values.
[[noreturn]] void fail_at(const std::string& source, std::size_t line_number, std::string_view what) {
  throw InvalidInput(fmt::format("{}:{}: {}", source, line_number, what));
}

class LineReader {
 public:
  LineReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  /// The next non-blank line, trailing blanks and '\r' removed; false at the end of the file.
  bool next() {
    while (std::getline(in_, line_.text)) {
      ++line_.number;
      const auto end = line_.text.find_last_not_of(" \t\r");
      if (end == std::string::npos) continue;
      line_.text.erase(end + 1);
      const auto begin = line_.text.find_first_not_of(" \t");
      if (begin > 0) line_.text.erase(0, begin);
      split();
      return true;
    }
    line_.text.clear();
    tokens_.clear();
    return false;
  }

  /// The next line, which must exist: the end of the file inside `section` is an error.
  void require_next(std::string_view section) {
    if (!next()) {
      throw InvalidInput(fmt::format("{}:{}: the file ends inside {} (no ${})", source_, line_.number,
                                     section, end_marker(section)));
    }
  }

  [[noreturn]] void fail(std::string_view rule) const { soil::fail(source_, line_, rule); }

  [[nodiscard]] const Line& line() const { return line_; }
  [[nodiscard]] const std::string& text() const { return line_.text; }
  [[nodiscard]] const std::vector<std::string_view>& tokens() const { return tokens_; }
  [[nodiscard]] const std::string& source() const { return source_; }

  static std::string end_marker(std::string_view section) {
    return fmt::format("End{}", section.substr(section.starts_with('$') ? 1 : 0));
  }

 private:
  void split() {
    tokens_.clear();
    const std::string_view s = line_.text;
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
      if (i > start) tokens_.push_back(s.substr(start, i - start));
    }
  }

  std::istream& in_;
  std::string source_;
  Line line_;
  std::vector<std::string_view> tokens_;
};

std::int64_t integer_token(const LineReader& r, std::string_view token, std::string_view what) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) {
    r.fail(fmt::format("{} = '{}' must be an integer", what, token));
  }
  return value;
}

double real_token(const LineReader& r, std::string_view token, std::string_view what) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) {
    r.fail(fmt::format("{} = '{}' must be a finite number", what, token));
  }
  return value;
}

/// A line of exactly N integers named `names`.
template <std::size_t N>
std::array<std::int64_t, N> integer_line(const LineReader& r, const std::array<std::string_view, N>& names) {
  if (r.tokens().size() != N) {
    std::string list;
    for (auto name : names) list += fmt::format("{}{}", list.empty() ? "" : " ", name);
    r.fail(fmt::format("expected {} integer{} ({}), found {} field{}", N, N == 1 ? "" : "s", list,
                       r.tokens().size(), r.tokens().size() == 1 ? "" : "s"));
  }
  std::array<std::int64_t, N> values{};
  for (std::size_t i = 0; i < N; ++i) values[i] = integer_token(r, r.tokens()[i], names[i]);
  return values;
}

void require_in_range(const LineReader& r, std::int64_t value, std::string_view what, std::int64_t low,
                      std::int64_t high) {
  if (value < low || value > high) r.fail(fmt::format("{} = {} must be in [{}, {}]", what, value, low, high));
}

void require_end(LineReader& r, std::string_view section) {
  r.require_next(section);
  const std::string end = fmt::format("${}", LineReader::end_marker(section));
  if (r.text() != end)
    r.fail(fmt::format("expected {} here (more lines than the counts of {} say)", end, section));
}

// ---------------------------------------------------------------------------------------------
// Sections

/// Node tag → index into the file's nodes: a dense table for compact tag ranges, a hash otherwise.
class TagIndex {
 public:
  void reset(std::int64_t min_tag, std::int64_t max_tag, std::size_t count) {
    min_ = min_tag;
    const auto range = static_cast<std::uint64_t>(max_tag - min_tag) + 1;
    dense_ = range <= 8 * static_cast<std::uint64_t>(count) + 1024;
    if (dense_)
      table_.assign(static_cast<std::size_t>(range), -1);
    else
      hash_.reserve(count);
  }
  /// False if the tag is already there.
  bool insert(std::int64_t tag, std::int32_t index) {
    if (!dense_) return hash_.emplace(tag, index).second;
    auto& slot = table_[static_cast<std::size_t>(tag - min_)];
    if (slot >= 0) return false;
    slot = index;
    return true;
  }
  /// −1 for an unknown tag.
  [[nodiscard]] std::int32_t find(std::int64_t tag) const {
    if (!dense_) {
      const auto it = hash_.find(tag);
      return it == hash_.end() ? -1 : it->second;
    }
    const std::int64_t i = tag - min_;
    return i < 0 || i >= static_cast<std::int64_t>(table_.size()) ? -1 : table_[static_cast<std::size_t>(i)];
  }

 private:
  std::int64_t min_ = 0;
  bool dense_ = true;
  std::vector<std::int32_t> table_;
  std::unordered_map<std::int64_t, std::int32_t> hash_;
};

/// The nodes of $Nodes in file order (coordinates in file units).
struct FileNodes {
  std::vector<Eigen::Vector3d> coordinates;
  std::vector<std::int64_t> tags;
  std::vector<std::size_t> lines;  ///< the line number of each node's coordinates
  TagIndex index;
};

/// The hexahedra of $Elements (node indices into FileNodes).
struct FileHexahedra {
  std::vector<std::array<std::int32_t, 8>> nodes;
  std::vector<std::int64_t> tags;
  std::vector<std::size_t> lines;
  std::size_t ignored = 0;
};

void read_mesh_format(LineReader& r) {
  if (!r.next()) fail_at(r.source(), 1, "the file is empty: expected a Gmsh MSH file ($MeshFormat)");
  if (r.text() != "$MeshFormat") r.fail("a Gmsh MSH file begins with $MeshFormat");
  r.require_next("$MeshFormat");
  if (r.tokens().size() != 3) {
    r.fail(fmt::format("expected 3 fields (version file-type data-size), found {}", r.tokens().size()));
  }
  const double version = real_token(r, r.tokens()[0], "version");
  const std::int64_t file_type = integer_token(r, r.tokens()[1], "file-type");
  integer_token(r, r.tokens()[2], "data-size");
  if (file_type == 1) r.fail("binary MSH files are not supported: export ASCII (Gmsh: Mesh.Binary = 0)");
  if (file_type != 0) r.fail(fmt::format("file-type = {} must be 0 (ASCII)", file_type));
  if (std::abs(version - 4.1) > 1e-9) {
    r.fail(
        fmt::format("MSH version {} is not supported: export MSH 4.1 ASCII (Gmsh: -format msh41, "
                    "Mesh.MshFileVersion = 4.1)",
                    r.tokens()[0]));
  }
  require_end(r, "$MeshFormat");
}

void skip_section(LineReader& r) {
  const std::string section = r.text();
  const std::string end = fmt::format("${}", LineReader::end_marker(section));
  do {
    r.require_next(section);
  } while (r.text() != end);
}

/// One entity block of $Nodes: its tag lines, then its coordinate lines (x y z, followed by
/// entityDim parametric coordinates when the block's parametric flag is 1).
void read_node_block(LineReader& r, std::int64_t min_tag, std::int64_t max_tag, FileNodes& nodes) {
  r.require_next("$Nodes");
  const auto [dim, entity, parametric, count] =
      integer_line<4>(r, {"entityDim", "entityTag", "parametric", "numNodesInBlock"});
  (void)entity;
  require_in_range(r, dim, "entityDim", 0, 3);
  require_in_range(r, parametric, "parametric", 0, 1);
  require_in_range(r, count, "numNodesInBlock", 0, std::numeric_limits<std::int32_t>::max());
  for (std::int64_t i = 0; i < count; ++i) {
    r.require_next("$Nodes");
    const std::int64_t tag = integer_line<1>(r, {"nodeTag"})[0];
    if (tag < min_tag || tag > max_tag) {
      r.fail(fmt::format("node tag {} is outside [{}, {}] of the $Nodes header", tag, min_tag, max_tag));
    }
    if (!nodes.index.insert(tag, static_cast<std::int32_t>(nodes.tags.size()))) {
      r.fail(fmt::format("node tag {} appears twice", tag));
    }
    nodes.tags.push_back(tag);
  }
  const std::size_t fields = 3 + static_cast<std::size_t>(parametric == 1 ? dim : 0);
  for (std::int64_t i = 0; i < count; ++i) {
    r.require_next("$Nodes");
    if (r.tokens().size() != fields) {
      r.fail(fmt::format(
          "expected {} numbers (x y z{}) for a node of a block with entityDim {} and "
          "parametric {}, found {}",
          fields, fields > 3 ? " and the parametric coordinates" : "", dim, parametric, r.tokens().size()));
    }
    nodes.coordinates.emplace_back(real_token(r, r.tokens()[0], "x"), real_token(r, r.tokens()[1], "y"),
                                   real_token(r, r.tokens()[2], "z"));
    for (std::size_t k = 3; k < fields; ++k) real_token(r, r.tokens()[k], "parametric coordinate");
    nodes.lines.push_back(r.line().number);
  }
}

FileNodes read_nodes(LineReader& r) {
  r.require_next("$Nodes");
  const Line header = r.line();
  const auto [blocks, count, min_tag, max_tag] =
      integer_line<4>(r, {"numEntityBlocks", "numNodes", "minNodeTag", "maxNodeTag"});
  require_in_range(r, blocks, "numEntityBlocks", 0, std::numeric_limits<std::int32_t>::max());
  require_in_range(r, count, "numNodes", 1, std::numeric_limits<std::int32_t>::max());
  require_in_range(r, min_tag, "minNodeTag", 1, max_tag);
  FileNodes nodes;
  nodes.index.reset(min_tag, max_tag, static_cast<std::size_t>(count));
  nodes.coordinates.reserve(static_cast<std::size_t>(count));
  nodes.tags.reserve(static_cast<std::size_t>(count));
  for (std::int64_t b = 0; b < blocks; ++b) read_node_block(r, min_tag, max_tag, nodes);
  if (nodes.tags.size() != static_cast<std::size_t>(count)) {
    fail(r.source(), header,
         fmt::format("numNodes = {}, but the {} entity blocks hold {} nodes", count, blocks,
                     nodes.tags.size()));
  }
  require_end(r, "$Nodes");
  return nodes;
}

/// One entity block of $Elements: hexahedra are kept, lower-dimensional elements checked and
/// counted, any other volume element is an error.
void read_element_block(LineReader& r, const FileNodes& nodes, FileHexahedra& hexahedra) {
  r.require_next("$Elements");
  const auto [dim, entity, type, count] =
      integer_line<4>(r, {"entityDim", "entityTag", "elementType", "numElementsInBlock"});
  (void)entity;
  require_in_range(r, dim, "entityDim", 0, 3);
  require_in_range(r, count, "numElementsInBlock", 0, std::numeric_limits<std::int32_t>::max());
  const std::string_view volume_name = volume_element_name(type);
  if (type != kHexahedron && (dim == 3 || !volume_name.empty())) {
    r.fail(fmt::format("element type {} ({}): only 8-node hexahedra (type 5) are supported", type,
                       volume_name.empty() ? "a volume element" : volume_name));
  }
  for (std::int64_t i = 0; i < count; ++i) {
    r.require_next("$Elements");
    const auto& tokens = r.tokens();
    if (type == kHexahedron && tokens.size() != 9) {
      r.fail(fmt::format("expected 9 integers (elementTag and 8 node tags) for a hexahedron, found {}",
                         tokens.size()));
    }
    if (tokens.size() < 2) r.fail("expected elementTag and node tags");
    const std::int64_t tag = integer_token(r, tokens[0], "elementTag");
    std::array<std::int32_t, 8> hex{};
    for (std::size_t k = 1; k < tokens.size(); ++k) {
      const std::int64_t node_tag = integer_token(r, tokens[k], "nodeTag");
      const std::int32_t index = nodes.index.find(node_tag);
      if (index < 0) r.fail(fmt::format("element {}: node tag {} is not in $Nodes", tag, node_tag));
      if (type == kHexahedron) hex[k - 1] = index;
    }
    if (type != kHexahedron) {
      ++hexahedra.ignored;
      continue;
    }
    hexahedra.nodes.push_back(hex);
    hexahedra.tags.push_back(tag);
    hexahedra.lines.push_back(r.line().number);
  }
}

FileHexahedra read_elements(LineReader& r, const FileNodes& nodes) {
  r.require_next("$Elements");
  const Line header = r.line();
  const auto [blocks, count, min_tag, max_tag] =
      integer_line<4>(r, {"numEntityBlocks", "numElements", "minElementTag", "maxElementTag"});
  (void)min_tag;
  (void)max_tag;
  require_in_range(r, blocks, "numEntityBlocks", 0, std::numeric_limits<std::int32_t>::max());
  require_in_range(r, count, "numElements", 0, std::numeric_limits<std::int32_t>::max());
  FileHexahedra hexahedra;
  for (std::int64_t b = 0; b < blocks; ++b) read_element_block(r, nodes, hexahedra);
  const std::size_t read = hexahedra.nodes.size() + hexahedra.ignored;
  if (read != static_cast<std::size_t>(count)) {
    fail(r.source(), header,
         fmt::format("numElements = {}, but the {} entity blocks hold {} elements", count, blocks, read));
  }
  require_end(r, "$Elements");
  if (hexahedra.nodes.empty()) {
    fail(r.source(), header,
         "no 8-node hexahedra (type 5): the soil mesh must be a volume mesh of hexahedra");
  }
  return hexahedra;
}

// ---------------------------------------------------------------------------------------------
// From the file's nodes and hexahedra to the soil mesh

/// The mesh of the used nodes (file order kept, scaled to m) and the hexahedra; `file_node`
/// gives the file node of each mesh node (for messages).
Mesh compact_mesh(const FileNodes& nodes, const FileHexahedra& hexahedra, double scale_to_m,
                  std::vector<std::int32_t>& file_node) {
  std::vector<std::int32_t> mesh_index(nodes.coordinates.size(), -1);
  for (const auto& hex : hexahedra.nodes) {
    for (auto n : hex) mesh_index[static_cast<std::size_t>(n)] = 0;
  }
  Mesh mesh;
  file_node.clear();
  for (std::size_t n = 0; n < mesh_index.size(); ++n) {
    if (mesh_index[n] < 0) continue;
    mesh_index[n] = static_cast<std::int32_t>(mesh.nodes.size());
    mesh.nodes.push_back(scale_to_m * nodes.coordinates[n]);
    file_node.push_back(static_cast<std::int32_t>(n));
  }
  mesh.elements.reserve(hexahedra.nodes.size());
  for (const auto& hex : hexahedra.nodes) {
    std::array<std::int32_t, 8> e{};
    for (std::size_t a = 0; a < 8; ++a) e[a] = mesh_index[static_cast<std::size_t>(hex[a])];
    mesh.elements.push_back(e);
  }
  return mesh;
}

double bounding_box_diagonal(const Mesh& mesh) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& p : mesh.nodes) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  return (high - low).norm();
}

/// No node above the ground (z > δ), none on the wrong side of an active symmetry plane; nodes
/// within δ of z = 0, x = 0, y = 0 (the planes that are tested exactly elsewhere) put on them.
void check_and_snap_nodes(Mesh& mesh, const FileNodes& nodes, const std::vector<std::int32_t>& file_node,
                          double tolerance_m, const std::string& source) {
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    Eigen::Vector3d& p = mesh.nodes[n];
    const auto f = static_cast<std::size_t>(file_node[n]);
    if (p.z() > tolerance_m) {
      fail_at(source, nodes.lines[f],
              fmt::format(
                  "node {}: z = {:.9g} m is above the ground surface z = 0 (tolerance {:.3g} m): the soil "
                  "is z <= 0",
                  nodes.tags[f], p.z(), tolerance_m));
    }
    if (mesh.symmetric_x && p.x() < -tolerance_m) {
      fail_at(source, nodes.lines[f],
              fmt::format(
                  "node {}: x = {:.9g} m < 0 with symmetric_x: a mesh symmetric about x = 0 covers x >= 0",
                  nodes.tags[f], p.x()));
    }
    if (mesh.symmetric_y && p.y() < -tolerance_m) {
      fail_at(
          source, nodes.lines[f],
          fmt::format(
              "node {}: y = {:.9g} m < 0 with symmetric_y: a mesh symmetric about y = 0 covers y >= 0 (for a "
              "full mesh set soil_fe.symmetric_y = false)",
              nodes.tags[f], p.y()));
    }
    if (std::abs(p.z()) <= tolerance_m) p.z() = 0.0;
    if (mesh.symmetric_x && std::abs(p.x()) <= tolerance_m) p.x() = 0.0;
    if (mesh.symmetric_y && std::abs(p.y()) <= tolerance_m) p.y() = 0.0;
  }
}

/// The corner Jacobians a·(b × c) of the edges a, b, c from each corner along ξ, η, ζ,
/// scaled by |a||b||c| (so in [−1, 1]; NaN for a collapsed edge).
std::array<double, 8> scaled_corner_jacobians(const Mesh& mesh, const std::array<std::int32_t, 8>& e) {
  auto x = [&](int i) -> const Eigen::Vector3d& {
    return mesh.nodes[static_cast<std::size_t>(e[static_cast<std::size_t>(i)])];
  };
  std::array<double, 8> j{};
  for (int corner = 0; corner < 8; ++corner) {
    const auto& next = kCornerNeighbours[corner];
    const Eigen::Vector3d a = x(next[0]) - x(corner), b = x(next[1]) - x(corner), c = x(next[2]) - x(corner);
    j[static_cast<std::size_t>(corner)] = a.dot(b.cross(c)) / (a.norm() * b.norm() * c.norm());
  }
  return j;
}

/// Elements of negative Jacobian get their bottom and top faces swapped; the count of them.
std::size_t orient_elements(Mesh& mesh, const FileHexahedra& hexahedra, const std::string& source) {
  constexpr double kDegenerate = 1e-9;  // |scaled det J| below this: a flat or collapsed corner
  std::size_t reoriented = 0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto j = scaled_corner_jacobians(mesh, mesh.elements[e]);
    const bool positive = std::all_of(j.begin(), j.end(), [](double v) { return v > kDegenerate; });
    const bool negative = std::all_of(j.begin(), j.end(), [](double v) { return v < -kDegenerate; });
    if (positive) continue;
    if (!negative) {
      const auto [low, high] = std::minmax_element(j.begin(), j.end());
      fail_at(
          source, hexahedra.lines[e],
          fmt::format("element {}: its scaled corner Jacobians range from {:.3g} to {:.3g}: mixed signs or "
                      "a collapsed corner, the element is tangled or degenerate",
                      hexahedra.tags[e], *low, *high));
    }
    auto& n = mesh.elements[e];
    for (std::size_t a = 0; a < 4; ++a) std::swap(n[a], n[a + 4]);
    ++reoriented;
  }
  return reoriented;
}

/// Depths of the layer interfaces below z = 0 [m]: Σ_{i≤k} h_i for every layer above the halfspace.
std::vector<double> interface_depths(const std::vector<SoilLayer>& profile) {
  if (profile.empty()) throw InvalidInput("gmsh import: the soil profile has no layer");
  std::vector<double> depths;
  double depth = 0.0;
  for (std::size_t l = 0; l + 1 < profile.size(); ++l) {
    const double h = profile[l].thickness_m;
    if (!(h > 0.0) || !std::isfinite(h)) {
      throw InvalidInput(fmt::format(
          "gmsh import: soil layer {} thickness_m = {}: must be > 0 and finite above the halfspace", l + 1,
          h));
    }
    depth += h;
    depths.push_back(depth);
  }
  return depths;
}

/// The layer of every element: the number of interfaces above its centroid. An element reaching
/// more than δ to both sides of an interface is an error.
void assign_layers(Mesh& mesh, const std::vector<SoilLayer>& profile, const FileHexahedra& hexahedra,
                   double tolerance_m, const std::string& source) {
  const std::vector<double> depths = interface_depths(profile);
  mesh.element_layer.resize(mesh.elements.size());
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    double z_low = INFINITY, z_high = -INFINITY, z_mean = 0.0;
    for (auto n : mesh.elements[e]) {
      const double z = mesh.nodes[static_cast<std::size_t>(n)].z();
      z_low = std::min(z_low, z);
      z_high = std::max(z_high, z);
      z_mean += z / 8.0;
    }
    std::int32_t layer = 0;
    for (double d : depths) {
      if (z_high > -d + tolerance_m && z_low < -d - tolerance_m) {
        fail_at(source, hexahedra.lines[e],
                fmt::format("element {} spans z = [{:.9g}, {:.9g}] m across the layer interface z = {:.9g} m "
                            "(depth {:.9g} m): no element may straddle a layer interface: put the interface "
                            "into the mesh",
                            hexahedra.tags[e], z_low, z_high, -d, d));
      }
      if (-z_mean > d) ++layer;
    }
    mesh.element_layer[e] = layer;
  }
}

// ---------------------------------------------------------------------------------------------
// Truncation faces

using FaceKey = std::array<std::int32_t, 4>;

FaceKey sorted_face(const std::array<std::int32_t, 8>& element, std::size_t face) {
  FaceKey key{};
  for (std::size_t a = 0; a < 4; ++a) key[a] = element[static_cast<std::size_t>(kHexFaces[face][a])];
  std::sort(key.begin(), key.end());
  return key;
}

/// The faces (6 e + f, ascending) that belong to one element only. The 6 E faces are bucketed by
/// their smallest node (a counting sort), then matched by their sorted nodes within each bucket.
std::vector<std::uint32_t> faces_of_one_element(const Mesh& mesh) {
  const std::size_t face_count = 6 * mesh.elements.size();
  RAILVIB_VERIFY(face_count < std::numeric_limits<std::uint32_t>::max(), "face index must fit 32 bits");
  std::vector<std::uint32_t> offsets(mesh.nodes.size() + 1, 0);
  for (const auto& element : mesh.elements) {
    for (std::size_t f = 0; f < 6; ++f) ++offsets[static_cast<std::size_t>(sorted_face(element, f)[0]) + 1];
  }
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) offsets[n + 1] += offsets[n];
  std::vector<std::uint32_t> bucketed(face_count);
  std::vector<std::uint32_t> cursor(offsets.begin(), offsets.end() - 1);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    for (std::size_t f = 0; f < 6; ++f) {
      const auto first = static_cast<std::size_t>(sorted_face(mesh.elements[e], f)[0]);
      bucketed[cursor[first]++] = static_cast<std::uint32_t>(6 * e + f);
    }
  }
  std::vector<std::uint32_t> single;
  std::vector<std::pair<FaceKey, std::uint32_t>> bucket;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    bucket.clear();
    for (std::uint32_t i = offsets[n]; i < offsets[n + 1]; ++i) {
      const std::uint32_t face = bucketed[i];
      bucket.emplace_back(sorted_face(mesh.elements[face / 6], face % 6), face);
    }
    std::sort(bucket.begin(), bucket.end());
    for (std::size_t i = 0; i < bucket.size();) {
      std::size_t j = i + 1;
      while (j < bucket.size() && bucket[j].first == bucket[i].first) ++j;
      if (j - i == 1) single.push_back(bucket[i].second);
      if (j - i > 2) {
        const FaceKey& k = bucket[i].first;
        throw InvalidInput(
            fmt::format("mesh: the face of nodes {} {} {} {} belongs to {} elements (at most 2): "
                        "duplicate or overlapping elements",
                        k[0], k[1], k[2], k[3], j - i));
      }
      i = j;
    }
  }
  std::sort(single.begin(), single.end());
  return single;
}

/// Face `f` of element `e` as a boundary face: nodes turned outward, unit mean normal, area by
/// 2 × 2 Gauss of |x_ξ × x_η| on the bilinear face.
BoundaryFace boundary_face(const Mesh& mesh, std::size_t e, std::size_t f) {
  const auto& element = mesh.elements[e];
  BoundaryFace face;
  std::array<Eigen::Vector3d, 4> x;
  for (std::size_t a = 0; a < 4; ++a) {
    face.nodes[a] = element[static_cast<std::size_t>(kHexFaces[f][a])];
    x[a] = mesh.nodes[static_cast<std::size_t>(face.nodes[a])];
  }
  const double g = 1.0 / std::sqrt(3.0);
  Eigen::Vector3d area_vector = Eigen::Vector3d::Zero();
  for (double s : {-g, g}) {
    for (double t : {-g, g}) {
      const Eigen::Vector3d x_s = 0.25 * ((1 - t) * (x[1] - x[0]) + (1 + t) * (x[2] - x[3]));
      const Eigen::Vector3d x_t = 0.25 * ((1 - s) * (x[3] - x[0]) + (1 + s) * (x[2] - x[1]));
      const Eigen::Vector3d n = x_s.cross(x_t);
      face.area_m2 += n.norm();  // Gauss weight 1
      area_vector += n;
    }
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (auto n : element) centroid += mesh.nodes[static_cast<std::size_t>(n)] / 8.0;
  const Eigen::Vector3d centre = 0.25 * (x[0] + x[1] + x[2] + x[3]);
  if (area_vector.dot(centre - centroid) < 0.0) {  // element of negative Jacobian: turn the face
    std::swap(face.nodes[1], face.nodes[3]);
    area_vector = -area_vector;
  }
  face.outward_normal = area_vector.normalized();
  face.layer = e < mesh.element_layer.size() ? mesh.element_layer[e] : 0;
  return face;
}

/// All four nodes of the face within `tolerance_m` of the plane {x : x_axis = 0}.
bool on_plane(const Mesh& mesh, const BoundaryFace& face, int axis, double tolerance_m) {
  return std::all_of(face.nodes.begin(), face.nodes.end(), [&](std::int32_t n) {
    return std::abs(mesh.nodes[static_cast<std::size_t>(n)][axis]) <= tolerance_m;
  });
}

}  // namespace

std::vector<BoundaryFace> truncation_faces(const Mesh& mesh, double tolerance_m) {
  std::vector<BoundaryFace> faces;
  for (const std::uint32_t i : faces_of_one_element(mesh)) {
    BoundaryFace face = boundary_face(mesh, i / 6, i % 6);
    if (on_plane(mesh, face, 2, tolerance_m)) continue;  // the ground surface
    if (mesh.symmetric_x && on_plane(mesh, face, 0, tolerance_m)) continue;
    if (mesh.symmetric_y && on_plane(mesh, face, 1, tolerance_m)) continue;
    faces.push_back(face);
  }
  return faces;
}

Mesh read_gmsh_mesh(std::istream& in, const std::string& source_name, const std::vector<SoilLayer>& profile,
                    const GmshImportOptions& options, GmshImportSummary& summary) {
  if (!(options.scale_to_m > 0.0) || !std::isfinite(options.scale_to_m)) {
    throw InvalidInput(
        fmt::format("gmsh import: scale_to_m = {}: must be > 0 and finite", options.scale_to_m));
  }
  if (options.tolerance_m && !(*options.tolerance_m > 0.0)) {
    throw InvalidInput(fmt::format("gmsh import: tolerance_m = {}: must be > 0", *options.tolerance_m));
  }
  LineReader r(in, source_name);
  read_mesh_format(r);
  std::optional<FileNodes> nodes;
  std::optional<FileHexahedra> hexahedra;
  while (r.next()) {
    if (r.text() == "$Nodes") {
      if (nodes) r.fail("a second $Nodes section");
      nodes = read_nodes(r);
    } else if (r.text() == "$Elements") {
      if (!nodes) r.fail("$Elements before $Nodes: the node tags of the elements are unknown");
      if (hexahedra) r.fail("a second $Elements section");
      hexahedra = read_elements(r, *nodes);
    } else if (r.text().starts_with("$End")) {
      r.fail("a section end without its beginning");
    } else if (r.text().starts_with('$')) {
      skip_section(r);
    } else {
      r.fail("expected a section name such as $Nodes or $Elements");
    }
  }
  if (!nodes || !hexahedra) {
    fail_at(source_name, r.line().number,
            fmt::format("the file ends without a {} section", nodes ? "$Elements" : "$Nodes"));
  }

  std::vector<std::int32_t> file_node;
  Mesh mesh = compact_mesh(*nodes, *hexahedra, options.scale_to_m, file_node);
  mesh.symmetric_x = options.symmetric_x;
  mesh.symmetric_y = options.symmetric_y;
  const double tolerance_m = options.tolerance_m.value_or(1e-6 * bounding_box_diagonal(mesh));
  check_and_snap_nodes(mesh, *nodes, file_node, tolerance_m, source_name);
  summary.reoriented_elements = orient_elements(mesh, *hexahedra, source_name);
  assign_layers(mesh, profile, *hexahedra, tolerance_m, source_name);
  mesh.absorbing_faces = truncation_faces(mesh, tolerance_m);
  summary.nodes_in_file = nodes->coordinates.size();
  summary.unused_nodes = nodes->coordinates.size() - mesh.nodes.size();
  summary.ignored_elements = hexahedra->ignored;
  summary.tolerance_m = tolerance_m;
  return mesh;
}

Mesh read_gmsh_mesh(const std::filesystem::path& file, const std::vector<SoilLayer>& profile,
                    const GmshImportOptions& options, GmshImportSummary& summary) {
  std::ifstream in(file);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the Gmsh mesh file", file.string()));
  return read_gmsh_mesh(in, file.string(), profile, options, summary);
}

Mesh read_gmsh_mesh(const std::filesystem::path& file, const std::vector<SoilLayer>& profile,
                    const GmshImportOptions& options) {
  GmshImportSummary summary;
  return read_gmsh_mesh(file, profile, options, summary);
}

}  // namespace railvib::soil
