// Time integration of the vehicle–track model: energy conservation, convergence with the
// tolerances, the paper case, the absence of end effects, and the two contact laws.
#include <algorithm>
#include <cmath>

#include "railvib/common/errors.hpp"
#include "railvib/vehicle_track/coupled_system.hpp"
#include "railvib/vehicle_track/time_integration.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"
#include "railvib/vehicle_track/vehicle.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

using railvib::test::is_close;

/// The paper case without any damping, at rest (V = 0): an autonomous conservative system.
TrackCase undamped_case_at_rest(ContactLaw law) {
  TrackCase c;
  c.vehicle.speed_m_per_s = 0.0;
  c.vehicle.primary_damping_n_s_per_m = c.vehicle.secondary_damping_n_s_per_m = 0.0;
  c.track.railpad_damping_n_s_per_m = c.track.ballast_damping_n_s_per_m = 0.0;
  c.track.rail_damping_ratio = 0.0;
  c.contact.law = law;
  c.defect.kind = DefectKind::none;
  return c;
}

struct EnergyRun {
  double initial_perturbation_j = 0.0;
  double largest_drift_j = 0.0;
  long steps = 0;
};

/// Static equilibrium plus upward carbody and front-wheel velocities; 10⁴ steps of 10 µs.
EnergyRun run_energy(const TrackCase& c) {
  const CoupledSystem system(c);
  const Eigen::VectorXd q0 = system.static_equilibrium(0.0);
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(system.dof_count());
  v0[system.vehicle_dof(kCarbody)] = 0.05;
  v0[system.vehicle_dof(kFrontWheel)] = 0.005;
  IntegrationOptions o = c.integration;
  o.duration_s = 0.1;
  o.output_step_s = 1e-3;
  o.relative_tolerance = 1e-5;
  o.displacement_tolerance_m = 1e-10;
  o.velocity_tolerance_m_per_s = 1e-7;
  StepLimits limits;
  limits.default_s = limits.defect_s = 1e-5;
  EnergyRun run;
  const double e_static = system.energy_j(q0, Eigen::VectorXd::Zero(q0.size()));
  const double e0 = system.energy_j(q0, v0);
  run.initial_perturbation_j = e0 - e_static;
  const IntegrationSummary s = integrate(
      system, o, limits,
      [&](double, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd&) {
        run.largest_drift_j = std::max(run.largest_drift_j, std::abs(system.energy_j(q, v) - e0));
      },
      &q0, &v0);
  run.steps = s.steps;
  return run;
}

TEST(Integration, UndampedRunConservesEnergy) {
  // BDF2 is dissipative only at high ωh: the motion (1.7–300 Hz) has ωh <= 0.02 at h <= 10 µs,
  // so the energy of the perturbation must be kept to 1e-4 over 10⁴ steps (measured: 3e-7
  // over 3.1·10⁴ steps at rtol 1e-5).
  for (ContactLaw law : {ContactLaw::linear, ContactLaw::hertz}) {
    const EnergyRun run = run_energy(undamped_case_at_rest(law));
    EXPECT_GE(run.steps, 10000);
    EXPECT_LT(run.largest_drift_j, 1e-4 * run.initial_perturbation_j)
        << to_string(law) << ": drift " << run.largest_drift_j << " J of " << run.initial_perturbation_j
        << " J";
    std::printf("[ energy   ] %s contact: drift %.3g of the perturbation energy over %ld steps\n",
                to_string(law), run.largest_drift_j / run.initial_perturbation_j, run.steps);
  }
}

TEST(Integration, ControlDampedRunLosesEnergy) {
  TrackCase c = undamped_case_at_rest(ContactLaw::linear);
  c.vehicle.secondary_damping_n_s_per_m = 3.65e4;
  c.track.ballast_damping_n_s_per_m = 5.88e4;
  const EnergyRun run = run_energy(c);
  EXPECT_GT(run.largest_drift_j, 1e-2 * run.initial_perturbation_j);
}

/// The paper case cut to 0.15 s: the front wheel crosses the step at 0.103 s.
TrackCase short_paper_case(double relative_tolerance) {
  TrackCase c;
  c.integration.duration_s = 0.15;
  c.integration.relative_tolerance = relative_tolerance;
  c.integration.displacement_tolerance_m = 1e-4 * relative_tolerance;
  c.integration.velocity_tolerance_m_per_s = 0.1 * relative_tolerance;
  return c;
}

/// Largest difference of the force of the sleeper under the defect, relative to its dynamic range.
double sleeper_force_error(const TrackResult& a, const TrackResult& reference, int sleeper) {
  const auto& fa = a.sleeper_force_n[static_cast<std::size_t>(sleeper)];
  const auto& fr = reference.sleeper_force_n[static_cast<std::size_t>(sleeper)];
  double error = 0.0;
  for (std::size_t i = 0; i < fr.size(); ++i) error = std::max(error, std::abs(fa[i] - fr[i]));
  const auto [lo, hi] = std::minmax_element(fr.begin(), fr.end());
  return error / (*hi - *lo);
}

TEST(Integration, ConvergesAsTolerancesTighten) {
  const TrackResult reference = simulate_track(short_paper_case(1e-7));
  const int sleeper = TrackCase{}.track.sleeper_count / 2;  // under the defect
  std::vector<double> errors;
  for (double rtol : {1e-3, 1e-4, 1e-5})
    errors.push_back(sleeper_force_error(simulate_track(short_paper_case(rtol)), reference, sleeper));
  std::printf("[ converge ] sleeper force error at rtol 1e-3, 1e-4, 1e-5: %.3g %.3g %.3g\n", errors[0],
              errors[1], errors[2]);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  // The shipped default (1e-4) must be within 1 % of the dynamic range.
  EXPECT_LT(errors[1], 1e-2);
}

TEST(PaperCase, AxlesReachTheStepAWheelbaseApartAndTheMotorWheelHitsHarder) {
  const TrackCase c;
  const TrackResult r = simulate_track(c);
  const TrackSummary& s = r.summary;
  // Each wheel's impact: the time of its peak contact force, between the start of the filtered
  // ramp (the wheel meets the step's edge √(2 R h) ≈ 26 mm, 3.1 ms, early) and 3 ms after the
  // step (a quarter period of the ~300 Hz wheel–rail resonance). The two peaks are L_b / V
  // apart, as the stated 0.103 s and 0.307 s are, to 1 ms.
  const double early_s =
      std::sqrt(2.0 * c.vehicle.wheel_radius_m * c.defect.height_m) / c.vehicle.speed_m_per_s;
  std::array<double, 2> peak_time{};
  for (int w = 0; w < 2; ++w) {
    const auto& f = r.contact_force_n[w];
    const auto it = std::max_element(f.begin(), f.end());
    peak_time[w] = r.time_s[static_cast<std::size_t>(it - f.begin())];
    EXPECT_GE(peak_time[w], s.defect_times_s[w] - early_s) << "wheel " << w;
    EXPECT_LE(peak_time[w], s.defect_times_s[w] + 3e-3) << "wheel " << w;
  }
  const double separation = c.vehicle.wheelbase_m / c.vehicle.speed_m_per_s;
  EXPECT_TRUE(is_close(peak_time[1] - peak_time[0], separation, 0.0, 1e-3));
  EXPECT_TRUE(is_close(s.defect_times_s[0], 0.103, 0.0, 1e-4));
  EXPECT_TRUE(is_close(s.defect_times_s[1], 0.307, 0.0, 1e-3));
  // The front wheel carries the motor: heavier unsprung mass, larger impact force.
  EXPECT_GT(s.peak_contact_force_n[0], s.peak_contact_force_n[1]);
  // The impacts excite the bogie's pitch mode: its acceleration peaks at 26.5 Hz (to the 1.7 Hz
  // resolution of a 0.6 s record, refined by zero padding: 1 Hz). The motor, fixed to the
  // unsprung wheel, is dominated by the wheel-on-track resonance well above it.
  ASSERT_FALSE(s.bogie_pitch_acceleration_dominant_frequencies_hz.empty());
  EXPECT_TRUE(is_close(s.bogie_pitch_acceleration_dominant_frequencies_hz.front(), 26.5, 0.0, 1.0));
  ASSERT_FALSE(s.motor_acceleration_dominant_frequencies_hz.empty());
  EXPECT_GT(s.motor_acceleration_dominant_frequencies_hz.front(), 40.0);
  // Static balance at t = 0 and the vehicle modes in the summary.
  EXPECT_TRUE(is_close(s.static_sleeper_force_sum_n, s.static_vehicle_load_n, 1e-9, 0.0));
  EXPECT_TRUE(is_close(s.vehicle_modes_hz.front(), 1.7, 0.01, 0.0));
}

TEST(PaperCase, TrackEndsDoNotDisturbTheSleeperForces) {
  // 100 sleepers against 160 (both centred on the defect): the force history of the sleeper
  // under the defect changes by < 0.5 % of its range, i.e. the rail ends are far enough.
  TrackCase shorter = short_paper_case(1e-5), longer = short_paper_case(1e-5);
  longer.track.sleeper_count = 160;
  const TrackResult a = simulate_track(shorter), b = simulate_track(longer);
  TrackResult b_on_a = b;  // index the longer track's sleepers like the shorter one's
  b_on_a.sleeper_force_n.erase(b_on_a.sleeper_force_n.begin(), b_on_a.sleeper_force_n.begin() + 30);
  EXPECT_LT(sleeper_force_error(a, b_on_a, 50), 5e-3);
  EXPECT_LT(a.summary.end_deflection_ratio, 1e-6);
}

TEST(PaperCase, ControlTooShortTrackIsRefused) {
  TrackCase c;
  c.track.sleeper_count = 14;  // rail from −4.2 m to 3.6 m
  c.vehicle.front_axle_start_x_m = 0.2;
  c.integration.duration_s = 0.05;
  EXPECT_GT(end_deflection_ratio(c), 1e-2);
  EXPECT_THROW((void)simulate_track(c), InvalidInput);
}

TEST(ContactLaws, HertzLosesContactWhereTheLinearLawPulls) {
  TrackCase linear = short_paper_case(1e-4), hertz = short_paper_case(1e-4);
  hertz.contact.law = ContactLaw::hertz;
  const TrackResult l = simulate_track(linear), h = simulate_track(hertz);
  // The 1 mm step throws the wheel off the rail: the linear law goes into tension.
  EXPECT_LT(l.summary.min_contact_force_n[0], 0.0);
  EXPECT_EQ(h.summary.min_contact_force_n[0], 0.0);
  EXPECT_TRUE(h.summary.contact_lost[0]);
}

TEST(ContactLaws, AgreeForASmallDefect) {
  // A 5 µm bump over 5 cm perturbs the load by ~1 %: the linearisation error, 0.375 x² with
  // x = ΔF/(1.5 P0), is ~3e-5 of P0; with integration error the peaks agree to 1e-3.
  TrackCase linear = short_paper_case(1e-5);
  linear.defect.kind = DefectKind::bump;
  linear.defect.height_m = 5e-6;
  linear.defect.length_m = 0.05;
  TrackCase hertz = linear;
  hertz.contact.law = ContactLaw::hertz;
  const TrackResult l = simulate_track(linear), h = simulate_track(hertz);
  EXPECT_TRUE(is_close(h.summary.peak_contact_force_n[0], l.summary.peak_contact_force_n[0], 1e-3, 0.0));
  EXPECT_GT(l.summary.peak_contact_force_n[0], 1.005 * l.summary.static_wheel_load_n[0]);  // it did hit
}

}  // namespace
}  // namespace railvib::vehicle_track
