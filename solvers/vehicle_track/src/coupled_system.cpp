#include "railvib/vehicle_track/coupled_system.hpp"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

#include "railvib/common/errors.hpp"
#include "railvib/vehicle_track/vehicle.hpp"

namespace railvib::vehicle_track {

namespace {

std::array<WheelRailContact, 2> make_contacts(const ContactModel& model, const std::array<double, 2>& loads) {
  return {WheelRailContact(model, loads[0]), WheelRailContact(model, loads[1])};
}

}  // namespace

CoupledSystem::CoupledSystem(const TrackCase& c)
    : track_(c.track),
      has_vehicle_(true),
      vehicle_(c.vehicle),
      contacts_(make_contacts(c.contact, vehicle_track::static_wheel_loads_n(c.vehicle))),
      profile_(RailProfile(c.defect, c.vehicle.wheel_radius_m)),
      static_loads_n_(vehicle_track::static_wheel_loads_n(c.vehicle)) {
  assemble(&vehicle_);
}

CoupledSystem::CoupledSystem(const TrackModel& track, std::vector<PointLoad> loads)
    : track_(track), loads_(std::move(loads)) {
  for (const auto& load : loads_) load_points_.push_back(track_.locate(load.x_m));
  assemble(nullptr);
}

void CoupledSystem::assemble(const VehicleModel* vehicle) {
  const int nt = track_.dof_count();
  dof_count_ = nt + (vehicle ? kVehicleDofs : 0);
  gravity_n_ = Eigen::VectorXd::Zero(dof_count_);
  std::vector<Eigen::Triplet<double>> m, c, k;
  auto copy = [](const SparseMatrix& from, std::vector<Eigen::Triplet<double>>& to) {
    for (int col = 0; col < from.outerSize(); ++col) {
      for (SparseMatrix::InnerIterator it(from, col); it; ++it) {
        to.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
      }
    }
  };
  copy(track_.mass(), m);
  copy(track_.damping(), c);
  copy(track_.stiffness(), k);
  if (vehicle) {
    const VehicleMatrices vm = vehicle_matrices(*vehicle);
    for (int i = 0; i < kVehicleDofs; ++i) {
      gravity_n_[nt + i] = vm.gravity_force_n[i];
      for (int j = 0; j < kVehicleDofs; ++j) {
        if (vm.mass(i, j) != 0.0) m.emplace_back(nt + i, nt + j, vm.mass(i, j));
        if (vm.damping(i, j) != 0.0) c.emplace_back(nt + i, nt + j, vm.damping(i, j));
        if (vm.stiffness(i, j) != 0.0) k.emplace_back(nt + i, nt + j, vm.stiffness(i, j));
      }
    }
  }
  mass_.resize(dof_count_, dof_count_);
  damping_.resize(dof_count_, dof_count_);
  stiffness_.resize(dof_count_, dof_count_);
  mass_.setFromTriplets(m.begin(), m.end());
  damping_.setFromTriplets(c.begin(), c.end());
  stiffness_.setFromTriplets(k.begin(), k.end());
}

double CoupledSystem::wheel_x_m(int wheel, double t) const {
  return vehicle_.front_axle_start_x_m - (wheel == 1 ? vehicle_.wheelbase_m : 0.0) +
         vehicle_.speed_m_per_s * t;
}

ContactState CoupledSystem::contact_state(int wheel, const Eigen::VectorXd& q, double t) const {
  ContactState s;
  s.x_m = wheel_x_m(wheel, t);
  s.point = track_.locate(s.x_m);
  double rail = 0.0;
  for (int i = 0; i < 4; ++i) rail += s.point.shape[i] * q[s.point.dofs[i]];
  const int wheel_dof = vehicle_dof(wheel == 0 ? kFrontWheel : kRearWheel);
  s.approach_m = rail + profile_->height_m(s.x_m) - q[wheel_dof];
  s.force = (*contacts_)[wheel].evaluate(s.approach_m);
  return s;
}

void CoupledSystem::external_forces(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    Eigen::Ref<Eigen::VectorXd> f) const {
  f = gravity_n_;
  for (std::size_t i = 0; i < loads_.size(); ++i) {
    const double p = loads_[i].force_n_of_time(t);
    for (int a = 0; a < 4; ++a) f[load_points_[i].dofs[a]] -= p * load_points_[i].shape[a];
  }
  if (!has_vehicle_) return;
  for (int w = 0; w < 2; ++w) {
    const ContactState s = contact_state(w, q, t);
    f[vehicle_dof(w == 0 ? kFrontWheel : kRearWheel)] += s.force.force_n;
    for (int a = 0; a < 4; ++a) f[s.point.dofs[a]] -= s.force.force_n * s.point.shape[a];
  }
}

void CoupledSystem::for_each_contact_stiffness(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                               const std::function<void(int, int, double)>& add) const {
  if (!has_vehicle_) return;
  for (int w = 0; w < 2; ++w) {
    const ContactState s = contact_state(w, q, t);
    const double k = s.force.stiffness_n_per_m;
    const int zw = vehicle_dof(w == 0 ? kFrontWheel : kRearWheel);
    // −∂f/∂q with ∂δ/∂z_w = −1, ∂δ/∂q_rail = N.
    add(zw, zw, k);
    for (int a = 0; a < 4; ++a) {
      add(zw, s.point.dofs[a], -k * s.point.shape[a]);
      add(s.point.dofs[a], zw, -k * s.point.shape[a]);
      for (int b = 0; b < 4; ++b)
        add(s.point.dofs[a], s.point.dofs[b], k * s.point.shape[a] * s.point.shape[b]);
    }
  }
}

void CoupledSystem::for_each_contact_pattern_entry(double t_end,
                                                   const std::function<void(int, int)>& add) const {
  if (!has_vehicle_) return;
  // Only the rail elements the wheels visit in [0, t_end] couple to the wheels: a narrow
  // pattern keeps the fill-in of the sparse factorisation small.
  for (int w = 0; w < 2; ++w) {
    const double x0 = std::min(wheel_x_m(w, 0.0), wheel_x_m(w, t_end));
    const double x1 = std::max(wheel_x_m(w, 0.0), wheel_x_m(w, t_end));
    const int first = track_.locate(std::max(x0, track_.rail_start_x_m())).element;
    const int last = track_.locate(std::min(x1, track_.rail_end_x_m())).element;
    for (int zw : {vehicle_dof(kFrontWheel), vehicle_dof(kRearWheel)}) {
      for (int r = 2 * std::max(first - 1, 0); r <= std::min(2 * last + 5, 2 * track_.rail_node_count() - 1);
           ++r) {
        add(zw, r);
        add(r, zw);
      }
    }
  }
}

Eigen::VectorXd CoupledSystem::static_equilibrium(double t) const {
  const int n = dof_count_;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd f(n);
  // Start a Hertz contact from the solution with its tangent at the static load, where the
  // law is smooth; the linear law converges in one step.
  if (has_vehicle_) {
    for (int w = 0; w < 2; ++w) {
      q[vehicle_dof(w == 0 ? kFrontWheel : kRearWheel)] = -(*contacts_)[w].static_approach_m();
    }
  }
  Eigen::SparseLU<SparseMatrix> lu;
  constexpr int kMaxIterations = 50;
  double last_correction = 0.0;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    external_forces(t, q, f);
    const Eigen::VectorXd residual = stiffness_ * q - f;
    std::vector<Eigen::Triplet<double>> entries;
    for (int col = 0; col < stiffness_.outerSize(); ++col) {
      for (SparseMatrix::InnerIterator it(stiffness_, col); it; ++it) {
        entries.emplace_back(static_cast<int>(it.row()), col, it.value());
      }
    }
    for_each_contact_stiffness(t, q, [&](int r, int c, double v) { entries.emplace_back(r, c, v); });
    if (has_vehicle_) {
      // A Hertz wheel out of contact has no stiffness: hold it with the linearised one.
      for (int w = 0; w < 2; ++w) {
        const ContactState s = contact_state(w, q, t);
        if (s.force.stiffness_n_per_m <= 0.0) {
          const int zw = vehicle_dof(w == 0 ? kFrontWheel : kRearWheel);
          entries.emplace_back(zw, zw, (*contacts_)[w].linear_stiffness_n_per_m());
        }
      }
    }
    SparseMatrix jacobian(n, n);
    jacobian.setFromTriplets(entries.begin(), entries.end());
    if (iteration == 0) lu.analyzePattern(jacobian);
    lu.factorize(jacobian);
    if (lu.info() != Eigen::Success) {
      throw NumericalError("static equilibrium: the stiffness matrix is singular");
    }
    const Eigen::VectorXd correction = lu.solve(residual);
    q -= correction;
    last_correction = correction.lpNorm<Eigen::Infinity>();
    // Converged when the correction is at the level of the solve's rounding (1e-9 of |q|).
    if (last_correction <= 1e-15 + 1e-9 * q.lpNorm<Eigen::Infinity>()) return q;
  }
  throw NumericalError(
      fmt::format("static equilibrium did not converge in {} Newton iterations (last correction {:.3g} m); "
                  "check the contact constants and the defect height at the start position",
                  kMaxIterations, last_correction));
}

double CoupledSystem::energy_j(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  double e = 0.5 * v.dot(mass_ * v) + 0.5 * q.dot(stiffness_ * q) - gravity_n_.dot(q);
  if (has_vehicle_) {
    for (int w = 0; w < 2; ++w) e += (*contacts_)[w].energy_j(contact_state(w, q, 0.0).approach_m);
  }
  return e;
}

}  // namespace railvib::vehicle_track
