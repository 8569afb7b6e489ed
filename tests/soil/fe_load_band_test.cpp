// The FE soil's load band (fe_simulation.hpp band_limited_loads): the soil is at rest before
// t = 0, so the load is band-limited as zero before its onset, and the run starts before t = 0 to
// apply the zero-phase filter's precursor. The FE is linear and time-invariant: its velocity has
// energy above the load band 1.25 f_max only where its load has. Checked on the fe-halfspace
// validation case at its quick settings (40 ms Hann pulse of 10 kN on a 0.5 m disc, f_max 30 Hz,
// homogeneous soil, 0.2 s at Δt = 0.2 ms, surface receivers at 2 and 8 m): the load and the
// velocity carry next to nothing above the band, and the velocity agrees with the halfspace
// reference without further filtering. Control: the same pulse filtered as if mirrored before
// t = 0 and cut there (the FE's earlier filter) still jumps in curvature at t = 0, as the
// unfiltered pulse does, and the FE puts 6–17 % of its velocity's energy above the band.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "disc_reference.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/fe_simulation.hpp"
#include "railvib/soil/surface.hpp"
#include "railvib/soil/volume_locator.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::soil {
namespace {

constexpr double kFmaxHz = 30.0;      // the fe-halfspace case's quick settings
constexpr double kDtS = 2e-4;         // load and output sampling [s]
constexpr double kDurationS = 0.2;    // record [s]
constexpr double kPulseS = 0.04;      // Hann pulse length [s]
constexpr double kPeakN = 1e4;        // pulse peak [N]
constexpr double kDiscRadiusM = 0.5;  // load footprint

/// The fe-halfspace case's homogeneous soil (K2009's validation halfspace, β 0.0002).
std::vector<SoilLayer> validation_soil() {
  auto profile = test::homogeneous();
  profile[0].damping_ratio = 0.0002;
  return profile;
}

FeSoilOptions quick_options() {
  FeSoilOptions o;
  o.fmax_hz = kFmaxHz;
  return o;
}

/// F(t_i) [N], t_i = i Δt on [0, kDurationS], of `pulse(t)`.
template <class Pulse>
std::vector<double> history(Pulse pulse) {
  std::vector<double> f;
  for (std::size_t i = 0; static_cast<double>(i) * kDtS <= kDurationS + 1e-12; ++i)
    f.push_back(pulse(static_cast<double>(i) * kDtS));
  return f;
}

std::vector<double> hann_pulse() {
  return history([](double t) {
    return t < kPulseS ? kPeakN * std::pow(std::sin(std::numbers::pi * t / kPulseS), 2) : 0.0;
  });
}

FeLoads disc_loads(const std::vector<double>& force_n) {
  return test::disc_loads(force_n, kDtS, kDiscRadiusM);
}

/// The share of Σ|X(f)|² above `frequency_hz` of a record that is 0 before and after it (zero-
/// padded to 8 times its length, so that the padding does not wrap it around).
double energy_share_above(const std::vector<double>& x, double dt_s, double frequency_hz) {
  const Spectrum s = real_fourier_transform(x, dt_s, 8 * x.size());
  double all = 0.0, above = 0.0;
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    all += std::norm(s.value[k]);
    if (s.frequency_hz[k] > frequency_hz) above += std::norm(s.value[k]);
  }
  return above / all;
}

/// Vertical surface velocities [receiver][step] (v^{n+½}) of the FE model of run_fe_soil (mesh,
/// Rayleigh damping, dashpots, time step) under `applied` [N] on the disc, the sample i at
/// t = i Δt, from rest at t = 0 of that record: one explicit loop with the load given as it is.
std::vector<std::vector<double>> fe_velocities(const std::vector<double>& applied,
                                               const std::vector<double>& distances_m, double& step_s) {
  const auto profile = validation_soil();
  const FeSoilOptions o = quick_options();
  const Mesh mesh = fe_soil_mesh(profile, o);
  const ElasticOperator k(mesh, elasticities(profile));
  const RayleighCoefficients c = rayleigh_for_damping_ratio(profile[0].damping_ratio, 0.1 * kFmaxHz, kFmaxHz);
  step_s = o.time_step_factor * damped_time_step_limit_s(critical_time_step_s(k, 100), c.b_s);
  CentralDifference solver(k, lysmer_dashpots(mesh, profile), step_s);
  solver.set_fixed_dofs(symmetry_constraints(mesh));
  solver.set_rayleigh_damping(k.layer_weighted_mass({c.a_per_s}), {c.b_s});
  const SurfaceLocator surface(mesh);
  const NodalWeights load = footprint_weights(surface, disc_loads(applied).footprints.front());
  const VolumeLocator volume(mesh);
  std::vector<NodalWeights> receivers;
  for (double r : distances_m) receivers.push_back(*volume.locate(Eigen::Vector3d(0.0, r, 0.0)));
  std::vector<std::vector<double>> v(distances_m.size());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()));
  const double end_s = static_cast<double>(applied.size() - 1) * kDtS;
  while (solver.time_s() < end_s) {
    const double x = solver.time_s() / kDtS;
    const auto i = std::min(static_cast<std::size_t>(x), applied.size() - 2);
    const double w = x - static_cast<double>(i);
    const double fz = -((1.0 - w) * applied[i] + w * applied[i + 1]);  // downward load, z up
    for (std::size_t a = 0; a < load.nodes.size(); ++a) f[3 * load.nodes[a] + 2] = fz * load.weights[a];
    solver.step(f);
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      double vz = 0.0;
      for (std::size_t a = 0; a < receivers[j].nodes.size(); ++a)
        vz += receivers[j].weights[a] * solver.velocity()[3 * receivers[j].nodes[a] + 2];
      v[j].push_back(vz);
    }
  }
  return v;
}

TEST(FeSoilLoadBand, TheLoadIsBandLimitedFromItsOnset) {
  // The Hann pulse jumps in curvature at t = 0 and t = 40 ms (F'' = 2π² F/T² = 1.2e8 N/s²), so
  // that 0.52 % of its energy lies above f_c = 1.25 f_max = 37.5 Hz. Band-limited as zero before
  // t = 0, and applied from the start of its precursor (above 1e-3 of the peak), measured 2.4e-7
  // remain; the bound 1e-5 leaves a factor 40, and lies 250 times below the control's 2.5e-3
  // (the pulse filtered as if mirrored before t = 0 and cut there: half the pulse's share, that
  // of its onset).
  constexpr double kMaxShare = 1e-5;
  constexpr double kMinControlShare = 1e-3;
  const FeSoilOptions o = quick_options();
  const double band_hz = load_band_limit_hz(o);
  const FeLoads loads = disc_loads(hann_pulse());
  const BandLimitedLoads applied = band_limited_loads(o, loads);
  const double share = energy_share_above(applied.forces_n.front(), kDtS, band_hz);
  const double control =
      energy_share_above(low_pass_filtered(loads.forces_n.front(), kDtS, band_hz, 0.2), kDtS, band_hz);
  std::printf(
      "load energy above %.1f Hz: band-limited from its onset %.3g (lead %.3f s), cut at t = 0 %.3g\n",
      band_hz, share, applied.lead_s(), control);
  EXPECT_LT(share, kMaxShare);
  EXPECT_GT(control, kMinControlShare);
  // The precursor search spans 2/W = 10/f_c = 0.267 s; the pulse's is above 1e-3 of the peak from
  // −0.156 s (measured). The samples from t = 0 on follow.
  EXPECT_GT(applied.lead_s(), 0.1);
  EXPECT_LE(applied.lead_s(), 10.0 / band_hz + kDtS);
  EXPECT_EQ(applied.forces_n.front().size(), applied.lead_samples + loads.forces_n.front().size());

  // A load that is band-limited already and at rest at both ends (a Gaussian of σ = 20 ms at
  // 0.1 s: its spectrum e^{−(2πfσ)²/2} of its value at 0 Hz is below 1e-4 above 34 Hz, and it is
  // 3.7e-6 of its peak at the ends) needs no lead and passes unchanged but for what the taper
  // takes between f_max = 30 Hz (8e-4) and f_c: measured 2.9e-5 of the peak; bound 1e-4.
  constexpr double kUnchanged = 1e-4;  // of the peak
  const FeLoads smooth =
      disc_loads(history([](double t) { return kPeakN * std::exp(-0.5 * std::pow((t - 0.1) / 0.02, 2)); }));
  const BandLimitedLoads same = band_limited_loads(o, smooth);
  EXPECT_EQ(same.lead_samples, 0u);
  double largest_change = 0.0;
  for (std::size_t i = 0; i < smooth.forces_n.front().size(); ++i)
    largest_change =
        std::max(largest_change, std::abs(same.forces_n.front()[i] - smooth.forces_n.front()[i]));
  EXPECT_LT(largest_change, kUnchanged * kPeakN) << "largest change " << largest_change << " N";
}

TEST(FeSoilLoadBand, TheVelocityHasNoEnergyAboveTheLoadBandAndMatchesTheHalfspaceUnfiltered) {
  // run_fe_soil under the Hann pulse: the share of the vertical velocity's energy above the load
  // band over the record (its real DFT, as fe-halfspace's energy_share_above) at 2 and 8 m.
  // Measured 0.85 % and 0.67 % (before band_limited_loads: 5.5 % and 17 %). What remains is the
  // record's start: the response to the precursor is not 0 at t = 0 (the halfspace reference,
  // band-limited to the same band and so without energy above it, shows 0.31 % and 0.09 % on
  // this record). Bound 2 %: a factor 2.4 above the measured, 2.7 below the earlier 5.5 %.
  constexpr double kMaxShare = 0.02;
  // Unfiltered against the halfspace reference at 2 m (its mesh error at 8 elements per
  // wavelength is smallest there): measured peak ratio 0.974 and correlation 0.990 (before:
  // 1.246 and 0.952); the bounds are those of SoilLamb, 5 % and 0.98.
  constexpr double kPeakTolerance = 0.05;
  constexpr double kMinCorrelation = 0.98;
  const auto profile = validation_soil();
  const FeSoilOptions o = quick_options();
  const std::vector<double> distances{2.0, 8.0};
  std::vector<Receiver> receivers;
  for (double r : distances) receivers.push_back({"r", 0.0, r, 0.0});
  const FeLoads loads = disc_loads(hann_pulse());
  const FeRunResult fe = run_fe_soil(profile, o, loads, receivers);
  const auto reference =
      test::disc_reference(profile, o, loads.forces_n.front(), kDtS, kDiscRadiusM, receivers);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const std::vector<double>& a = fe.velocity_m_per_s[j][2];
    std::vector<double> b = reference.velocity_m_per_s[j][2];
    b.resize(a.size());
    const Spectrum sa = real_fourier_transform(a, kDtS);
    double all = 0.0, above = 0.0;
    for (std::size_t k = 0; k < sa.value.size(); ++k) {
      all += std::norm(sa.value[k]);
      if (sa.frequency_hz[k] > load_band_limit_hz(o)) above += std::norm(sa.value[k]);
    }
    double ab = 0.0, aa = 0.0, bb = 0.0, peak_a = 0.0, peak_b = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ab += a[i] * b[i];
      aa += a[i] * a[i];
      bb += b[i] * b[i];
      peak_a = std::max(peak_a, std::abs(a[i]));
      peak_b = std::max(peak_b, std::abs(b[i]));
    }
    const double correlation = ab / std::sqrt(aa * bb);
    std::printf(
        "r = %.0f m: energy above the band %.4f (lead %.3f s); unfiltered peak ratio %.4f, correlation "
        "%.4f\n",
        distances[j], above / all, fe.load_lead_s, peak_a / peak_b, correlation);
    EXPECT_LT(above / all, kMaxShare) << "r = " << distances[j];
    if (distances[j] == 2.0) {
      EXPECT_TRUE(railvib::test::is_close(peak_a / peak_b, 1.0, 0.0, kPeakTolerance));
      EXPECT_GE(correlation, kMinCorrelation);
    }
  }
}

TEST(FeSoilLoadBand, ALoadCutAtItsOnsetPutsEnergyAboveTheBand) {
  // The cause, on one explicit loop (the model of run_fe_soil) driven two ways, the energy share
  // above the band taken over the whole run (lead included, so no record start cuts the
  // response): by band_limited_loads (measured 0.04 % at 2 m, 0.38 % at 8 m) and by the pulse
  // filtered as if mirrored before t = 0 and cut there (measured 5.7 % and 17 %). The FE
  // amplifies the cut onset's content between 45 and 110 Hz (3–6 elements per wavelength) 1.4–3.5
  // times over the halfspace's, but nothing above the band comes from elsewhere: not from the
  // output's interpolation (none here), nor a mode or the time step (a third of the step changes
  // the shares by < 0.01).
  constexpr double kMaxShare = 0.01;         // band-limited: 2.6 × the measured 0.38 %
  constexpr double kMinControlShare = 0.03;  // cut: half the measured 5.7 %
  const FeSoilOptions o = quick_options();
  const double band_hz = load_band_limit_hz(o);
  const FeLoads loads = disc_loads(hann_pulse());
  const BandLimitedLoads applied = band_limited_loads(o, loads);
  const std::vector<double> cut = low_pass_filtered(loads.forces_n.front(), kDtS, band_hz, 0.2);
  const std::vector<double> distances{2.0, 8.0};
  double step_s = 0.0;
  const auto fixed = fe_velocities(applied.forces_n.front(), distances, step_s);
  const auto control = fe_velocities(cut, distances, step_s);
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const double fixed_share = energy_share_above(fixed[j], step_s, band_hz);
    const double control_share = energy_share_above(control[j], step_s, band_hz);
    std::printf("r = %.0f m: velocity energy above %.1f Hz, band-limited load %.4f, load cut at t = 0 %.4f\n",
                distances[j], band_hz, fixed_share, control_share);
    EXPECT_LT(fixed_share, kMaxShare) << "r = " << distances[j];
    EXPECT_GT(control_share, kMinControlShare) << "r = " << distances[j];
  }
}

}  // namespace
}  // namespace railvib::soil
