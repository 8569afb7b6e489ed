// Contact laws and rail profiles (with the wheel's geometric filtering) against closed forms.
#include <cmath>

#include "railvib/vehicle_track/contact.hpp"
#include "railvib/vehicle_track/rail_profile.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

using railvib::test::is_close;

TEST(Contact, LinearLawIsTheHertzTangentAtTheStaticLoad) {
  ContactModel hertz_model;
  hertz_model.law = ContactLaw::hertz;
  ContactModel linear_model;
  const double p0 = 30e3;
  const WheelRailContact hertz(hertz_model, p0), linear(linear_model, p0);
  const double d0 = hertz.static_approach_m();
  EXPECT_TRUE(is_close(hertz.evaluate(d0).force_n, p0, 1e-12, 0.0));
  EXPECT_TRUE(is_close(linear.evaluate(d0).force_n, p0, 1e-12, 0.0));
  // Central difference of the Hertz law (step 1e-4 δ0: truncation ~1e-9 relative).
  const double step = 1e-4 * d0;
  const double slope = (hertz.evaluate(d0 + step).force_n - hertz.evaluate(d0 - step).force_n) / (2 * step);
  EXPECT_TRUE(is_close(linear.evaluate(d0).stiffness_n_per_m, slope, 1e-7, 0.0));
  EXPECT_TRUE(is_close(hertz.evaluate(d0).stiffness_n_per_m, slope, 1e-7, 0.0));
  // k_H = 1.5 C_H^(2/3) P0^(1/3): 0.907e9 N/m at 29.2 kN (parameters.md §2c, 3 digits).
  const WheelRailContact reference(linear_model, 29.2e3);
  EXPECT_TRUE(is_close(reference.linear_stiffness_n_per_m(), 0.907e9, 2e-3, 0.0));
}

TEST(Contact, ControlTangentWithoutTheFactorOneAndAHalfIsDetected) {
  ContactModel model;
  model.law = ContactLaw::hertz;
  const double p0 = 30e3;
  const WheelRailContact hertz(model, p0);
  const double d0 = hertz.static_approach_m();
  const double slope =
      (hertz.evaluate(1.0001 * d0).force_n - hertz.evaluate(0.9999 * d0).force_n) / (2e-4 * d0);
  const double wrong = std::pow(model.hertz_constant_n_per_m1p5, 2.0 / 3.0) * std::cbrt(p0);  // 1.5 dropped
  EXPECT_FALSE(is_close(wrong, slope, 0.1, 0.0));
}

TEST(Contact, HertzLosesContactAndLinearDoesNot) {
  ContactModel model;
  model.law = ContactLaw::hertz;
  const WheelRailContact hertz(model, 30e3);
  EXPECT_EQ(hertz.evaluate(-1e-6).force_n, 0.0);
  EXPECT_EQ(hertz.evaluate(-1e-6).stiffness_n_per_m, 0.0);
  const WheelRailContact linear(ContactModel{}, 30e3);
  EXPECT_LT(linear.evaluate(-1e-6).force_n, 0.0);  // the linearised law pulls (K2009 keeps it)
}

TEST(Contact, EnergyDerivativeIsTheForce) {
  for (ContactLaw law : {ContactLaw::linear, ContactLaw::hertz}) {
    ContactModel model;
    model.law = law;
    const WheelRailContact c(model, 30e3);
    const double d = 1.3 * c.static_approach_m();
    const double step = 1e-5 * d;
    const double derivative = (c.energy_j(d + step) - c.energy_j(d - step)) / (2 * step);
    EXPECT_TRUE(is_close(derivative, c.evaluate(d).force_n, 1e-7, 0.0)) << to_string(law);
  }
}

TEST(RailProfile, ShapesOfTheDefects) {
  DefectModel d;
  d.wheel_radius_filter = false;
  d.kind = DefectKind::step;
  d.x_m = 1.0;
  d.height_m = 1e-3;
  d.length_m = 5e-3;
  const RailProfile step(d, 0.34);
  EXPECT_EQ(step.height_m(0.99), 0.0);
  EXPECT_TRUE(is_close(step.height_m(1.0025), 0.5e-3, 1e-12, 0.0));
  EXPECT_EQ(step.height_m(2.0), 1e-3);
  d.kind = DefectKind::bump;
  const RailProfile bump(d, 0.34);
  EXPECT_TRUE(is_close(bump.height_m(1.0025), 1e-3, 1e-12, 0.0));
  EXPECT_EQ(bump.height_m(1.01), 0.0);
  d.kind = DefectKind::dipped_joint;
  const RailProfile dip(d, 0.34);
  EXPECT_TRUE(is_close(dip.height_m(1.0025), -1e-3, 1e-12, 0.0));
  EXPECT_TRUE(is_close(dip.height_m(1.00125), -0.5e-3, 1e-12, 0.0));
  d.kind = DefectKind::measured;
  d.profile_x_m = {0.0, 1.0, 2.0};
  d.profile_height_m = {0.0, 1e-3, 0.0};
  const RailProfile measured(d, 0.34);
  EXPECT_TRUE(is_close(measured.height_m(1.5), 0.5e-3, 1e-12, 0.0));
}

TEST(RailProfile, WheelFilteringOfAStepFollowsTheCircleOverTheEdge) {
  // A wheel of radius R meets the top edge (x_e, h) of a steep step: its lowest point follows
  // h − (R − √(R² − (x_e − x)²)) from x_e − √(2Rh − h²) to x_e (docs/theory.md §4).
  DefectModel d;
  d.kind = DefectKind::step;
  d.x_m = 0.0;
  d.height_m = 1e-3;
  d.length_m = 5e-3;
  d.wheel_radius_filter = true;
  const double r = 0.34;
  const RailProfile filtered(d, r);
  const double edge = d.x_m + d.length_m;
  const double reach = std::sqrt(2 * r * d.height_m - d.height_m * d.height_m);
  // Sampling on a 0.1 mm grid: error <= grid × largest circle slope (0.08) ≈ 8e-6 m.
  constexpr double kGridError = 1e-5;
  for (double s : {0.0, 0.005, 0.01, 0.02, 0.025}) {
    const double expected = d.height_m - (r - std::sqrt(r * r - s * s));
    EXPECT_TRUE(is_close(filtered.height_m(edge - s), std::max(expected, 0.0), 0.0, kGridError)) << "s " << s;
  }
  EXPECT_TRUE(is_close(filtered.height_m(edge - 1.1 * reach), 0.0, 0.0, kGridError));
  EXPECT_TRUE(is_close(filtered.height_m(edge + 0.01), d.height_m, 0.0, kGridError));
  // Control: the unfiltered profile is far from the circle 10 mm before the edge.
  const DefectModel raw = [&] {
    DefectModel copy = d;
    copy.wheel_radius_filter = false;
    return copy;
  }();
  const RailProfile unfiltered(raw, r);
  const double expected = d.height_m - (r - std::sqrt(r * r - 0.01 * 0.01));
  EXPECT_FALSE(is_close(unfiltered.height_m(edge - 0.01), expected, 0.0, kGridError));
}

}  // namespace
}  // namespace railvib::vehicle_track
