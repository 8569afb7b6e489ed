// The axisymmetric ring element and model: rigid vertical motion is force-free, a uniform
// radial expansion is not (hoop strain), the constant-strain patch passes on a distorted mesh,
// the ring volumes add up to the annulus, and the disc load totals 1 N over the ring.
#include "railvib/soil/axisymmetric.hpp"

#include <cmath>
#include <numbers>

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

}  // namespace
}  // namespace railvib::soil
