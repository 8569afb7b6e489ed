// Explicit central differences: exact discrete energy conservation without a boundary, energy
// balance with the Lysmer dashpots (energy leaves), the stability limit from the power
// iteration (stable just below, reported as a NumericalError just above).
#include <omp.h>

#include <cmath>

#include "railvib/common/errors.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/hemisphere_mesh.hpp"
#include "railvib/soil/infinite_elements.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

using railvib::test::is_close;

Mesh small_box(double half, double depth, double h) {
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = half;
  spec.depth_m = depth;
  spec.element_size_m = h;
  spec.core_half_size_m = 1e9;
  return box_mesh(spec, test::homogeneous());
}

/// The node nearest to p.
std::int32_t nearest_node(const Mesh& mesh, const Eigen::Vector3d& p) {
  std::int32_t best = 0;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    if ((mesh.nodes[n] - p).norm() < (mesh.nodes[static_cast<std::size_t>(best)] - p).norm())
      best = static_cast<std::int32_t>(n);
  }
  return best;
}

/// A downward Hann pulse of `peak` N and `duration` s on one node.
Eigen::VectorXd pulse(std::size_t dofs, std::int32_t node, double t, double duration, double peak) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs));
  if (t < duration) f[3 * node + 2] = -peak * std::pow(std::sin(M_PI * t / duration), 2);
  return f;
}

TEST(CentralDifference, WithoutABoundaryTheDiscreteEnergyIsConserved) {
  // A free box kicked by a surface pulse: after the pulse, Eⁿ stays at the work put in to 1e-9
  // relative over 3000 steps at 0.9 Δt_crit (the discrete energy is exact; what remains is
  // rounding).
  const Mesh mesh = small_box(2.0, 2.0, 0.25);
  const ElasticOperator k(mesh, elasticities(test::homogeneous()));
  const double dt = 0.9 * critical_time_step_s(k);
  CentralDifference solver(k, {}, dt);
  const auto node = nearest_node(mesh, Eigen::Vector3d::Zero());
  const double duration = 0.01;
  double energy_after_pulse = 0.0;
  for (int n = 0; n < 3000; ++n) {
    solver.step(pulse(k.dofs(), node, solver.time_s(), duration, 1e4));
    if (solver.time_s() > duration + 2 * dt && energy_after_pulse == 0.0)
      energy_after_pulse = solver.energy_j();
  }
  ASSERT_GT(energy_after_pulse, 0.0);
  EXPECT_TRUE(is_close(solver.energy_j(), energy_after_pulse, 1e-9, 0.0));
  EXPECT_TRUE(is_close(solver.energy_j(), solver.work_j(), 1e-9, 0.0));
  EXPECT_EQ(solver.dissipated_j(), 0.0);
}

TEST(CentralDifference, DashpotsTakeTheEnergyOutAndTheBalanceCloses) {
  // The same pulse with Lysmer dashpots on the sides and bottom: E − E⁰ + D − W = 0 to 1e-9
  // of W at every step, during the pulse too, and once the waves have crossed the box a few times most of the
  // work has left through the dashpots (D > 0.9 W). Control: without dashpots nothing leaves.
  const Mesh mesh = small_box(2.0, 2.0, 0.25);
  const auto profile = test::homogeneous();
  const ElasticOperator k(mesh, elasticities(profile));
  const double dt = 0.9 * critical_time_step_s(k);
  CentralDifference solver(k, lysmer_dashpots(mesh, profile), dt);
  const auto node = nearest_node(mesh, Eigen::Vector3d::Zero());
  double worst_balance = 0.0;
  for (int n = 0; n < 4000; ++n) {
    solver.step(pulse(k.dofs(), node, solver.time_s(), 0.01, 1e4));
    worst_balance = std::max(worst_balance, std::abs(solver.energy_j() - solver.initial_energy_j() +
                                                     solver.dissipated_j() - solver.work_j()));
  }
  EXPECT_LT(worst_balance, 1e-9 * solver.work_j());
  EXPECT_GT(solver.dissipated_j(), 0.9 * solver.work_j()) << "after " << solver.time_s() << " s";
}

TEST(CentralDifference, StableBelowThePowerIterationLimitAndReportedAbove) {
  // 0.95 Δt_crit runs 5000 steps with bounded energy; 1.05 Δt_crit grows the highest mode by
  // orders of magnitude and ends in a NumericalError that names the time step.
  const Mesh mesh = small_box(1.0, 1.0, 0.25);
  const ElasticOperator k(mesh, elasticities(test::homogeneous()));
  const double dt_crit = critical_time_step_s(k);
  // A rough estimate for comparison: h / c_P of the 0.25 m cubes (c_P = 473.7 m/s) is 5.3e-4 s;
  // the hex8 limit with lumped mass is of that order.
  EXPECT_GT(dt_crit, 0.2 * 0.25 / 473.7);
  EXPECT_LT(dt_crit, 2.0 * 0.25 / 473.7);
  Eigen::VectorXd u0 =
      Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(k.dofs()), 0.0, 1.0).array().sin() * 1e-6;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()));
  CentralDifference stable(k, {}, 0.95 * dt_crit);
  stable.set_state(u0, zero);
  for (int n = 0; n < 5000; ++n) stable.step(zero);
  const double e0 = 0.5 * u0.dot([&] {
    Eigen::VectorXd f;
    k.apply(u0, f);
    return f;
  }());
  EXPECT_LT(std::abs(stable.energy_j()), 2.0 * e0);
  CentralDifference unstable(k, {}, 1.05 * dt_crit);
  unstable.set_state(u0, zero);
  try {
    for (int n = 0; n < 5000; ++n) unstable.step(zero);
    ADD_FAILURE() << "no instability reported";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("time step"), std::string::npos) << e.what();
  }
}

TEST(CentralDifference, ResultsDoNotDependOnTheThreadCount) {
  // The element colouring makes every nodal sum run in the same order whatever the thread
  // count, and the nodal updates are elementwise: 1 and 2 threads give the same bits, on a
  // graded two-layer half-sphere (many distinct shapes) with Rayleigh damping, dashpots,
  // symmetry rollers and the implicit infinite elements, 60 steps of a pulse.
  const auto profile = test::paper_layered();
  HemisphereMeshSpec spec;
  spec.radius_m = 8.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 1.0;
  spec.grading_ratio = 1.2;
  spec.symmetric_y = true;
  const Mesh mesh = hemisphere_mesh(spec, profile);
  const auto layers = elasticities(profile);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    const ElasticOperator k(mesh, layers);
    const double dt = 0.9 * critical_time_step_s(k, 50);
    CentralDifference solver(k, lysmer_dashpots(mesh, profile), dt);
    solver.set_fixed_dofs(symmetry_constraints(mesh));
    solver.set_rayleigh_damping(k.layer_weighted_mass({5.0, 5.0}), {1e-4, 1e-4});
    solver.set_implicit_boundary_stiffness(mesh,
                                           infinite_element_stiffness(mesh, layers, Eigen::Vector3d::Zero()));
    const std::int32_t node = nearest_node(mesh, Eigen::Vector3d::Zero());
    for (int n = 0; n < 60; ++n) solver.step(pulse(k.dofs(), node, solver.time_s(), 20 * dt, 1e4));
    return std::pair(solver.displacement(), dt);
  };
  const int previous = omp_get_max_threads();
  const auto [one, dt_one] = run(1);
  const auto [two, dt_two] = run(2);
  omp_set_num_threads(previous);
  EXPECT_EQ(dt_one, dt_two);
  EXPECT_GT(one.norm(), 0.0);
  EXPECT_EQ((one - two).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace railvib::soil
