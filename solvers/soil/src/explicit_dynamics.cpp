#include "railvib/soil/explicit_dynamics.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

Dashpots lysmer_dashpots(const Mesh& mesh, const std::vector<SoilLayer>& profile) {
  std::map<std::int32_t, Eigen::Matrix3d> by_node;
  for (const BoundaryFace& face : mesh.absorbing_faces) {
    const SoilLayer& s = profile[static_cast<std::size_t>(face.layer)];
    const Eigen::Vector3d n = face.outward_normal.normalized();
    const Eigen::Matrix3d nn = n * n.transpose();
    const Eigen::Matrix3d d =
        s.density_kg_per_m3 * (s.compression_wave_speed_m_per_s() * nn +
                               s.shear_wave_speed_m_per_s() * (Eigen::Matrix3d::Identity() - nn));
    for (auto node : face.nodes) {
      auto [it, inserted] = by_node.try_emplace(node, Eigen::Matrix3d::Zero());
      it->second += 0.25 * face.area_m2 * d;
    }
  }
  Dashpots out;
  for (const auto& [node, c] : by_node) {
    out.nodes.push_back(node);
    out.damping_n_s_per_m.push_back(c);
  }
  return out;
}

RayleighCoefficients rayleigh_for_damping_ratio(double beta, double f1, double f2) {
  RAILVIB_VERIFY(f1 > 0.0 && f2 > f1, "Rayleigh band must satisfy 0 < f1 < f2");
  // Minimise Σ (a/(2ω) + bω/2 − β)²: normal equations in (a, b).
  double s11 = 0.0, s12 = 0.0, s22 = 0.0, r1 = 0.0, r2 = 0.0;
  std::vector<double> omegas;
  for (int i = 0; i < 32; ++i) {
    const double w = 2.0 * M_PI * f1 * std::pow(f2 / f1, i / 31.0);
    omegas.push_back(w);
    const double p = 0.5 / w, q = 0.5 * w;
    s11 += p * p;
    s12 += p * q;
    s22 += q * q;
    r1 += p * beta;
    r2 += q * beta;
  }
  const double det = s11 * s22 - s12 * s12;
  RayleighCoefficients c;
  c.a_per_s = (r1 * s22 - r2 * s12) / det;
  c.b_s = (s11 * r2 - s12 * r1) / det;
  for (double w : omegas) {
    if (beta > 0.0)
      c.worst_ratio = std::max(c.worst_ratio, std::abs((c.a_per_s / (2 * w) + c.b_s * w / 2) / beta - 1));
  }
  return c;
}

double damped_time_step_limit_s(double undamped_limit_s, double b_max_s) {
  const double omega = 2.0 / undamped_limit_s, xi = 0.5 * b_max_s * omega;
  return (2.0 / omega) * (std::sqrt(1.0 + xi * xi) - xi);
}

double critical_time_step_s(const ElasticOperator& k, int iterations) {
  const auto n = static_cast<Eigen::Index>(k.dofs());
  const Eigen::VectorXd inverse_mass = k.lumped_mass().cwiseInverse();
  // Start from an alternating pattern: rich in the highest (checkerboard) modes.
  Eigen::VectorXd x(n), y(n);
  for (Eigen::Index i = 0; i < n; ++i)
    x[i] = ((i / 3) % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.1 * std::sin(1.3 * static_cast<double>(i)));
  double lambda = 0.0;
  for (int it = 0; it < iterations; ++it) {
    x /= x.norm();
    k.apply(x, y);
    y = inverse_mass.cwiseProduct(y);
    lambda = x.dot(y);  // Rayleigh quotient of M⁻¹K in the Euclidean product: converges to ω_max²
    x = y;
  }
  RAILVIB_VERIFY(lambda > 0.0, "power iteration found no positive eigenvalue");
  return 2.0 / std::sqrt(lambda);
}

CentralDifference::CentralDifference(const ElasticOperator& stiffness, Dashpots dashpots, double dt)
    : k_(stiffness), dashpots_(std::move(dashpots)), dt_(dt) {
  RAILVIB_VERIFY(dt > 0.0, "time step must be > 0");
  const auto n = static_cast<Eigen::Index>(k_.dofs());
  u_ = Eigen::VectorXd::Zero(n);
  v_ = Eigen::VectorXd::Zero(n);
  f_int_ = Eigen::VectorXd::Zero(n);
  inverse_mass_ = k_.lumped_mass().cwiseInverse();
  for (std::size_t i = 0; i < dashpots_.nodes.size(); ++i) {
    const double m = k_.lumped_mass()[3 * dashpots_.nodes[i]];
    const Eigen::Matrix3d& c = dashpots_.damping_n_s_per_m[i];
    const Eigen::Matrix3d lhs_inverse = (m / dt_ * Eigen::Matrix3d::Identity() + 0.5 * c).inverse();
    update_old_.push_back(lhs_inverse * (m / dt_ * Eigen::Matrix3d::Identity() - 0.5 * c));
    update_force_.push_back(lhs_inverse);
  }
}

void CentralDifference::set_rayleigh_damping(const Eigen::VectorXd& mass_damping,
                                             std::vector<double> b_per_layer) {
  RAILVIB_VERIFY(!boundary_, "set the Rayleigh damping before the implicit boundary stiffness");
  mass_damping_ = mass_damping;
  b_per_layer_ = std::move(b_per_layer);
  const Eigen::VectorXd& m = k_.lumped_mass();
  update_interior_old_ = (m / dt_ - 0.5 * mass_damping_).cwiseQuotient(m / dt_ + 0.5 * mass_damping_);
  update_interior_force_ = (m / dt_ + 0.5 * mass_damping_).cwiseInverse();
  for (std::size_t i = 0; i < dashpots_.nodes.size(); ++i) {
    const Eigen::Index d = 3 * dashpots_.nodes[i];
    const double mi = m[d], ci = mass_damping_[d];
    const Eigen::Matrix3d& c = dashpots_.damping_n_s_per_m[i];
    const Eigen::Matrix3d lhs_inverse =
        ((mi / dt_ + 0.5 * ci) * Eigen::Matrix3d::Identity() + 0.5 * c).inverse();
    update_old_[i] = lhs_inverse * ((mi / dt_ - 0.5 * ci) * Eigen::Matrix3d::Identity() - 0.5 * c);
    update_force_[i] = lhs_inverse;
  }
}

struct CentralDifference::ImplicitBoundary {
  std::vector<Eigen::Index> dofs;                            ///< global DOF of each local one
  Eigen::SparseMatrix<double> stiffness;                     ///< K_b on the local DOFs
  Eigen::SparseMatrix<double> old_velocity;                  ///< M/Δt − ½ a M − ½ C on the local DOFs
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> factor;  ///< of M' + Δt K_b
  std::vector<char> fixed;                                   ///< local DOF held at zero
  Eigen::VectorXd u, v_old, rhs;
};

void CentralDifference::set_implicit_boundary_stiffness(const Mesh& mesh,
                                                        const std::vector<FaceStiffness>& faces) {
  RAILVIB_VERIFY(faces.size() == mesh.absorbing_faces.size(), "one boundary stiffness per truncation face");
  auto b = std::make_shared<ImplicitBoundary>();
  std::map<std::int32_t, Eigen::Index> local_node;
  auto local = [&](std::int32_t node) {
    auto [it, inserted] = local_node.try_emplace(node, static_cast<Eigen::Index>(local_node.size()));
    if (inserted) {
      for (int c = 0; c < 3; ++c) b->dofs.push_back(3 * static_cast<Eigen::Index>(node) + c);
    }
    return it->second;
  };
  for (const BoundaryFace& f : mesh.absorbing_faces) {
    for (auto n : f.nodes) (void)local(n);
  }
  for (auto n : dashpots_.nodes) (void)local(n);
  const auto size = static_cast<Eigen::Index>(b->dofs.size());
  std::vector<Eigen::Triplet<double>> k, lhs, old;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& nodes = mesh.absorbing_faces[i].nodes;
    for (int a = 0; a < 4; ++a) {
      for (int c = 0; c < 4; ++c) {
        const Eigen::Index ra = 3 * local(nodes[static_cast<std::size_t>(a)]);
        const Eigen::Index rc = 3 * local(nodes[static_cast<std::size_t>(c)]);
        for (int i3 = 0; i3 < 3; ++i3)
          for (int j3 = 0; j3 < 3; ++j3) k.emplace_back(ra + i3, rc + j3, faces[i](3 * a + i3, 3 * c + j3));
      }
    }
  }
  const Eigen::VectorXd& m = k_.lumped_mass();
  for (Eigen::Index l = 0; l < size; ++l) {
    const Eigen::Index d = b->dofs[static_cast<std::size_t>(l)];
    const double a_m = mass_damping_.size() > 0 ? mass_damping_[d] : 0.0;
    lhs.emplace_back(l, l, m[d] / dt_ + 0.5 * a_m);
    old.emplace_back(l, l, m[d] / dt_ - 0.5 * a_m);
  }
  for (std::size_t i = 0; i < dashpots_.nodes.size(); ++i) {
    const Eigen::Index r = 3 * local(dashpots_.nodes[i]);
    for (int i3 = 0; i3 < 3; ++i3) {
      for (int j3 = 0; j3 < 3; ++j3) {
        lhs.emplace_back(r + i3, r + j3, 0.5 * dashpots_.damping_n_s_per_m[i](i3, j3));
        old.emplace_back(r + i3, r + j3, -0.5 * dashpots_.damping_n_s_per_m[i](i3, j3));
      }
    }
  }
  b->stiffness.resize(size, size);
  b->stiffness.setFromTriplets(k.begin(), k.end());
  for (const auto& t : k) lhs.emplace_back(t.row(), t.col(), dt_ * t.value());
  // Fixed DOFs: identity rows and columns (their velocity is 0).
  b->fixed.assign(static_cast<std::size_t>(size), 0);
  std::map<Eigen::Index, Eigen::Index> local_dof;
  for (Eigen::Index l = 0; l < size; ++l) local_dof[b->dofs[static_cast<std::size_t>(l)]] = l;
  for (const Eigen::Index d : fixed_) {
    if (auto it = local_dof.find(d); it != local_dof.end())
      b->fixed[static_cast<std::size_t>(it->second)] = 1;
  }
  std::vector<Eigen::Triplet<double>> kept;
  for (const auto& t : lhs) {
    if (!b->fixed[static_cast<std::size_t>(t.row())] && !b->fixed[static_cast<std::size_t>(t.col())])
      kept.push_back(t);
  }
  for (Eigen::Index l = 0; l < size; ++l) {
    if (b->fixed[static_cast<std::size_t>(l)]) kept.emplace_back(l, l, 1.0);
  }
  Eigen::SparseMatrix<double> a(size, size);
  a.setFromTriplets(kept.begin(), kept.end());
  b->old_velocity.resize(size, size);
  b->old_velocity.setFromTriplets(old.begin(), old.end());
  b->factor.compute(a);
  RAILVIB_VERIFY(b->factor.info() == Eigen::Success, "implicit boundary matrix is not positive definite");
  b->u.resize(size);
  b->v_old.resize(size);
  boundary_ = std::move(b);
}

void CentralDifference::update_implicit_boundary(const Eigen::VectorXd& force, double& strain) {
  ImplicitBoundary& b = *boundary_;
  const auto size = static_cast<Eigen::Index>(b.dofs.size());
  for (Eigen::Index l = 0; l < size; ++l) {
    const Eigen::Index d = b.dofs[static_cast<std::size_t>(l)];
    b.u[l] = u_[d];
    b.v_old[l] = v_old_[d];
  }
  const Eigen::VectorXd ku = b.stiffness * b.u;
  strain += b.u.dot(ku);
  b.rhs = b.old_velocity * b.v_old - ku;
  for (Eigen::Index l = 0; l < size; ++l) {
    const Eigen::Index d = b.dofs[static_cast<std::size_t>(l)];
    b.rhs[l] = b.fixed[static_cast<std::size_t>(l)] ? 0.0 : b.rhs[l] + force[d] - f_int_[d];
  }
  const Eigen::VectorXd v = b.factor.solve(b.rhs);
  for (Eigen::Index l = 0; l < size; ++l) v_[b.dofs[static_cast<std::size_t>(l)]] = v[l];
}

void CentralDifference::set_state(const Eigen::VectorXd& displacement, const Eigen::VectorXd& velocity) {
  u_ = displacement;
  v_ = velocity;
}

void CentralDifference::step(const Eigen::VectorXd& force) {
  if (b_per_layer_.empty()) {
    k_.apply(u_, f_int_);
  } else {
    k_.apply_damped(u_, v_, b_per_layer_, f_int_);
  }
  const bool mass_damped = mass_damping_.size() > 0;
  const Eigen::VectorXd& m = k_.lumped_mass();
  const Eigen::Index n = u_.size();
  v_old_ = v_;
  // Interior DOFs in one pass: the velocity update and the sums of the energy bookkeeping.
  // (OpenMP: the state updates are elementwise, so u and v do not depend on the thread count;
  // only the energy sums are reduced in another order.)
  double strain = 0.0, kinetic = 0.0, work = 0.0, work_end = 0.0, work_begin = 0.0;
#pragma omp parallel for reduction(+ : strain) schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    strain += u_[i] * f_int_[i];
    if (mass_damped) {
      v_[i] = update_interior_old_[i] * v_[i] + update_interior_force_[i] * (force[i] - f_int_[i]);
    } else {
      v_[i] += dt_ * inverse_mass_[i] * (force[i] - f_int_[i]);
    }
  }
  if (boundary_) {
    update_implicit_boundary(force, strain);
  } else {
    for (std::size_t i = 0; i < dashpots_.nodes.size(); ++i) {
      const Eigen::Index d = 3 * dashpots_.nodes[i];
      v_.segment<3>(d) = update_old_[i] * v_old_.segment<3>(d) +
                         update_force_[i] * (force.segment<3>(d) - f_int_.segment<3>(d));
    }
  }
  for (const Eigen::Index d : fixed_) v_[d] = 0.0;
#pragma omp parallel for reduction(+ : kinetic, work, work_end, work_begin) schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    kinetic += v_old_[i] * m[i] * v_[i];
    work += (v_old_[i] + v_[i]) * force[i];
    work_end += force[i] * v_[i];
    work_begin += force[i] * v_old_[i];
    u_[i] += dt_ * v_[i];
  }
  // Energy bookkeeping of step n (file comment): the sums over v̄ₙ and the end terms that make
  // E_N − E_0 = W − D exact.
  double dissipated = 0.0, dissipated_end = 0.0, dissipated_begin = 0.0;
  for (std::size_t i = 0; i < dashpots_.nodes.size(); ++i) {
    const Eigen::Index d = 3 * dashpots_.nodes[i];
    const Eigen::Vector3d mean = 0.5 * (v_old_.segment<3>(d) + v_.segment<3>(d));
    const Eigen::Vector3d c_mean = dashpots_.damping_n_s_per_m[i] * mean;
    dissipated += mean.dot(c_mean);
    dissipated_end += c_mean.dot(v_.segment<3>(d));
    dissipated_begin += c_mean.dot(v_old_.segment<3>(d));
  }
  work_sum_ += 0.5 * dt_ * work;
  dissipated_sum_ += dt_ * dissipated;
  energy_ = 0.5 * kinetic + 0.5 * strain;
  if (steps_ == 0) {
    initial_energy_ = energy_;
    work_start_ = 0.5 * dt_ * work_begin;
    dissipated_start_ = 0.5 * dt_ * dissipated_begin;
  }
  work_ = work_sum_ - work_start_ - 0.5 * dt_ * work_end;
  dissipated_ = dissipated_sum_ - dissipated_start_ - 0.5 * dt_ * dissipated_end;
  time_s_ += dt_;
  ++steps_;
  // Instability: energy growing by orders of magnitude beyond everything put in.
  initial_scale_ = std::max({initial_scale_, std::abs(work_), std::abs(initial_energy_)});
  if (!std::isfinite(energy_) || std::abs(energy_) > 1e6 * std::max(initial_scale_, 1e-300)) {
    throw NumericalError(fmt::format(
        "explicit soil integration unstable at step {} (t = {:.6g} s): energy {:.3g} J against {:.3g} J put "
        "in; "
        "the time step {:.4g} s exceeds the stability limit: lower the time-step factor or check the mesh",
        steps_, time_s_, energy_, initial_scale_, dt_));
  }
}

}  // namespace railvib::soil
