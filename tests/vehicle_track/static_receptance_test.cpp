// Static and frequency-domain checks of the track: load balance, the beam on an elastic
// foundation, the pinned–pinned resonance, the static limit of the receptance, and the
// time-domain impulse response against the frequency-domain receptance.
#include <cmath>
#include <complex>
#include <numbers>

#include "railvib/common/fft.hpp"
#include "railvib/vehicle_track/coupled_system.hpp"
#include "railvib/vehicle_track/receptance.hpp"
#include "railvib/vehicle_track/time_integration.hpp"
#include "railvib_test.hpp"

namespace railvib::vehicle_track {
namespace {

using railvib::test::is_close;
constexpr double kPi = std::numbers::pi;

TEST(TrackStatics, SleeperForcesSumToTheVehicleWeight) {
  // With free rail ends every newton of the vehicle goes through the ballast; only the linear
  // solve's rounding separates the two (1e-9 relative).
  for (ContactLaw law : {ContactLaw::linear, ContactLaw::hertz}) {
    TrackCase c;
    c.contact.law = law;
    const CoupledSystem system(c);
    const Eigen::VectorXd q = system.static_equilibrium(0.0);
    const double total = system.track().sleeper_forces_n(q, Eigen::VectorXd::Zero(q.size())).sum();
    const VehicleModel& v = c.vehicle;
    const double weight = v.gravity_m_per_s2 * (v.carbody_mass_kg + v.bogie_mass_kg + v.front_axle_mass_kg +
                                                v.rear_axle_mass_kg + v.motor_mass_kg);
    EXPECT_TRUE(is_close(total, weight, 1e-9, 0.0)) << to_string(law);
  }
}

/// Rail deflection under a static point load P above the centre sleeper of a track whose
/// supports (series pad + ballast, k_s = k_p k_b / (k_p + k_b)) are spaced d apart, keeping the
/// foundation modulus k = k_s / d fixed.
double discrete_deflection_m(double spacing_m, double foundation_n_per_m2, double load_n) {
  TrackModel m;
  m.sleeper_spacing_m = spacing_m;
  m.sleeper_count = 2 * static_cast<int>(std::ceil(12.0 / spacing_m)) + 1;  // ±12 m ≈ ±15/β
  m.railpad_stiffness_n_per_m = 2.0 * foundation_n_per_m2 * spacing_m;
  m.ballast_stiffness_n_per_m = 2.0 * foundation_n_per_m2 * spacing_m;  // series: k_s = k d
  const PointLoad load{0.0, [load_n](double) { return load_n; }};
  const CoupledSystem system(m, {load});
  const Eigen::VectorXd q = system.static_equilibrium(0.0);
  return -q[TrackStructure::rail_deflection_dof(system.track().rail_node_at_sleeper(m.sleeper_count / 2))];
}

TEST(TrackStatics, ClosesOnTheBeamOnElasticFoundationAsSleepersCloseUp) {
  // Winkler beam: w(0) = P β / (2 k), β = (k / 4EI)^(1/4) (Hetényi 1946). Discrete supports
  // differ by O((β d)²): the error must shrink with order ~2 and be below 0.1 % at β d ≈ 0.1.
  const TrackModel reference;
  const double ei = reference.rail_youngs_modulus_pa * reference.rail_second_moment_m4;
  const double k = 7.36e7;  // N/m², the shipped track's k_s/d
  const double beta = std::pow(k / (4 * ei), 0.25);
  const double load = 50e3;
  const double winkler = load * beta / (2 * k);
  std::vector<double> errors;
  for (double d : {0.6, 0.3, 0.15, 0.075}) {
    errors.push_back(std::abs(discrete_deflection_m(d, k, load) - winkler) / winkler);
  }
  const double order = std::log2(errors[2] / errors[3]);
  EXPECT_GT(order, 1.7) << "errors " << errors[0] << " " << errors[1] << " " << errors[2] << " " << errors[3];
  EXPECT_LT(errors[3], 1e-3);
  // Control: with pads and ballast added in parallel instead of in series the foundation is
  // four times stiffer and the deflection far off (> 30 %).
  const double parallel = load * std::pow(4 * k / (4 * ei), 0.25) / (2 * 4 * k);
  EXPECT_FALSE(is_close(discrete_deflection_m(0.075, k, load), parallel, 0.3, 0.0));
}

TEST(Receptance, MidspanPeakIsThePinnedPinnedResonance) {
  // f_pp = (π/d)² √(EI/m) / 2π: 1422.8 Hz for UIC60 on 0.6 m spans; the issue asks for 2 %.
  const TrackModel m;
  const double ei = m.rail_youngs_modulus_pa * m.rail_second_moment_m4;
  const double f_pp =
      std::pow(kPi / m.sleeper_spacing_m, 2) * std::sqrt(ei / m.rail_mass_per_length_kg_per_m) / (2 * kPi);
  const auto mid = track_receptance(m, ReceptancePosition::midspan, 1000.0, 2000.0, 1.0);
  const auto peak = std::max_element(mid.begin(), mid.end(), [](const auto& a, const auto& b) {
    return std::abs(a.receptance_m_per_n) < std::abs(b.receptance_m_per_n);
  });
  EXPECT_TRUE(is_close(peak->frequency_hz, f_pp, 0.02, 0.0));
  // The mode has nodes at the sleepers: at f_pp mid-span moves several times more than the rail
  // above a sleeper (5.2 for this track; bound 3).
  const auto at_mid =
      track_receptance(m, ReceptancePosition::midspan, peak->frequency_hz, peak->frequency_hz, 1.0);
  const auto at_sleeper =
      track_receptance(m, ReceptancePosition::sleeper, peak->frequency_hz, peak->frequency_hz, 1.0);
  EXPECT_GT(std::abs(at_mid.front().receptance_m_per_n),
            3.0 * std::abs(at_sleeper.front().receptance_m_per_n));
  // Control: a span of 0.55 m moves the peak by 19 %, outside the 2 % band.
  EXPECT_FALSE(is_close(peak->frequency_hz, f_pp * std::pow(0.6 / 0.55, 2), 0.02, 0.0));
}

TEST(Receptance, LowFrequencyLimitIsTheStaticTrackStiffness) {
  // At 0.05 Hz the inertia and damping terms are (ω/ω_track)² ~ 1e-7 and ω c/k ~ 1e-4 of k:
  // the receptance equals 1/k_static (solved by a separate Cholesky path) to 2e-4.
  const TrackModel m;
  for (ReceptancePosition p : {ReceptancePosition::sleeper, ReceptancePosition::midspan}) {
    const double k_static = static_track_stiffness_n_per_m(m, p);
    const auto r = track_receptance(m, p, 0.05, 0.05, 1.0);
    EXPECT_TRUE(is_close(r.front().receptance_m_per_n.real(), 1.0 / k_static, 2e-4, 0.0)) << to_string(p);
    EXPECT_GT(r.front().receptance_m_per_n.real(), 0.0);  // displacement follows the force
    EXPECT_LT(r.front().receptance_m_per_n.imag(), 0.0);  // e^{+iωt}: the response lags
  }
}

TEST(Receptance, TimeDomainImpulseResponseMatchesFrequencyDomain) {
  // A 2 ms Hann force pulse at mid-span, integrated by IDA; the transfer W(f)/P(f) of the
  // sampled histories must equal α(f). BDF2 at h <= 20 µs has a phase error ~(ωh)²/12 < 1e-3
  // up to 600 Hz; the response has decayed to < 1e-4 of its peak at 0.2 s. Bound: 2 %.
  const TrackModel m;
  const double x = receptance_point_x_m(m, ReceptancePosition::midspan);
  const double width = 2e-3, amplitude = 10e3;
  const PointLoad pulse{x, [=](double t) {
                          return (t > 0.0 && t < width) ? amplitude * std::pow(std::sin(kPi * t / width), 2)
                                                        : 0.0;
                        }};
  const CoupledSystem system(m, {pulse});
  IntegrationOptions o;
  o.duration_s = 0.2;
  o.output_step_s = 2e-5;
  o.relative_tolerance = 1e-7;
  o.displacement_tolerance_m = 1e-13;
  o.velocity_tolerance_m_per_s = 1e-10;
  StepLimits limits;
  limits.default_s = limits.defect_s = 2e-5;
  const RailPoint point = system.track().locate(x);
  std::vector<double> w, p;
  (void)integrate(system, o, limits,
                  [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&) {
                    double deflection = 0.0;
                    for (int a = 0; a < 4; ++a) deflection += point.shape[a] * q[point.dofs[a]];
                    w.push_back(-deflection);  // downward, as the force
                    p.push_back(pulse.force_n_of_time(t));
                  });
  const Spectrum wf = real_fourier_transform(w, o.output_step_s);
  const Spectrum pf = real_fourier_transform(p, o.output_step_s);
  int compared = 0, conjugate_mismatches = 0;
  for (std::size_t k = 0; k < wf.frequency_hz.size(); ++k) {
    const double f = wf.frequency_hz[k];
    if (f < 20.0 || f > 600.0) continue;
    const std::complex<double> transfer = wf.value[k] / pf.value[k];
    const auto alpha = track_receptance(m, ReceptancePosition::midspan, f, f, 1.0).front().receptance_m_per_n;
    EXPECT_LT(std::abs(transfer - alpha), 0.02 * std::abs(alpha)) << "f " << f;
    // Control: the other sign convention (e^{−iωt}, the conjugate) must not pass.
    if (std::abs(transfer - std::conj(alpha)) > 0.02 * std::abs(alpha)) ++conjugate_mismatches;
    ++compared;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(conjugate_mismatches, compared / 2);
}

}  // namespace
}  // namespace railvib::vehicle_track
