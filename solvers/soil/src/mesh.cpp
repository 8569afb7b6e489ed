#include "railvib/soil/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

std::vector<double> graded_lines(double half, double size, double core, double ratio, double max_size) {
  if (ratio == 1.0 || core >= half) {  // uniform: equal elements no larger than `size`
    const int n = std::max(1, static_cast<int>(std::ceil(half / size - 1e-9)));
    std::vector<double> lines;
    for (int i = 0; i <= n; ++i) lines.push_back(half * i / n);
    lines.back() = half;
    return lines;
  }
  std::vector<double> lines{0.0};
  double x = 0.0, h = size;
  while (true) {
    if (x + 1e-9 * size >= core) h = std::min(max_size, h * ratio);
    const double rest = half - x;
    if (rest <= h * (1.0 + 1e-9)) {  // the last element: no larger than h
      lines.push_back(half);
      break;
    }
    if (rest < 2.0 * h) {  // two equal elements between h/2 and h rather than one sliver
      lines.push_back(x + 0.5 * rest);
      lines.push_back(half);
      break;
    }
    x += h;
    lines.push_back(x);
  }
  return lines;
}

namespace {

std::vector<double> mirrored(const std::vector<double>& half_lines) {
  std::vector<double> all;
  for (auto it = half_lines.rbegin(); it != half_lines.rend(); ++it) all.push_back(-*it);
  all.insert(all.end(), half_lines.begin() + 1, half_lines.end());
  return all;
}

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) throw InvalidInput(fmt::format("box mesh: {} = {}: {}", field, value, rule));
}

}  // namespace

Mesh box_mesh(const BoxMeshSpec& spec, const std::vector<SoilLayer>& profile) {
  require(spec.half_length_m > 0.0, "half_length_m", spec.half_length_m, "must be > 0");
  require(spec.half_width_m > 0.0, "half_width_m", spec.half_width_m, "must be > 0");
  require(spec.depth_m > 0.0, "depth_m", spec.depth_m, "must be > 0");
  require(spec.element_size_m > 0.0, "element_size_m", spec.element_size_m, "must be > 0");
  require(spec.grading_ratio >= 1.0, "grading_ratio", spec.grading_ratio, "must be >= 1");
  require(spec.max_element_size_m >= spec.element_size_m, "max_element_size_m", spec.max_element_size_m,
          "must be >= element_size_m");
  if (profile.empty()) throw InvalidInput("box mesh: the soil profile has no layer");

  const auto lines = [&](double half, bool symmetric) {
    const auto positive = graded_lines(half, spec.element_size_m, spec.core_half_size_m, spec.grading_ratio,
                                       spec.max_element_size_m);
    return symmetric ? positive : mirrored(positive);
  };
  const std::vector<double> xs = lines(spec.half_length_m, spec.symmetric_x),
                            ys = lines(spec.half_width_m, spec.symmetric_y);

  // z: every interface above the bottom is a grid line; each layer gets equal elements no taller
  // than the graded size at its top.
  const std::vector<double> depth_lines = graded_lines(
      spec.depth_m, spec.element_size_m, spec.core_half_size_m, spec.grading_ratio, spec.max_element_size_m);
  auto size_at_depth = [&](double d) {
    for (std::size_t i = 1; i < depth_lines.size(); ++i) {
      if (depth_lines[i] > d + 1e-12) return depth_lines[i] - depth_lines[i - 1];
    }
    return depth_lines.back() - depth_lines[depth_lines.size() - 2];
  };
  std::vector<double> zs{0.0};  // downward depths, converted to z at the end
  std::vector<std::int32_t> cell_layer;
  double top = 0.0;
  for (std::size_t l = 0; l < profile.size() && top < spec.depth_m - 1e-12; ++l) {
    const double bottom = std::min(spec.depth_m, top + profile[l].thickness_m);
    const int n = std::max(1, static_cast<int>(std::ceil((bottom - top) / size_at_depth(top) - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      zs.push_back(top + (bottom - top) * k / n);
      cell_layer.push_back(static_cast<std::int32_t>(l));
    }
    top = bottom;
  }

  Mesh mesh;
  mesh.symmetric_x = spec.symmetric_x;
  mesh.symmetric_y = spec.symmetric_y;
  const auto nx = static_cast<std::int32_t>(xs.size()), ny = static_cast<std::int32_t>(ys.size()),
             nz = static_cast<std::int32_t>(zs.size());
  // Node (i, j, k), k = 0 at the bottom.
  auto id = [&](std::int32_t i, std::int32_t j, std::int32_t k) { return i + nx * (j + ny * k); };
  mesh.nodes.reserve(static_cast<std::size_t>(nx) * ny * nz);
  for (std::int32_t k = 0; k < nz; ++k) {
    const double z = -zs[static_cast<std::size_t>(nz - 1 - k)];
    for (std::int32_t j = 0; j < ny; ++j) {
      for (std::int32_t i = 0; i < nx; ++i)
        mesh.nodes.emplace_back(xs[static_cast<std::size_t>(i)], ys[static_cast<std::size_t>(j)], z);
    }
  }
  for (std::int32_t k = 0; k + 1 < nz; ++k) {
    const std::int32_t layer = cell_layer[static_cast<std::size_t>(nz - 2 - k)];
    for (std::int32_t j = 0; j + 1 < ny; ++j) {
      for (std::int32_t i = 0; i + 1 < nx; ++i) {
        mesh.elements.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                                 id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                                 id(i, j + 1, k + 1)});
        mesh.element_layer.push_back(layer);
      }
    }
  }
  // Truncation boundary: x = ±L, y = ±W, z = −depth.
  auto add_face = [&](std::array<std::int32_t, 4> n, Eigen::Vector3d normal, std::int32_t layer) {
    const Eigen::Vector3d a =
        mesh.nodes[static_cast<std::size_t>(n[1])] - mesh.nodes[static_cast<std::size_t>(n[0])];
    const Eigen::Vector3d b =
        mesh.nodes[static_cast<std::size_t>(n[3])] - mesh.nodes[static_cast<std::size_t>(n[0])];
    mesh.absorbing_faces.push_back({n, normal, a.cross(b).norm(), layer});
  };
  for (std::int32_t k = 0; k + 1 < nz; ++k) {
    const std::int32_t layer = cell_layer[static_cast<std::size_t>(nz - 2 - k)];
    for (std::int32_t j = 0; j + 1 < ny; ++j) {
      if (!spec.symmetric_x) {
        add_face({id(0, j, k), id(0, j + 1, k), id(0, j + 1, k + 1), id(0, j, k + 1)},
                 -Eigen::Vector3d::UnitX(), layer);
      }
      add_face({id(nx - 1, j, k), id(nx - 1, j + 1, k), id(nx - 1, j + 1, k + 1), id(nx - 1, j, k + 1)},
               Eigen::Vector3d::UnitX(), layer);
    }
    for (std::int32_t i = 0; i + 1 < nx; ++i) {
      if (!spec.symmetric_y) {
        add_face({id(i, 0, k), id(i + 1, 0, k), id(i + 1, 0, k + 1), id(i, 0, k + 1)},
                 -Eigen::Vector3d::UnitY(), layer);
      }
      add_face({id(i, ny - 1, k), id(i + 1, ny - 1, k), id(i + 1, ny - 1, k + 1), id(i, ny - 1, k + 1)},
               Eigen::Vector3d::UnitY(), layer);
    }
  }
  const std::int32_t bottom_layer = cell_layer.back();
  for (std::int32_t j = 0; j + 1 < ny; ++j) {
    for (std::int32_t i = 0; i + 1 < nx; ++i) {
      add_face({id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0)},
               -Eigen::Vector3d::UnitZ(), bottom_layer);
    }
  }
  return mesh;
}

std::vector<std::array<std::int32_t, 4>> ground_surface_faces(const Mesh& mesh) {
  // The six faces of a hex8 in VTK order, each counter-clockwise seen from outside.
  static constexpr int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<std::array<std::int32_t, 4>> faces;
  for (const auto& e : mesh.elements) {
    for (const auto& face : kFaces) {
      std::array<std::int32_t, 4> f{};
      bool on_surface = true;
      for (std::size_t a = 0; a < 4; ++a) {
        f[a] = e[static_cast<std::size_t>(face[a])];
        on_surface = on_surface && mesh.nodes[static_cast<std::size_t>(f[a])].z() == 0.0;
      }
      if (on_surface) faces.push_back(f);
    }
  }
  return faces;
}

std::vector<Eigen::Index> symmetry_constraints(const Mesh& mesh) {
  std::vector<Eigen::Index> dofs;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    const auto base = static_cast<Eigen::Index>(3 * n);
    if (mesh.symmetric_x && mesh.nodes[n].x() == 0.0) dofs.push_back(base);
    if (mesh.symmetric_y && mesh.nodes[n].y() == 0.0) dofs.push_back(base + 1);
  }
  return dofs;
}

MeshReport mesh_report(const Mesh& mesh, const std::vector<SoilLayer>& profile, double fmax_hz,
                       double zone_radius_m) {
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  // At corner c the three edges towards its neighbours in ξ, η, ζ (right-handed order).
  static constexpr int kCorner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                        {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  MeshReport r;
  r.nodes = mesh.node_count();
  r.elements = mesh.element_count();
  r.absorbing_faces = mesh.absorbing_faces.size();
  r.smallest_edge_m = std::numeric_limits<double>::infinity();
  r.least_elements_per_wavelength = std::numeric_limits<double>::infinity();
  r.least_elements_per_wavelength_in_zone = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& n = mesh.elements[e];
    auto x = [&](int i) -> const Eigen::Vector3d& {
      return mesh.nodes[static_cast<std::size_t>(n[static_cast<std::size_t>(i)])];
    };
    double longest = 0.0;
    for (const auto& edge : kEdges) {
      const double l = (x(edge[1]) - x(edge[0])).norm();
      r.smallest_edge_m = std::min(r.smallest_edge_m, l);
      longest = std::max(longest, l);
    }
    r.largest_edge_m = std::max(r.largest_edge_m, longest);
    double jmin = std::numeric_limits<double>::infinity(), jmax = 0.0;
    for (int c = 0; c < 8; ++c) {
      const double j =
          (x(kCorner[c][0]) - x(c)).dot((x(kCorner[c][1]) - x(c)).cross(x(kCorner[c][2]) - x(c)));
      jmin = std::min(jmin, j);
      jmax = std::max(jmax, std::abs(j));
    }
    r.worst_jacobian_ratio = std::min(r.worst_jacobian_ratio, jmax > 0.0 ? jmin / jmax : -1.0);
    const double cs = profile[static_cast<std::size_t>(mesh.element_layer[e])].shear_wave_speed_m_per_s();
    r.least_elements_per_wavelength = std::min(r.least_elements_per_wavelength, cs / fmax_hz / longest);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int c = 0; c < 8; ++c) centre += 0.125 * x(c);
    if (centre.norm() <= zone_radius_m) {
      r.least_elements_per_wavelength_in_zone =
          std::min(r.least_elements_per_wavelength_in_zone, cs / fmax_hz / longest);
    }
  }
  return r;
}

}  // namespace railvib::soil
