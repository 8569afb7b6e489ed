#include "railvib/soil/volume_locator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

namespace {

/// Reference corners (ξ_a, η_a, ζ_a) of the hex8 (mesh.hpp node order).
constexpr double kCorner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                  {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

constexpr double kInsideTolerance = 1e-9;  // accept max |ξ_i| <= 1 + this
constexpr double kBoxTolerance = 1e-9;     // bounding boxes widened by this × their diagonal

/// N_a(ξ) = ⅛(1 + ξ_a ξ)(1 + η_a η)(1 + ζ_a ζ).
std::array<double, 8> shape(const Eigen::Vector3d& xi) {
  std::array<double, 8> n{};
  for (std::size_t a = 0; a < 8; ++a) {
    n[a] = 0.125 * (1 + kCorner[a][0] * xi.x()) * (1 + kCorner[a][1] * xi.y()) * (1 + kCorner[a][2] * xi.z());
  }
  return n;
}

/// ∂N_a/∂ξ_i, one row per node.
Eigen::Matrix<double, 8, 3> shape_derivatives(const Eigen::Vector3d& xi) {
  Eigen::Matrix<double, 8, 3> d;
  for (int a = 0; a < 8; ++a) {
    const double fx = 1 + kCorner[a][0] * xi.x(), fy = 1 + kCorner[a][1] * xi.y(),
                 fz = 1 + kCorner[a][2] * xi.z();
    d(a, 0) = 0.125 * kCorner[a][0] * fy * fz;
    d(a, 1) = 0.125 * kCorner[a][1] * fx * fz;
    d(a, 2) = 0.125 * kCorner[a][2] * fx * fy;
  }
  return d;
}

}  // namespace

VolumeLocator::VolumeLocator(const Mesh& mesh) : mesh_(mesh) {
  RAILVIB_VERIFY(!mesh.elements.empty(), "the mesh has no elements");
  const std::size_t count = mesh.elements.size();
  low_.resize(count);
  high_.resize(count);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = Eigen::Vector3d::Constant(-INFINITY);
  for (std::size_t e = 0; e < count; ++e) {
    Eigen::Vector3d l = Eigen::Vector3d::Constant(INFINITY), h = Eigen::Vector3d::Constant(-INFINITY);
    for (auto n : mesh.elements[e]) {
      l = l.cwiseMin(mesh.nodes[static_cast<std::size_t>(n)]);
      h = h.cwiseMax(mesh.nodes[static_cast<std::size_t>(n)]);
    }
    const double widen = kBoxTolerance * (h - l).norm();
    low_[e] = l.array() - widen;
    high_[e] = h.array() + widen;
    low = low.cwiseMin(low_[e]);
    high = high.cwiseMax(high_[e]);
  }
  origin_ = low;
  extent_ = high - low;
  // Cells of about the mean element size (V / E)^(1/3), no more of them than about 2 E.
  const double volume = extent_.prod();
  cell_m_ = std::max(std::cbrt(volume / static_cast<double>(count)), 1e-9 * extent_.maxCoeff());
  auto cells_along = [&](double length) {
    return std::max(1, static_cast<int>(std::ceil(length / cell_m_)));
  };
  while (true) {
    cells_ = Eigen::Vector3i(cells_along(extent_.x()), cells_along(extent_.y()), cells_along(extent_.z()));
    if (cells_.cast<double>().prod() <= 2.0 * static_cast<double>(count) + 64.0) break;
    cell_m_ *= 1.25;
  }
  // Bucket grid as compressed rows: count, prefix sum, fill.
  bucket_start_.assign(static_cast<std::size_t>(cells_.prod()) + 1, 0);
  auto for_each_cell = [&](std::size_t e, auto&& visit) {
    const Eigen::Vector3i c0 = cell_of(low_[e]), c1 = cell_of(high_[e]);
    for (int k = c0.z(); k <= c1.z(); ++k) {
      for (int j = c0.y(); j <= c1.y(); ++j) {
        for (int i = c0.x(); i <= c1.x(); ++i) visit(cell_index(Eigen::Vector3i(i, j, k)));
      }
    }
  };
  for (std::size_t e = 0; e < count; ++e) for_each_cell(e, [&](std::size_t c) { ++bucket_start_[c + 1]; });
  for (std::size_t c = 1; c < bucket_start_.size(); ++c) bucket_start_[c] += bucket_start_[c - 1];
  RAILVIB_VERIFY(bucket_start_.back() < std::numeric_limits<std::uint32_t>::max(), "bucket grid too large");
  bucket_elements_.resize(bucket_start_.back());
  std::vector<std::uint32_t> cursor(bucket_start_.begin(), bucket_start_.end() - 1);
  for (std::size_t e = 0; e < count; ++e) {
    for_each_cell(e, [&](std::size_t c) { bucket_elements_[cursor[c]++] = static_cast<std::int32_t>(e); });
  }
}

Eigen::Vector3i VolumeLocator::cell_of(const Eigen::Vector3d& x) const {
  Eigen::Vector3i c;
  for (int i = 0; i < 3; ++i) {
    c[i] = std::clamp(static_cast<int>(std::floor((x[i] - origin_[i]) / cell_m_)), 0, cells_[i] - 1);
  }
  return c;
}

std::size_t VolumeLocator::cell_index(const Eigen::Vector3i& c) const {
  return static_cast<std::size_t>(c.x()) +
         static_cast<std::size_t>(cells_.x()) *
             (static_cast<std::size_t>(c.y()) +
              static_cast<std::size_t>(cells_.y()) * static_cast<std::size_t>(c.z()));
}

std::optional<Eigen::Vector3d> VolumeLocator::local_coordinates(std::int32_t e,
                                                                const Eigen::Vector3d& x) const {
  const auto& element = mesh_.elements[static_cast<std::size_t>(e)];
  Eigen::Matrix<double, 3, 8> nodes;
  for (int a = 0; a < 8; ++a)
    nodes.col(a) = mesh_.nodes[static_cast<std::size_t>(element[static_cast<std::size_t>(a)])];
  // Newton on r(ξ) = Σ N_a(ξ) x_a − x with J = Σ x_a ∇_ξ N_aᵀ, from the centre.
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();
  for (int iteration = 0; iteration < 50; ++iteration) {
    const auto n = shape(xi);
    Eigen::Vector3d r = -x;
    for (int a = 0; a < 8; ++a) r += n[static_cast<std::size_t>(a)] * nodes.col(a);
    const Eigen::Matrix3d j = nodes * shape_derivatives(xi);
    const Eigen::Vector3d step = j.partialPivLu().solve(r);
    if (!step.allFinite()) return std::nullopt;
    xi -= step;
    if (xi.cwiseAbs().maxCoeff() > 10.0) return std::nullopt;  // far outside: no need to converge
    if (step.cwiseAbs().maxCoeff() < 1e-13) {
      if (xi.cwiseAbs().maxCoeff() > 1.0 + kInsideTolerance) return std::nullopt;
      return xi;
    }
  }
  return std::nullopt;
}

std::optional<VolumePoint> VolumeLocator::find(const Eigen::Vector3d& x) const {
  if ((x.array() < origin_.array()).any() || (x.array() > (origin_ + extent_).array()).any()) {
    return std::nullopt;
  }
  const std::size_t c = cell_index(cell_of(x));
  for (std::uint32_t i = bucket_start_[c]; i < bucket_start_[c + 1]; ++i) {
    const std::int32_t e = bucket_elements_[i];
    const auto ue = static_cast<std::size_t>(e);
    if ((x.array() < low_[ue].array()).any() || (x.array() > high_[ue].array()).any()) continue;
    if (const auto xi = local_coordinates(e, x)) return VolumePoint{e, *xi};
  }
  return std::nullopt;
}

std::optional<NodalWeights> VolumeLocator::locate(const Eigen::Vector3d& x) const {
  const auto point = find(x);
  if (!point) return std::nullopt;
  const auto& element = mesh_.elements[static_cast<std::size_t>(point->element)];
  const auto n = shape(point->local);
  NodalWeights w;
  w.nodes.assign(element.begin(), element.end());
  w.weights.assign(n.begin(), n.end());
  return w;
}

}  // namespace railvib::soil
