#include "railvib/soil/axisymmetric.hpp"

#include <fmt/format.h>

#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

#include "railvib/common/errors.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/hemisphere_mesh.hpp"

namespace railvib::soil {

namespace {

/// Grid lines on [0, length] of equal elements no larger than `size`, through every break.
std::vector<double> lines_through(double length, double size, std::vector<double> breaks) {
  breaks.push_back(0.0);
  breaks.push_back(length);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> lines{0.0};
  for (std::size_t i = 1; i < breaks.size(); ++i) {
    const double a = breaks[i - 1], b = std::min(breaks[i], length);
    if (b - a <= 1e-12 * length) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / size - 1e-9)));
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
  const std::vector<double> rs = lines_through(spec.radius_m + pml, spec.element_size_m, radial_breaks);
  const std::vector<double> depths = lines_through(spec.depth_m + pml, spec.element_size_m, interfaces);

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
  Eigen::Matrix4d d = Eigen::Matrix4d::Zero();
  d.topLeftCorner<3, 3>().setConstant(m.lambda_pa);
  for (int i = 0; i < 3; ++i) d(i, i) += 2.0 * m.mu_pa;
  d(3, 3) = m.mu_pa;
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
  Eigen::Matrix4d d = Eigen::Matrix4d::Zero();
  d.topLeftCorner<3, 3>().setConstant(m.lambda_pa);
  for (int i = 0; i < 3; ++i) d(i, i) += 2.0 * m.mu_pa;
  d(3, 3) = m.mu_pa;
  const Eigen::Matrix4cd dc = modulus_factor * d.cast<Complex>();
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

std::vector<std::complex<double>> axisymmetric_vertical_flexibility(const AxisymmetricModel& model,
                                                                    const std::vector<SoilLayer>& profile,
                                                                    double omega,
                                                                    const std::vector<double>& receivers_m) {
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
  const Eigen::VectorXcd u = lu.solve(f);
  const AxisymmetricMesh& mesh = model.mesh;
  std::vector<Complex> out;
  for (double r : receivers_m) {
    const SurfacePoint p = surface_point(mesh, r);
    const auto n0 = p.first, n1 = p.second;
    const double w = p.weight;
    out.push_back(-((1.0 - w) * u[static_cast<Eigen::Index>(2 * n0 + 1)] +
                    w * u[static_cast<Eigen::Index>(2 * n1 + 1)]));
  }
  return out;
}

std::vector<std::vector<std::complex<double>>> axisymmetric_frequency_sweep(
    const std::vector<SoilLayer>& profile, const std::vector<double>& frequencies_hz,
    const std::function<AxisymmetricMeshSpec(double)>& mesh_for, const std::vector<double>& receivers_m) {
  std::vector<std::vector<std::complex<double>>> out(frequencies_hz.size());
  std::exception_ptr failure;
  const auto count = static_cast<long>(frequencies_hz.size());
#pragma omp parallel for schedule(dynamic)
  for (long k = 0; k < count; ++k) {
    try {
      const double f = frequencies_hz[static_cast<std::size_t>(k)];
      const AxisymmetricModel model = axisymmetric_model(mesh_for(f), profile);
      out[static_cast<std::size_t>(k)] =
          axisymmetric_vertical_flexibility(model, profile, 2.0 * std::numbers::pi * f, receivers_m);
    } catch (...) {
#pragma omp critical
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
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
  Eigen::SparseMatrix<double> k = model.stiffness_per_layer.front();
  for (std::size_t l = 1; l < model.stiffness_per_layer.size(); ++l) k += model.stiffness_per_layer[l];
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
  // (M/Δt + C/2) v^{n+½} = (M/Δt − C/2) v^{n−½} + fⁿ − K uⁿ.
  const Eigen::VectorXd keep = (m / dt - 0.5 * c).cwiseQuotient(m / dt + 0.5 * c);
  const Eigen::VectorXd gain = (m / dt + 0.5 * c).cwiseInverse();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n), f(n);
  const double record = force_dt_s * static_cast<double>(force_n.size() - 1);
  out.velocity_m_per_s.assign(receivers_m.size(), {});
  for (double t = 0.0; t < duration_s; t += dt) {
    const double s = std::clamp(t / force_dt_s, 0.0, static_cast<double>(force_n.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(s), force_n.size() - 2);
    const double w = s - static_cast<double>(i);
    const double force = t > record ? 0.0 : (1.0 - w) * force_n[i] + w * force_n[i + 1];
    f.noalias() = force * model.load_n_per_rad - k * u;
    for (Eigen::Index d = 0; d < n; ++d)
      v[d] = fixed[static_cast<std::size_t>(d)] ? 0.0 : keep[d] * v[d] + gain[d] * f[d];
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
