// The static far field of the axisymmetric model: a 1 m disc (1 N) on the homogeneous soil (E 250
// MPa, ν 0.3) in a square of R = D = 12 m with the mapped infinite elements on its border (outer
// nodes tied to the 1/r decay, tied_axisymmetric_infinite_element; the condensed variant for
// comparison), against the exact static disc of the halfspace module
// (static_closed_form.hpp), statically and in the time domain, with the controls that must fail: a
// fixed border, a misplaced pole (a wrong mapping, Jacobian and decay law), dashpots only.
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>

#include "railvib/halfspace/static_closed_form.hpp"
#include "railvib/soil/axisymmetric.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

constexpr double kSize = 12.0, kElement = 0.25, kDiscRadius = 1.0;
const std::vector<double> kReceivers{0.0, 2.0, 8.0};  ///< surface distances [m]

AxisymmetricMeshSpec disc_spec(bool infinite_elements) {
  AxisymmetricMeshSpec spec;
  spec.radius_m = spec.depth_m = kSize;
  spec.element_size_m = kElement;
  spec.load_radius_m = kDiscRadius;
  spec.infinite_elements = infinite_elements;
  return spec;
}

/// u_z of the exact static disc at kReceivers [m per newton, down].
std::vector<double> exact_static() {
  const SoilLayer soil = test::homogeneous()[0];
  std::vector<double> u;
  for (double r : kReceivers)
    u.push_back(halfspace::static_disc_flexibility(soil.shear_modulus_pa(), soil.poisson_ratio, kDiscRadius,
                                                   r, 0.0)(2, 2));
  return u;
}

std::vector<double> ratios(const std::vector<double>& u) {
  const std::vector<double> exact = exact_static();
  std::vector<double> out;
  for (std::size_t j = 0; j < u.size(); ++j) out.push_back(u[j] / exact[j]);
  return out;
}

using EdgeStiffness = std::function<Eigen::Matrix4d(const Eigen::Vector2d&, const Eigen::Vector2d&)>;

/// The model without infinite elements, plus `edge_stiffness` on every border edge (test-side
/// assembly, for the wrong mappings of the controls).
AxisymmetricModel with_border_stiffness(const EdgeStiffness& edge_stiffness) {
  AxisymmetricModel model = axisymmetric_model(disc_spec(false), test::homogeneous());
  const auto dofs = model.mass_kg_per_rad.size();
  std::vector<Eigen::Triplet<double>> triplets;
  for (const AxisymmetricEdge& edge : model.mesh.absorbing_edges) {
    const Eigen::Matrix4d kb = edge_stiffness(model.mesh.nodes[static_cast<std::size_t>(edge.nodes[0])],
                                              model.mesh.nodes[static_cast<std::size_t>(edge.nodes[1])]);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j)
            triplets.emplace_back(2 * edge.nodes[static_cast<std::size_t>(a)] + i,
                                  2 * edge.nodes[static_cast<std::size_t>(b)] + j, kb(2 * a + i, 2 * b + j));
  }
  Eigen::SparseMatrix<double> k(dofs, dofs);
  k.setFromTriplets(triplets.begin(), triplets.end());
  model.stiffness_per_layer[0] += k;
  return model;
}

/// The static u_z at kReceivers with the uncondensed infinite elements assembled conformingly:
/// each border node's outer node is one node (two DOFs, u_r held on the axis) shared by the two
/// elements of its ray, as in an ordinary FE/IE mesh.
std::vector<double> shared_outer_nodes_static(const AxisymmetricModel& model) {
  const Elasticity soil = elasticities(test::homogeneous())[0];
  const auto& nodes = model.mesh.nodes;
  std::map<std::int32_t, Eigen::Index> outer;  // border node -> its outer node
  auto count = static_cast<Eigen::Index>(nodes.size());
  for (const AxisymmetricEdge& edge : model.mesh.absorbing_edges)
    for (std::int32_t n : edge.nodes)
      if (!outer.contains(n)) outer[n] = count++;
  const Eigen::Index dofs = 2 * count;
  std::vector<Eigen::Triplet<double>> triplets;
  const Eigen::SparseMatrix<double>& fe = model.stiffness_per_layer[0];
  for (Eigen::Index c = 0; c < fe.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(fe, c); it; ++it)
      triplets.emplace_back(it.row(), it.col(), it.value());
  for (const AxisymmetricEdge& edge : model.mesh.absorbing_edges) {
    const Eigen::Matrix<double, 8, 8> k = detail::axisymmetric_infinite_element(
        nodes[static_cast<std::size_t>(edge.nodes[0])], nodes[static_cast<std::size_t>(edge.nodes[1])],
        Eigen::Vector2d::Zero(), soil, {});
    const std::array<Eigen::Index, 4> id{edge.nodes[0], edge.nodes[1], outer[edge.nodes[0]],
                                         outer[edge.nodes[1]]};
    for (std::size_t a = 0; a < 4; ++a)
      for (std::size_t b = 0; b < 4; ++b)
        for (Eigen::Index i = 0; i < 2; ++i)
          for (Eigen::Index j = 0; j < 2; ++j)
            triplets.emplace_back(
                2 * id[a] + i, 2 * id[b] + j,
                k(2 * static_cast<Eigen::Index>(a) + i, 2 * static_cast<Eigen::Index>(b) + j));
  }
  std::vector<Eigen::Index> fixed = model.fixed_dofs;
  for (const auto& [n, o] : outer)
    if (nodes[static_cast<std::size_t>(n)].x() == 0.0) fixed.push_back(2 * o);
  Eigen::SparseMatrix<double> k(dofs, dofs);
  k.setFromTriplets(triplets.begin(), triplets.end());
  std::vector<char> held(static_cast<std::size_t>(dofs), 0);
  for (Eigen::Index d : fixed) held[static_cast<std::size_t>(d)] = 1;
  k.prune([&](Eigen::Index row, Eigen::Index col, const double&) {
    return !held[static_cast<std::size_t>(row)] && !held[static_cast<std::size_t>(col)];
  });
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs);
  f.head(model.load_n_per_rad.size()) = model.load_n_per_rad;
  for (Eigen::Index d : fixed) {
    k.coeffRef(d, d) = 1.0;
    f[d] = 0.0;
  }
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(k);
  EXPECT_EQ(llt.info(), Eigen::Success);
  const Eigen::VectorXd u = llt.solve(f);
  std::vector<double> out;
  for (double r : kReceivers) {
    for (std::int32_t n : model.mesh.surface_nodes) {
      if (std::abs(nodes[static_cast<std::size_t>(n)].x() - r) < 1e-9) out.push_back(-u[2 * n + 1]);
    }
  }
  EXPECT_EQ(out.size(), kReceivers.size());
  return out;
}

TEST(AxisymmetricStatic, InfiniteElementsGiveTheStaticHalfspaceDisc) {
  // u_z at the centre, 2 m and 8 m of the disc, K u = F with the model's infinite elements (outer
  // nodes tied to the 1/r decay, 2 × 2 Gauss, pole at the load centre) on r = R and z = −D.
  // Measured FE / exact: 1.0042, 0.9995, 0.9994 (0.03 s): what remains is the finite elements'
  // error (the same as with the elements assembled conformingly, next test); at the centre, where
  // the uniform pressure ends at a grid line, 1.0042 at h = 0.25 m and 1.0016 at 0.125 m. The
  // statically condensed elements leave +0.3 % at 2 m and +2.4 % at 8 m (printed; docs/theory.md).
  // Bounds: 1 % at the centre, 0.2 % at 2 m and 8 m (four times the measured).
  // Controls, which must miss: (a) a fixed border (u = 0 on r = R and z = −D), measured 0.943,
  // 0.765, 0.171; (b) a wrong Jacobian of the mapping: the pole misplaced to (0, −D/2), so that
  // the rays and their decay u ~ 1/|x − x_O| are about the wrong point, measured below.
  constexpr double kNear = 0.01, kFar = 2e-3;
  const auto profile = test::homogeneous();
  const auto with_ie = ratios(
      axisymmetric_static_vertical_displacement(axisymmetric_model(disc_spec(true), profile), kReceivers));
  AxisymmetricModel fixed = axisymmetric_model(disc_spec(false), profile);
  for (std::size_t n = 0; n < fixed.mesh.nodes.size(); ++n) {
    const Eigen::Vector2d& x = fixed.mesh.nodes[n];
    if (x.x() < kSize - 1e-9 && x.y() > -kSize + 1e-9) continue;
    if (x.x() > 0.0) fixed.fixed_dofs.push_back(static_cast<Eigen::Index>(2 * n));
    fixed.fixed_dofs.push_back(static_cast<Eigen::Index>(2 * n + 1));
  }
  const auto fixed_border = ratios(axisymmetric_static_vertical_displacement(fixed, kReceivers));
  const Elasticity soil = elasticities(profile)[0];
  const auto misplaced_pole = ratios(axisymmetric_static_vertical_displacement(
      with_border_stiffness([&](const Eigen::Vector2d& x0, const Eigen::Vector2d& x1) {
        return tied_axisymmetric_infinite_element(x0, x1, Eigen::Vector2d(0.0, -0.5 * kSize), soil);
      }),
      kReceivers));
  const auto condensed = ratios(axisymmetric_static_vertical_displacement(
      with_border_stiffness([&](const Eigen::Vector2d& x0, const Eigen::Vector2d& x1) {
        return condensed_axisymmetric_infinite_element(x0, x1, Eigen::Vector2d::Zero(), soil);
      }),
      kReceivers));
  std::printf("static disc, condensed infinite elements: %.4f %.4f %.4f\n", condensed[0], condensed[1],
              condensed[2]);
  std::printf(
      "static disc, u_z FE / exact at 0, 2, 8 m: infinite elements %.4f %.4f %.4f; fixed border %.4f %.4f "
      "%.4f; "
      "pole at (0, -D/2) %.4f %.4f %.4f\n",
      with_ie[0], with_ie[1], with_ie[2], fixed_border[0], fixed_border[1], fixed_border[2],
      misplaced_pole[0], misplaced_pole[1], misplaced_pole[2]);
  EXPECT_NEAR(with_ie[0], 1.0, kNear);
  EXPECT_NEAR(with_ie[1], 1.0, kFar);
  EXPECT_NEAR(with_ie[2], 1.0, kFar);
  EXPECT_GT(std::abs(fixed_border[1] - 1.0), 10.0 * kNear);
  EXPECT_GT(std::abs(fixed_border[2] - 1.0), 10.0 * kFar);
  EXPECT_GT(std::abs(misplaced_pole[1] - 1.0), kNear);
  EXPECT_GT(std::abs(misplaced_pole[2] - 1.0), kFar);
}

TEST(AxisymmetricStatic, TheElementIsExactWhenItsOuterNodesAreShared) {
  // The same elements uncondensed, their outer nodes shared along each ray (a conforming FE/IE
  // mesh with 2 × 97 extra DOFs): the element itself is right, and the 2.4 % at 8 m of the
  // previous test is the per-element condensation's. Measured 1.0042, 0.9995, 0.9998 (centre,
  // 2 m, 8 m), the same on a 24 m square (1.0042, 0.9995, 0.9999): the infinite elements hold the
  // exact far field and what remains is the finite elements' error. Likewise conforming, and as
  // cheap as K_b (4 × 4 per edge, no extra DOFs): tying the outer nodes to the 1/r decay,
  // u_{i+2} = u_i/2, i.e. K_b = Tᵀ K T with T = [I; I/2]: measured 1.0042, 0.9995, 0.9994.
  // Bounds: 0.2 % at 2 and 8 m (four times the largest measured), 1 % at the centre (as above).
  constexpr double kTight = 2e-3, kNear = 0.01;
  const AxisymmetricModel plain = axisymmetric_model(disc_spec(false), test::homogeneous());
  const auto shared = ratios(shared_outer_nodes_static(plain));
  const Elasticity soil = elasticities(test::homogeneous())[0];
  const auto tied = ratios(axisymmetric_static_vertical_displacement(
      with_border_stiffness([&](const Eigen::Vector2d& x0, const Eigen::Vector2d& x1) {
        Eigen::Matrix<double, 8, 4> t;
        t << Eigen::Matrix4d::Identity(), 0.5 * Eigen::Matrix4d::Identity();
        return Eigen::Matrix4d(
            t.transpose() * detail::axisymmetric_infinite_element(x0, x1, Eigen::Vector2d::Zero(), soil, {}) *
            t);
      }),
      kReceivers));
  std::printf(
      "static disc, u_z FE / exact at 0, 2, 8 m: shared outer nodes %.4f %.4f %.4f; tied 1/r %.4f %.4f "
      "%.4f\n",
      shared[0], shared[1], shared[2], tied[0], tied[1], tied[2]);
  for (const auto& u : {shared, tied}) {
    EXPECT_NEAR(u[0], 1.0, kNear);
    EXPECT_NEAR(u[1], 1.0, kTight);
    EXPECT_NEAR(u[2], 1.0, kTight);
  }
}

TEST(AxisymmetricStatic, AHeldLoadSettlesWithInfiniteElementsAndCreepsWithDashpotsOnly) {
  // The same disc in axisymmetric_time_response: 1 N ramped in over 0.1 s (sin²) and held to 1.2
  // s, u_z at 2 m by summing the velocity (u^{n+1} = uⁿ + Δt v^{n+½}, exact). With the infinite
  // elements (their K_b implicit on the border DOFs, so Δt is the finite elements' 3.09e-4 s; in
  // K explicitly it was 3.0e-5 s) the settlement is the static solve's 0.99947 of the exact disc
  // (measured 0.99873 at 0.6 s and 0.99947 at 1.2 s) and does not drift; bounds 0.1 % of the
  // static value for both (the dashpots damp the transient below that by 0.6 s).
  // Control: with dashpots only the surface keeps sinking (2.30 at 0.6 s, 3.80 at 1.2 s).
  constexpr double kSettled = 1e-3;
  const auto profile = test::homogeneous();
  const double ramp = 0.1, end = 1.2, dt_force = 1e-3;
  std::vector<double> force;
  for (double t = 0.0; t <= end + 0.05; t += dt_force)
    force.push_back(t < ramp ? std::pow(std::sin(0.5 * std::numbers::pi * t / ramp), 2) : 1.0);
  struct Settlement {
    double early = 0.0, late = 0.0, dt = 0.0;
  };
  auto settle = [&](bool infinite_elements) {
    const AxisymmetricTimeResponse run = axisymmetric_time_response(
        axisymmetric_model(disc_spec(infinite_elements), profile), force, dt_force, {2.0}, end);
    Settlement s;
    s.dt = run.time_step_s;
    for (std::size_t i = 0; i < run.time_s.size(); ++i) {
      s.late -= run.velocity_m_per_s[0][i] * run.time_step_s;  // z up: settlement down
      if (s.early == 0.0 && run.time_s[i] >= 0.6) s.early = s.late;
    }
    return s;
  };
  const double exact = exact_static()[1];
  const double statics =
      axisymmetric_static_vertical_displacement(axisymmetric_model(disc_spec(true), profile), {2.0})[0];
  const Settlement with = settle(true), without = settle(false);
  std::printf(
      "held disc, u_z at 2 m / exact static: infinite elements %.5f (0.6 s) %.5f (1.2 s), dt %.3g s; static "
      "solve "
      "%.5f; dashpots only %.4f %.4f, dt %.3g s\n",
      with.early / exact, with.late / exact, with.dt, statics / exact, without.early / exact,
      without.late / exact, without.dt);
  EXPECT_TRUE(railvib::test::is_close(with.late, statics, kSettled, 0.0));
  EXPECT_TRUE(railvib::test::is_close(with.early, with.late, kSettled, 0.0));
  EXPECT_GT(without.late - without.early, 0.1 * without.late);
  // The implicit border does not lower the step.
  EXPECT_NEAR(with.dt, without.dt, 1e-3 * without.dt);
}

}  // namespace
}  // namespace railvib::soil

namespace railvib::soil {
namespace {

TEST(AxisymmetricStatic, TheImplicitBorderMatchesTheExplicitOneAtItsSmallStep) {
  // The infinite elements' K_b on the border DOFs implicitly (the model's default, Δt of the
  // finite elements) against K_b inside K explicitly (Δt cut about tenfold by the power
  // iteration): a 20 ms Hann pulse on the 0.5 m disc, an 8 m square with infinite elements and
  // dashpots, u_z velocity at 2 and 6 m over 0.12 s, echoes included. The implicit scheme is
  // first order in its treatment of K_b, so they differ by O(Δt): measured peak ratio 1.0004 and
  // 0.9984, correlation 0.99928 and 0.99918 (Δt 3.1e-4 against 3.6e-5 s); bounds 2 % in peak and
  // 0.995 in correlation.
  const auto profile = test::homogeneous();
  AxisymmetricMeshSpec spec;
  spec.radius_m = spec.depth_m = 8.0;
  spec.element_size_m = 0.25;
  spec.load_radius_m = 0.5;
  spec.infinite_elements = true;
  const AxisymmetricModel implicit_model = axisymmetric_model(spec, profile);
  AxisymmetricModel explicit_model = implicit_model;
  explicit_model.infinite_element_stiffness = Eigen::SparseMatrix<double>();  // K_b stays in K
  const double pulse = 0.02, dt_force = 2.5e-4, end = 0.12;
  std::vector<double> force;
  for (double t = 0.0; t <= end + 1e-12; t += dt_force)
    force.push_back(t < pulse ? std::pow(std::sin(std::numbers::pi * t / pulse), 2) : 0.0);
  const auto a = axisymmetric_time_response(implicit_model, force, dt_force, {2.0, 6.0}, end);
  const auto b = axisymmetric_time_response(explicit_model, force, dt_force, {2.0, 6.0}, end);
  EXPECT_GT(a.time_step_s, 5.0 * b.time_step_s);
  for (std::size_t j = 0; j < 2; ++j) {
    // b on a's time grid (linear).
    double ab = 0.0, aa = 0.0, bb = 0.0, peak_a = 0.0, peak_b = 0.0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < a.time_s.size(); ++i) {
      const double t = a.time_s[i];
      while (k + 2 < b.time_s.size() && b.time_s[k + 1] < t) ++k;
      const double w = std::clamp((t - b.time_s[k]) / (b.time_s[k + 1] - b.time_s[k]), 0.0, 1.0);
      const double vb = (1.0 - w) * b.velocity_m_per_s[j][k] + w * b.velocity_m_per_s[j][k + 1];
      const double va = a.velocity_m_per_s[j][i];
      ab += va * vb;
      aa += va * va;
      bb += vb * vb;
      peak_a = std::max(peak_a, std::abs(va));
      peak_b = std::max(peak_b, std::abs(vb));
    }
    const double correlation = ab / std::sqrt(aa * bb);
    std::printf("receiver %zu: implicit / explicit border peak %.4f, correlation %.5f (dt %.3g / %.3g s)\n",
                j, peak_a / peak_b, correlation, a.time_step_s, b.time_step_s);
    EXPECT_NEAR(peak_a / peak_b, 1.0, 0.02);
    EXPECT_GT(correlation, 0.995);
  }
}

}  // namespace
}  // namespace railvib::soil
