#include "railvib/soil/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

SurfaceLocator::SurfaceLocator(const Mesh& mesh) : mesh_(mesh) {
  smallest_ = std::numeric_limits<double>::infinity();
  Eigen::Vector2d low(INFINITY, INFINITY), high(-INFINITY, -INFINITY);
  for (const auto& top : ground_surface_faces(mesh)) {
    Face f{top, Eigen::Vector2d(INFINITY, INFINITY), Eigen::Vector2d(-INFINITY, -INFINITY)};
    for (auto n : top) {
      const Eigen::Vector2d p = mesh.nodes[static_cast<std::size_t>(n)].head<2>();
      f.low = f.low.cwiseMin(p);
      f.high = f.high.cwiseMax(p);
    }
    smallest_ = std::min(smallest_, (f.high - f.low).minCoeff());
    low = low.cwiseMin(f.low);
    high = high.cwiseMax(f.high);
    faces_.push_back(f);
  }
  RAILVIB_VERIFY(!faces_.empty(), "the mesh has no surface faces at z = 0");
  origin_ = low;
  cell_ = std::max(smallest_, 1e-9);
  cells_x_ = std::max(1, static_cast<int>(std::ceil((high.x() - low.x()) / cell_)));
  cells_y_ = std::max(1, static_cast<int>(std::ceil((high.y() - low.y()) / cell_)));
  // Bucket grid no finer than about the face count.
  while (static_cast<double>(cells_x_) * cells_y_ > 4.0 * static_cast<double>(faces_.size()) + 16.0) {
    cell_ *= 1.5;
    cells_x_ = std::max(1, static_cast<int>(std::ceil((high.x() - low.x()) / cell_)));
    cells_y_ = std::max(1, static_cast<int>(std::ceil((high.y() - low.y()) / cell_)));
  }
  buckets_.assign(static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(cells_y_), {});
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const int x0 = std::clamp(static_cast<int>((faces_[i].low.x() - origin_.x()) / cell_), 0, cells_x_ - 1);
    const int x1 = std::clamp(static_cast<int>((faces_[i].high.x() - origin_.x()) / cell_), 0, cells_x_ - 1);
    const int y0 = std::clamp(static_cast<int>((faces_[i].low.y() - origin_.y()) / cell_), 0, cells_y_ - 1);
    const int y1 = std::clamp(static_cast<int>((faces_[i].high.y() - origin_.y()) / cell_), 0, cells_y_ - 1);
    for (int cx = x0; cx <= x1; ++cx) {
      for (int cy = y0; cy <= y1; ++cy) {
        buckets_[static_cast<std::size_t>(cx + cells_x_ * cy)].push_back(static_cast<std::int32_t>(i));
      }
    }
  }
}

std::optional<Eigen::Vector2d> SurfaceLocator::local_coordinates(const Face& f,
                                                                 const Eigen::Vector2d& p) const {
  const double tolerance = 1e-10 * (f.high - f.low).maxCoeff();
  if ((p.array() < f.low.array() - tolerance).any() || (p.array() > f.high.array() + tolerance).any()) {
    return std::nullopt;
  }
  std::array<Eigen::Vector2d, 4> x;
  for (std::size_t a = 0; a < 4; ++a) x[a] = mesh_.nodes[static_cast<std::size_t>(f.nodes[a])].head<2>();
  // Newton on x(ξ, η) = Σ N_a x_a, N = ¼(1 ± ξ)(1 ± η), nodes (−−, +−, ++, −+).
  Eigen::Vector2d xi = Eigen::Vector2d::Zero();
  for (int it = 0; it < 20; ++it) {
    const double s = xi.x(), t = xi.y();
    const Eigen::Vector2d r = 0.25 * ((1 - s) * (1 - t) * x[0] + (1 + s) * (1 - t) * x[1] +
                                      (1 + s) * (1 + t) * x[2] + (1 - s) * (1 + t) * x[3]) -
                              p;
    Eigen::Matrix2d j;
    j.col(0) = 0.25 * (-(1 - t) * x[0] + (1 - t) * x[1] + (1 + t) * x[2] - (1 + t) * x[3]);
    j.col(1) = 0.25 * (-(1 - s) * x[0] - (1 + s) * x[1] + (1 + s) * x[2] + (1 - s) * x[3]);
    const Eigen::Vector2d step = j.inverse() * r;
    xi -= step;
    if (step.norm() < 1e-13) break;
  }
  if ((xi.array().abs() > 1.0 + 1e-9).any()) return std::nullopt;
  return xi;
}

std::optional<NodalWeights> SurfaceLocator::locate(double x, double y) const {
  const Eigen::Vector2d p(x, y);
  const int cx = static_cast<int>(std::floor((x - origin_.x()) / cell_));
  const int cy = static_cast<int>(std::floor((y - origin_.y()) / cell_));
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      const int bx = cx + dx, by = cy + dy;
      if (bx < 0 || by < 0 || bx >= cells_x_ || by >= cells_y_) continue;
      for (auto i : buckets_[static_cast<std::size_t>(bx + cells_x_ * by)]) {
        const Face& f = faces_[static_cast<std::size_t>(i)];
        if (const auto xi = local_coordinates(f, p)) {
          const double s = xi->x(), t = xi->y();
          NodalWeights w;
          w.nodes.assign(f.nodes.begin(), f.nodes.end());
          w.weights = {0.25 * (1 - s) * (1 - t), 0.25 * (1 + s) * (1 - t), 0.25 * (1 + s) * (1 + t),
                       0.25 * (1 - s) * (1 + t)};
          return w;
        }
      }
    }
  }
  return std::nullopt;
}

NodalWeights footprint_weights(const SurfaceLocator& surface, const Footprint& fp) {
  std::map<std::int32_t, double> sum;
  auto add = [&](const Eigen::Vector2d& p, double weight) {
    if (const auto w = surface.locate(p.x(), p.y())) {
      for (std::size_t a = 0; a < 4; ++a) sum[w->nodes[a]] += weight * w->weights[a];
    }
  };
  const double g = 1.0 / std::sqrt(3.0);
  const double cell = 0.25 * surface.smallest_face_m();
  if (fp.shape == Footprint::Shape::point) {
    // On a symmetry plane of the mesh the point load is shared with its mirror half.
    double share = 1.0;
    if (surface.mesh().symmetric_x && fp.centre_m.x() == 0.0) share *= 0.5;
    if (surface.mesh().symmetric_y && fp.centre_m.y() == 0.0) share *= 0.5;
    add(fp.centre_m, share);
  } else if (fp.shape == Footprint::Shape::rectangle) {
    RAILVIB_VERIFY(fp.length_m > 0.0 && fp.width_m > 0.0, "rectangle sides must be > 0");
    const int na = std::max(1, static_cast<int>(std::ceil(fp.length_m / cell)));
    const int nb = std::max(1, static_cast<int>(std::ceil(fp.width_m / cell)));
    const Eigen::Vector2d along(std::cos(fp.angle_rad), std::sin(fp.angle_rad)),
        across(-along.y(), along.x());
    const double weight = 1.0 / (4.0 * na * nb);
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nb; ++j) {
        for (double ga : {-g, g}) {
          for (double gb : {-g, g}) {
            const double a = fp.length_m * ((i + 0.5 + 0.5 * ga) / na - 0.5);
            const double b = fp.width_m * ((j + 0.5 + 0.5 * gb) / nb - 0.5);
            add(fp.centre_m + a * along + b * across, weight);
          }
        }
      }
    }
  } else {
    RAILVIB_VERIFY(fp.radius_m > 0.0, "disc radius must be > 0");
    // Polar cells of equal radial width; 2 × 2 Gauss in (r, θ) with the Jacobian r.
    const int nr = std::max(2, static_cast<int>(std::ceil(fp.radius_m / cell)));
    const double area = std::numbers::pi * fp.radius_m * fp.radius_m;
    for (int i = 0; i < nr; ++i) {
      const double r0 = fp.radius_m * i / nr, r1 = fp.radius_m * (i + 1) / nr;
      // A multiple of 4 cells in θ: a quarter mesh receives exactly a quarter of the load.
      const int nt = 4 * std::max(2, static_cast<int>(std::ceil(0.5 * std::numbers::pi * r1 / cell)));
      for (int j = 0; j < nt; ++j) {
        for (double gr : {-g, g}) {
          for (double gt : {-g, g}) {
            const double r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * gr;
            const double t = 2.0 * std::numbers::pi * (j + 0.5 + 0.5 * gt) / nt;
            const double weight = 0.25 * (r1 - r0) * (2.0 * std::numbers::pi / nt) * r / area;
            add(fp.centre_m + r * Eigen::Vector2d(std::cos(t), std::sin(t)), weight);
          }
        }
      }
    }
  }
  NodalWeights out;
  for (const auto& [node, w] : sum) {
    out.nodes.push_back(node);
    out.weights.push_back(w);
  }
  return out;
}

}  // namespace railvib::soil
