// Surface responses of finite loads (surface_response.hpp) and the time histories of
// site_response.hpp: the rectangle against an independent brute-force sum of point loads, its
// quasi-static limit against the exact static rectangle, its far field against the point load,
// the parallel frequency sweep against one call per frequency, and the causality of the
// synthesised velocity under a force pulse.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/halfspace/static_closed_form.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/halfspace/wavenumber_integration.hpp"
#include "railvib_test.hpp"

// The OpenMP runtime is linked through railvib::halfspace (a static library with a private
// OpenMP dependency); the test sets the thread count without compiling with -fopenmp.
extern "C" void omp_set_num_threads(int);
extern "C" int omp_get_max_threads();

namespace railvib::halfspace {
namespace {

using Complex = std::complex<double>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegree = std::numbers::pi / 180.0;

SoilLayer homogeneous_soil(double beta = 0.02) {
  SoilLayer s;
  s.youngs_modulus_pa = 250e6;
  s.poisson_ratio = 0.3;
  s.density_kg_per_m3 = 1500.0;
  s.damping_ratio = beta;
  return s;
}

SurfaceLoad rectangle(double length_m, double width_m, double angle_rad) {
  SurfaceLoad load;
  load.shape = SurfaceLoad::Shape::rectangle;
  load.length_m = length_m;
  load.width_m = width_m;
  load.angle_rad = angle_rad;
  return load;
}

/// A point in the rectangle's own axes (a along its length) in the global x, y.
Eigen::Vector2d to_global(double a, double b, double angle_rad) {
  return {a * std::cos(angle_rad) - b * std::sin(angle_rad),
          a * std::sin(angle_rad) + b * std::cos(angle_rad)};
}

double max_abs(const Eigen::Matrix3cd& f) { return f.cwiseAbs().maxCoeff(); }

/// Largest entry of |a − b| relative to the largest entry of |b|.
double relative_difference(const Eigen::Matrix3cd& a, const Eigen::Matrix3cd& b) {
  return (a - b).cwiseAbs().maxCoeff() / max_abs(b);
}

/// The rectangle by brute force: the midpoint rule on n_a × n_b cells, each cell a point load of
/// 1/(n_a n_b) N evaluated by the ring integrals at its exact distance.
Eigen::Matrix3cd brute_force_rectangle(const std::vector<SoilLayer>& profile, Complex omega,
                                       const SurfaceLoad& load, const Eigen::Vector2d& receiver, int n_a,
                                       int n_b) {
  const double reach = receiver.norm() + 0.5 * std::hypot(load.length_m, load.width_m) + 1e-9;
  const RingIntegrator ring(profile, omega, reach, AxisymmetricShape::point, 0.0, {true, true, true});
  Eigen::Matrix3cd f = Eigen::Matrix3cd::Zero();
  const double weight = 1.0 / (n_a * n_b);
  for (int i = 0; i < n_a; ++i) {
    for (int j = 0; j < n_b; ++j) {
      const double a = ((i + 0.5) / n_a - 0.5) * load.length_m;
      const double b = ((j + 0.5) / n_b - 0.5) * load.width_m;
      const Eigen::Vector2d e = receiver - to_global(a, b, load.angle_rad);
      f += weight * ring_flexibility(ring.at(e.norm()), e.x(), e.y());
    }
  }
  return f;
}

TEST(SurfaceResponse, RectangleEqualsABruteForceSumOfPointLoads) {
  // 2.5 m × 0.25 m at 30°, 40 Hz (λ_S = 6.3 m), receiver 1.5 m beyond the long edge, off the
  // centre line so that all nine entries are nonzero. The midpoint rule on 100 × 10 cells of
  // h = 0.025 m has a relative error ~ (h/d)²/24 ≈ 1e-5 for the near field (d >= 1.5 m) and
  // ~ (k_S h)²/24 ≈ 2e-6 for the wave; the wavenumber integrals are good to ~1e-7. 1e-3 of the
  // largest entry leaves a wide margin, yet catches a wrong rotation, sign or weight (>= 1 %).
  const std::vector<SoilLayer> profile{homogeneous_soil()};
  const Complex omega = kTwoPi * 40.0;
  const SurfaceLoad load = rectangle(2.5, 0.25, 30.0 * kDegree);
  const Eigen::Vector2d receiver = to_global(0.8, 0.125 + 1.5, load.angle_rad);
  const Eigen::Matrix3cd f = surface_flexibilities(profile, omega, load, {receiver}, {true, true, true})[0];
  const Eigen::Matrix3cd expected = brute_force_rectangle(profile, omega, load, receiver, 100, 10);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_GT(std::abs(expected(i, j)), 1e-3 * max_abs(expected)) << i << j << ": a trivial entry";
      EXPECT_LE(std::abs(f(i, j) - expected(i, j)), 1e-3 * max_abs(expected))
          << i << j << ": " << f(i, j) << " vs " << expected(i, j);
    }
  }
  // Control: the same rectangle at 0° (the receiver unchanged) must miss by more than 1 %.
  const Eigen::Matrix3cd unrotated =
      surface_flexibilities(profile, omega, rectangle(2.5, 0.25, 0.0), {receiver}, {true, true, true})[0];
  EXPECT_GT(relative_difference(unrotated, expected), 1e-2);
}

TEST(SurfaceResponse, QuasiStaticRectangleIsTheStaticRectangle) {
  // At 1e-4 Hz, k_S × 5 m ≈ 1.2e-5: the dynamic remainder is far below the 0.5 % bound. The
  // oracle is the exact static rectangle in its own axes, divided by μ* = μ (1 + 2iβ) and
  // rotated by hand; it is cross-checked with the fan quadrature of the rotated polygon
  // (global axes, no rotation at all), ~1e-12.
  const SoilLayer s = homogeneous_soil();
  const Complex omega = kTwoPi * 1e-4;
  const double angle = 30.0 * kDegree, length = 2.5, width = 0.25;
  const SurfaceLoad load = rectangle(length, width, angle);
  const Complex mu = s.shear_modulus_pa() * Complex(1.0, 2.0 * s.damping_ratio);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r.block<2, 1>(0, 0) = to_global(1.0, 0.0, angle);
  r.block<2, 1>(0, 1) = to_global(0.0, 1.0, angle);
  std::vector<Eigen::Vector2d> corners;
  for (auto [a, b] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}) {
    corners.push_back(to_global(a * length, b * width, angle));
  }
  struct Place {
    const char* name;
    double a, b;  // rectangle axes
  };
  const Place places[] = {{"inside", 0.4, 0.05},
                          {"on the long edge", -0.3, 0.125},
                          {"at a corner", 1.25, -0.125},
                          {"outside", 2.0, 1.0},
                          {"far", 3.0, -4.0}};
  std::vector<Eigen::Vector2d> offsets;
  for (const Place& p : places) offsets.push_back(to_global(p.a, p.b, angle));
  const auto f = surface_flexibilities({s}, omega, load, offsets, {true, true, true});
  for (std::size_t n = 0; n < offsets.size(); ++n) {
    const Place& p = places[n];
    const Eigen::Matrix3d local = static_rectangle_flexibility(1.0, s.poisson_ratio, length, width, p.a, p.b);
    const Eigen::Matrix3cd expected = (r * local * r.transpose()).cast<Complex>() / mu;
    EXPECT_LT(relative_difference(f[n], expected), 5e-3) << p.name;
    // The oracle's rotation, against the polygon in global axes.
    const Eigen::Matrix3d polygon = static_polygon_flexibility_by_quadrature(1.0, s.poisson_ratio, corners,
                                                                             offsets[n].x(), offsets[n].y());
    EXPECT_LT((polygon - r * local * r.transpose()).cwiseAbs().maxCoeff(), 1e-9 * local.cwiseAbs().maxCoeff())
        << p.name;
    // Control: the elastic μ instead of μ* (a 4 % change) must miss.
    const Eigen::Matrix3cd elastic = (r * local * r.transpose()).cast<Complex>() / s.shear_modulus_pa();
    EXPECT_GT(relative_difference(f[n], elastic), 1e-2) << p.name;
  }
  // Control: the oracle rotated the wrong way (−30°) must miss outside the footprint.
  const Eigen::Matrix3d wrong =
      static_rectangle_flexibility(1.0, s.poisson_ratio, length, width, places[3].a, places[3].b);
  const Eigen::Matrix3d rt = r.transpose();
  EXPECT_GT(relative_difference(f[3], (rt * wrong * r).cast<Complex>() / mu), 1e-2);
}

TEST(SurfaceResponse, SmallDistantRectangleIsAPointLoad) {
  // 0.1 m × 0.05 m at 10 m, 30 Hz (k_S = 0.745 rad/m): the footprint average differs from the
  // point load by ~ k_S² (L² + W²)/24 ≈ 3e-4 and (L/r)² ≈ 1e-4: within 1e-3.
  const std::vector<SoilLayer> profile{homogeneous_soil()};
  const Complex omega = kTwoPi * 30.0;
  const Eigen::Vector2d receiver(6.0, 8.0);
  SurfaceLoad point;
  const auto p = surface_flexibilities(profile, omega, point, {receiver}, {true, true, true})[0];
  const auto small = surface_flexibilities(profile, omega, rectangle(0.1, 0.05, 20.0 * kDegree), {receiver},
                                           {true, true, true})[0];
  EXPECT_LT(relative_difference(small, p), 1e-3);
  // Control: a 1 m × 0.5 m rectangle (k_S² (L² + W²)/24 ≈ 3 %) must not pass as a point load.
  const auto large = surface_flexibilities(profile, omega, rectangle(1.0, 0.5, 20.0 * kDegree), {receiver},
                                           {true, true, true})[0];
  EXPECT_GT(relative_difference(large, p), 1e-3);
}

TEST(SurfaceResponse, RectangleAtAnOffsetDoesNotDependOnTheOtherOffsets) {
  // The response at one offset is a property of the load and the soil: asking for a second,
  // farther offset in the same call may change it only by the integration accuracy (~1e-7;
  // bound 1e-5 of the largest entry). Case: 0.1 m × 0.05 m at 10 m, 5 Hz and 30 Hz, alone and
  // with a second offset at 20 m.
  const std::vector<SoilLayer> profile{homogeneous_soil()};
  const SurfaceLoad load = rectangle(0.1, 0.05, 20.0 * kDegree);
  const Eigen::Vector2d receiver(6.0, 8.0);
  for (double f_hz : {5.0, 30.0}) {
    const Complex omega = kTwoPi * f_hz;
    const auto alone = surface_flexibilities(profile, omega, load, {receiver}, {true, true, true})[0];
    const auto both =
        surface_flexibilities(profile, omega, load, {receiver, {0.0, 20.0}}, {true, true, true});
    EXPECT_LT(relative_difference(alone, both[0]), 1e-5) << f_hz << " Hz";
    // Control: the second offset's own response differs from the first by far more.
    EXPECT_GT(relative_difference(both[1], both[0]), 1e-2) << f_hz << " Hz";
  }
}

TEST(SurfaceResponse, RectangleDoesNotMoveWhenEveryParameterIsDoubled) {
  // The rectangle's own discretisation (radial table λ/24, 6-point Lagrange, footprint Gauss
  // order 2.2 L/λ + 8) doubled together with every wavenumber-integration parameter: a sleeper
  // footprint at 30 and 150 Hz (λ_S ≈ 1.1 m at 150 Hz), receivers at the centre, on an edge, at
  // a corner, 0.5 m outside, 8 m and 40 m away; the change must stay below 1e-4 of the largest
  // entry, the issue's convergence criterion. Control: the table at λ/4 (footprint_oversampling
  // 1/6) moves by more than that.
  const std::vector<SoilLayer> profile{homogeneous_soil(0.02)};
  const SurfaceLoad sleeper = rectangle(2.5, 0.25, 90.0 * kDegree);
  const std::vector<Eigen::Vector2d> receivers{{0.0, 0.0},  {0.125, 0.3}, {0.125, 1.25},
                                               {0.0, 1.75}, {3.0, 7.4},   {10.0, 38.0}};
  WavenumberIntegrationOptions doubled;
  doubled.relative_tolerance /= 2.0;
  doubled.kmax_factor *= 2.0;
  doubled.oscillation_oversampling *= 2.0;
  doubled.pole_scan_samples *= 2;
  doubled.footprint_oversampling *= 2.0;
  WavenumberIntegrationOptions coarse;
  coarse.footprint_oversampling = 1.0 / 6.0;
  for (double f : {30.0, 150.0}) {
    const auto base = surface_flexibilities(profile, kTwoPi * f, sleeper, receivers, {true, true, true});
    const auto fine =
        surface_flexibilities(profile, kTwoPi * f, sleeper, receivers, {true, true, true}, doubled);
    const auto rough =
        surface_flexibilities(profile, kTwoPi * f, sleeper, receivers, {true, true, true}, coarse);
    double worst_rough = 0.0;
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      EXPECT_LT(relative_difference(base[j], fine[j]), 1e-4) << "f " << f << " receiver " << j;
      worst_rough = std::max(worst_rough, relative_difference(rough[j], fine[j]));
    }
    EXPECT_GT(worst_rough, 1e-4) << "f " << f;
  }
}

TEST(SurfaceResponse, FrequencySweepEqualsOneCallPerFrequency) {
  // The sweep runs the same deterministic computation per frequency on several threads: the
  // results must be identical to one serial call per frequency (1e-14 of the largest entry
  // allows only for a different summation order, which there should not be).
  const int threads = omp_get_max_threads();
  omp_set_num_threads(4);
  ASSERT_GE(omp_get_max_threads(), 2);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{threads};
  const std::vector<SoilLayer> profile{homogeneous_soil()};
  std::vector<Complex> omegas;
  for (double f : {2.0, 7.5, 13.0, 25.0, 40.0, 55.0, 80.0}) omegas.emplace_back(kTwoPi * f, -0.5);
  const std::vector<Eigen::Vector2d> offsets{{1.0, 0.5}, {-3.0, 4.0}, {0.0, 12.0}};
  SurfaceLoad disc;
  disc.shape = SurfaceLoad::Shape::disc;
  disc.radius_m = 0.3;
  for (const SurfaceLoad& load : {disc, rectangle(2.5, 0.25, 30.0 * kDegree)}) {
    const auto sweep = frequency_sweep(profile, omegas, load, offsets, {true, true, true});
    ASSERT_EQ(sweep.size(), omegas.size());
    for (std::size_t k = 0; k < omegas.size(); ++k) {
      const auto one = surface_flexibilities(profile, omegas[k], load, offsets, {true, true, true});
      ASSERT_EQ(sweep[k].size(), offsets.size());
      for (std::size_t j = 0; j < offsets.size(); ++j) {
        EXPECT_LE((sweep[k][j] - one[j]).cwiseAbs().maxCoeff(), 1e-14 * max_abs(one[j])) << k << " " << j;
      }
    }
    // Control: a frequency 1e-6 away gives a difference far above the tolerance.
    const auto shifted =
        surface_flexibilities(profile, omegas[3] * (1.0 + 1e-6), load, offsets, {true, true, true});
    EXPECT_GT((sweep[3][1] - shifted[1]).cwiseAbs().maxCoeff(), 1e-12 * max_abs(shifted[1]));
  }
}

TEST(SiteResponse, VelocityUnderAForcePulseIsCausal) {
  // A Hann force pulse of 20 ms (spectrum mostly below 100 Hz) starting at t_s = 50 ms, on a
  // disc of radius 0.3 m; receiver 20 m away. Nothing may arrive before the P wave from the
  // nearest edge, t_s + (r − a)/c_P; band-limiting to 250 Hz smears an arrival by a few of its
  // periods (4 ms), and the constant hysteretic damping (β = 0.02) is itself weakly non-causal,
  // so the margin is 10 ms. Before then |v| < 1e-3 of the peak; after the S and Rayleigh
  // arrivals the motion is large.
  const SoilLayer s = homogeneous_soil();
  const double c_p = s.compression_wave_speed_m_per_s();
  const double dt = 1e-3, t_start = 0.05, duration = 0.02, r = 20.0, a = 0.3;
  VerticalLoads loads;
  loads.dt_s = dt;
  loads.centres_m = {Eigen::Vector2d::Zero()};
  std::vector<double> force(400, 0.0);
  for (std::size_t i = 0; i < force.size(); ++i) {
    const double t = static_cast<double>(i) * dt - t_start;
    if (t > 0.0 && t < duration) force[i] = 1000.0 * std::pow(std::sin(std::numbers::pi * t / duration), 2);
  }
  loads.forces_n = {force};
  loads.footprint.shape = SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = a;
  Receiver receiver;
  receiver.name = "R";
  receiver.x_m = r;
  const ReceiverVelocities v = receiver_velocities({s}, loads, {receiver}, 250.0);
  ASSERT_EQ(v.velocity_m_per_s.size(), 1u);
  const auto& vz = v.velocity_m_per_s[0][2];
  const auto& vx = v.velocity_m_per_s[0][0];
  ASSERT_EQ(vz.size(), force.size());
  double peak = 0.0;
  for (std::size_t i = 0; i < vz.size(); ++i) peak = std::max({peak, std::abs(vz[i]), std::abs(vx[i])});
  ASSERT_GT(peak, 0.0);
  const double t_p = t_start + (r - a) / c_p;
  auto largest_before = [&](double t_end) {
    double m = 0.0;
    for (std::size_t i = 0; i < vz.size() && static_cast<double>(i) * dt < t_end; ++i)
      m = std::max({m, std::abs(vz[i]), std::abs(vx[i])});
    return m;
  };
  const double margin = 0.01;
  EXPECT_LT(largest_before(t_p - margin), 1e-3 * peak)
      << "t_P = " << t_p << " s, peak " << peak << " m/s, c_P " << c_p << " m/s";
  // Not zero after: the pulse has passed the receiver by the end of its Rayleigh arrival.
  const double t_r = t_start + (r + a) / (0.92 * s.shear_wave_speed_m_per_s()) + duration;
  EXPECT_GT(largest_before(t_r), 0.5 * peak);
  // Control: the same bound up to one pulse length after the P arrival must fail.
  EXPECT_GT(largest_before(t_p + duration), 1e-3 * peak);

  // A receiver below the surface is refused.
  Receiver buried = receiver;
  buried.z_m = -1.0;
  EXPECT_THROW((void)receiver_velocities({s}, loads, {buried}, 250.0), InvalidInput);
}

TEST(SiteResponse, TheGreensCacheServesALaterSuperpositionOnTheSameGridBitForBit) {
  // Two sources, two receivers; a second load history on the same centres and grid (another
  // vehicle) takes every bin from the cache and gives exactly what a fresh superposition gives.
  // Control: moving a receiver empties the cache (other offsets), and its velocities differ.
  const SoilLayer s = homogeneous_soil();
  VerticalLoads loads;
  loads.dt_s = 2e-3;
  loads.centres_m = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.6, 0.0)};
  std::vector<double> a(200, 0.0), b(200, 0.0);
  for (std::size_t i = 20; i < 40; ++i)
    a[i] = 500.0 * std::sin(std::numbers::pi * static_cast<double>(i - 20) / 20.0);
  for (std::size_t i = 30; i < 70; ++i)
    b[i] = 300.0 * std::sin(std::numbers::pi * static_cast<double>(i - 30) / 40.0);
  loads.forces_n = {a, b};
  loads.footprint.shape = SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = 0.2;
  Receiver r1, r2;
  r1.name = "A";
  r1.x_m = 5.0;
  r2.name = "B";
  r2.y_m = 8.0;
  auto cache = std::make_shared<SuperpositionGreensCache>();
  (void)receiver_velocities({s}, loads, {r1, r2}, 100.0, {}, cache);
  const std::size_t evaluated = cache->evaluated_bins();
  ASSERT_GT(evaluated, 10u);
  EXPECT_EQ(cache->reused_bins(), 0u);
  VerticalLoads other = loads;
  other.forces_n = {b, a};
  const ReceiverVelocities cached = receiver_velocities({s}, other, {r1, r2}, 100.0, {}, cache);
  EXPECT_EQ(cache->reused_bins(), evaluated);
  EXPECT_EQ(cache->evaluated_bins(), evaluated);
  const ReceiverVelocities fresh = receiver_velocities({s}, other, {r1, r2}, 100.0);
  for (std::size_t j = 0; j < 2; ++j) {
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_EQ(cached.velocity_m_per_s[j][c], fresh.velocity_m_per_s[j][c]);
  }
  Receiver moved = r1;
  moved.x_m = 6.0;
  const ReceiverVelocities elsewhere = receiver_velocities({s}, other, {moved, r2}, 100.0, {}, cache);
  EXPECT_EQ(cache->reused_bins(), evaluated);  // nothing taken: the offsets changed
  EXPECT_EQ(cache->evaluated_bins(), 2 * evaluated);
  EXPECT_NE(elsewhere.velocity_m_per_s[0][2], fresh.velocity_m_per_s[0][2]);
}

}  // namespace
}  // namespace railvib::halfspace
