#include "railvib/halfspace/surface_response.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>

#include "railvib/common/errors.hpp"
#include "railvib/halfspace/gauss_legendre.hpp"
#include "railvib/halfspace/static_closed_form.hpp"

namespace railvib::halfspace {

namespace {

using Complex = std::complex<double>;

/// The shortest shear wavelength of the profile at ω [m] (infinite at ω = 0).
double shortest_shear_wavelength(const std::vector<SoilLayer>& profile, ComplexFrequency omega) {
  double slowest = INFINITY;
  for (const SoilLayer& s : profile) slowest = std::min(slowest, s.shear_wave_speed_m_per_s());
  const double w = std::abs(omega);
  return w > 0.0 ? 2.0 * std::numbers::pi * slowest / w : std::numeric_limits<double>::infinity();
}

/// The 6-point Lagrange stencil of a uniform table at s = r/h: its first index and weights.
struct Stencil {
  int first = 0;
  std::array<double, 6> weight{};
};

/// The stencil around s among the table's n >= 6 entries, by prefix and suffix products of
/// (t − j) and the fixed denominators Π_{j≠i}(i − j) = (−1)^{5−i} i! (5 − i)!.
inline Stencil lagrange_stencil(double s, int n) {
  constexpr std::array<double, 6> inverse_denominator = {-1.0 / 120.0, 1.0 / 24.0,  -1.0 / 12.0,
                                                         1.0 / 12.0,   -1.0 / 24.0, 1.0 / 120.0};
  Stencil out;
  out.first = std::clamp(static_cast<int>(std::floor(s)) - 2, 0, n - 6);
  const double t = s - out.first;
  std::array<double, 6> left{}, right{};
  left[0] = 1.0;
  right[5] = 1.0;
  for (int j = 1; j < 6; ++j) left[j] = left[j - 1] * (t - (j - 1));
  for (int j = 4; j >= 0; --j) right[j] = right[j + 1] * (t - (j + 1));
  for (int i = 0; i < 6; ++i) out.weight[i] = left[i] * right[i] * inverse_denominator[i];
  return out;
}

/// The regular ring integrals on r_j = j h (RingIntegrator::on_grid), interpolated by 6-point
/// Lagrange; the vertical-load pair (u_z, u_r) also kept apart for the fast footprint sums.
class RingTable {
 public:
  RingTable(const RingIntegrator& ring, double max_distance, double spacing) : h_(spacing) {
    const int n = std::max(6, static_cast<int>(std::ceil(max_distance / spacing)) + 3);
    // The grid stops at the integrator's reach; the last few stencil points are clamped to it.
    const auto on_grid =
        static_cast<std::size_t>(std::min<double>(n, std::floor(max_distance / spacing) + 1.0));
    values_ = ring.on_grid(spacing, on_grid, false);
    if (values_.size() < static_cast<std::size_t>(n))
      values_.resize(static_cast<std::size_t>(n), ring.at(max_distance, false));
    vertical_.reserve(values_.size());
    for (const RingResponse& v : values_) vertical_.push_back({v.vertical_z, v.vertical_r});
  }

  [[nodiscard]] RingResponse at(double r) const {
    const Stencil st = lagrange_stencil(r / h_, static_cast<int>(values_.size()));
    RingResponse out{};
    for (int i = 0; i < 6; ++i) {
      const double weight = st.weight[static_cast<std::size_t>(i)];
      const RingResponse& v = values_[static_cast<std::size_t>(st.first + i)];
      out.vertical_z += weight * v.vertical_z;
      out.vertical_r += weight * v.vertical_r;
      out.horizontal_sum += weight * v.horizontal_sum;
      out.horizontal_difference += weight * v.horizontal_difference;
      out.horizontal_z += weight * v.horizontal_z;
    }
    return out;
  }

  /// u_z and u_r of the regular part under a vertical load at r.
  [[nodiscard]] std::array<Complex, 2> vertical_at(double r) const {
    const Stencil st = lagrange_stencil(r / h_, static_cast<int>(vertical_.size()));
    Complex z = 0.0, radial = 0.0;
    for (int i = 0; i < 6; ++i) {
      const auto& v = vertical_[static_cast<std::size_t>(st.first + i)];
      z += st.weight[static_cast<std::size_t>(i)] * v[0];
      radial += st.weight[static_cast<std::size_t>(i)] * v[1];
    }
    return {z, radial};
  }

 private:
  double h_;
  std::vector<RingResponse> values_;
  std::vector<std::array<Complex, 2>> vertical_;
};

/// Rotation about z by α, as a 3×3 matrix acting on (x, y, z).
Eigen::Matrix3d rotation(double alpha) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(0, 0) = r(1, 1) = std::cos(alpha);
  r(1, 0) = std::sin(alpha);
  r(0, 1) = -r(1, 0);
  return r;
}

/// Points (rectangle axes) and weights (Σ = 1) of a Duffy fan rule over the rectangle
/// |a| <= L/2, |b| <= W/2 around its point c: up to four sub-rectangles with c as a corner, each
/// as two triangles mapped from the unit square with the corner collapsed, Jacobian u A B. A
/// cone-like integrand (|x − c|, or a direction (x − c)/|x − c|) becomes smooth, so the rule
/// keeps Gauss accuracy when the receiver lies on or near the footprint, where the regular part
/// of the Green's function has the k|x − x'| kink of e^{−ik|x − x'|}/|x − x'|.
void fan_rule(double length, double width, const Eigen::Vector2d& c, const GaussLegendreRule& rule,
              std::vector<Eigen::Vector2d>& points, std::vector<double>& weights) {
  points.clear();
  weights.clear();
  const double area = length * width;
  for (double sa : {-1.0, 1.0}) {
    for (double sb : {-1.0, 1.0}) {
      const double a_extent = sa > 0.0 ? 0.5 * length - c.x() : c.x() + 0.5 * length;
      const double b_extent = sb > 0.0 ? 0.5 * width - c.y() : c.y() + 0.5 * width;
      if (!(a_extent > 0.0 && b_extent > 0.0)) continue;
      for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
        const double u = 0.5 * (1.0 + rule.nodes[i]);
        for (std::size_t j = 0; j < rule.nodes.size(); ++j) {
          const double v = 0.5 * (1.0 + rule.nodes[j]);
          const double weight = u * a_extent * b_extent * 0.25 * rule.weights[i] * rule.weights[j] / area;
          points.emplace_back(c.x() + sa * u * a_extent, c.y() + sb * u * v * b_extent);
          weights.push_back(weight);
          points.emplace_back(c.x() + sa * u * v * a_extent, c.y() + sb * u * b_extent);
          weights.push_back(weight);
        }
      }
    }
  }
}

/// Table spacing of the regular part, as a fraction of 2π/k_max: four points per period of the
/// integral's highest wavenumber, whose truncation ripple sets the table's smoothness (at low
/// frequency, where k_max is held at 12 / top-layer thickness, as well as at high).
constexpr double kTablePointsPerCutoffPeriod = 4.0;

}  // namespace

/// What does not depend on the frequency: the footprint's axes, each offset in them, its nearest
/// footprint point, whether it is near the footprint, and its static solution (per unit μ).
struct SurfaceFlexibilities::Rectangle {
  Eigen::Matrix3d to_global;
  Eigen::Vector2d along, across;
  std::vector<Eigen::Vector2d> nearest;
  std::vector<char> near;
  /// By how much the distance to the receiver varies along a side of the footprint [m].
  std::vector<double> distance_range_along, distance_range_across;
  std::vector<Eigen::Matrix3d> static_global;
};

namespace {

/// max − min of √((x − a)² + y²) over a ∈ [−L/2, L/2], with |y| the smallest distance across the
/// other side's extent [y_c − W/2, y_c + W/2] (where the variation is largest).
double distance_range(double x, double y_centre, double length, double width) {
  const double y = std::max(0.0, std::abs(y_centre) - 0.5 * width);
  const double nearest = std::hypot(x - std::clamp(x, -0.5 * length, 0.5 * length), y);
  const double farthest = std::max(std::hypot(x + 0.5 * length, y), std::hypot(x - 0.5 * length, y));
  return farthest - nearest;
}

}  // namespace

SurfaceFlexibilities::SurfaceFlexibilities(const std::vector<SoilLayer>& profile, const SurfaceLoad& load,
                                           std::vector<Eigen::Vector2d> offsets_m, RingComponents components,
                                           const WavenumberIntegrationOptions& options)
    : profile_(profile),
      load_(load),
      offsets_(std::move(offsets_m)),
      components_(components),
      options_(options) {
  RAILVIB_VERIFY(!profile_.empty(), "the soil profile has no layer");
  if (load_.shape != SurfaceLoad::Shape::rectangle) {
    for (const auto& d : offsets_) {
      if (load_.shape == SurfaceLoad::Shape::point && !(d.norm() > 0.0)) {
        throw InvalidInput(
            "a receiver coincides with the point load: its response is singular; use "
            "load = \"circle\" or move the receiver");
      }
    }
    return;
  }
  auto rectangle = std::make_shared<Rectangle>();
  rectangle->to_global = rotation(load_.angle_rad);
  rectangle->along = rectangle->to_global.block<2, 1>(0, 0);
  rectangle->across = rectangle->to_global.block<2, 1>(0, 1);
  const double nu = profile_.front().poisson_ratio;
  for (const auto& d : offsets_) {
    const Eigen::Vector3d local = rectangle->to_global.transpose() * Eigen::Vector3d(d.x(), d.y(), 0.0);
    const Eigen::Vector2d nearest(std::clamp(local.x(), -0.5 * load_.length_m, 0.5 * load_.length_m),
                                  std::clamp(local.y(), -0.5 * load_.width_m, 0.5 * load_.width_m));
    rectangle->nearest.push_back(nearest);
    rectangle->near.push_back((local.head<2>() - nearest).norm() <
                              0.1 * std::max(load_.length_m, load_.width_m));
    rectangle->distance_range_along.push_back(
        distance_range(local.x(), local.y(), load_.length_m, load_.width_m));
    rectangle->distance_range_across.push_back(
        distance_range(local.y(), local.x(), load_.width_m, load_.length_m));
    const Eigen::Matrix3d f0 =
        static_rectangle_flexibility(1.0, nu, load_.length_m, load_.width_m, local.x(), local.y());
    rectangle->static_global.push_back(rectangle->to_global * f0 * rectangle->to_global.transpose());
  }
  rectangle_ = std::move(rectangle);
}

std::vector<Eigen::Matrix3cd> SurfaceFlexibilities::at(ComplexFrequency omega) const {
  if (load_.shape == SurfaceLoad::Shape::rectangle) return rectangle_at(omega);
  const bool disc = load_.shape == SurfaceLoad::Shape::disc;
  double reach = disc ? load_.radius_m : 0.0;
  for (const auto& d : offsets_) reach = std::max(reach, d.norm());
  const RingIntegrator ring(profile_, omega, reach, disc ? AxisymmetricShape::disc : AxisymmetricShape::point,
                            load_.radius_m, components_, options_);
  std::vector<Eigen::Matrix3cd> out;
  out.reserve(offsets_.size());
  for (const auto& d : offsets_) out.push_back(ring_flexibility(ring.at(d.norm()), d.x(), d.y()));
  return out;
}

std::vector<Eigen::Matrix3cd> SurfaceFlexibilities::rectangle_at(ComplexFrequency omega) const {
  const Rectangle& geometry = *rectangle_;
  const double half_diagonal = 0.5 * std::hypot(load_.length_m, load_.width_m);
  double reach = half_diagonal;
  for (const auto& d : offsets_) reach = std::max(reach, d.norm() + half_diagonal);
  const double wavelength = shortest_shear_wavelength(profile_, omega);
  // The table runs 6 spacings past the farthest distance, so that the 6-point stencil of every
  // needed distance holds true values.
  const double kmax = wavenumber_limit_rad_per_m(profile_, omega, AxisymmetricShape::point, 0.0, options_);
  const double cutoff_period = kmax > 0.0 ? 2.0 * std::numbers::pi / kmax : reach;
  const double spacing =
      std::min(cutoff_period / kTablePointsPerCutoffPeriod, reach / 8.0) / options_.footprint_oversampling;
  const double table_reach = reach + 6.0 * spacing;
  const RingIntegrator ring(profile_, omega, table_reach, AxisymmetricShape::point, 0.0, components_,
                            options_);
  const RingTable table(ring, table_reach, spacing);

  // Footprint quadrature in the rectangle's own axes (a, b), rotated to x, y: Gauss–Legendre of
  // order 2.2 P + 8 along each side, P the periods (shortest shear wavelength) by which the
  // distance to the receiver varies along that side (at most its length).
  auto order = [&](double range) {
    return std::clamp(
        static_cast<int>(std::ceil(options_.footprint_oversampling * (2.2 * range / wavelength + 8.0))), 8,
        256);
  };
  auto tensor_rule = [&](std::size_t o, std::vector<Eigen::Vector2d>& points, std::vector<double>& weights) {
    const GaussLegendreRule& rule_a = gauss_legendre(order(geometry.distance_range_along[o]));
    const GaussLegendreRule& rule_b = gauss_legendre(order(geometry.distance_range_across[o]));
    points.clear();
    weights.clear();
    for (std::size_t i = 0; i < rule_a.nodes.size(); ++i) {
      for (std::size_t j = 0; j < rule_b.nodes.size(); ++j) {
        points.push_back(0.5 * load_.length_m * rule_a.nodes[i] * geometry.along +
                         0.5 * load_.width_m * rule_b.nodes[j] * geometry.across);
        weights.push_back(0.25 * rule_a.weights[i] * rule_b.weights[j]);  // Σ = 1: a unit total load
      }
    }
  };
  std::vector<Eigen::Vector2d> points;
  std::vector<double> weights;

  const SoilLayer& top = profile_.front();
  const Complex mu = top.shear_modulus_pa() * Complex(1.0, 2.0 * top.damping_ratio);
  // Receivers on the footprint or closer to it than a tenth of its size get the fan rule around
  // their nearest footprint point; the others, whose integrand is analytic over the footprint,
  // the tensor rule (for vertical loads alone, only the vertical column).
  const GaussLegendreRule& rule_fan = gauss_legendre(order(std::max(load_.length_m, load_.width_m)));
  std::vector<Eigen::Vector2d> fan_points;
  std::vector<double> fan_weights;
  std::vector<Eigen::Matrix3cd> out;
  out.reserve(offsets_.size());
  for (std::size_t o = 0; o < offsets_.size(); ++o) {
    const Eigen::Vector2d& d = offsets_[o];
    Eigen::Matrix3cd f = Eigen::Matrix3cd::Zero();
    if (geometry.near[o]) {
      fan_rule(load_.length_m, load_.width_m, geometry.nearest[o], rule_fan, fan_points, fan_weights);
      for (std::size_t q = 0; q < fan_points.size(); ++q) {
        const Eigen::Vector2d e =
            d - (fan_points[q].x() * geometry.along + fan_points[q].y() * geometry.across);
        f += fan_weights[q] * ring_flexibility(table.at(e.norm()), e.x(), e.y());
      }
    } else if (!components_.horizontal) {
      tensor_rule(o, points, weights);
      Complex uz = 0.0, ux = 0.0, uy = 0.0;
      for (std::size_t q = 0; q < points.size(); ++q) {
        const double ex = d.x() - points[q].x(), ey = d.y() - points[q].y();
        const double r = std::sqrt(ex * ex + ey * ey);
        const auto [z, radial] = table.vertical_at(r);
        const double w = weights[q], wr = w / r;
        uz += w * z;
        ux += (wr * ex) * radial;
        uy += (wr * ey) * radial;
      }
      f(0, 2) = ux;
      f(1, 2) = uy;
      f(2, 2) = uz;
    } else {
      tensor_rule(o, points, weights);
      for (std::size_t q = 0; q < points.size(); ++q) {
        const Eigen::Vector2d e = d - points[q];
        f += weights[q] * ring_flexibility(table.at(e.norm()), e.x(), e.y());
      }
    }
    f += geometry.static_global[o].cast<Complex>() / mu;
    out.push_back(f);
  }
  return out;
}

namespace {}  // namespace

SurfaceLoad surface_load(const HalfspaceBlock& block) {
  SurfaceLoad load;
  if (block.load == "point") {
    load.shape = SurfaceLoad::Shape::point;
  } else if (block.load == "circle") {
    load.shape = SurfaceLoad::Shape::disc;
    load.radius_m = block.load_radius_m;
  } else if (block.load == "rectangle") {
    load.shape = SurfaceLoad::Shape::rectangle;
    load.length_m = block.load_length_m;
    load.width_m = block.load_width_m;
    load.angle_rad = block.load_angle_deg * std::numbers::pi / 180.0;
  } else {
    throw NotImplemented("load shape '" + block.load + "'");
  }
  return load;
}

std::vector<Eigen::Matrix3cd> surface_flexibilities(const std::vector<SoilLayer>& profile,
                                                    ComplexFrequency omega, const SurfaceLoad& load,
                                                    const std::vector<Eigen::Vector2d>& offsets,
                                                    RingComponents components,
                                                    const WavenumberIntegrationOptions& options) {
  return SurfaceFlexibilities(profile, load, offsets, components, options).at(omega);
}

std::vector<std::vector<Eigen::Matrix3cd>> frequency_sweep(const std::vector<SoilLayer>& profile,
                                                           const std::vector<ComplexFrequency>& omegas,
                                                           const SurfaceLoad& load,
                                                           const std::vector<Eigen::Vector2d>& offsets,
                                                           RingComponents components,
                                                           const WavenumberIntegrationOptions& options) {
  const SurfaceFlexibilities flexibilities(profile, load, offsets, components, options);
  std::vector<std::vector<Eigen::Matrix3cd>> out(omegas.size());
  std::exception_ptr failure;
  const auto count = static_cast<long>(omegas.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < count; ++i) {
    try {
      out[static_cast<std::size_t>(i)] = flexibilities.at(omegas[static_cast<std::size_t>(i)]);
    } catch (...) {
#pragma omp critical(railvib_frequency_sweep)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace railvib::halfspace
