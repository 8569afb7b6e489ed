#include "railvib/soil/axisymmetric.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <string>

#include "railvib/common/errors.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/hemisphere_mesh.hpp"

namespace railvib::soil {

namespace {

/// Grid lines on [0, length] through every break, the segments between breaks divided into equal
/// elements no larger than `size`, or than `fine_size` in segments that end by `fine_until`.
std::vector<double> lines_through(double length, double size, std::vector<double> breaks,
                                  double fine_until = 0.0, double fine_size = 0.0) {
  breaks.push_back(0.0);
  breaks.push_back(length);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> lines{0.0};
  for (std::size_t i = 1; i < breaks.size(); ++i) {
    const double a = breaks[i - 1], b = std::min(breaks[i], length);
    if (b - a <= 1e-12 * length) continue;
    const double h = b <= fine_until * (1.0 + 1e-12) ? std::min(size, fine_size) : size;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / h - 1e-9)));
    for (int k = 1; k <= n; ++k) lines.push_back(a + (b - a) * k / n);
  }
  return lines;
}

/// Bilinear shape functions and their (ξ, η) derivatives, nodes (−−, +−, ++, −+).
void quad4_shape(double s, double t, Eigen::Vector4d& n, Eigen::Matrix<double, 4, 2>& dn) {
  n << 0.25 * (1 - s) * (1 - t), 0.25 * (1 + s) * (1 - t), 0.25 * (1 + s) * (1 + t), 0.25 * (1 - s) * (1 + t);
  dn << -0.25 * (1 - t), -0.25 * (1 - s), 0.25 * (1 - t), -0.25 * (1 + s), 0.25 * (1 + t), 0.25 * (1 + s),
      -0.25 * (1 + t), 0.25 * (1 - s);
}

constexpr double kGauss = 0.57735026918962576;  // 1/√3

/// The isotropic D of the strains [ε_rr, ε_zz, ε_θθ, γ_rz] [Pa].
Eigen::Matrix4d axisymmetric_d(const Elasticity& m) {
  Eigen::Matrix4d d = Eigen::Matrix4d::Zero();
  d.topLeftCorner<3, 3>().setConstant(m.lambda_pa);
  for (int i = 0; i < 3; ++i) d(i, i) += 2.0 * m.mu_pa;
  d(3, 3) = m.mu_pa;
  return d;
}

/// The n-point Gauss–Legendre rule on [−1, 1] (Golub & Welsch 1969: the nodes are the eigenvalues
/// of the Jacobi matrix of the Legendre polynomials, the weights 2 v₀² from its normalised
/// eigenvectors); exact for polynomials of degree 2n − 1.
struct GaussRule {
  Eigen::VectorXd nodes, weights;
};

GaussRule gauss_legendre_rule(int n) {
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) jacobi(k, k - 1) = jacobi(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobi);
  return {eigen.eigenvalues(), 2.0 * eigen.eigenvectors().row(0).transpose().array().square().matrix()};
}

/// ∫ N_a r ds of the two nodes of the straight edge x0–x1 (two-point Gauss, exact: the
/// integrand is quadratic along the edge).
std::array<double, 2> edge_ring_integrals(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1) {
  const double length = (x1 - x0).norm();
  std::array<double, 2> ring{};
  for (double g : {-kGauss, kGauss}) {
    const double r = 0.5 * (1 - g) * x0.x() + 0.5 * (1 + g) * x1.x();
    ring[0] += 0.5 * (1 - g) * r * 0.5 * length;
    ring[1] += 0.5 * (1 + g) * r * 0.5 * length;
  }
  return ring;
}

/// The two surface nodes around the distance r and the linear weight of the second.
struct SurfacePoint {
  std::size_t first = 0, second = 0;
  double weight = 0.0;
};

SurfacePoint surface_point(const AxisymmetricMesh& mesh, double r) {
  std::size_t i = 0;
  while (i + 2 < mesh.surface_nodes.size() &&
         mesh.nodes[static_cast<std::size_t>(mesh.surface_nodes[i + 1])].x() < r)
    ++i;
  SurfacePoint p{static_cast<std::size_t>(mesh.surface_nodes[i]),
                 static_cast<std::size_t>(mesh.surface_nodes[i + 1]), 0.0};
  p.weight = std::clamp((r - mesh.nodes[p.first].x()) / (mesh.nodes[p.second].x() - mesh.nodes[p.first].x()),
                        0.0, 1.0);
  return p;
}

}  // namespace

AxisymmetricMesh axisymmetric_mesh(const AxisymmetricMeshSpec& spec, const std::vector<SoilLayer>& profile) {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw InvalidInput(fmt::format("axisymmetric mesh: {} = {}: {}", field, value, rule));
  };
  require(spec.radius_m > 0.0, "radius_m", spec.radius_m, "must be > 0");
  require(spec.depth_m > 0.0, "depth_m", spec.depth_m, "must be > 0");
  require(spec.element_size_m > 0.0, "element_size_m", spec.element_size_m, "must be > 0");
  require(spec.load_radius_m > 0.0 && spec.load_radius_m < spec.radius_m, "load_radius_m", spec.load_radius_m,
          "must lie in (0, radius_m)");
  if (profile.empty()) throw InvalidInput("axisymmetric mesh: the soil profile has no layer");
  require(spec.pml_thickness_m >= 0.0, "pml_thickness_m", spec.pml_thickness_m, "must be >= 0");
  require(spec.load_element_size_m >= 0.0, "load_element_size_m", spec.load_element_size_m, "must be >= 0");
  if (spec.infinite_elements && spec.pml_thickness_m > 0.0) {
    throw InvalidInput(fmt::format(
        "axisymmetric mesh: infinite_elements = true with pml_thickness_m = {} m: the infinite elements "
        "and the matched layer exclude each other (the infinite elements sit on the FE border, which the "
        "layer would cover); set infinite_elements = false or pml_thickness_m = 0",
        spec.pml_thickness_m));
  }
  const double pml = spec.pml_thickness_m;
  // Grid lines at every interface inside the mesh, and at the PML's inner faces.
  std::vector<double> interfaces;
  double depth = 0.0;
  for (std::size_t l = 0; l + 1 < profile.size(); ++l) {
    depth += profile[l].thickness_m;
    if (depth < spec.depth_m + pml) interfaces.push_back(depth);
  }
  if (pml > 0.0) interfaces.push_back(spec.depth_m);
  std::vector<double> radial_breaks{spec.load_radius_m};
  if (pml > 0.0) radial_breaks.push_back(spec.radius_m);
  // The load zone, r and depth up to 2a, on elements of at most load_element_size_m (its rows
  // and columns run through the whole tensor grid).
  const double zone = 2.0 * spec.load_radius_m;
  const double fine = spec.load_element_size_m > 0.0 ? spec.load_element_size_m : spec.element_size_m;
  if (zone < spec.radius_m) radial_breaks.push_back(zone);
  if (zone < spec.depth_m) interfaces.push_back(zone);
  const std::vector<double> rs =
      lines_through(spec.radius_m + pml, spec.element_size_m, radial_breaks, zone, fine);
  const std::vector<double> depths =
      lines_through(spec.depth_m + pml, spec.element_size_m, interfaces, zone, fine);

  AxisymmetricMesh mesh;
  const auto nr = static_cast<std::int32_t>(rs.size()), nz = static_cast<std::int32_t>(depths.size());
  // Node (i, k): r index i, depth index k (k = 0 at the surface).
  auto id = [&](std::int32_t i, std::int32_t k) { return i + nr * k; };
  for (std::int32_t k = 0; k < nz; ++k) {
    for (std::int32_t i = 0; i < nr; ++i)
      mesh.nodes.emplace_back(rs[static_cast<std::size_t>(i)], -depths[static_cast<std::size_t>(k)]);
  }
  for (std::int32_t i = 0; i < nr; ++i) mesh.surface_nodes.push_back(id(i, 0));
  for (std::int32_t k = 0; k + 1 < nz; ++k) {
    const double middle =
        0.5 * (depths[static_cast<std::size_t>(k)] + depths[static_cast<std::size_t>(k + 1)]);
    const auto layer = static_cast<std::int32_t>(layer_at_depth(profile, middle));
    for (std::int32_t i = 0; i + 1 < nr; ++i) {
      // Counter-clockwise in (r, z): (r_i, z_{k+1}), (r_{i+1}, z_{k+1}), (r_{i+1}, z_k), (r_i, z_k).
      mesh.elements.push_back({id(i, k + 1), id(i + 1, k + 1), id(i + 1, k), id(i, k)});
      mesh.element_layer.push_back(layer);
    }
    mesh.absorbing_edges.push_back({{id(nr - 1, k), id(nr - 1, k + 1)}, Eigen::Vector2d(1.0, 0.0), layer});
  }
  const std::int32_t bottom_layer = mesh.element_layer.back();
  for (std::int32_t i = 0; i + 1 < nr; ++i) {
    mesh.absorbing_edges.push_back(
        {{id(i, nz - 1), id(i + 1, nz - 1)}, Eigen::Vector2d(0.0, -1.0), bottom_layer});
  }
  return mesh;
}

AxisymmetricStiffness axisymmetric_quad4_stiffness(const std::array<Eigen::Vector2d, 4>& x,
                                                   const Elasticity& m) {
  const Eigen::Matrix4d d = axisymmetric_d(m);
  AxisymmetricStiffness k = AxisymmetricStiffness::Zero();
  for (double s : {-kGauss, kGauss}) {
    for (double t : {-kGauss, kGauss}) {
      Eigen::Vector4d n;
      Eigen::Matrix<double, 4, 2> dn;
      quad4_shape(s, t, n, dn);
      Eigen::Matrix2d j = Eigen::Matrix2d::Zero();  // ∂(r, z)/∂(ξ, η)
      double r = 0.0;
      for (int a = 0; a < 4; ++a) {
        j += x[static_cast<std::size_t>(a)] * dn.row(a);
        r += n[a] * x[static_cast<std::size_t>(a)].x();
      }
      const double det = j.determinant();
      if (!(det > 0.0) || !(r > 0.0)) throw NumericalError("axisymmetric element with det J <= 0 or r <= 0");
      const Eigen::Matrix<double, 4, 2> grad = dn * j.inverse();  // ∂N/∂(r, z)
      Eigen::Matrix<double, 4, 8> b = Eigen::Matrix<double, 4, 8>::Zero();
      for (int a = 0; a < 4; ++a) {
        b(0, 2 * a) = grad(a, 0);
        b(1, 2 * a + 1) = grad(a, 1);
        b(2, 2 * a) = n[a] / r;
        b(3, 2 * a) = grad(a, 1);
        b(3, 2 * a + 1) = grad(a, 0);
      }
      k.noalias() += b.transpose() * d * b * (r * det);
    }
  }
  return k;
}

std::array<double, 4> axisymmetric_quad4_ring_volumes(const std::array<Eigen::Vector2d, 4>& x) {
  std::array<double, 4> v{};
  for (double s : {-kGauss, kGauss}) {
    for (double t : {-kGauss, kGauss}) {
      Eigen::Vector4d n;
      Eigen::Matrix<double, 4, 2> dn;
      quad4_shape(s, t, n, dn);
      Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
      double r = 0.0;
      for (int a = 0; a < 4; ++a) {
        j += x[static_cast<std::size_t>(a)] * dn.row(a);
        r += n[a] * x[static_cast<std::size_t>(a)].x();
      }
      for (std::size_t a = 0; a < 4; ++a) v[a] += n[static_cast<Eigen::Index>(a)] * r * j.determinant();
    }
  }
  return v;
}

// The ring-shaped mapped infinite element (Zienkiewicz, Emson & Bettess 1983, IJNME 19:393; ABAQUS
// CINAX4; reference/infinite-elements-and-boundaries.md §2.2 for the 3D CIN3D8). Nodes 0, 1 on
// the FE border (ζ = −1), nodes 2, 3 their outer nodes x_{i+2} = x_i + f (x_i − x_O) (ζ = 0; f = 1
// for the element, other f only for the tests' wrong-mapping control), DOFs node-major (u_r, u_z).
//
// Why 2 × 2 Gauss (f = 1, the pole x_O on the axis). The mapping is x − x_O = ρ (x̄(ξ) − x_O) with
// ρ = 2/(1 − ζ) = 1/σ, σ = (1 − ζ)/2 ∈ (0, 1], and x̄ = Σ L_i x_i linear in ξ. Then
//   r = r̄(ξ)/σ (x_O,r = 0),  |det ∂x/∂(ξ, ζ)| = c/σ³ with c = |(x_1 − x_0) × (x̄ − x_O)|/4, constant,
//   ∂ξ/∂x ∝ σ (x̄ − x_O)^⊥ (linear in ξ),  ∂σ/∂x ∝ σ² (x_1 − x_0)^⊥ (constant),
//   N_a = σ(2σ − 1), N_b = 4σ(1 − σ) (no constant term: u → 0 like 1/ρ and 1/ρ²),
// so every strain (∂u/∂x, and the hoop strain u_r/r = σ u_r/r̄) is σ² times a linear function of σ,
// and the integrand Bᵀ D B r |det J| = σ⁴ · quadratic(σ) · r̄/σ · c/σ³ · (ξ terms) is a quadratic
// polynomial in σ, hence in ζ: 2 Gauss points along ζ integrate it exactly (1 does not). Along ξ
// the ∂/∂x strains are linear, so the products with r̄ are at most cubic: exact with 2 points;
// only the hoop–hoop term L_i L_j/r̄(ξ) is rational on an edge whose r varies (the bottom edges;
// exact on r = R), as the ring element's own N_a N_b/r under 2 × 2 Gauss. On the axis edge
// (r̄(−1) = 0) the singular 1/r̄ terms belong to the dropped u_r DOFs, and what remains is
// polynomial. Units: K [N/m per radian] = ∫ [1/m]² [Pa] r dA [m³].
Eigen::Matrix<double, 8, 8> detail::axisymmetric_infinite_element(
    const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const Eigen::Vector2d& pole,
    const Elasticity& material, const AxisymmetricInfiniteElementRule& rule) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput("axisymmetric infinite element: " + what);
  };
  require(pole.x() == 0.0, fmt::format("pole r = {} m: must be 0 (on the axis; off it the pole would be a "
                                       "ring and the element would cross the axis)",
                                       pole.x()));
  require(x0.x() >= 0.0 && x1.x() >= 0.0, fmt::format("node r = {} m, {} m: must be >= 0", x0.x(), x1.x()));
  require(rule.xi_points >= 1 && rule.xi_points <= 32 && rule.zeta_points >= 1 && rule.zeta_points <= 32,
          fmt::format("Gauss points {} × {}: must lie in [1, 32]", rule.xi_points, rule.zeta_points));
  require(rule.outer_node_factor > 0.0,
          fmt::format("outer_node_factor = {}: must be > 0", rule.outer_node_factor));
  const double f = rule.outer_node_factor;
  const std::array<Eigen::Vector2d, 4> node{x0, x1, x0 + f * (x0 - pole), x1 + f * (x1 - pole)};
  const Eigen::Matrix4d d = axisymmetric_d(material);
  const GaussRule along_edge = gauss_legendre_rule(rule.xi_points);
  const GaussRule along_ray = gauss_legendre_rule(rule.zeta_points);
  Eigen::Matrix<double, 8, 8> k = Eigen::Matrix<double, 8, 8>::Zero();
  for (Eigen::Index p = 0; p < along_edge.nodes.size(); ++p) {
    const double xi = along_edge.nodes[p];
    const std::array<double, 2> l{0.5 * (1.0 - xi), 0.5 * (1.0 + xi)}, dl{-0.5, 0.5};
    for (Eigen::Index q = 0; q < along_ray.nodes.size(); ++q) {
      const double zeta = along_ray.nodes[q];
      const double m0 = -2.0 * zeta / (1.0 - zeta), m1 = (1.0 + zeta) / (1.0 - zeta);
      const double dm0 = -2.0 / ((1.0 - zeta) * (1.0 - zeta)), dm1 = 2.0 / ((1.0 - zeta) * (1.0 - zeta));
      const double na = 0.5 * zeta * (zeta - 1.0), nb = 1.0 - zeta * zeta;
      const double dna = zeta - 0.5, dnb = -2.0 * zeta;
      Eigen::Matrix2d jac = Eigen::Matrix2d::Zero();  // rows: ∂(r, z)/∂ξ, ∂(r, z)/∂ζ
      Eigen::Vector2d x = Eigen::Vector2d::Zero();
      Eigen::Vector4d n;
      Eigen::Matrix<double, 4, 2> dn;  // displacement functions, ∂/∂(ξ, ζ)
      for (std::size_t i = 0; i < 2; ++i) {
        const Eigen::Vector2d mapped = m0 * node[i] + m1 * node[i + 2];
        x += l[i] * mapped;
        jac.row(0) += dl[i] * mapped.transpose();
        jac.row(1) += l[i] * (dm0 * node[i] + dm1 * node[i + 2]).transpose();
        const auto a = static_cast<Eigen::Index>(i);
        n[a] = l[i] * na;
        n[a + 2] = l[i] * nb;
        dn.row(a) << dl[i] * na, l[i] * dna;
        dn.row(a + 2) << dl[i] * nb, l[i] * dnb;
      }
      const double det = jac.determinant();
      if (!(std::abs(det) > 0.0) || !(x.x() > 0.0)) {
        throw NumericalError(fmt::format(
            "degenerate axisymmetric infinite element on ({}, {}) m – ({}, {}) m with pole ({}, {}) m: det J "
            "= {} or r = {} m at a Gauss point (the edge's line must not pass through the pole)",
            x0.x(), x0.y(), x1.x(), x1.y(), pole.x(), pole.y(), det, x.x()));
      }
      const Eigen::Matrix<double, 4, 2> grad = dn * jac.inverse().transpose();  // ∂N/∂(r, z)
      Eigen::Matrix<double, 4, 8> b = Eigen::Matrix<double, 4, 8>::Zero();
      for (int a = 0; a < 4; ++a) {
        b(0, 2 * a) = grad(a, 0);
        b(1, 2 * a + 1) = grad(a, 1);
        b(2, 2 * a) = n[a] / x.x();
        b(3, 2 * a) = grad(a, 1);
        b(3, 2 * a + 1) = grad(a, 0);
      }
      k.noalias() +=
          b.transpose() * d * b * (x.x() * std::abs(det) * along_edge.weights[p] * along_ray.weights[q]);
    }
  }
  return k;
}

Eigen::Matrix4d detail::condensed_axisymmetric_infinite_element(const Eigen::Vector2d& x0,
                                                                const Eigen::Vector2d& x1,
                                                                const Eigen::Vector2d& pole,
                                                                const Elasticity& material,
                                                                const AxisymmetricInfiniteElementRule& rule) {
  const Eigen::Matrix<double, 8, 8> k = axisymmetric_infinite_element(x0, x1, pole, material, rule);
  const double f = rule.outer_node_factor;
  const std::array<Eigen::Vector2d, 4> node{x0, x1, x0 + f * (x0 - pole), x1 + f * (x1 - pole)};
  // Static condensation onto the interface DOFs, without the u_r of a node on the axis and of its
  // outer node (held at 0).
  std::vector<Eigen::Index> inner, outer;
  for (Eigen::Index i = 0; i < 2; ++i) {
    if (node[static_cast<std::size_t>(i)].x() != 0.0) {
      inner.push_back(2 * i);
      outer.push_back(2 * (i + 2));
    }
    inner.push_back(2 * i + 1);
    outer.push_back(2 * (i + 2) + 1);
  }
  const auto ni = static_cast<Eigen::Index>(inner.size()), no = static_cast<Eigen::Index>(outer.size());
  Eigen::MatrixXd kii(ni, ni), kio(ni, no), koo(no, no);
  for (Eigen::Index a = 0; a < ni; ++a) {
    for (Eigen::Index b = 0; b < ni; ++b)
      kii(a, b) = k(inner[static_cast<std::size_t>(a)], inner[static_cast<std::size_t>(b)]);
    for (Eigen::Index b = 0; b < no; ++b)
      kio(a, b) = k(inner[static_cast<std::size_t>(a)], outer[static_cast<std::size_t>(b)]);
  }
  for (Eigen::Index a = 0; a < no; ++a)
    for (Eigen::Index b = 0; b < no; ++b)
      koo(a, b) = k(outer[static_cast<std::size_t>(a)], outer[static_cast<std::size_t>(b)]);
  const Eigen::LLT<Eigen::MatrixXd> outer_llt(koo);
  if (outer_llt.info() != Eigen::Success)
    throw NumericalError("axisymmetric infinite element: the outer-node stiffness is not positive definite");
  const Eigen::MatrixXd condensed = kii - kio * outer_llt.solve(kio.transpose());
  Eigen::Matrix4d kb = Eigen::Matrix4d::Zero();
  for (Eigen::Index a = 0; a < ni; ++a)
    for (Eigen::Index b = 0; b < ni; ++b)
      kb(inner[static_cast<std::size_t>(a)], inner[static_cast<std::size_t>(b)]) = condensed(a, b);
  return kb;
}

Eigen::Matrix4d condensed_axisymmetric_infinite_element(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1,
                                                        const Eigen::Vector2d& pole,
                                                        const Elasticity& material) {
  return detail::condensed_axisymmetric_infinite_element(x0, x1, pole, material, {});
}

Eigen::Matrix4d tied_axisymmetric_infinite_element(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1,
                                                   const Eigen::Vector2d& pole, const Elasticity& material) {
  // u_{i+2} = u_i / 2: T = [I; I/2], K_b = Tᵀ K T. A node on the axis has u_r = 0 and so has its
  // outer node through the tie; its row and column are zeroed as in the condensed element.
  Eigen::Matrix<double, 8, 4> t;
  t << Eigen::Matrix4d::Identity(), 0.5 * Eigen::Matrix4d::Identity();
  Eigen::Matrix4d kb = t.transpose() * detail::axisymmetric_infinite_element(x0, x1, pole, material, {}) * t;
  for (int i = 0; i < 2; ++i) {
    if ((i == 0 ? x0 : x1).x() == 0.0) {
      kb.row(2 * i).setZero();
      kb.col(2 * i).setZero();
    }
  }
  return kb;
}

AxisymmetricModel axisymmetric_model(const AxisymmetricMeshSpec& spec,
                                     const std::vector<SoilLayer>& profile) {
  AxisymmetricModel model;
  model.mesh = axisymmetric_mesh(spec, profile);
  model.spec = spec;
  const AxisymmetricMesh& mesh = model.mesh;
  const auto dofs = static_cast<Eigen::Index>(2 * mesh.nodes.size());
  const auto layers = elasticities(profile);
  if (spec.pml_thickness_m > 0.0) {
    double fastest = 0.0;
    for (const SoilLayer& l : profile) fastest = std::max(fastest, l.compression_wave_speed_m_per_s());
    model.pml_sigma0_per_s =
        3.0 * fastest * std::log(1.0 / spec.pml_reflection) / (2.0 * spec.pml_thickness_m);
  }
  std::vector<std::vector<Eigen::Triplet<double>>> triplets(profile.size());
  model.mass_kg_per_rad = Eigen::VectorXd::Zero(dofs);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    std::array<Eigen::Vector2d, 4> x;
    for (std::size_t a = 0; a < 4; ++a) x[a] = mesh.nodes[static_cast<std::size_t>(mesh.elements[e][a])];
    if (spec.pml_thickness_m > 0.0) {
      const Eigen::Vector2d centre = 0.25 * (x[0] + x[1] + x[2] + x[3]);
      if (centre.x() > spec.radius_m || -centre.y() > spec.depth_m) {
        model.pml_elements.push_back(static_cast<std::int32_t>(e));
        continue;
      }
    }
    const auto layer = static_cast<std::size_t>(mesh.element_layer[e]);
    const AxisymmetricStiffness k = axisymmetric_quad4_stiffness(x, layers[layer]);
    const auto volumes = axisymmetric_quad4_ring_volumes(x);
    for (int a = 0; a < 4; ++a) {
      const Eigen::Index na = mesh.elements[e][static_cast<std::size_t>(a)];
      model.mass_kg_per_rad.segment<2>(2 * na).array() +=
          layers[layer].density_kg_per_m3 * volumes[static_cast<std::size_t>(a)];
      for (int b = 0; b < 4; ++b) {
        const Eigen::Index nb = mesh.elements[e][static_cast<std::size_t>(b)];
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j)
            triplets[layer].emplace_back(2 * na + i, 2 * nb + j, k(2 * a + i, 2 * b + j));
      }
    }
  }
  std::vector<Eigen::Triplet<double>> boundary;
  // The infinite elements of the border edges (pole at the load centre), their outer nodes tied
  // to the 1/r decay, with their layer so that the frequency domain gives them the layer's
  // complex modulus.
  if (spec.infinite_elements) {
    for (const AxisymmetricEdge& edge : mesh.absorbing_edges) {
      const auto layer = static_cast<std::size_t>(edge.layer);
      const Eigen::Matrix4d kb = tied_axisymmetric_infinite_element(
          mesh.nodes[static_cast<std::size_t>(edge.nodes[0])],
          mesh.nodes[static_cast<std::size_t>(edge.nodes[1])], Eigen::Vector2d::Zero(), layers[layer]);
      for (int a = 0; a < 2; ++a) {
        const Eigen::Index na = edge.nodes[static_cast<std::size_t>(a)];
        for (int b = 0; b < 2; ++b) {
          const Eigen::Index nb = edge.nodes[static_cast<std::size_t>(b)];
          for (int i = 0; i < 2; ++i) {
            for (int j = 0; j < 2; ++j) {
              const Eigen::Triplet<double> entry(static_cast<int>(2 * na + i), static_cast<int>(2 * nb + j),
                                                 kb(2 * a + i, 2 * b + j));
              triplets[layer].push_back(entry);
              boundary.push_back(entry);
            }
          }
        }
      }
    }
  }
  model.infinite_element_stiffness.resize(dofs, dofs);
  model.infinite_element_stiffness.setFromTriplets(boundary.begin(), boundary.end());
  for (auto& t : triplets) {
    Eigen::SparseMatrix<double> k(dofs, dofs);
    k.setFromTriplets(t.begin(), t.end());
    model.stiffness_per_layer.push_back(std::move(k));
  }
  // Dashpots: ρ c ∫ N_a r ds on each border edge (two-point Gauss along it), c_P along the
  // normal, c_S along the edge.
  model.damping_n_s_per_m_per_rad = Eigen::VectorXd::Zero(dofs);
  for (const AxisymmetricEdge& edge : mesh.absorbing_edges) {
    const SoilLayer& s = profile[static_cast<std::size_t>(edge.layer)];
    const Eigen::Vector2d& x0 = mesh.nodes[static_cast<std::size_t>(edge.nodes[0])];
    const Eigen::Vector2d& x1 = mesh.nodes[static_cast<std::size_t>(edge.nodes[1])];
    const std::array<double, 2> rings = edge_ring_integrals(x0, x1);  // ∫ N_a r ds
    for (int a = 0; a < 2; ++a) {
      const double ring = rings[static_cast<std::size_t>(a)];
      const Eigen::Index d = 2 * edge.nodes[static_cast<std::size_t>(a)];
      const double normal = s.density_kg_per_m3 * s.compression_wave_speed_m_per_s() * ring;
      const double tangential = s.density_kg_per_m3 * s.shear_wave_speed_m_per_s() * ring;
      const bool radial_normal = std::abs(edge.outward_normal.x()) > 0.5;
      model.damping_n_s_per_m_per_rad[d] += radial_normal ? normal : tangential;
      model.damping_n_s_per_m_per_rad[d + 1] += radial_normal ? tangential : normal;
    }
  }
  // The disc load (downward, so −z): F_a = −∫_0^a N_a r dr / (π a²) on the surface edges inside it.
  model.load_n_per_rad = Eigen::VectorXd::Zero(dofs);
  const double pressure = 1.0 / (std::numbers::pi * spec.load_radius_m * spec.load_radius_m);
  for (std::size_t i = 0; i + 1 < mesh.surface_nodes.size(); ++i) {
    const Eigen::Vector2d& x0 = mesh.nodes[static_cast<std::size_t>(mesh.surface_nodes[i])];
    const Eigen::Vector2d& x1 = mesh.nodes[static_cast<std::size_t>(mesh.surface_nodes[i + 1])];
    if (x1.x() > spec.load_radius_m * (1.0 + 1e-12)) break;  // a grid line sits at the load radius
    const std::array<double, 2> rings = edge_ring_integrals(x0, x1);
    for (int a = 0; a < 2; ++a) {
      const double ring = rings[static_cast<std::size_t>(a)];
      model.load_n_per_rad[2 * mesh.surface_nodes[i + static_cast<std::size_t>(a)] + 1] -= pressure * ring;
    }
  }
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    if (mesh.nodes[n].x() == 0.0) model.fixed_dofs.push_back(static_cast<Eigen::Index>(2 * n));
  }
  return model;
}

namespace {

using Complex = std::complex<double>;

/// The PML stretch along one coordinate x measured beyond the layer's inner face (x > 0):
/// s = 1 − iσ/ω with σ = σ₀ (x/L)², and the stretched offset x̃ − x = −(i/ω) σ₀ L (x/L)³ / 3.
struct Stretch {
  Complex factor{1.0, 0.0}, offset{0.0, 0.0};
};

Stretch stretch(double beyond_m, double thickness_m, double sigma0, double omega) {
  if (beyond_m <= 0.0) return {};
  const double x = beyond_m / thickness_m;
  return {Complex(1.0, -sigma0 * x * x / omega),
          Complex(0.0, -sigma0 * thickness_m * x * x * x / (3.0 * omega))};
}

/// K_e and the lumped mass of a PML element at ω (complex; per radian): in the stretched
/// coordinates ∂/∂r → (1/s_r) ∂/∂r, ∂/∂z → (1/s_z) ∂/∂z, ε_θθ = u_r/r̃, dV = r̃ s_r s_z dr dz.
void pml_element(const std::array<Eigen::Vector2d, 4>& x, const Elasticity& m, Complex modulus_factor,
                 const AxisymmetricMeshSpec& spec, double sigma0, double omega,
                 Eigen::Matrix<Complex, 8, 8>& k, Eigen::Matrix<Complex, 4, 1>& mass) {
  const Eigen::Matrix4cd dc = modulus_factor * axisymmetric_d(m).cast<Complex>();
  k.setZero();
  mass.setZero();
  for (double s : {-kGauss, kGauss}) {
    for (double t : {-kGauss, kGauss}) {
      Eigen::Vector4d n;
      Eigen::Matrix<double, 4, 2> dn;
      quad4_shape(s, t, n, dn);
      Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      for (int a = 0; a < 4; ++a) {
        j += x[static_cast<std::size_t>(a)] * dn.row(a);
        p += n[a] * x[static_cast<std::size_t>(a)];
      }
      const double det = j.determinant();
      const Eigen::Matrix<double, 4, 2> grad = dn * j.inverse();
      const Stretch sr = stretch(p.x() - spec.radius_m, spec.pml_thickness_m, sigma0, omega);
      const Stretch sz = stretch(-p.y() - spec.depth_m, spec.pml_thickness_m, sigma0, omega);
      const Complex r_tilde = p.x() + sr.offset;
      Eigen::Matrix<Complex, 4, 8> b = Eigen::Matrix<Complex, 4, 8>::Zero();
      for (int a = 0; a < 4; ++a) {
        b(0, 2 * a) = grad(a, 0) / sr.factor;
        b(1, 2 * a + 1) = grad(a, 1) / sz.factor;
        b(2, 2 * a) = n[a] / r_tilde;
        b(3, 2 * a) = grad(a, 1) / sz.factor;
        b(3, 2 * a + 1) = grad(a, 0) / sr.factor;
      }
      const Complex volume = r_tilde * sr.factor * sz.factor * det;
      k.noalias() += b.transpose() * dc * b * volume;
      for (int a = 0; a < 4; ++a) mass[a] += m.density_kg_per_m3 * n[a] * volume;
    }
  }
}

}  // namespace

namespace {

/// The nodal displacements (u_r, u_z per node, z up) under the disc's 1 N at ω > 0:
/// (K* + iωC − ω²M) u = F, u = 0 on the fixed DOFs.
Eigen::VectorXcd harmonic_displacements(const AxisymmetricModel& model, const std::vector<SoilLayer>& profile,
                                        double omega) {
  RAILVIB_VERIFY(omega > 0.0, "angular frequency must be > 0");
  const Eigen::Index dofs = model.mass_kg_per_rad.size();
  Eigen::SparseMatrix<Complex> a(dofs, dofs);
  for (std::size_t l = 0; l < model.stiffness_per_layer.size(); ++l) {
    a += (Complex(1.0, 2.0 * profile[l].damping_ratio) * model.stiffness_per_layer[l].cast<Complex>());
  }
  std::vector<Eigen::Triplet<Complex>> diagonal;
  for (Eigen::Index i = 0; i < dofs; ++i) {
    diagonal.emplace_back(
        i, i, Complex(-omega * omega * model.mass_kg_per_rad[i], omega * model.damping_n_s_per_m_per_rad[i]));
  }
  // The PML elements at this ω: complex stiffness and lumped mass.
  const auto layers = elasticities(profile);
  for (const std::int32_t e : model.pml_elements) {
    const auto& nodes = model.mesh.elements[static_cast<std::size_t>(e)];
    std::array<Eigen::Vector2d, 4> x;
    for (std::size_t i = 0; i < 4; ++i) x[i] = model.mesh.nodes[static_cast<std::size_t>(nodes[i])];
    const auto layer = static_cast<std::size_t>(model.mesh.element_layer[static_cast<std::size_t>(e)]);
    Eigen::Matrix<Complex, 8, 8> k;
    Eigen::Matrix<Complex, 4, 1> mass;
    pml_element(x, layers[layer], Complex(1.0, 2.0 * profile[layer].damping_ratio), model.spec,
                model.pml_sigma0_per_s, omega, k, mass);
    for (int p = 0; p < 4; ++p) {
      const Eigen::Index np = nodes[static_cast<std::size_t>(p)];
      for (int c = 0; c < 2; ++c) diagonal.emplace_back(2 * np + c, 2 * np + c, -omega * omega * mass[p]);
      for (int q = 0; q < 4; ++q) {
        const Eigen::Index nq = nodes[static_cast<std::size_t>(q)];
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) diagonal.emplace_back(2 * np + i, 2 * nq + j, k(2 * p + i, 2 * q + j));
      }
    }
  }
  Eigen::SparseMatrix<Complex> dynamic(dofs, dofs);
  dynamic.setFromTriplets(diagonal.begin(), diagonal.end());
  a += dynamic;
  Eigen::VectorXcd f = model.load_n_per_rad.cast<Complex>();
  // Fixed DOFs: identity rows and columns.
  std::vector<char> fixed(static_cast<std::size_t>(dofs), 0);
  for (auto d : model.fixed_dofs) fixed[static_cast<std::size_t>(d)] = 1;
  a.prune([&](Eigen::Index row, Eigen::Index col, const Complex&) {
    return !fixed[static_cast<std::size_t>(row)] && !fixed[static_cast<std::size_t>(col)];
  });
  for (auto d : model.fixed_dofs) {
    a.coeffRef(d, d) = 1.0;
    f[d] = 0.0;
  }
  a.makeCompressed();
  Eigen::UmfPackLU<Eigen::SparseMatrix<Complex>> lu;  // UMFPACK (SuiteSparse)
  lu.compute(a);
  if (lu.info() != Eigen::Success) {
    throw NumericalError(
        fmt::format("axisymmetric frequency response at {:.4g} Hz: the system matrix is singular",
                    omega / (2.0 * std::numbers::pi)));
  }
  return lu.solve(f);
}

}  // namespace

std::vector<Eigen::Vector2cd> axisymmetric_surface_flexibility(const AxisymmetricModel& model,
                                                               const std::vector<SoilLayer>& profile,
                                                               double omega,
                                                               const std::vector<double>& receivers_m) {
  const Eigen::VectorXcd u = harmonic_displacements(model, profile, omega);
  std::vector<Eigen::Vector2cd> out;
  for (double r : receivers_m) {
    const SurfacePoint p = surface_point(model.mesh, r);
    auto at = [&](std::size_t node, int component) {
      return u[static_cast<Eigen::Index>(2 * node + component)];
    };
    const Complex radial = (1.0 - p.weight) * at(p.first, 0) + p.weight * at(p.second, 0);
    const Complex up = (1.0 - p.weight) * at(p.first, 1) + p.weight * at(p.second, 1);
    out.emplace_back(radial, -up);
  }
  return out;
}

std::vector<std::complex<double>> axisymmetric_vertical_flexibility(const AxisymmetricModel& model,
                                                                    const std::vector<SoilLayer>& profile,
                                                                    double omega,
                                                                    const std::vector<double>& receivers_m) {
  std::vector<Complex> out;
  for (const Eigen::Vector2cd& u : axisymmetric_surface_flexibility(model, profile, omega, receivers_m))
    out.push_back(u.y());
  return out;
}

std::vector<double> axisymmetric_static_vertical_displacement(const AxisymmetricModel& model,
                                                              const std::vector<double>& receivers_m) {
  if (!model.pml_elements.empty()) {
    throw InvalidInput("axisymmetric static solve: pml_thickness_m > 0 is for the frequency domain only");
  }
  Eigen::SparseMatrix<double> k = model.stiffness_per_layer.front();
  for (std::size_t l = 1; l < model.stiffness_per_layer.size(); ++l) k += model.stiffness_per_layer[l];
  const Eigen::Index dofs = k.rows();
  std::vector<char> fixed(static_cast<std::size_t>(dofs), 0);
  for (auto d : model.fixed_dofs) fixed[static_cast<std::size_t>(d)] = 1;
  // The rigid vertical translation (u_z = 1 on every free u_z DOF) is force-free in the finite
  // elements: unless the infinite elements or held u_z DOFs resist it, K is singular.
  Eigen::VectorXd translation = Eigen::VectorXd::Zero(dofs);
  for (Eigen::Index d = 1; d < dofs; d += 2) translation[d] = fixed[static_cast<std::size_t>(d)] ? 0.0 : 1.0;
  Eigen::VectorXd force = k * translation;
  for (auto d : model.fixed_dofs) force[d] = 0.0;
  const double scale = k.coeffs().cwiseAbs().maxCoeff();
  if (!(force.lpNorm<Eigen::Infinity>() > 1e-10 * scale)) {
    throw NumericalError(
        "axisymmetric static solve: the stiffness is singular, nothing holds the rigid vertical translation "
        "(the dashpots carry no static force): set AxisymmetricMeshSpec::infinite_elements = true, or hold "
        "u_z "
        "somewhere through the model's fixed_dofs");
  }
  Eigen::VectorXd f = model.load_n_per_rad;
  k.prune([&](Eigen::Index row, Eigen::Index col, const double&) {
    return !fixed[static_cast<std::size_t>(row)] && !fixed[static_cast<std::size_t>(col)];
  });
  for (auto d : model.fixed_dofs) {
    k.coeffRef(d, d) = 1.0;
    f[d] = 0.0;
  }
  k.makeCompressed();
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(k);
  if (llt.info() != Eigen::Success) {
    throw NumericalError("axisymmetric static solve: the stiffness is not positive definite");
  }
  const Eigen::VectorXd u = llt.solve(f);
  std::vector<double> out;
  for (double r : receivers_m) {
    const SurfacePoint p = surface_point(model.mesh, r);
    out.push_back(-((1.0 - p.weight) * u[static_cast<Eigen::Index>(2 * p.first + 1)] +
                    p.weight * u[static_cast<Eigen::Index>(2 * p.second + 1)]));
  }
  return out;
}

std::vector<std::vector<Eigen::Vector2cd>> axisymmetric_surface_frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<double>& frequencies_hz,
    const std::function<AxisymmetricMeshSpec(double)>& mesh_for, const std::vector<double>& receivers_m) {
  std::vector<std::vector<Eigen::Vector2cd>> out(frequencies_hz.size());
  std::exception_ptr failure;
  const auto count = static_cast<long>(frequencies_hz.size());
#pragma omp parallel for schedule(dynamic)
  for (long k = 0; k < count; ++k) {
    try {
      const double f = frequencies_hz[static_cast<std::size_t>(k)];
      const AxisymmetricModel model = axisymmetric_model(mesh_for(f), profile);
      out[static_cast<std::size_t>(k)] =
          axisymmetric_surface_flexibility(model, profile, 2.0 * std::numbers::pi * f, receivers_m);
    } catch (...) {
#pragma omp critical
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

std::vector<std::vector<std::complex<double>>> axisymmetric_frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<double>& frequencies_hz,
    const std::function<AxisymmetricMeshSpec(double)>& mesh_for, const std::vector<double>& receivers_m) {
  std::vector<std::vector<std::complex<double>>> out;
  for (const auto& at_frequency :
       axisymmetric_surface_frequency_sweep(profile, frequencies_hz, mesh_for, receivers_m)) {
    out.emplace_back();
    for (const Eigen::Vector2cd& u : at_frequency) out.back().push_back(u.y());
  }
  return out;
}

AxisymmetricTimeResponse axisymmetric_time_response(const AxisymmetricModel& model,
                                                    const std::vector<double>& force_n, double force_dt_s,
                                                    const std::vector<double>& receivers_m, double duration_s,
                                                    double time_step_factor) {
  RAILVIB_VERIFY(force_dt_s > 0.0 && force_n.size() >= 2, "force history needs two samples or more");
  RAILVIB_VERIFY(time_step_factor > 0.0 && time_step_factor < 1.0, "time-step factor must lie in (0, 1)");
  if (!model.pml_elements.empty()) {
    throw InvalidInput("axisymmetric time response: pml_thickness_m > 0 is for the frequency domain only");
  }
  // The finite elements explicitly; the infinite elements' K_b (stiff for short patterns along the
  // border: alone it would cut Δt about tenfold) implicitly on the border DOFs.
  Eigen::SparseMatrix<double> k = model.stiffness_per_layer.front();
  for (std::size_t l = 1; l < model.stiffness_per_layer.size(); ++l) k += model.stiffness_per_layer[l];
  const Eigen::SparseMatrix<double>& kb = model.infinite_element_stiffness;
  const bool implicit_border = kb.nonZeros() > 0;
  if (implicit_border) k -= kb;
  const Eigen::VectorXd& m = model.mass_kg_per_rad;
  const Eigen::VectorXd& c = model.damping_n_s_per_m_per_rad;
  const Eigen::Index n = m.size();
  // ω_max² by power iteration on M⁻¹K from an alternating start (rich in the highest modes).
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i)
    x[i] = ((i / 2) % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.1 * std::sin(1.3 * static_cast<double>(i)));
  double lambda = 0.0;
  for (int it = 0; it < 200; ++it) {
    x /= x.norm();
    const Eigen::VectorXd y = (k * x).cwiseQuotient(m);
    lambda = x.dot(y);
    x = y;
  }
  AxisymmetricTimeResponse out;
  out.time_step_s = time_step_factor * 2.0 / std::sqrt(lambda);
  const double dt = out.time_step_s;
  // Receivers: the two surface nodes around each distance and their linear weights.
  const AxisymmetricMesh& mesh = model.mesh;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  std::vector<double> weights;
  for (double r : receivers_m) {
    const SurfacePoint p = surface_point(mesh, r);
    pairs.emplace_back(static_cast<Eigen::Index>(2 * p.first + 1),
                       static_cast<Eigen::Index>(2 * p.second + 1));
    weights.push_back(p.weight);
  }
  std::vector<char> fixed(static_cast<std::size_t>(n), 0);
  for (auto d : model.fixed_dofs) fixed[static_cast<std::size_t>(d)] = 1;
  // Central differences with half-step velocities; the diagonal dashpots averaged over the step:
  // (M/Δt + C/2) v^{n+½} = (M/Δt − C/2) v^{n−½} + fⁿ − K uⁿ, and with K_b acting on u^{n+1} =
  // uⁿ + Δt v^{n+½} on the border DOFs B:
  // (M/Δt + C/2 + Δt K_b) v_B^{n+½} = (M/Δt − C/2) v_B^{n−½} + f_Bⁿ − K uⁿ − K_b uⁿ,
  // one sparse LDLᵀ factorisation for the run (docs/theory.md).
  const Eigen::VectorXd keep = (m / dt - 0.5 * c).cwiseQuotient(m / dt + 0.5 * c);
  const Eigen::VectorXd gain = (m / dt + 0.5 * c).cwiseInverse();
  std::vector<Eigen::Index> border;  // free DOFs K_b touches
  std::vector<char> on_border(static_cast<std::size_t>(n), 0);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> border_solver;
  Eigen::SparseMatrix<double> kb_border;  // K_b restricted to `border`
  if (implicit_border) {
    for (Eigen::Index col = 0; col < kb.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(kb, col); it; ++it)
        if (it.value() != 0.0 && !fixed[static_cast<std::size_t>(it.row())])
          on_border[static_cast<std::size_t>(it.row())] = 1;
    std::vector<Eigen::Index> local(static_cast<std::size_t>(n), -1);
    for (Eigen::Index d = 0; d < n; ++d) {
      if (on_border[static_cast<std::size_t>(d)]) {
        local[static_cast<std::size_t>(d)] = static_cast<Eigen::Index>(border.size());
        border.push_back(d);
      }
    }
    const auto nb = static_cast<Eigen::Index>(border.size());
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index col = 0; col < kb.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(kb, col); it; ++it) {
        const Eigen::Index a = local[static_cast<std::size_t>(it.row())],
                           b = local[static_cast<std::size_t>(it.col())];
        if (a >= 0 && b >= 0) t.emplace_back(a, b, it.value());
      }
    kb_border.resize(nb, nb);
    kb_border.setFromTriplets(t.begin(), t.end());
    Eigen::SparseMatrix<double> a = dt * kb_border;
    for (Eigen::Index i = 0; i < nb; ++i) {
      const auto d = border[static_cast<std::size_t>(i)];
      a.coeffRef(i, i) += m[d] / dt + 0.5 * c[d];
    }
    border_solver.compute(a);
    if (border_solver.info() != Eigen::Success)
      throw NumericalError(
          "axisymmetric explicit run: the border matrix M/Δt + C/2 + Δt K_b is not positive definite");
  }
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n), f(n);
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(border.size())), u_border(rhs.size());
  const double record = force_dt_s * static_cast<double>(force_n.size() - 1);
  out.velocity_m_per_s.assign(receivers_m.size(), {});
  for (double t = 0.0; t < duration_s; t += dt) {
    const double s = std::clamp(t / force_dt_s, 0.0, static_cast<double>(force_n.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(s), force_n.size() - 2);
    const double w = s - static_cast<double>(i);
    const double force = t > record ? 0.0 : (1.0 - w) * force_n[i] + w * force_n[i + 1];
    f.noalias() = force * model.load_n_per_rad - k * u;
    if (implicit_border) {
      // The border's right-hand side from v^{n−½} and uⁿ, before v is overwritten.
      for (std::size_t b = 0; b < border.size(); ++b) u_border[static_cast<Eigen::Index>(b)] = u[border[b]];
      rhs.noalias() = -(kb_border * u_border);
      for (std::size_t b = 0; b < border.size(); ++b) {
        const Eigen::Index d = border[b];
        rhs[static_cast<Eigen::Index>(b)] += (m[d] / dt - 0.5 * c[d]) * v[d] + f[d];
      }
    }
    for (Eigen::Index d = 0; d < n; ++d) {
      if (!on_border[static_cast<std::size_t>(d)])
        v[d] = fixed[static_cast<std::size_t>(d)] ? 0.0 : keep[d] * v[d] + gain[d] * f[d];
    }
    if (implicit_border) {
      const Eigen::VectorXd vb = border_solver.solve(rhs);
      for (std::size_t b = 0; b < border.size(); ++b) v[border[b]] = vb[static_cast<Eigen::Index>(b)];
    }
    u += dt * v;
    out.time_s.push_back(t + 0.5 * dt);  // v^{n+½}
    for (std::size_t j = 0; j < pairs.size(); ++j) {
      // z up in the model; the output is z up too.
      out.velocity_m_per_s[j].push_back((1.0 - weights[j]) * v[pairs[j].first] +
                                        weights[j] * v[pairs[j].second]);
    }
    if (!std::isfinite(v.squaredNorm())) {
      throw NumericalError(
          fmt::format("axisymmetric explicit run unstable at t = {:.4g} s: lower the time-step factor {}", t,
                      time_step_factor));
    }
  }
  return out;
}

}  // namespace railvib::soil
