#include "railvib/vehicle_track/contact.hpp"

#include <cmath>

#include "railvib/common/errors.hpp"

namespace railvib::vehicle_track {

WheelRailContact::WheelRailContact(const ContactModel& model, double static_load_n)
    : law_(model.law),
      hertz_constant_(model.hertz_constant_n_per_m1p5),
      static_load_n_(static_load_n),
      static_approach_m_(std::pow(static_load_n / model.hertz_constant_n_per_m1p5, 2.0 / 3.0)),
      linear_stiffness_n_per_m_(model.linear_stiffness_n_per_m > 0.0
                                    ? model.linear_stiffness_n_per_m
                                    : 1.5 * std::pow(model.hertz_constant_n_per_m1p5, 2.0 / 3.0) *
                                          std::cbrt(static_load_n)) {}

ContactForce WheelRailContact::evaluate(double delta) const {
  switch (law_) {
    case ContactLaw::linear:
      return {static_load_n_ + linear_stiffness_n_per_m_ * (delta - static_approach_m_),
              linear_stiffness_n_per_m_};
    case ContactLaw::hertz: {
      if (delta <= 0.0) return {0.0, 0.0};
      const double root = std::sqrt(delta);
      return {hertz_constant_ * delta * root, 1.5 * hertz_constant_ * root};
    }
  }
  throw NotImplemented("WheelRailContact::evaluate");
}

double WheelRailContact::energy_j(double delta) const {
  switch (law_) {
    case ContactLaw::linear: {
      // ∫₀^δ [P_0 + k_H (s − δ_0)] ds = (P_0 − k_H δ_0) δ + k_H δ²/2
      return (static_load_n_ - linear_stiffness_n_per_m_ * static_approach_m_) * delta +
             0.5 * linear_stiffness_n_per_m_ * delta * delta;
    }
    case ContactLaw::hertz:
      return delta <= 0.0 ? 0.0 : 0.4 * hertz_constant_ * std::pow(delta, 2.5);
  }
  throw NotImplemented("WheelRailContact::energy_j");
}

}  // namespace railvib::vehicle_track
