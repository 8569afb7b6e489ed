// Wheel–rail normal contact. δ is the approach (interpenetration) of wheel and rail, positive in
// compression: δ = w_rail(x_c) + h(x_c) − z_wheel, displacements from the unloaded geometry.
//   hertz:  F = C_H δ^{3/2} (δ > 0), F = 0 otherwise             (Johnson 1985, §4.2)
//   linear: F = P_0 + k_H (δ − δ_0), δ_0 = (P_0/C_H)^{2/3},
//           k_H = dF/dδ at P_0 = 1.5 C_H^{2/3} P_0^{1/3} unless given   (K2009)
#pragma once

#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

struct ContactForce {
  double force_n = 0.0;            ///< F, compression positive [N]
  double stiffness_n_per_m = 0.0;  ///< dF/dδ [N/m]
};

/// The contact law of one wheel, set up about its static load P_0.
class WheelRailContact {
 public:
  WheelRailContact(const ContactModel& model, double static_load_n);
  [[nodiscard]] ContactForce evaluate(double approach_m) const;
  /// Potential energy of the contact spring at approach δ [J], ∫ F dδ from δ = 0.
  [[nodiscard]] double energy_j(double approach_m) const;
  [[nodiscard]] double static_approach_m() const { return static_approach_m_; }
  [[nodiscard]] double linear_stiffness_n_per_m() const { return linear_stiffness_n_per_m_; }

 private:
  ContactLaw law_;
  double hertz_constant_;
  double static_load_n_;
  double static_approach_m_;
  double linear_stiffness_n_per_m_;
};

}  // namespace railvib::vehicle_track
