// The static far field: a disc load ramped up and then held on a truncated homogeneous soil.
// With the condensed infinite elements on the truncation faces the surface settles to the
// static halfspace solution (the exact static disc, static_closed_form.hpp) and stays there;
// with dashpots alone (the control) the boundary has no static stiffness and the settlement
// keeps growing.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "railvib/common/errors.hpp"
#include "railvib/halfspace/static_closed_form.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/hemisphere_mesh.hpp"
#include "railvib/soil/infinite_elements.hpp"
#include "railvib/soil/surface.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

struct Settlement {
  double early = 0.0, late = 0.0;  ///< u_z (down) at 2 m at 0.6 s and 1.2 s
  double dt = 0.0;
};

/// How the truncation's static stiffness enters: none (dashpots only), the condensed infinite
/// elements inside K (explicit) or on the boundary DOFs implicitly.
enum class Far { dashpots, explicit_ie, implicit_ie };

Mesh quarter_box() {
  BoxMeshSpec spec;
  spec.half_length_m = spec.half_width_m = spec.depth_m = 12.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  return box_mesh(spec, test::homogeneous());
}

/// `dt_s` = 0: 0.9 of the power-iteration limit of the model.
Settlement held_disc(const Mesh& mesh, Far far, double dt_s = 0.0) {
  const auto profile = test::homogeneous();
  const auto layers = elasticities(profile);
  ElasticOperator k(mesh, layers);
  if (far == Far::explicit_ie)
    k.add_boundary_stiffness(mesh, infinite_element_stiffness(mesh, layers, Eigen::Vector3d::Zero()));
  const double dt = dt_s > 0.0 ? dt_s : 0.9 * critical_time_step_s(k, 100);
  CentralDifference solver(k, lysmer_dashpots(mesh, profile), dt);
  solver.set_fixed_dofs(symmetry_constraints(mesh));
  if (far == Far::implicit_ie)
    solver.set_implicit_boundary_stiffness(mesh,
                                           infinite_element_stiffness(mesh, layers, Eigen::Vector3d::Zero()));
  const SurfaceLocator surface(mesh);
  Footprint disc;
  disc.shape = Footprint::Shape::disc;
  disc.radius_m = 1.0;
  const NodalWeights load = footprint_weights(surface, disc);
  const NodalWeights receiver = *surface.locate(2.0, 0.0);
  const double peak = 1e5, ramp = 0.1;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()));
  Settlement s;
  s.dt = dt;
  auto settlement = [&] {
    double u = 0.0;
    for (std::size_t a = 0; a < 4; ++a)
      u -= receiver.weights[a] * solver.displacement()[3 * receiver.nodes[a] + 2];
    return u / peak;  // per newton, positive down
  };
  while (solver.time_s() < 1.2) {
    const double t = solver.time_s();
    const double fz = -peak * (t < ramp ? std::pow(std::sin(0.5 * std::numbers::pi * t / ramp), 2) : 1.0);
    for (std::size_t i = 0; i < load.nodes.size(); ++i) f[3 * load.nodes[i] + 2] = fz * load.weights[i];
    solver.step(f);
    if (s.early == 0.0 && solver.time_s() >= 0.6) s.early = settlement();
  }
  s.late = settlement();
  return s;
}

TEST(SoilStaticFarField, AHeldLoadSettlesToTheStaticHalfspaceWithInfiniteElements) {
  // A 1 m disc (1e5 N) on a 12 m quarter box of 0.5 m elements, ramped over 0.1 s and held: at
  // 2 m the settlement at 1.2 s is the exact static disc value within 5 % (the bound) and
  // moved by less than 1 % since 0.6 s (no drift). Control: with dashpots alone the settlement
  // is off by more, or still drifting.
  const auto profile = test::homogeneous();
  const double expected =
      halfspace::static_disc_flexibility(profile[0].shear_modulus_pa(), 0.3, 1.0, 2.0, 0.0)(2, 2);
  const Mesh mesh = quarter_box();
  const Settlement with = held_disc(mesh, Far::explicit_ie);
  const Settlement without = held_disc(mesh, Far::dashpots);
  std::printf("static disc at 2 m: %.4e m/N; with IE %.4e (0.6 s) %.4e (1.2 s); dashpots only %.4e %.4e\n",
              expected, with.early, with.late, without.early, without.late);
  EXPECT_NEAR(with.late / expected, 1.0, 0.05);
  EXPECT_LT(std::abs(with.late - with.early), 0.01 * std::abs(with.late));
  EXPECT_TRUE(std::abs(without.late / expected - 1.0) > 0.05 ||
              std::abs(without.late - without.early) > 0.01 * std::abs(without.late));
}

TEST(SoilStaticFarField, ImplicitInfiniteElementsOnTheHalfSphereKeepTheStaticPartAndTheTimeStep) {
  // The paper's geometry: a quarter half-sphere of 12 m (0.5 m elements in the core) with the
  // infinite elements on its spherical border (pole at the centre, the ideal CIN3D8 geometry),
  // the same held disc. Treated implicitly (CentralDifference::set_implicit_boundary_stiffness)
  // they run at the stable step of the dashpot-only model, where inside K they cut it; the
  // settlement at 2 m is the static disc value within 5 % and does not drift (1 %). The same
  // run with the box of the previous test checks the box border too.
  const auto profile = test::homogeneous();
  const double expected =
      halfspace::static_disc_flexibility(profile[0].shear_modulus_pa(), 0.3, 1.0, 2.0, 0.0)(2, 2);
  HemisphereMeshSpec spec;
  spec.radius_m = 12.0;
  spec.element_size_m = 0.5;
  spec.core_half_size_m = 1e9;
  spec.symmetric_x = spec.symmetric_y = true;
  const Mesh sphere = hemisphere_mesh(spec, profile);
  const Settlement implicit_ie = held_disc(sphere, Far::implicit_ie);
  const Settlement explicit_ie = held_disc(sphere, Far::explicit_ie);
  const Settlement dashpots = held_disc(sphere, Far::dashpots);
  const Settlement box = held_disc(quarter_box(), Far::implicit_ie);
  std::printf(
      "half-sphere, static disc at 2 m %.4e m/N: implicit IE %.4e (0.6 s) %.4e (1.2 s), dt %.3g s; "
      "explicit IE %.4e, dt %.3g s; dashpots only %.4e %.4e, dt %.3g s; box with implicit IE %.4e %.4e\n",
      expected, implicit_ie.early, implicit_ie.late, implicit_ie.dt, explicit_ie.late, explicit_ie.dt,
      dashpots.early, dashpots.late, dashpots.dt, box.early, box.late);
  EXPECT_NEAR(implicit_ie.late / expected, 1.0, 0.05);
  EXPECT_LT(std::abs(implicit_ie.late - implicit_ie.early), 0.01 * std::abs(implicit_ie.late));
  // The implicit elements ran at the dashpot model's step; inside K they need a shorter one
  // (control: at the dashpot model's step the explicit run blows up).
  EXPECT_LT(explicit_ie.dt, 0.9 * dashpots.dt);
  EXPECT_THROW((void)held_disc(sphere, Far::explicit_ie, dashpots.dt), NumericalError);
  EXPECT_NEAR(box.late / expected, 1.0, 0.05);
  EXPECT_LT(std::abs(box.late - box.early), 0.01 * std::abs(box.late));
  // Control: without the infinite elements the half-sphere creeps or misses.
  EXPECT_TRUE(std::abs(dashpots.late / expected - 1.0) > 0.05 ||
              std::abs(dashpots.late - dashpots.early) > 0.01 * std::abs(dashpots.late));
}

}  // namespace
}  // namespace railvib::soil
