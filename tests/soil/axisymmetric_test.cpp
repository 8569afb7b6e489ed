// The axisymmetric ring element and model: rigid vertical motion is force-free, a uniform
// radial expansion is not (hoop strain), the constant-strain patch passes on a distorted mesh,
// the ring volumes add up to the annulus, and the disc load totals 1 N over the ring.
#include "railvib/soil/axisymmetric.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "railvib/common/errors.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

const Elasticity kSoil = elasticities(test::homogeneous()).front();

TEST(AxisymmetricElement, VerticalTranslationIsFreeAndRadialExpansionIsNot) {
  const std::array<Eigen::Vector2d, 4> x{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(1.5, -1.0),
                                         Eigen::Vector2d(1.6, -0.4), Eigen::Vector2d(1.1, -0.5)};
  const AxisymmetricStiffness k = axisymmetric_quad4_stiffness(x, kSoil);
  Eigen::Matrix<double, 8, 1> uz, ur;
  for (int a = 0; a < 4; ++a) {
    uz.segment<2>(2 * a) << 0.0, 1e-3;
    ur.segment<2>(2 * a) << 1e-3, 0.0;
  }
  EXPECT_LT((k * uz).norm(), 1e-9 * k.norm() * 1e-3);
  // u_r = const strains the hoop (ε_θθ = u_r/r): the control of the hoop term.
  EXPECT_GT((k * ur).norm(), 1e-3 * k.norm() * 1e-3);
  EXPECT_LT((k - k.transpose()).cwiseAbs().maxCoeff(), 1e-12 * k.cwiseAbs().maxCoeff());
}

TEST(AxisymmetricElement, RingVolumesAddUpToTheAnnulus) {
  // ∫ r dA over the element [1, 2] × [−1, 0] is (2² − 1²)/2 = 1.5 m³ per radian.
  const std::array<Eigen::Vector2d, 4> x{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(2.0, -1.0),
                                         Eigen::Vector2d(2.0, 0.0), Eigen::Vector2d(1.0, 0.0)};
  const auto v = axisymmetric_quad4_ring_volumes(x);
  EXPECT_NEAR(v[0] + v[1] + v[2] + v[3], 1.5, 1e-12);
  EXPECT_GT(v[1], v[0]);  // the outer nodes carry more of the ring
}

TEST(AxisymmetricModel, UniformStrainPatchHasNoInteriorForcesAndTheLoadTotalsOneNewton) {
  // u_r = a r, u_z = b z (ε_rr = ε_θθ = a, ε_zz = b: uniform stress, div σ = 0 in cylindrical
  // coordinates): every node away from the border (and off the axis) is in equilibrium; the
  // integrands are polynomials that 2 × 2 Gauss integrates exactly on rectangles.
  AxisymmetricMeshSpec spec;
  spec.radius_m = 3.0;
  spec.depth_m = 2.0;
  spec.element_size_m = 0.25;
  spec.load_radius_m = 0.5;
  const auto profile = test::paper_layered();
  const AxisymmetricModel model = axisymmetric_model(spec, profile);
  Eigen::SparseMatrix<double> k = model.stiffness_per_layer[0];
  for (std::size_t l = 1; l < model.stiffness_per_layer.size(); ++l) k += model.stiffness_per_layer[l];
  const auto& nodes = model.mesh.nodes;
  Eigen::VectorXd u(static_cast<Eigen::Index>(2 * nodes.size()));
  for (std::size_t n = 0; n < nodes.size(); ++n)
    u.segment<2>(static_cast<Eigen::Index>(2 * n)) << 1e-4 * nodes[n].x(), -2e-4 * nodes[n].y();
  const Eigen::VectorXd f = k * u;
  double worst = 0.0, scale = 0.0;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Eigen::Vector2d& x = nodes[n];
    scale = std::max(scale, f.segment<2>(static_cast<Eigen::Index>(2 * n)).norm());
    // Interior: not on r = 0, r = R, z = 0, z = −D. (The layer interface at 2.5 m is below D.)
    if (x.x() > 1e-9 && x.x() < 3.0 - 1e-9 && x.y() < -1e-9 && x.y() > -2.0 + 1e-9)
      worst = std::max(worst, f.segment<2>(static_cast<Eigen::Index>(2 * n)).norm());
  }
  EXPECT_LT(worst, 1e-9 * scale);
  // Control: the same field with the hoop term missing would not balance; here, a field with
  // u_r = a r² (non-uniform strain) leaves interior forces.
  for (std::size_t n = 0; n < nodes.size(); ++n)
    u[static_cast<Eigen::Index>(2 * n)] = 1e-4 * nodes[n].x() * nodes[n].x();
  const Eigen::VectorXd g = k * u;
  double unbalanced = 0.0;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Eigen::Vector2d& x = nodes[n];
    if (x.x() > 1e-9 && x.x() < 3.0 - 1e-9 && x.y() < -1e-9 && x.y() > -2.0 + 1e-9)
      unbalanced = std::max(unbalanced, g.segment<2>(static_cast<Eigen::Index>(2 * n)).norm());
  }
  EXPECT_GT(unbalanced, 1e-6 * scale);
  // The disc load: 2π Σ F = −1 N (downward, z up).
  EXPECT_NEAR(2.0 * std::numbers::pi * model.load_n_per_rad.sum(), -1.0, 1e-12);
  // The mass: 2π Σ m = ρ π R² D over the u_z DOFs.
  double mass = 0.0;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    mass += model.mass_kg_per_rad[static_cast<Eigen::Index>(2 * n + 1)];
  EXPECT_NEAR(2.0 * std::numbers::pi * mass / (1600.0 * std::numbers::pi * 9.0 * 2.0), 1.0, 1e-12);
}

TEST(AxisymmetricModel, AMatchedLayerWithoutStretchingIsThePlainExtension) {
  // σ₀ = 0 (R₀ = 1) turns the matched layer into ordinary soil: a 6 m domain with a 2 m layer
  // must answer as the plain 8 m domain on the same nodes; with stretching (R₀ = 1e-4) it must
  // not (the control).
  const auto profile = test::homogeneous();
  AxisymmetricMeshSpec plain;
  plain.radius_m = plain.depth_m = 8.0;
  plain.element_size_m = 0.25;
  AxisymmetricMeshSpec layered = plain;
  layered.radius_m = layered.depth_m = 6.0;
  layered.pml_thickness_m = 2.0;
  layered.pml_reflection = 1.0;
  const double omega = 2.0 * std::numbers::pi * 40.0;
  const auto a = axisymmetric_vertical_flexibility(axisymmetric_model(plain, profile), profile, omega, {3.0});
  const auto b =
      axisymmetric_vertical_flexibility(axisymmetric_model(layered, profile), profile, omega, {3.0});
  EXPECT_LT(std::abs(a[0] - b[0]), 1e-10 * std::abs(a[0]));
  layered.pml_reflection = 1e-4;
  const auto c =
      axisymmetric_vertical_flexibility(axisymmetric_model(layered, profile), profile, omega, {3.0});
  EXPECT_GT(std::abs(a[0] - c[0]), 1e-3 * std::abs(a[0]));
}

// --- The ring-shaped mapped infinite element -------------------------------------------------

/// A border edge on r = R (12 m, the top one: 0 to −0.25 m), one on z = −D (r from 3 to 3.25 m)
/// and the one on the axis (r from 0 to 0.25 m), pole at the load centre.
const Eigen::Vector2d kPole = Eigen::Vector2d::Zero();
const std::array<Eigen::Vector2d, 2> kSide{Eigen::Vector2d(12.0, 0.0), Eigen::Vector2d(12.0, -0.25)};
const std::array<Eigen::Vector2d, 2> kBottom{Eigen::Vector2d(3.0, -12.0), Eigen::Vector2d(3.25, -12.0)};
const std::array<Eigen::Vector2d, 2> kAxis{Eigen::Vector2d(0.0, -12.0), Eigen::Vector2d(0.25, -12.0)};

Eigen::Matrix4d condensed(const std::array<Eigen::Vector2d, 2>& edge) {
  return condensed_axisymmetric_infinite_element(edge[0], edge[1], kPole, kSoil);
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

TEST(AxisymmetricInfiniteElement, IsSymmetricPositiveDefiniteAndResistsAVerticalTranslation) {
  // K_b = K_ii − K_io K_oo⁻¹ K_oi is symmetric (to rounding: 1e-12 of its largest entry) and
  // positive definite: the element's displacements decay like 1/ρ and 1/ρ², so no nonzero
  // interface motion is strain-free, not even the rigid vertical translation, which the ring
  // element carries for free (the first test) and the infinite element must resist (u → 0 at
  // infinity: it is what makes the static problem regular). Measured eigenvalues on the side
  // edge: 6.1e3, 3.9e7, 5.7e7, 8.8e10 N/m per radian. The smallest is the vertical motion, across
  // the rays: alone, the thin wedge (0.25 m at 12 m) bends like a cantilever (its outer nodes are
  // its own) and resists it with e_zᵀ K_b e_z = 2.1e4, where along the rays (the bottom edge) it
  // is 1.6e7. Bounds: above rounding (1e-12 and 1e-10 of the largest eigenvalue).
  for (const auto& edge : {kSide, kBottom}) {
    const Eigen::Matrix4d k = condensed(edge);
    EXPECT_LT((k - k.transpose()).cwiseAbs().maxCoeff(), 1e-12 * k.cwiseAbs().maxCoeff());
    const Eigen::Vector4d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(k).eigenvalues();
    EXPECT_GT(eigenvalues.minCoeff(), 1e-12 * eigenvalues.maxCoeff()) << eigenvalues.transpose();
    const Eigen::Vector4d vertical(0.0, 1.0, 0.0, 1.0);
    EXPECT_GT(vertical.dot(k * vertical), 1e-10 * eigenvalues.maxCoeff());
    // Swapping the two nodes permutes K_b.
    Eigen::Matrix4d swap = Eigen::Matrix4d::Zero();
    swap.block<2, 2>(0, 2).setIdentity();
    swap.block<2, 2>(2, 0).setIdentity();
    const Eigen::Matrix4d swapped = condensed_axisymmetric_infinite_element(edge[1], edge[0], kPole, kSoil);
    EXPECT_LT(relative_difference(swapped, swap * k * swap), 1e-11);  // rounding (1.6e-12 with FMA)
  }
}

TEST(AxisymmetricInfiniteElement, OnTheAxisTheRadialDofIsLeftOut) {
  // The edge from the axis: the interface node (0, −12) and its outer node (0, −24) hold u_r = 0,
  // so K_b has a zero row and column for u_r0 and is positive definite on the other three DOFs.
  const Eigen::Matrix4d k = condensed(kAxis);
  EXPECT_EQ(k.row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(k.col(0).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::Matrix3d rest = k.bottomRightCorner<3, 3>();
  EXPECT_LT((rest - rest.transpose()).cwiseAbs().maxCoeff(), 1e-12 * rest.cwiseAbs().maxCoeff());
  const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(rest).eigenvalues();
  EXPECT_GT(eigenvalues.minCoeff(), 1e-6 * eigenvalues.maxCoeff()) << eigenvalues.transpose();
  for (double value : k.reshaped()) EXPECT_TRUE(std::isfinite(value));
}

TEST(AxisymmetricInfiniteElement, TwoGaussPointsAlongTheRaysAreExact) {
  // Along ζ the integrand Bᵀ D B r |det J| is a quadratic polynomial (with σ = (1 − ζ)/2 every
  // strain is σ² (a + b σ), r = r̄/σ and |det J| ∝ σ⁻³: axisymmetric.cpp derives it), so 2 Gauss
  // points integrate it exactly and 8 give the same to rounding (1e-12, measured ~1e-15);
  // 1 point does not (control: > 1e-3). Along ξ 2 points are exact on r = R (the hoop–hoop term
  // L_i L_j/r̄ has r̄ constant) and on the axis edge (its singular terms belong to the dropped
  // u_r0); on the bottom edge r ∈ [3, 3.25] m that term is rational and 2 points are off by a
  // small, measured amount (the same rule as the ring elements beside it).
  using detail::AxisymmetricInfiniteElementRule;
  auto full = [](const std::array<Eigen::Vector2d, 2>& edge, int xi_points, int zeta_points) {
    return detail::axisymmetric_infinite_element(
        edge[0], edge[1], kPole, kSoil, AxisymmetricInfiniteElementRule{xi_points, zeta_points, 1.0});
  };
  auto condensed_with = [](const std::array<Eigen::Vector2d, 2>& edge, int xi_points, int zeta_points) {
    return detail::condensed_axisymmetric_infinite_element(
        edge[0], edge[1], kPole, kSoil, AxisymmetricInfiniteElementRule{xi_points, zeta_points, 1.0});
  };
  for (const auto& edge : {kSide, kBottom}) {
    EXPECT_LT(relative_difference(full(edge, 2, 2), full(edge, 2, 8)), 1e-12);
    EXPECT_GT(relative_difference(full(edge, 2, 1), full(edge, 2, 8)), 1e-3);
  }
  EXPECT_LT(relative_difference(full(kSide, 2, 2), full(kSide, 8, 8)), 1e-12);
  EXPECT_LT(relative_difference(condensed_with(kAxis, 2, 2), condensed_with(kAxis, 8, 8)), 1e-12);
  const double bottom = relative_difference(full(kBottom, 2, 2), full(kBottom, 16, 2));
  std::printf("infinite element on z = -D, r in [3, 3.25] m: 2 against 16 points along the edge %.3g\n",
              bottom);
  EXPECT_LT(bottom, 1e-5);
  EXPECT_GT(bottom, 0.0);
  // The default is the 2 × 2 rule.
  EXPECT_EQ(condensed(kBottom), condensed_with(kBottom, 2, 2));
}

TEST(AxisymmetricInfiniteElement, ScalesLikeTheEdgeLength) {
  // Scaling the edge by s about a pole on the axis scales the element by s in every direction
  // (the outer nodes 2x_i − x_O follow, the axis stays the axis): the strains of given nodal
  // displacements scale like 1/s, the ring volume r dr dz like s³, so the energy per radian
  // ½ uᵀ K u and hence K_b [N/m per radian] scale like s (a plane-strain K would not change; the
  // 3D CIN3D8 scales like s too). Exact up to rounding, which the condensation amplifies by the
  // condition of K_b (~1e7, the previous test): measured 1e-12, bound 1e-10. Control: not like s⁰.
  const double s = 2.5;
  for (const Eigen::Vector2d& pole : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, -1.5)}) {
    for (const auto& edge : {kSide, kBottom, kAxis}) {
      const Eigen::Matrix4d k = condensed_axisymmetric_infinite_element(edge[0], edge[1], pole, kSoil);
      const Eigen::Matrix4d scaled = condensed_axisymmetric_infinite_element(
          pole + s * (edge[0] - pole), pole + s * (edge[1] - pole), pole, kSoil);
      EXPECT_LT(relative_difference(scaled, s * k), 1e-10);
      EXPECT_GT(relative_difference(scaled, k), 0.5);
    }
  }
}

TEST(AxisymmetricInfiniteElement, StoresTheClosedFormEnergyOfItsOneOverRFields) {
  // An independent check of the mapping, the Jacobian, the B matrix (with the hoop term) and the
  // ring weight r: fields the element holds exactly, with their strain energy integrated by hand.
  // Interface values U at both nodes and U/2 at both outer nodes (ρ = 2) give u = U/ρ. On the
  // side edge r = R = 12 m (z from 0 to −h) the rays from the pole cross it at distance R/cos φ,
  // so u = U R/r, and over the wedge {r >= R, −r h/R <= z <= 0} (per radian, dV = r dr dz):
  //   u_z = U R/r: γ_rz = −U R/r², ½ vᵀ K v = ½ μ ∫ (U R/r²)² r (r h/R) dr = ½ μ h U²,
  //   u_r = U R/r: ε_rr = −ε_θθ = −U R/r², ½ vᵀ K v = ½ 4μ h U² (the hoop term is half of it).
  // On the bottom edge z = −D (r from r_0 to r_1) u = U D/d at depth d, the wedge at depth d spans
  // r ∈ [r_0, r_1] d/D, ∫ r dr = d² (r_1² − r_0²)/(2D²):
  //   u_z = U D/d: ε_zz = U D/d², vᵀ K v = (λ + 2μ)(r_1² − r_0²)/24 U² (D = 12 m),
  //   u_r = U D/d: γ_rz = U D/d², ε_θθ = U D/(d r), vᵀ K v = μ (r_1² − r_0²)/24 U²
  //                + (λ + 2μ) D ln(r_1/r_0) U² (the rational hoop–hoop term: 16 points along ξ).
  // 2 × 2 Gauss is exact for the side edge (bound 1e-12). Control: the mapping with the outer
  // nodes at x_i + ½ (x_i − x_O) holds other fields for the same nodal values (off by > 1 %).
  const double mu = kSoil.mu_pa, p_modulus = kSoil.lambda_pa + 2.0 * kSoil.mu_pa, h = 0.25;
  Eigen::Matrix<double, 8, 1> vertical, radial;
  vertical << 0.0, 1.0, 0.0, 1.0, 0.0, 0.5, 0.0, 0.5;
  radial << 1.0, 0.0, 1.0, 0.0, 0.5, 0.0, 0.5, 0.0;
  auto energy = [](const std::array<Eigen::Vector2d, 2>& edge, const Eigen::Matrix<double, 8, 1>& v,
                   int xi_points, double outer_node_factor) {
    const Eigen::Matrix<double, 8, 8> k = detail::axisymmetric_infinite_element(
        edge[0], edge[1], kPole, kSoil,
        detail::AxisymmetricInfiniteElementRule{xi_points, 2, outer_node_factor});
    return v.dot(k * v);
  };
  EXPECT_TRUE(railvib::test::is_close(energy(kSide, vertical, 2, 1.0), mu * h, 1e-12, 0.0));
  EXPECT_TRUE(railvib::test::is_close(energy(kSide, radial, 2, 1.0), 4.0 * mu * h, 1e-12, 0.0));
  const double r0 = kBottom[0].x(), r1 = kBottom[1].x(), ring = (r1 * r1 - r0 * r0) / 24.0;
  EXPECT_TRUE(railvib::test::is_close(energy(kBottom, vertical, 2, 1.0), p_modulus * ring, 1e-12, 0.0));
  const double hoop = mu * ring + p_modulus * 12.0 * std::log(r1 / r0);
  EXPECT_TRUE(railvib::test::is_close(energy(kBottom, radial, 16, 1.0), hoop, 1e-12, 0.0));
  const double two_points = energy(kBottom, radial, 2, 1.0) / hoop - 1.0;
  std::printf("u_r = U D/d on z = -D, r in [3, 3.25] m: 2 Gauss points along the edge off by %.3g\n",
              two_points);
  EXPECT_LT(std::abs(two_points), 1e-5);
  EXPECT_GT(std::abs(energy(kSide, vertical, 2, 0.5) / (mu * h) - 1.0), 0.01);
  EXPECT_GT(std::abs(energy(kSide, radial, 2, 0.5) / (4.0 * mu * h) - 1.0), 0.01);
}

TEST(AxisymmetricInfiniteElement, RejectsAPoleOffTheAxisAndAnEdgeThroughThePole) {
  EXPECT_THROW(
      (void)condensed_axisymmetric_infinite_element(kSide[0], kSide[1], Eigen::Vector2d(1.0, 0.0), kSoil),
      InvalidInput);
  // The surface edge (12, 0)–(13, 0) lies on a ray from the pole: det J = 0.
  EXPECT_THROW((void)condensed_axisymmetric_infinite_element(Eigen::Vector2d(12.0, 0.0),
                                                             Eigen::Vector2d(13.0, 0.0), kPole, kSoil),
               NumericalError);
}

TEST(AxisymmetricModel, InfiniteElementsGoIntoTheirLayersStiffness) {
  // With infinite_elements the model's stiffness of each layer grows by the tied elements of that
  // layer's border edges, exactly, and nowhere else (and infinite_element_stiffness holds their
  // sum); the vertical translation is then
  // resisted, at border nodes only.
  AxisymmetricMeshSpec spec;
  spec.radius_m = 4.0;
  spec.depth_m = 4.0;
  spec.element_size_m = 0.5;
  const auto profile = test::paper_layered();  // the interface at 2.5 m
  const auto layers = elasticities(profile);
  const AxisymmetricModel plain = axisymmetric_model(spec, profile);
  spec.infinite_elements = true;
  const AxisymmetricModel model = axisymmetric_model(spec, profile);
  ASSERT_EQ(model.stiffness_per_layer.size(), 2u);
  const auto dofs = model.mass_kg_per_rad.size();
  Eigen::SparseMatrix<double> border_sum(dofs, dofs);
  for (std::size_t l = 0; l < 2; ++l) {
    std::vector<Eigen::Triplet<double>> triplets;
    for (const AxisymmetricEdge& edge : model.mesh.absorbing_edges) {
      if (static_cast<std::size_t>(edge.layer) != l) continue;
      const Eigen::Matrix4d kb = tied_axisymmetric_infinite_element(
          model.mesh.nodes[static_cast<std::size_t>(edge.nodes[0])],
          model.mesh.nodes[static_cast<std::size_t>(edge.nodes[1])], kPole, layers[l]);
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
          for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
              triplets.emplace_back(2 * edge.nodes[static_cast<std::size_t>(a)] + i,
                                    2 * edge.nodes[static_cast<std::size_t>(b)] + j,
                                    kb(2 * a + i, 2 * b + j));
    }
    Eigen::SparseMatrix<double> expected(dofs, dofs);
    expected.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::SparseMatrix<double> added = model.stiffness_per_layer[l] - plain.stiffness_per_layer[l];
    EXPECT_GT(expected.norm(), 0.0);
    EXPECT_LT((added - expected).norm(), 1e-12 * expected.norm());
    border_sum += expected;
  }
  EXPECT_LT((model.infinite_element_stiffness - border_sum).norm(), 1e-12 * border_sum.norm());
  Eigen::SparseMatrix<double> k = model.stiffness_per_layer[0] + model.stiffness_per_layer[1];
  Eigen::VectorXd vertical = Eigen::VectorXd::Zero(dofs);
  for (Eigen::Index d = 1; d < dofs; d += 2) vertical[d] = 1.0;
  const Eigen::VectorXd f = k * vertical;
  // Interior nodes feel nothing; the border resists as a whole (Σ f_z > 0). Single border nodes
  // may not: along a straight border the tied elements' nodal forces of a uniform translation
  // cancel between neighbours (the far field u_z = U R/r is carried by the border's ends).
  double resultant = 0.0;
  for (std::size_t n = 0; n < model.mesh.nodes.size(); ++n) {
    const Eigen::Vector2d& x = model.mesh.nodes[n];
    const bool border = x.x() > 4.0 - 1e-9 || x.y() < -4.0 + 1e-9;
    const double force = f.segment<2>(static_cast<Eigen::Index>(2 * n)).norm();
    if (border)
      resultant += f[static_cast<Eigen::Index>(2 * n + 1)];
    else
      EXPECT_LT(force, 1e-9 * f.norm()) << "node " << n << " at (" << x.x() << ", " << x.y() << ")";
  }
  EXPECT_GT(resultant, 1e-3 * f.norm());
}

TEST(AxisymmetricModel, InfiniteElementsExcludeTheMatchedLayer) {
  AxisymmetricMeshSpec spec;
  spec.radius_m = spec.depth_m = 4.0;
  spec.infinite_elements = true;
  spec.pml_thickness_m = 1.0;
  try {
    (void)axisymmetric_model(spec, test::homogeneous());
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("infinite_elements"), std::string::npos) << message;
    EXPECT_NE(message.find("pml_thickness_m"), std::string::npos) << message;
  }
}

TEST(AxisymmetricModel, TheStaticSolveNeedsSomethingToHoldTheVerticalTranslation) {
  // Without infinite elements only the dashpots hold the border, and they carry no static force:
  // K u = F is singular (a rigid vertical translation is free) and the static solve says so.
  // With them it is regular, and the frequency domain tends to it as ω → 0 (no material damping:
  // at 0.001 Hz the inertia changes Re u_z by O(ω²), below 1e-5, and the dashpots give an
  // imaginary part O(ω), nearly the same at every receiver, measured 2.4e-5 of the centre's u;
  // bound 1e-4 of it).
  AxisymmetricMeshSpec spec;
  spec.radius_m = spec.depth_m = 6.0;
  spec.element_size_m = 0.5;
  spec.load_radius_m = 1.0;
  const auto profile = test::homogeneous();
  try {
    (void)axisymmetric_static_vertical_displacement(axisymmetric_model(spec, profile), {2.0});
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("infinite_elements"), std::string::npos) << e.what();
  }
  spec.infinite_elements = true;
  const AxisymmetricModel model = axisymmetric_model(spec, profile);
  const std::vector<double> receivers{0.0, 2.0, 5.0};
  const auto u = axisymmetric_static_vertical_displacement(model, receivers);
  const auto low =
      axisymmetric_vertical_flexibility(model, profile, 2.0 * std::numbers::pi * 1e-3, receivers);
  for (std::size_t j = 0; j < receivers.size(); ++j) {
    EXPECT_GT(u[j], 0.0);
    EXPECT_TRUE(railvib::test::is_close(low[j].real(), u[j], 1e-5, 0.0));
    EXPECT_LT(std::abs(low[j].imag()), 1e-4 * u[0]);
  }
  AxisymmetricMeshSpec matched = spec;
  matched.infinite_elements = false;
  matched.pml_thickness_m = 1.0;
  EXPECT_THROW((void)axisymmetric_static_vertical_displacement(axisymmetric_model(matched, profile), {2.0}),
               InvalidInput);
}

}  // namespace
}  // namespace railvib::soil
