#include "railvib/vehicle_track/track_structure.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "railvib/common/errors.hpp"

namespace railvib::vehicle_track {

double TrackModel::pinned_pinned_rad_per_s() const {
  const double ratio = std::numbers::pi / sleeper_spacing_m;
  return ratio * ratio *
         std::sqrt(rail_youngs_modulus_pa * rail_second_moment_m4 / rail_mass_per_length_kg_per_m);
}

std::array<double, 4> hermite_shape(double xi, double h) {
  const double xi2 = xi * xi;
  const double xi3 = xi2 * xi;
  return {1.0 - 3.0 * xi2 + 2.0 * xi3, h * (xi - 2.0 * xi2 + xi3), 3.0 * xi2 - 2.0 * xi3, h * (xi3 - xi2)};
}

TrackStructure::TrackStructure(const TrackModel& model) : model_(model) {
  const int ne = (model.sleeper_count - 1) * model.elements_per_span;
  rail_node_count_ = ne + 1;
  element_length_m_ = model.sleeper_spacing_m / model.elements_per_span;
  const int n = dof_count();
  const double h = element_length_m_;
  const double ei = model.rail_youngs_modulus_pa * model.rail_second_moment_m4;
  const double mr = model.rail_mass_per_length_kg_per_m;

  // Hermite beam element matrices, DOF order (w1, θ1, w2, θ2).
  const double ke[4][4] = {{12, 6 * h, -12, 6 * h},
                           {6 * h, 4 * h * h, -6 * h, 2 * h * h},
                           {-12, -6 * h, 12, -6 * h},
                           {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
  const double me[4][4] = {{156, 22 * h, 54, -13 * h},
                           {22 * h, 4 * h * h, 13 * h, -3 * h * h},
                           {54, 13 * h, 156, -22 * h},
                           {-13 * h, -3 * h * h, -22 * h, 4 * h * h}};
  const double k_scale = ei / (h * h * h);
  const double m_scale = mr * h / 420.0;
  const double c_scale = 2.0 * model.rail_damping_ratio / model.pinned_pinned_rad_per_s() * k_scale;

  std::vector<Eigen::Triplet<double>> k_entries, m_entries, c_entries;
  for (int e = 0; e < ne; ++e) {
    const int dofs[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        k_entries.emplace_back(dofs[a], dofs[b], k_scale * ke[a][b]);
        m_entries.emplace_back(dofs[a], dofs[b], m_scale * me[a][b]);
        if (c_scale > 0.0) c_entries.emplace_back(dofs[a], dofs[b], c_scale * ke[a][b]);
      }
    }
  }
  // Two-node connection of coefficient k between DOF r (rail) and s (sleeper).
  auto connect = [](std::vector<Eigen::Triplet<double>>& entries, int r, int s, double k) {
    entries.emplace_back(r, r, k);
    entries.emplace_back(s, s, k);
    entries.emplace_back(r, s, -k);
    entries.emplace_back(s, r, -k);
  };
  for (int k = 0; k < model.sleeper_count; ++k) {
    const int r = rail_deflection_dof(rail_node_at_sleeper(k));
    const int s = sleeper_dof(k);
    connect(k_entries, r, s, model.railpad_stiffness_n_per_m);
    connect(c_entries, r, s, model.railpad_damping_n_s_per_m);
    k_entries.emplace_back(s, s, model.ballast_stiffness_n_per_m);
    c_entries.emplace_back(s, s, model.ballast_damping_n_s_per_m);
    m_entries.emplace_back(s, s, model.sleeper_mass_kg);
  }
  stiffness_.resize(n, n);
  mass_.resize(n, n);
  damping_.resize(n, n);
  stiffness_.setFromTriplets(k_entries.begin(), k_entries.end());
  mass_.setFromTriplets(m_entries.begin(), m_entries.end());
  damping_.setFromTriplets(c_entries.begin(), c_entries.end());
}

RailPoint TrackStructure::locate(double x_m) const {
  const double s = (x_m - rail_start_x_m()) / element_length_m_;
  const double tolerance = 1e-9;
  if (!(s >= -tolerance && s <= element_count() + tolerance)) {
    throw InvalidInput(
        fmt::format("x = {} m is off the modelled rail ({} m to {} m): raise "
                    "track.sleeper_count",
                    x_m, rail_start_x_m(), rail_end_x_m()));
  }
  RailPoint p;
  p.element = std::min(std::max(static_cast<int>(std::floor(s)), 0), element_count() - 1);
  p.xi = std::min(std::max(s - p.element, 0.0), 1.0);
  p.dofs = {2 * p.element, 2 * p.element + 1, 2 * p.element + 2, 2 * p.element + 3};
  p.shape = hermite_shape(p.xi, element_length_m_);
  return p;
}

Eigen::VectorXd TrackStructure::sleeper_forces_n(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  Eigen::VectorXd f(model_.sleeper_count);
  for (int k = 0; k < model_.sleeper_count; ++k) {
    const int s = sleeper_dof(k);
    f[k] = -model_.rails_per_sleeper *
           (model_.ballast_stiffness_n_per_m * q[s] + model_.ballast_damping_n_s_per_m * v[s]);
  }
  return f;
}

}  // namespace railvib::vehicle_track
