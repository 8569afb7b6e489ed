// The contact Jacobian against central differences, the quasi-static start, and the agreement
// of the built-in defaults with the shipped case file (so tests on TrackCase{} test the file).
#include <cmath>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/vehicle_track/case_blocks.hpp"
#include "railvib/vehicle_track/coupled_system.hpp"
#include "railvib/vehicle_track/time_integration.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"
#include "railvib/vehicle_track/vehicle.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

using railvib::test::is_close;

/// −∂f/∂q from for_each_contact_stiffness as a dense matrix (rows and columns of `dofs`).
Eigen::MatrixXd analytic_block(const CoupledSystem& s, double t, const Eigen::VectorXd& q,
                               const std::vector<int>& dofs) {
  Eigen::MatrixXd j =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(dofs.size()), static_cast<Eigen::Index>(dofs.size()));
  s.for_each_contact_stiffness(t, q, [&](int row, int col, double value) {
    const auto r = std::find(dofs.begin(), dofs.end(), row), c = std::find(dofs.begin(), dofs.end(), col);
    if (r != dofs.end() && c != dofs.end()) j(r - dofs.begin(), c - dofs.begin()) += value;
  });
  return j;
}

/// The same by central differences of the external forces, step cbrt(eps)·scale.
Eigen::MatrixXd numerical_block(const CoupledSystem& s, double t, const Eigen::VectorXd& q,
                                const std::vector<int>& dofs) {
  const auto n = static_cast<Eigen::Index>(dofs.size());
  Eigen::MatrixXd j(n, n);
  Eigen::VectorXd plus(q.size()), minus(q.size());
  const double step = std::cbrt(2.2e-16) * 1e-4;  // displacements are ~1e-4 m
  for (Eigen::Index c = 0; c < n; ++c) {
    Eigen::VectorXd qp = q, qm = q;
    qp[dofs[c]] += step;
    qm[dofs[c]] -= step;
    s.external_forces(t, qp, plus);
    s.external_forces(t, qm, minus);
    for (Eigen::Index r = 0; r < n; ++r) j(r, c) = -(plus[dofs[r]] - minus[dofs[r]]) / (2 * step);
  }
  return j;
}

TEST(ContactJacobian, MatchesCentralDifferences) {
  // Both laws, with each wheel in the middle of an element (all four shape functions non-zero).
  for (ContactLaw law : {ContactLaw::linear, ContactLaw::hertz}) {
    TrackCase c;
    c.contact.law = law;
    const CoupledSystem s(c);
    const double t = 0.0067;  // front wheel at ξ ≈ 0.65, rear at ξ ≈ 0.32 of their elements
    const Eigen::VectorXd q = s.static_equilibrium(t);
    std::vector<int> dofs;
    for (int w = 0; w < 2; ++w) {
      const ContactState cs = s.contact_state(w, q, t);
      ASSERT_GT(cs.point.xi, 0.05);
      ASSERT_LT(cs.point.xi, 0.95);
      dofs.insert(dofs.end(), cs.point.dofs.begin(), cs.point.dofs.end());
      dofs.push_back(s.vehicle_dof(w == 0 ? kFrontWheel : kRearWheel));
    }
    const Eigen::MatrixXd a = analytic_block(s, t, q, dofs), n = numerical_block(s, t, q, dofs);
    // Central differences of a smooth law: truncation ~ step² F''' and rounding ~ eps F/step,
    // together below 1e-6 of the largest entry (k_H ~ 1e9 N/m).
    EXPECT_LT((a - n).cwiseAbs().maxCoeff(), 1e-6 * a.cwiseAbs().maxCoeff()) << to_string(law) << "\n"
                                                                             << a - n;
    // Control: a Jacobian with the wheel–rail coupling of the wrong sign must fail the check.
    Eigen::MatrixXd wrong = a;
    wrong.block(0, 4, 4, 1) *= -1.0;  // front rail rows, front wheel column
    EXPECT_GT((wrong - n).cwiseAbs().maxCoeff(), 1e-2 * a.cwiseAbs().maxCoeff());
  }
}

/// Largest |acceleration| of the front wheel over the first 10 ms on a smooth rail.
double start_transient(bool quasi_static_start) {
  TrackCase c;
  c.defect.kind = DefectKind::none;
  c.integration.duration_s = 0.01;
  c.integration.quasi_static_start = quasi_static_start;
  const TrackResult r = simulate_track(c);
  double peak = 0.0;
  for (double a : r.acceleration[kFrontWheel]) peak = std::max(peak, std::abs(a));
  return peak;
}

TEST(QuasiStaticStart, RemovesTheStartUpTransient) {
  // Starting at rest, the moving load's deflection bowl must first be set in motion: a start-up
  // transient. With the quasi-static velocities the only excitation left is the slow sleeper
  // passing (13.9 Hz) and the wheel following the curvature of its own deflection bowl,
  // V² w'' ≈ 0.06 m/s²: the peak acceleration must be at most half (measured: 0.45).
  const double smooth = start_transient(true), at_rest = start_transient(false);
  std::printf("[ start    ] peak front-wheel acceleration, quasi-static %.4g m/s², at rest %.4g m/s²\n",
              smooth, at_rest);
  EXPECT_LT(smooth, 0.5 * at_rest);
}

TEST(ShippedCase, BuiltInDefaultsAreTheValuesOfTheCaseFile) {
  CaseDocument document = CaseDocument::parse_file(railvib::test::default_case_path());
  CaseTable root = document.root();
  const TrackCase file = read_track_case(document, root);
  document.throw_if_errors();
  const TrackCase d;
  const VehicleModel &fv = file.vehicle, &dv = d.vehicle;
  for (auto [a, b] : std::vector<std::pair<double, double>>{
           {fv.speed_m_per_s, dv.speed_m_per_s},
           {fv.carbody_mass_kg, dv.carbody_mass_kg},
           {fv.bogie_mass_kg, dv.bogie_mass_kg},
           {fv.bogie_pitch_inertia_kg_m2, dv.bogie_pitch_inertia_kg_m2},
           {fv.wheelbase_m, dv.wheelbase_m},
           {fv.front_axle_mass_kg, dv.front_axle_mass_kg},
           {fv.rear_axle_mass_kg, dv.rear_axle_mass_kg},
           {fv.motor_mass_kg, dv.motor_mass_kg},
           {fv.primary_stiffness_n_per_m, dv.primary_stiffness_n_per_m},
           {fv.primary_damping_n_s_per_m, dv.primary_damping_n_s_per_m},
           {fv.secondary_stiffness_n_per_m, dv.secondary_stiffness_n_per_m},
           {fv.secondary_damping_n_s_per_m, dv.secondary_damping_n_s_per_m},
           {fv.wheel_radius_m, dv.wheel_radius_m},
           {fv.front_axle_start_x_m, dv.front_axle_start_x_m},
           {fv.gravity_m_per_s2, dv.gravity_m_per_s2}}) {
    EXPECT_EQ(a, b);
  }
  const TrackModel &ft = file.track, &dt = d.track;
  EXPECT_EQ(ft.sleeper_count, dt.sleeper_count);
  EXPECT_EQ(ft.elements_per_span, dt.elements_per_span);
  EXPECT_EQ(ft.rails_per_sleeper, dt.rails_per_sleeper);
  for (auto [a, b] : std::vector<std::pair<double, double>>{
           {ft.sleeper_spacing_m, dt.sleeper_spacing_m},
           {ft.rail_youngs_modulus_pa, dt.rail_youngs_modulus_pa},
           {ft.rail_second_moment_m4, dt.rail_second_moment_m4},
           {ft.rail_mass_per_length_kg_per_m, dt.rail_mass_per_length_kg_per_m},
           {ft.sleeper_mass_kg, dt.sleeper_mass_kg},
           {ft.railpad_stiffness_n_per_m, dt.railpad_stiffness_n_per_m},
           {ft.railpad_damping_n_s_per_m, dt.railpad_damping_n_s_per_m},
           {ft.ballast_stiffness_n_per_m, dt.ballast_stiffness_n_per_m},
           {ft.ballast_damping_n_s_per_m, dt.ballast_damping_n_s_per_m},
           {ft.rail_damping_ratio, dt.rail_damping_ratio}}) {
    EXPECT_EQ(a, b);
  }
  EXPECT_EQ(file.contact.law, d.contact.law);
  EXPECT_EQ(file.contact.hertz_constant_n_per_m1p5, d.contact.hertz_constant_n_per_m1p5);
  EXPECT_EQ(file.contact.linear_stiffness_n_per_m, d.contact.linear_stiffness_n_per_m);
  EXPECT_EQ(file.defect.kind, d.defect.kind);
  EXPECT_EQ(file.defect.x_m, d.defect.x_m);
  EXPECT_EQ(file.defect.height_m, d.defect.height_m);
  EXPECT_EQ(file.defect.length_m, d.defect.length_m);
  EXPECT_EQ(file.defect.wheel_radius_filter, d.defect.wheel_radius_filter);
  const IntegrationOptions &fo = file.integration, &o = d.integration;
  EXPECT_EQ(fo.duration_s, o.duration_s);
  EXPECT_EQ(fo.output_step_s, o.output_step_s);
  EXPECT_EQ(fo.relative_tolerance, o.relative_tolerance);
  EXPECT_EQ(fo.displacement_tolerance_m, o.displacement_tolerance_m);
  EXPECT_EQ(fo.velocity_tolerance_m_per_s, o.velocity_tolerance_m_per_s);
  EXPECT_EQ(fo.max_step_s, o.max_step_s);
  EXPECT_EQ(fo.max_steps, o.max_steps);
  EXPECT_EQ(fo.max_order, o.max_order);
  EXPECT_EQ(fo.quasi_static_start, o.quasi_static_start);
  // The reported modes then hold for the file as well (issue: 1.7 and 26.5 Hz within 1 %).
  const auto modes = vehicle_modes_hz(file.vehicle);
  EXPECT_TRUE(is_close(modes.front(), 1.7, 0.01, 0.0));
  EXPECT_TRUE(is_close(modes.back(), 26.5, 0.01, 0.0));
}

TEST(StepBudget, ExceedingMaxStepsIsANumericalErrorNamingTheKey) {
  TrackCase c;
  c.integration.duration_s = 0.05;
  c.integration.max_steps = 100;
  try {
    (void)simulate_track(c);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.max_steps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace railvib::vehicle_track
