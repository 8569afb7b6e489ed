#include "railvib/soil/hemisphere_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

std::size_t layer_at_depth(const std::vector<SoilLayer>& profile, double depth_m) {
  double bottom = 0.0;
  for (std::size_t l = 0; l + 1 < profile.size(); ++l) {
    bottom += profile[l].thickness_m;
    if (depth_m < bottom) return l;
  }
  return profile.size() - 1;
}

namespace {

void require(bool ok, const char* field, double value, const std::string& rule) {
  if (!ok) throw InvalidInput(fmt::format("hemisphere mesh: {} = {}: {}", field, value, rule));
}

/// Smoothstep weight of the horizontal ray: 1 down to `keep`, 0 from `core_depth`.
double horizontal_weight(double depth, double keep, double core_depth) {
  if (depth <= keep) return 1.0;
  if (depth >= core_depth) return 0.0;
  const double s = (depth - keep) / (core_depth - keep);
  return 1.0 - s * s * (3.0 - 2.0 * s);
}

/// The ray target on the sphere of radius R for the core-surface node p (file comment of the
/// header).
Eigen::Vector3d ray_target(const Eigen::Vector3d& p, double radius, double core_half, double keep,
                           double core_depth) {
  // Projection from O' = (0, 0, c − d) on the axis: the rays from the core's bottom edges leave
  // at 45° to both faces, those from its bottom corners along the cube diagonal (the usual
  // O-grid of a cube, for a core flatter than a cube). The target solves |O' + s (p − O')| = R.
  const Eigen::Vector3d origin(0.0, 0.0, core_half - core_depth);
  const Eigen::Vector3d direction = (p - origin).normalized();
  const double b = origin.dot(direction);
  const Eigen::Vector3d central =
      origin + (-b + std::sqrt(b * b - origin.squaredNorm() + radius * radius)) * direction;
  const double horizontal_reach = std::max(std::abs(p.x()), std::abs(p.y()));
  const bool on_side = horizontal_reach >= core_half * (1.0 - 1e-12);
  if (!on_side) return central;
  const double w = horizontal_weight(-p.z(), keep, core_depth);
  const Eigen::Vector2d across = p.head<2>().normalized();
  const Eigen::Vector3d horizontal(std::sqrt(radius * radius - p.z() * p.z()) * across.x(),
                                   std::sqrt(radius * radius - p.z() * p.z()) * across.y(), p.z());
  if (w == 1.0) return horizontal;  // exactly the depth of p: the interfaces stay planes
  if (w == 0.0) return central;
  return radius * (w * horizontal + (1.0 - w) * central).normalized();
}

/// The ratio q of n geometric steps that start at 1 and add up to `total`:
/// (qⁿ − 1)/(q − 1) = total (q < 1 when total < n), by bisection.
double geometric_ratio(double total, int n) {
  auto sum = [&](double q) { return std::abs(q - 1.0) < 1e-12 ? n : (std::pow(q, n) - 1.0) / (q - 1.0); };
  double low = 1e-3, high = 2.0;
  while (sum(high) < total) high *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    (sum(mid) < total ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace

Mesh hemisphere_mesh(const HemisphereMeshSpec& spec, const std::vector<SoilLayer>& profile) {
  const double radius = spec.radius_m, h = spec.element_size_m;
  require(radius > 0.0, "radius_m", radius, "must be > 0");
  require(h > 0.0 && h < 0.1 * radius, "element_size_m", h, "must lie in (0, radius_m/10)");
  if (profile.empty()) throw InvalidInput("hemisphere mesh: the soil profile has no layer");
  const double core_half = spec.inner_box_half_size_m > 0.0 ? spec.inner_box_half_size_m : 0.4 * radius;
  double deepest = 0.0, top = 0.0;
  for (std::size_t l = 0; l + 1 < profile.size(); ++l) {
    top += profile[l].thickness_m;
    if (top < radius) deepest = top;
  }
  const double core_depth =
      spec.inner_box_depth_m > 0.0
          ? spec.inner_box_depth_m
          : std::max(0.6 * core_half, deepest > 0.0 ? deepest + std::max(0.1 * radius, 2.0 * h) : 0.0);
  if (deepest > 0.0) {
    require(core_depth >= deepest + 2.0 * h, "inner_box_depth_m", core_depth,
            fmt::format("must exceed the deepest layer interface ({} m) by two elements ({} m), so that "
                        "the shell keeps the interfaces horizontal (with a deep interface enlarge radius_m)",
                        deepest, 2.0 * h));
  }
  require(std::sqrt(2.0 * core_half * core_half + core_depth * core_depth) <= 0.9 * radius,
          "inner_box_half_size_m", core_half,
          fmt::format("the core corner (c, c, −{}) must lie within 0.9 radius_m = {} m of the centre: "
                      "reduce inner_box_half_size_m or inner_box_depth_m",
                      core_depth, 0.9 * radius));

  BoxMeshSpec box;
  box.half_length_m = box.half_width_m = core_half;
  box.depth_m = core_depth;
  box.element_size_m = h;
  box.core_half_size_m = spec.core_half_size_m;
  box.grading_ratio = spec.grading_ratio;
  box.max_element_size_m = std::max(spec.max_element_size_m, h);
  box.symmetric_x = spec.symmetric_x;
  box.symmetric_y = spec.symmetric_y;
  Mesh mesh = box_mesh(box, profile);
  const std::vector<BoundaryFace> core_faces = std::move(mesh.absorbing_faces);
  mesh.absorbing_faces.clear();

  // One ray per core-surface node; its local size is the largest edge of the faces around it.
  std::vector<std::int32_t> ray_of_node(mesh.node_count(), -1);
  std::vector<std::int32_t> ray_node;
  std::vector<double> local_size;
  for (const BoundaryFace& f : core_faces) {
    double edge = 0.0;
    for (std::size_t a = 0; a < 4; ++a) {
      edge = std::max(edge, (mesh.nodes[static_cast<std::size_t>(f.nodes[(a + 1) % 4])] -
                             mesh.nodes[static_cast<std::size_t>(f.nodes[a])])
                                .norm());
    }
    for (auto n : f.nodes) {
      auto& ray = ray_of_node[static_cast<std::size_t>(n)];
      if (ray < 0) {
        ray = static_cast<std::int32_t>(ray_node.size());
        ray_node.push_back(n);
        local_size.push_back(0.0);
      }
      local_size[static_cast<std::size_t>(ray)] = std::max(local_size[static_cast<std::size_t>(ray)], edge);
    }
  }
  const double keep = deepest;
  std::vector<Eigen::Vector3d> start, target;
  std::vector<double> beta;
  int shells = 1;
  for (std::size_t r = 0; r < ray_node.size(); ++r) {
    const Eigen::Vector3d& p = mesh.nodes[static_cast<std::size_t>(ray_node[r])];
    start.push_back(p);
    target.push_back(ray_target(p, radius, core_half, keep, core_depth));
    beta.push_back(radius / p.norm());
    // First shell element L (β^{1/n} − 1)/(β − 1) no larger than the local core size.
    const double length = (target.back() - p).norm();
    const double needed = std::log(beta.back()) / std::log1p(local_size[r] * (beta.back() - 1.0) / length);
    shells = std::max(shells, static_cast<int>(std::ceil(needed - 1e-9)));
  }

  // Shell nodes: ray r, level k = 1..n at base + r n + k − 1 (level 0 is the core node), the
  // first shell element as long as the local core size h and the next ones growing by the
  // ray's own ratio q (h (qⁿ − 1)/(q − 1) = L), so that no ray starts with a short element.
  const auto base = static_cast<std::int32_t>(mesh.node_count());
  for (std::size_t r = 0; r < ray_node.size(); ++r) {
    const double length = (target[r] - start[r]).norm();
    const double first = std::min(local_size[r], length / shells);  // q >= 1: no shrinking ray
    const double q = geometric_ratio(length / first, shells);
    double reach = 0.0, step = first;
    for (int k = 1; k <= shells; ++k) {
      reach += step;
      step *= q;
      const double t = k == shells ? 1.0 : reach / length;
      mesh.nodes.push_back(start[r] + t * (target[r] - start[r]));
    }
  }
  auto shell_node = [&](std::int32_t core_node, int k) {
    if (k == 0) return core_node;
    return base + ray_of_node[static_cast<std::size_t>(core_node)] * shells + (k - 1);
  };
  // Layer bounds, for checking that no shell element straddles an interface.
  std::vector<double> layer_top{0.0};
  for (const SoilLayer& s : profile) layer_top.push_back(layer_top.back() + s.thickness_m);
  layer_top.back() = INFINITY;
  for (const BoundaryFace& face : core_faces) {
    std::array<std::int32_t, 4> f = face.nodes;
    const auto x = [&](std::int32_t n) -> const Eigen::Vector3d& {
      return mesh.nodes[static_cast<std::size_t>(n)];
    };
    if ((x(f[1]) - x(f[0])).cross(x(f[3]) - x(f[0])).dot(face.outward_normal) < 0.0) std::swap(f[1], f[3]);
    for (int k = 0; k < shells; ++k) {
      std::array<std::int32_t, 8> e{};
      double depth = 0.0;
      for (std::size_t a = 0; a < 4; ++a) {
        e[a] = shell_node(f[a], k);
        e[a + 4] = shell_node(f[a], k + 1);
      }
      for (auto n : e) depth -= 0.125 * x(n).z();
      const std::size_t layer = layer_at_depth(profile, depth);
      for (auto n : e) {
        RAILVIB_VERIFY(-x(n).z() >= layer_top[layer] - 1e-9 * radius &&
                           -x(n).z() <= layer_top[layer + 1] + 1e-9 * radius,
                       "hemisphere shell element straddles a layer interface");
      }
      mesh.elements.push_back(e);
      mesh.element_layer.push_back(static_cast<std::int32_t>(layer));
      if (k + 1 == shells) {
        const std::array<std::int32_t, 4> outer{e[4], e[5], e[6], e[7]};
        const Eigen::Vector3d diagonal_cross = (x(outer[2]) - x(outer[0])).cross(x(outer[3]) - x(outer[1]));
        mesh.absorbing_faces.push_back({outer, diagonal_cross.normalized(), 0.5 * diagonal_cross.norm(),
                                        static_cast<std::int32_t>(layer)});
      }
    }
  }
  return mesh;
}

}  // namespace railvib::soil
