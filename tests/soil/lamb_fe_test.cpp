// Lamb's problem on the FE soil: a homogeneous halfspace (the paper's soil, no damping) under a
// vertical disc load with a smooth pulse, on a quarter box with symmetry rollers and Lysmer
// dashpots; the vertical surface velocity at 2 m and 8 m against the halfspace reference of
// this suite (railvib::halfspace::receiver_velocities, wavenumber integration and FFT).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "railvib/common/timing.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/soil/axisymmetric.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/hemisphere_mesh.hpp"
#include "railvib/soil/infinite_elements.hpp"
#include "railvib/soil/surface.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

struct Comparison {
  double peak_ratio = 0.0, correlation = 0.0;
};

/// Peak ratio and zero-lag normalised cross-correlation of fe(t) (sampled at t_fe) against the
/// reference sampled at i dt_ref, over the reference samples up to t_end.
Comparison compare(const std::vector<double>& t_fe, const std::vector<double>& fe,
                   const std::vector<double>& ref, double dt_ref, double t_end) {
  double ab = 0.0, aa = 0.0, bb = 0.0, peak_fe = 0.0, peak_ref = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < ref.size() && static_cast<double>(i) * dt_ref <= t_end; ++i) {
    const double t = static_cast<double>(i) * dt_ref;
    while (j + 1 < t_fe.size() && t_fe[j + 1] < t) ++j;
    if (j + 1 >= t_fe.size()) break;
    const double s = std::clamp((t - t_fe[j]) / (t_fe[j + 1] - t_fe[j]), 0.0, 1.0);
    const double a = t < t_fe.front() ? 0.0 : (1 - s) * fe[j] + s * fe[j + 1];
    const double b = ref[i];
    ab += a * b;
    aa += a * a;
    bb += b * b;
    peak_fe = std::max(peak_fe, std::abs(a));
    peak_ref = std::max(peak_ref, std::abs(b));
  }
  return {peak_fe / peak_ref, ab / std::sqrt(aa * bb)};
}

/// The FE run of a quarter box under a 0.5 m disc with a Hann pulse (peak 1e4 N, `duration`),
/// and the halfspace reference of the same profile, at surface receivers on the x axis.
struct LambRun {
  std::vector<double> times;                   ///< FE sample times (v^{n+½})
  std::vector<std::vector<double>> fe;         ///< [receiver][sample] vertical velocity, z up
  std::vector<std::vector<double>> reference;  ///< [receiver][i] at i · reference_dt
  double reference_dt = 2.5e-4;
  std::size_t elements = 0, nodes = 0;
  double dt = 0.0, seconds = 0.0;
  long steps = 0;
};

LambRun run_lamb(const std::vector<SoilLayer>& profile, const Mesh& mesh,
                 const std::vector<double>& distances, double duration, double t_end, bool absorbing = true,
                 bool with_reference = true, double rayleigh_f1_hz = 0.0, double rayleigh_f2_hz = 0.0,
                 bool infinite_elements = false) {
  LambRun run;
  const auto started = std::chrono::steady_clock::now();
  const ElasticOperator k(mesh, elasticities(profile));
  // Rayleigh damping fitted to each layer's β on [f1, f2] (when f2 > 0).
  std::vector<double> a_layer, b_layer;
  double b_max = 0.0;
  for (const SoilLayer& layer : profile) {
    const auto c = rayleigh_f2_hz > 0.0
                       ? rayleigh_for_damping_ratio(layer.damping_ratio, rayleigh_f1_hz, rayleigh_f2_hz)
                       : RayleighCoefficients{};
    a_layer.push_back(c.a_per_s);
    b_layer.push_back(c.b_s);
    b_max = std::max(b_max, c.b_s);
  }
  run.dt = 0.9 * damped_time_step_limit_s(critical_time_step_s(k, 100), b_max);
  CentralDifference solver(k, absorbing ? lysmer_dashpots(mesh, profile) : Dashpots{}, run.dt);
  solver.set_fixed_dofs(symmetry_constraints(mesh));
  if (rayleigh_f2_hz > 0.0) solver.set_rayleigh_damping(k.layer_weighted_mass(a_layer), b_layer);
  if (infinite_elements) {
    solver.set_implicit_boundary_stiffness(
        mesh, infinite_element_stiffness(mesh, elasticities(profile), Eigen::Vector3d::Zero()));
  }
  const SurfaceLocator surface(mesh);
  Footprint disc;
  disc.shape = Footprint::Shape::disc;
  disc.radius_m = 0.5;
  const NodalWeights load = footprint_weights(surface, disc);
  double share = 0.0;
  for (double w : load.weights) share += w;
  EXPECT_NEAR(share, 0.25, 1e-12);  // the quarter of the disc inside the quarter mesh
  const double peak_force = 1e4;
  auto force = [&](double t) {
    return t < duration ? peak_force * std::pow(std::sin(std::numbers::pi * t / duration), 2) : 0.0;
  };
  std::vector<NodalWeights> receivers;
  for (double r : distances) receivers.push_back(*surface.locate(r, 0.0));
  run.fe.assign(distances.size(), {});
  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()));
  while (solver.time_s() < t_end) {
    const double fz = -force(solver.time_s());  // downward: z up
    for (std::size_t i = 0; i < load.nodes.size(); ++i) f[3 * load.nodes[i] + 2] = fz * load.weights[i];
    solver.step(f);
    run.times.push_back(solver.time_s() - 0.5 * run.dt);  // v^{n+½}
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      double v = 0.0;
      for (std::size_t a = 0; a < 4; ++a) {
        v += receivers[j].weights[a] * solver.velocity()[3 * receivers[j].nodes[a] + 2];
      }
      run.fe[j].push_back(v);
    }
  }
  run.seconds = seconds_since(started);
  run.elements = mesh.element_count();
  run.nodes = mesh.node_count();
  run.steps = solver.steps();

  if (!with_reference) return run;
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = run.reference_dt;
  loads.centres_m = {Eigen::Vector2d::Zero()};
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = 0.5;
  std::vector<double> history;
  for (double t = 0.0; t <= t_end + 1e-12; t += loads.dt_s) history.push_back(force(t));
  loads.forces_n = {history};
  std::vector<Receiver> points;
  for (double r : distances) points.push_back({"R", r, 0.0, 0.0});
  const auto reference = halfspace::receiver_velocities(profile, loads, points, 400.0);
  for (const auto& v : reference.velocity_m_per_s) run.reference.push_back(v[2]);
  std::printf("FE: %zu elements, %zu nodes, dt %.3g s, %ld steps, %.1f s\n", run.elements, run.nodes, run.dt,
              run.steps, run.seconds);
  return run;
}

LambRun run_lamb(const std::vector<SoilLayer>& profile, const BoxMeshSpec& spec,
                 const std::vector<double>& distances, double duration, double t_end, bool absorbing = true,
                 bool with_reference = true, double rayleigh_f1_hz = 0.0, double rayleigh_f2_hz = 0.0) {
  return run_lamb(profile, box_mesh(spec, profile), distances, duration, t_end, absorbing, with_reference,
                  rayleigh_f1_hz, rayleigh_f2_hz);
}

TEST(SoilLamb, DiscPulseOnAHomogeneousHalfspaceMatchesTheHalfspaceReference) {
  // Mesh: quarter box 14 × 14 × 14 m of 0.25 m cubes (175 616 elements; 12.7 elements per shear
  // wavelength at 80 Hz, the pulse's band: a 30 ms Hann pulse has its first spectral zero at
  // 67 Hz). Δt = 0.9 × the power-iteration limit. Window 0.08 s: the Rayleigh pulse has passed
  // 8 m (34 ms + 30 ms) before anything reflected from the truncation (the Rayleigh reflection
  // from x = 14 m returns at 85 ms). The issue's criteria: peak within 5 %, correlation ≥ 0.98.
  const auto profile = test::homogeneous();
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = spec.depth_m = 14.0;
  spec.element_size_m = 0.25;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const std::vector<double> distances{2.0, 8.0};
  const double t_end = 0.08;
  const LambRun run = run_lamb(profile, spec, distances, 0.03, t_end);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const Comparison c = compare(run.times, run.fe[j], run.reference[j], run.reference_dt, t_end);
    std::printf("r = %.0f m: peak ratio %.4f, correlation %.4f\n", distances[j], c.peak_ratio, c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.05) << "r = " << distances[j];
    EXPECT_GE(c.correlation, 0.98) << "r = " << distances[j];
  }
  // Control: the reference of a 10 % stiffer soil is out of bounds at 8 m.
  auto stiffer = profile;
  stiffer[0].youngs_modulus_pa *= 1.1;
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = run.reference_dt;
  loads.centres_m = {Eigen::Vector2d::Zero()};
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = 0.5;
  std::vector<double> history;
  for (double t = 0.0; t <= t_end + 1e-12; t += loads.dt_s) {
    history.push_back(t < 0.03 ? 1e4 * std::pow(std::sin(std::numbers::pi * t / 0.03), 2) : 0.0);
  }
  loads.forces_n = {history};
  const auto other = halfspace::receiver_velocities(stiffer, loads, {{"R", 8.0, 0.0, 0.0}}, 400.0);
  const Comparison c = compare(run.times, run.fe[1], other.velocity_m_per_s[0][2], loads.dt_s, t_end);
  EXPECT_TRUE(std::abs(c.peak_ratio - 1.0) > 0.05 || c.correlation < 0.98)
      << c.peak_ratio << " " << c.correlation;
}

TEST(SoilLamb, DiscPulseOnThePapersLayeredSiteMatchesTheLayeredReference) {
  // The paper's site: 2.5 m of E 120 MPa, ρ 1600 over E 704 MPa, ρ 3500 (ν 0.3), no damping.
  // Quarter box 21 × 21 × 15 m of 0.25 m elements (13 elements per shear wavelength of the
  // layer, c_S = 168 m/s, at 50 Hz, where the 40 ms pulse's band ends); receivers at 2, 8 and
  // 16 m (the issue's); window 0.145 s (the Rayleigh pulse passes 16 m at about 0.1 + 0.04 s,
  // before the Rayleigh reflection from x = 21 m returns at about 0.16 s). Same criteria as the
  // homogeneous case. (With a 30 ms pulse on a 19 m box the 16 m receiver gave peak 0.951 and
  // correlation 0.978: 8.4 elements per wavelength at 80 Hz disperse over 16 m.)
  const auto profile = test::paper_layered();
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = 21.0;
  spec.depth_m = 15.0;
  spec.element_size_m = 0.25;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const std::vector<double> distances{2.0, 8.0, 16.0};
  const double t_end = 0.145;
  const LambRun run = run_lamb(profile, spec, distances, 0.04, t_end);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const Comparison c = compare(run.times, run.fe[j], run.reference[j], run.reference_dt, t_end);
    std::printf("r = %.0f m: peak ratio %.4f, correlation %.4f\n", distances[j], c.peak_ratio, c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.05) << "r = " << distances[j];
    EXPECT_GE(c.correlation, 0.98) << "r = " << distances[j];
  }
}

TEST(SoilLamb, ErrorFallsLikeTheSquareOfTheElementSize) {
  // Trilinear elements with lumped mass disperse waves with a phase error ∝ (k h)²: the
  // largest velocity error at 2 m against the halfspace reference (relative to the peak), for
  // h = 0.5, 0.354 and 0.25 m on a quarter box of 12 m (window 0.05 s, a 30 ms pulse), must fall
  // with an observed order between 1.5 and 3 (2 expected) over the range, and the finest mesh
  // must be within 5 % (the reflections of the truncation reach 2 m after the window).
  // Measured: 0.118, 0.031, 0.0215 (order 2.5 over the range, but 3.9 then 1.1: the last step
  // reaches a floor of about 2 % whose source — the disc's sampling on the mesh, the receiver
  // interpolation or the time step — is not yet identified).
  const auto profile = test::homogeneous();
  std::vector<double> sizes{0.5, 0.5 / std::sqrt(2.0), 0.25}, errors;
  for (double h : sizes) {
    BoxMeshSpec spec;
    spec.half_length_m = spec.half_width_m = spec.depth_m = 12.0;
    spec.element_size_m = h;
    spec.core_half_size_m = 1e9;
    spec.symmetric_x = spec.symmetric_y = true;
    const LambRun run = run_lamb(profile, spec, {2.0}, 0.03, 0.05);
    double worst = 0.0, peak = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; static_cast<double>(i) * run.reference_dt <= 0.05 && i < run.reference[0].size();
         ++i) {
      const double t = static_cast<double>(i) * run.reference_dt;
      while (j + 1 < run.times.size() && run.times[j + 1] < t) ++j;
      if (j + 1 >= run.times.size()) break;
      const double w = std::clamp((t - run.times[j]) / (run.times[j + 1] - run.times[j]), 0.0, 1.0);
      const double fe = t < run.times.front() ? 0.0 : (1 - w) * run.fe[0][j] + w * run.fe[0][j + 1];
      worst = std::max(worst, std::abs(fe - run.reference[0][i]));
      peak = std::max(peak, std::abs(run.reference[0][i]));
    }
    errors.push_back(worst / peak);
    std::printf("h = %.3f m: relative error %.4f\n", h, errors.back());
  }
  const double order = std::log(errors.front() / errors.back()) / std::log(sizes.front() / sizes.back());
  std::printf("observed order %.2f\n", order);
  EXPECT_GT(order, 1.5);
  EXPECT_LT(order, 3.0);
  EXPECT_LT(errors.back(), 0.05);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
}

/// v(t) of a run at t (linear between its samples; 0 before the first).
double at_time(const LambRun& run, double t) {
  if (t < run.times.front()) return 0.0;
  const auto it = std::upper_bound(run.times.begin(), run.times.end(), t);
  if (it == run.times.end()) return run.fe[0].back();
  const auto j = static_cast<std::size_t>(it - run.times.begin()) - 1;
  const double w = (t - run.times[j]) / (run.times[j + 1] - run.times[j]);
  return (1 - w) * run.fe[0][j] + w * run.fe[0][j + 1];
}

/// Energy of a − b relative to the energy of b on [0, t_end] (0.1 ms samples), in dB.
double difference_db(const LambRun& a, const LambRun& b, double t_end) {
  double d = 0.0, e = 0.0;
  for (double t = 0.0; t <= t_end; t += 1e-4) {
    const double x = at_time(a, t), y = at_time(b, t);
    d += (x - y) * (x - y);
    e += y * y;
  }
  return 10.0 * std::log10(d / e);
}

TEST(SoilBoundary, ReflectionOfTheDashpotBorderMeasuredAgainstALargeDomain) {
  // The reflected energy of the truncation, measured as the Abaqus benchmark does: the surface
  // velocity at 4 m on a small quarter box (8 m) against a large one (16 m) whose reflections
  // arrive after the window (P from its side at 59 ms); window 55 ms, 30 ms pulse, h = 0.35 m.
  // The difference holds the small box's P and S reflections (from 25 ms) and the start of its
  // Rayleigh reflection (51 ms). Measured: −27.1 dB with dashpots; a free border (the control)
  // reflects everything, −9.6 dB. Bounds: below −20 dB with dashpots, above −15 dB without.
  const auto profile = test::homogeneous();
  auto box = [](double size) {
    BoxMeshSpec spec;
    spec.half_length_m = spec.half_width_m = spec.depth_m = size;
    spec.element_size_m = 0.35;
    spec.core_half_size_m = 1e9;
    spec.symmetric_x = spec.symmetric_y = true;
    return spec;
  };
  const double t_end = 0.055;
  const LambRun large = run_lamb(profile, box(16.0), {4.0}, 0.03, t_end, true, false);
  const LambRun small = run_lamb(profile, box(8.0), {4.0}, 0.03, t_end, true, false);
  const LambRun free = run_lamb(profile, box(8.0), {4.0}, 0.03, t_end, false, false);
  const double absorbing_db = difference_db(small, large, t_end);
  const double free_db = difference_db(free, large, t_end);
  std::printf("reflection at 4 m: dashpots %.1f dB, free border %.1f dB\n", absorbing_db, free_db);
  EXPECT_LT(absorbing_db, -20.0);
  EXPECT_GT(free_db, -15.0);
}

TEST(SoilLamb, RayleighDampingMatchedToBetaFollowsTheHystereticReference) {
  // β = 0.03 in the homogeneous soil: the FE uses Rayleigh damping a M + b K fitted to ζ = β on
  // 5–70 Hz (the 30 ms pulse's band; |ζ/β − 1| <= 0.42 on it, measured), the
  // reference the hysteretic moduli μ(1 + 2iβ). At 8 m the damping takes about 15 % off the
  // peak; the FE must follow the damped reference within the issue's bounds (5 %, ≥ 0.98).
  // Control: the undamped FE run is more than 5 % above the damped reference.
  auto profile = test::homogeneous();
  profile[0].damping_ratio = 0.03;
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = spec.depth_m = 14.0;
  spec.element_size_m = 0.25;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const double t_end = 0.08;
  const RayleighCoefficients fit = rayleigh_for_damping_ratio(0.03, 5.0, 70.0);
  std::printf("Rayleigh fit: a %.4g 1/s, b %.4g s, worst |zeta/beta - 1| %.2f\n", fit.a_per_s, fit.b_s,
              fit.worst_ratio);
  const LambRun damped = run_lamb(profile, spec, {8.0}, 0.03, t_end, true, true, 5.0, 70.0);
  const Comparison c = compare(damped.times, damped.fe[0], damped.reference[0], damped.reference_dt, t_end);
  std::printf("damped, r = 8 m: peak ratio %.4f, correlation %.4f\n", c.peak_ratio, c.correlation);
  EXPECT_NEAR(c.peak_ratio, 1.0, 0.05);
  EXPECT_GE(c.correlation, 0.98);
  const LambRun undamped = run_lamb(profile, spec, {8.0}, 0.03, t_end, true, false);
  const Comparison u =
      compare(undamped.times, undamped.fe[0], damped.reference[0], damped.reference_dt, t_end);
  std::printf("undamped FE against the damped reference: peak ratio %.4f\n", u.peak_ratio);
  EXPECT_GT(u.peak_ratio, 1.05);
}

TEST(SoilLamb, DiscPulseOnTheHalfSphereMatchesTheHalfspaceReference) {
  // The paper's geometry: a quarter half-sphere of 14 m (box core 5.6 m, shell to the sphere)
  // with the dashpots on its spherical border; the homogeneous case of the box test, same
  // pulse, window and criteria.
  const auto profile = test::homogeneous();
  HemisphereMeshSpec spec;
  spec.radius_m = 14.0;
  spec.element_size_m = 0.25;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const Mesh mesh = hemisphere_mesh(spec, profile);
  const std::vector<double> distances{2.0, 8.0};
  const double t_end = 0.08;
  const LambRun run = run_lamb(profile, mesh, distances, 0.03, t_end);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const Comparison c = compare(run.times, run.fe[j], run.reference[j], run.reference_dt, t_end);
    std::printf("half-sphere, r = %.0f m: peak ratio %.4f, correlation %.4f\n", distances[j], c.peak_ratio,
                c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.05) << "r = " << distances[j];
    EXPECT_GE(c.correlation, 0.98) << "r = " << distances[j];
  }
  // With the infinite elements on the border (implicit, at the same time step): the same wave
  // field (the far field's static stiffness does not disturb this transient).
  const LambRun with_ie = run_lamb(profile, mesh, distances, 0.03, t_end, true, true, 0.0, 0.0, true);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const Comparison c =
        compare(with_ie.times, with_ie.fe[j], with_ie.reference[j], with_ie.reference_dt, t_end);
    std::printf("half-sphere with infinite elements, r = %.0f m: peak ratio %.4f, correlation %.4f\n",
                distances[j], c.peak_ratio, c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.05) << "r = " << distances[j];
    EXPECT_GE(c.correlation, 0.98) << "r = " << distances[j];
  }
  // (That the elements' stiffness is active is shown by SoilStaticFarField, the same code path.)
}

TEST(SoilBoundary, TimeDomainResultsHoldOnDomainsWellBelowThreeRayleighWavelengths) {
  // Frequency-domain models of the soil are usually sized to about 3 Rayleigh wavelengths at the
  // lowest frequency of interest; the paper holds that its time-domain model with absorbing
  // border needs no such rule. Checked by shrinking the quarter half-sphere around the 30 ms
  // pulse (its spectrum's centroid near 20 Hz, λ_R = c_R/f = 11.7 m): the velocity at 2 m over a
  // window of 0.08 s, long enough for every reflection of the smaller domains to pass the
  // receiver, against the halfspace reference. Criteria as for Lamb's problem, down to a radius
  // of 0.6 λ_R (a fifth of the 3 λ_R rule).
  const auto profile = test::homogeneous();
  const double rayleigh_speed = 0.9274 * profile[0].shear_wave_speed_m_per_s();  // ν = 0.3
  const double wavelength = rayleigh_speed / 20.0;
  const double t_end = 0.08;
  for (double radius : {14.0, 10.0, 7.0}) {
    HemisphereMeshSpec spec;
    spec.radius_m = radius;
    spec.element_size_m = 0.25;
    spec.core_half_size_m = 1e9;
    spec.symmetric_x = spec.symmetric_y = true;
    const LambRun run = run_lamb(profile, hemisphere_mesh(spec, profile), {2.0}, 0.03, t_end);
    const Comparison c = compare(run.times, run.fe[0], run.reference[0], run.reference_dt, t_end);
    std::printf("radius %.0f m = %.2f lambda_R: peak ratio %.4f, correlation %.4f\n", radius,
                radius / wavelength, c.peak_ratio, c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.05) << "radius " << radius;
    EXPECT_GE(c.correlation, 0.98) << "radius " << radius;
  }
  // Control: the smallest domain without its dashpots (a free border) fails the criteria.
  HemisphereMeshSpec spec;
  spec.radius_m = 7.0;
  spec.element_size_m = 0.25;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const LambRun free = run_lamb(profile, hemisphere_mesh(spec, profile), {2.0}, 0.03, t_end, false);
  const Comparison c = compare(free.times, free.fe[0], free.reference[0], free.reference_dt, t_end);
  std::printf("radius 7 m, free border: peak ratio %.4f, correlation %.4f\n", c.peak_ratio, c.correlation);
  EXPECT_TRUE(std::abs(c.peak_ratio - 1.0) > 0.05 || c.correlation < 0.98);
}

TEST(SoilLamb, DiscPulseOnThePapersLayeredSiteMatchesOnTheHalfSphere) {
  // The layered case of the box test (2.5 m of E 120 MPa over E 704 MPa, 40 ms pulse, window
  // 0.145 s, receivers 2, 8 and 16 m) on a quarter half-sphere of 21 m with a box core of 11 m:
  // the 16 m receiver lies in the shell, 5 m from the border. Same criteria. Measured: 1.001 /
  // 0.9997, 1.018 / 0.9964, 1.030 / 0.9875 (peak ratio / correlation at 2, 8, 16 m). With the
  // default core of 0.4 R = 8.4 m the 16 m receiver, in the coarser shell, is 15 % high
  // (1.148 / 0.982); on a 25 m sphere (core 10 m) 0.955 / 0.985.
  const auto profile = test::paper_layered();
  HemisphereMeshSpec spec;
  spec.radius_m = 21.0;
  spec.inner_box_half_size_m = 11.0;
  spec.element_size_m = 0.25;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const std::vector<double> distances{2.0, 8.0, 16.0};
  const double t_end = 0.145;
  const LambRun run = run_lamb(profile, hemisphere_mesh(spec, profile), distances, 0.04, t_end);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const Comparison c = compare(run.times, run.fe[j], run.reference[j], run.reference_dt, t_end);
    std::printf("layered half-sphere, r = %.0f m: peak ratio %.4f, correlation %.4f\n", distances[j],
                c.peak_ratio, c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.05) << "r = " << distances[j];
    EXPECT_GE(c.correlation, 0.98) << "r = " << distances[j];
  }
}

TEST(SoilBoundary, ReflectionOfTheHalfSpheresBorderOverAllItsEchoes) {
  // The half-sphere's border, measured like the box's but over a window that every echo of the
  // small domain crosses: the vertical velocity at 4 m on a quarter half-sphere of 8 m against
  // one of 30 m (whose first echo, the P wave, reaches 4 m at 0.12 s), 0.12 s, h = 0.35 m,
  // 30 ms pulse. Measured: −14.8 dB with dashpots, −15.8 dB with the implicit infinite elements
  // too; a free border (the control) +0.5 dB. Bounds: below −12 dB with the dashpots (with and
  // without the infinite elements), above −8 dB free.
  const auto profile = test::homogeneous();
  auto sphere = [&](double radius) {
    HemisphereMeshSpec spec;
    spec.radius_m = radius;
    spec.element_size_m = 0.35;
    spec.core_half_size_m = 1e9;
    spec.symmetric_x = spec.symmetric_y = true;
    return hemisphere_mesh(spec, profile);
  };
  const double t_end = 0.12;
  const Mesh small = sphere(8.0);
  const LambRun large = run_lamb(profile, sphere(30.0), {4.0}, 0.03, t_end, true, false);
  const LambRun dashpots = run_lamb(profile, small, {4.0}, 0.03, t_end, true, false);
  const LambRun with_ie = run_lamb(profile, small, {4.0}, 0.03, t_end, true, false, 0.0, 0.0, true);
  const LambRun free = run_lamb(profile, small, {4.0}, 0.03, t_end, false, false);
  const double dashpots_db = difference_db(dashpots, large, t_end);
  const double ie_db = difference_db(with_ie, large, t_end);
  const double free_db = difference_db(free, large, t_end);
  std::printf(
      "half-sphere reflection at 4 m over 0.12 s: dashpots %.1f dB, with infinite elements %.1f dB, "
      "free border %.1f dB\n",
      dashpots_db, ie_db, free_db);
  EXPECT_LT(dashpots_db, -12.0);
  EXPECT_LT(ie_db, -12.0);
  EXPECT_GT(free_db, -8.0);
}

TEST(SoilLamb, AxisymmetricAnd3dModelsAgreeOnTheSameCase) {
  // The same homogeneous case (0.5 m disc, 30 ms pulse, 0.08 s) in the 3D half-sphere (quarter,
  // R = 14 m, h = 0.25 m) and in the axisymmetric model (14 m square, h = 0.125 m): the vertical
  // velocity at 2 m and 8 m of one against the other, without the halfspace in between. Issue
  // 5's bound: peak within 3 %; correlation >= 0.99. Control: the axisymmetric model of a soil
  // 10 % stiffer misses at 8 m.
  const auto profile = test::homogeneous();
  HemisphereMeshSpec sphere;
  sphere.radius_m = 14.0;
  sphere.element_size_m = 0.25;
  sphere.core_half_size_m = 1e9;
  sphere.symmetric_x = sphere.symmetric_y = true;
  const double t_end = 0.08, pulse = 0.03, dt_force = 2.5e-4;
  const LambRun three_d =
      run_lamb(profile, hemisphere_mesh(sphere, profile), {2.0, 8.0}, pulse, t_end, true, false);
  std::vector<double> force;
  for (double t = 0.0; t <= t_end + 1e-12; t += dt_force)
    force.push_back(t < pulse ? 1e4 * std::pow(std::sin(std::numbers::pi * t / pulse), 2) : 0.0);
  AxisymmetricMeshSpec ring;
  ring.radius_m = ring.depth_m = 14.0;
  ring.element_size_m = 0.125;
  ring.load_radius_m = 0.5;
  auto axisymmetric = [&](const std::vector<SoilLayer>& soil) {
    return axisymmetric_time_response(axisymmetric_model(ring, soil), force, dt_force, {2.0, 8.0}, t_end);
  };
  const AxisymmetricTimeResponse rings = axisymmetric(profile);
  // One against the other on the axisymmetric run's samples (the 3D run linear between its own).
  auto agreement = [&](const AxisymmetricTimeResponse& a, std::size_t j) {
    std::vector<double> sampled;
    for (double t = 0.0; t <= t_end - 1e-3; t += dt_force) {
      std::size_t i = 0;
      while (i + 1 < a.time_s.size() && a.time_s[i + 1] < t) ++i;
      const double w = std::clamp((t - a.time_s[i]) / (a.time_s[i + 1] - a.time_s[i]), 0.0, 1.0);
      sampled.push_back(t < a.time_s.front()
                            ? 0.0
                            : (1.0 - w) * a.velocity_m_per_s[j][i] + w * a.velocity_m_per_s[j][i + 1]);
    }
    return compare(three_d.times, three_d.fe[j], sampled, dt_force, t_end - 1e-3);
  };
  for (std::size_t j = 0; j < 2; ++j) {
    const Comparison c = agreement(rings, j);
    std::printf("3D / axisymmetric at %s m: peak ratio %.4f, correlation %.4f\n", j == 0 ? "2" : "8",
                c.peak_ratio, c.correlation);
    EXPECT_NEAR(c.peak_ratio, 1.0, 0.03);
    EXPECT_GE(c.correlation, 0.99);
  }
  auto stiffer = profile;
  stiffer[0].youngs_modulus_pa *= 1.1;
  const Comparison control = agreement(axisymmetric(stiffer), 1);
  std::printf("3D / axisymmetric of a 10 %% stiffer soil at 8 m: peak ratio %.4f, correlation %.4f\n",
              control.peak_ratio, control.correlation);
  EXPECT_TRUE(std::abs(control.peak_ratio - 1.0) > 0.03 || control.correlation < 0.99);
}

}  // namespace
}  // namespace railvib::soil
