// Accuracy tests of the track support identification (identification/track_fit.hpp) and of its
// fast forward model (track_receptance_model.hpp): the model against vehicle_track's
// track_receptance, its analytic derivatives against central differences, the recovery of the
// Brussels T2000 support from a noisy synthetic receptance, a control with the wrong model
// structure that must be flagged, and the error paths.
//
// Measured on the 2-core build machine (Release, load average 5–8 from other engineers'
// builds), numbers printed by each test:
//   model vs track_receptance: max relative difference 2.4e-13 (midspan), 2.6e-13 (sleeper),
//   1.3e-13 (N_n = 3), 2.9e-15 (N_n = 1); 399 frequencies in 0.01–0.02 s against 0.3–0.4 s;
//   Jacobian vs central differences: 2.7e-8 of the column maximum;
//   recovery (2 % / 2°, 20–2000 Hz, seed 1): k_p −0.11 %, c_p +0.41 %, k_b +0.76 %, c_b −0.74 %,
//   fits 0.5–0.9 s; two-layer ballast control flagged (RMS 1.03 dB, lag-1 autocorrelation 0.86,
//   reduced χ² 23.6), clean data not (0.18 dB, −0.04, 0.99).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib/identification/track_fit.hpp"
#include "railvib/identification/track_receptance_model.hpp"
#include "railvib/vehicle_track/receptance.hpp"
#include "railvib_test.hpp"

namespace railvib::identification {
namespace {

using Complex = std::complex<double>;
using vehicle_track::TrackModel;

/// Both models solve the same equations by different eliminations; rounding is ~cond · eps with
/// cond ~1e3 near the pinned–pinned resonance (measured 2.6e-13). 1e-10 as the brief requires.
constexpr double kModelAgreement = 1.0e-10;
/// Central differences with h = cbrt(eps) (relative) have truncation and rounding errors of
/// ~eps^{2/3} ≈ 4e-11 relative to the derivative's scale; 1e-6 leaves a wide margin and still
/// catches any wrong term (a wrong sign or factor is an O(1) error).
constexpr double kDerivativeAgreement = 1.0e-6;
/// Required accuracy of the recovered values (the brief): stiffnesses 3 %, dampings 10 %.
constexpr double kStiffnessTolerance = 0.03;
constexpr double kDampingTolerance = 0.10;
/// The fit must take at most this on the 2-core machine.
constexpr double kMaxFitWallTime_s = 2.0;
/// The synthetic measurement: 20–2000 Hz every 5 Hz (an FFT line spacing), 2 % / 2° noise.
constexpr double kFmin_hz = 20.0;
constexpr double kFmax_hz = 2000.0;
constexpr double kDf_hz = 5.0;
constexpr unsigned kNoiseSeed = 1;

std::vector<double> measurement_frequencies() {
  std::vector<double> f;
  for (double x = kFmin_hz; x <= kFmax_hz + 1e-9; x += kDf_hz) f.push_back(x);
  return f;
}

/// The truth with every fitted support value scaled (the sleeper mass stays unless asked).
TrackModel scaled_support(TrackModel t, double factor, bool sleeper_mass_too = false) {
  t.railpad_stiffness_n_per_m *= factor;
  t.railpad_damping_n_s_per_m *= factor;
  t.ballast_stiffness_n_per_m *= factor;
  t.ballast_damping_n_s_per_m *= factor;
  if (sleeper_mass_too) t.sleeper_mass_kg *= factor;
  return t;
}

std::vector<double> support_values(const TrackModel& t) {
  return {t.railpad_stiffness_n_per_m, t.railpad_damping_n_s_per_m, t.ballast_stiffness_n_per_m,
          t.ballast_damping_n_s_per_m, t.sleeper_mass_kg};
}

void print_fit(const char* title, const TrackFitResult& r, const TrackModel& truth) {
  std::printf("%s\n%s", title, r.brief_report().c_str());
  const std::vector<double> true_values = support_values(truth);
  for (std::size_t j = 0; j < r.final_values.size(); ++j) {
    std::printf("  %-27s error %+8.3f %%, sigma %6.3f %%, (value - truth)/sigma %+6.2f\n",
                r.parameter_names[j].c_str(), 100.0 * (r.final_values[j] / true_values[j] - 1.0),
                100.0 * r.standard_deviations[j] / r.final_values[j],
                (r.final_values[j] - true_values[j]) / r.standard_deviations[j]);
  }
  std::printf("  correlation:\n");
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    std::printf("   ");
    for (Eigen::Index j = 0; j < r.correlation.cols(); ++j) std::printf(" %+7.3f", r.correlation(i, j));
    std::printf("\n");
  }
}

/// The message of the InvalidInput that `call` throws (fails the test if none is thrown).
template <class Call>
std::string invalid_input_message(Call call) {
  try {
    call();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput thrown";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// The forward model

/// The fast model equals vehicle_track::track_receptance (the assembled sparse LU) at both
/// positions, also for geometries where the load is inside an element (N_n = 3), where the spans
/// have no interior node (N_n = 1), and for an odd sleeper count.
TEST(TrackReceptanceModel, EqualsTrackReceptance) {
  struct Case {
    const char* name;
    int sleepers;
    int elements_per_span;
  };
  for (const Case& c :
       {Case{"default (100 sleepers, 4 elements/span)", 100, 4}, Case{"31 sleepers, 3 elements/span", 31, 3},
        Case{"20 sleepers, 1 element/span", 20, 1}}) {
    TrackModel track;
    track.sleeper_count = c.sleepers;
    track.elements_per_span = c.elements_per_span;
    for (ReceptancePosition position : {ReceptancePosition::midspan, ReceptancePosition::sleeper}) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<vehicle_track::ReceptanceSample> reference =
          vehicle_track::track_receptance(track, position, 10.0, 2000.0, 5.0);
      const auto t1 = std::chrono::steady_clock::now();
      std::vector<double> f;
      for (const auto& sample : reference) f.push_back(sample.frequency_hz);
      const TrackReceptanceModel model(track, position);
      const std::vector<Complex> alpha = model.receptance_m_per_n(f);
      const auto t2 = std::chrono::steady_clock::now();
      double largest = 0.0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double difference =
            std::abs(alpha[i] - reference[i].receptance_m_per_n) / std::abs(reference[i].receptance_m_per_n);
        largest = std::max(largest, difference);
        ASSERT_LE(difference, kModelAgreement) << c.name << " at " << f[i] << " Hz";
      }
      std::printf(
          "%s, %s: %zu frequencies, max relative difference %.2e; track_receptance %.3f s, fast %.4f s\n",
          c.name, vehicle_track::to_string(position), f.size(), largest,
          std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
    }
  }
}

/// The static limit equals vehicle_track::static_track_stiffness_n_per_m.
TEST(TrackReceptanceModel, StaticLimitEqualsStaticStiffness) {
  const TrackModel track;
  for (ReceptancePosition position : {ReceptancePosition::midspan, ReceptancePosition::sleeper}) {
    const TrackReceptanceModel model(track, position);
    std::vector<Complex> alpha;
    model.evaluate({0.0}, {seat_stiffness(track, 0.0).value_n_per_m}, alpha);
    EXPECT_TRUE(test::is_close(1.0 / alpha[0].real(),
                               vehicle_track::static_track_stiffness_n_per_m(track, position),
                               kModelAgreement, 0.0));
    EXPECT_EQ(alpha[0].imag(), 0.0);
  }
}

/// ∂α/∂s of eq. (3) and the seat-stiffness derivatives of eq. (1) against central differences.
TEST(TrackReceptanceModel, SensitivitiesMatchCentralDifferences) {
  const TrackModel track;
  const TrackReceptanceModel model(track, ReceptancePosition::midspan);
  const double h = std::cbrt(std::numeric_limits<double>::epsilon());
  for (double f_hz : {20.0, 130.0, 700.0, 1420.0, 2000.0}) {
    const double w = 2.0 * std::numbers::pi * f_hz;
    const Complex s = seat_stiffness(track, w).value_n_per_m;
    std::vector<Complex> alpha, d_alpha, plus, minus;
    model.evaluate({w}, {s}, alpha, &d_alpha);
    // α is holomorphic in s, so a real step gives the complex derivative.
    const double step = h * std::abs(s);
    model.evaluate({w}, {s + step}, plus);
    model.evaluate({w}, {s - step}, minus);
    const Complex central = (plus[0] - minus[0]) / (2.0 * step);
    EXPECT_LE(std::abs(central - d_alpha[0]), kDerivativeAgreement * std::abs(d_alpha[0])) << f_hz << " Hz";

    const SeatStiffness analytic = seat_stiffness(track, w);
    auto numeric = [&](double TrackModel::*field) {
      TrackModel up = track, down = track;
      const double dp = h * track.*field;
      up.*field += dp;
      down.*field -= dp;
      return (seat_stiffness(up, w).value_n_per_m - seat_stiffness(down, w).value_n_per_m) / (2.0 * dp);
    };
    const std::pair<double TrackModel::*, Complex> checks[] = {
        {&TrackModel::railpad_stiffness_n_per_m, analytic.d_railpad_stiffness},
        {&TrackModel::railpad_damping_n_s_per_m, analytic.d_railpad_damping},
        {&TrackModel::ballast_stiffness_n_per_m, analytic.d_ballast_stiffness},
        {&TrackModel::ballast_damping_n_s_per_m, analytic.d_ballast_damping},
        {&TrackModel::sleeper_mass_kg, analytic.d_sleeper_mass}};
    for (const auto& [field, derivative] : checks) {
      EXPECT_LE(std::abs(numeric(field) - derivative), kDerivativeAgreement * std::abs(derivative))
          << f_hz << " Hz";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The cost and its Jacobian

/// The analytic Jacobian ∂r/∂ln p of the cost that fit_track minimises against central
/// differences of the residuals, at a point away from the optimum (support ×1.2), with and
/// without the sleeper mass among the parameters.
TEST(TrackFit, ResidualJacobianMatchesCentralDifferences) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, kNoiseSeed);
  const double h = std::cbrt(std::numeric_limits<double>::epsilon());
  for (bool fit_mass : {false, true}) {
    TrackFitOptions options;
    options.fit_sleeper_mass = fit_mass;
    options.magnitude_weight = 2.0;  // weights other than 1 must scale the rows
    options.phase_weight = 0.5;
    const TrackModel point = scaled_support(truth, 1.2, fit_mass);
    const TrackFitResiduals at = evaluate_track_fit_residuals(point, f, data, options);
    const std::size_t n = at.parameter_names.size(), m = at.residuals.size();
    ASSERT_EQ(n, fit_mass ? 5U : 4U);
    ASSERT_EQ(m, 2 * f.size());
    ASSERT_EQ(at.jacobian.size(), m * n);
    double worst = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<double> values = support_values(point);
      auto model_with = [&](double factor) {
        TrackModel t = point;
        double* fields[] = {&t.railpad_stiffness_n_per_m, &t.railpad_damping_n_s_per_m,
                            &t.ballast_stiffness_n_per_m, &t.ballast_damping_n_s_per_m, &t.sleeper_mass_kg};
        *fields[j] = values[j] * factor;
        return t;
      };
      // A step h in ln p_j.
      const TrackFitResiduals up = evaluate_track_fit_residuals(model_with(std::exp(h)), f, data, options);
      const TrackFitResiduals down = evaluate_track_fit_residuals(model_with(std::exp(-h)), f, data, options);
      double scale = 0.0;
      for (std::size_t i = 0; i < m; ++i) scale = std::max(scale, std::abs(at.jacobian[i * n + j]));
      ASSERT_GT(scale, 0.0) << at.parameter_names[j];
      for (std::size_t i = 0; i < m; ++i) {
        const double central = (up.residuals[i] - down.residuals[i]) / (2.0 * h);
        const double error = std::abs(central - at.jacobian[i * n + j]) / scale;
        worst = std::max(worst, error);
        ASSERT_LE(error, kDerivativeAgreement) << at.parameter_names[j] << ", residual " << i;
      }
    }
    std::printf("Jacobian (%s): largest |central difference − analytic| / column max = %.2e\n",
                fit_mass ? "with m_s" : "k_p, c_p, k_b, c_b", worst);
  }
}

// ---------------------------------------------------------------------------------------------
// Recovery of the truth

struct RecoveryCase {
  double start_factor;
  InitialGuess initial_guess;
};

std::string recovery_title(const RecoveryCase& c) {
  return std::string("start x") + std::to_string(c.start_factor).substr(0, 3) + ", initial guess " +
         (c.initial_guess == InitialGuess::from_data ? "from_data" : "from_start");
}

/// gtest prints the parameter with this (instead of its bytes).
void PrintTo(const RecoveryCase& c, std::ostream* out) { *out << recovery_title(c); }

class RecoversTheSupport : public ::testing::TestWithParam<RecoveryCase> {};

/// 2 % / 2° noise, 20–2000 Hz, midspan; the start model's support ×1.5 or ×0.5 (m_s exact, not
/// fitted). With from_data the start is run 1 of the multi-start; with from_start it is run 0.
/// Measured (seed 1), the same optimum from all four set-ups: k_p −0.11 % (σ 1.01 %),
/// c_p +0.41 % (σ 0.35 %), k_b +0.76 % (σ 0.63 %), c_b −0.74 % (σ 1.49 %); largest |correlation|
/// 0.35 (k_p–k_b); initial guess from the data k_p +17 %, c_p −14 %, k_b −21 %, c_b +87 %;
/// 5–8 iterations in the best run, 34–54 over the 6 runs, all 6 at the best cost; 0.54–0.87 s.
TEST_P(RecoversTheSupport, FromAStartFiftyPercentOff) {
  const RecoveryCase c = GetParam();
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, kNoiseSeed);
  TrackFitOptions options;
  options.initial_guess = c.initial_guess;
  const TrackFitResult r = fit_track(scaled_support(truth, c.start_factor), f, data, options);
  print_fit(recovery_title(c).c_str(), r, truth);

  const std::vector<double> expected = support_values(truth);
  EXPECT_TRUE(test::is_close(r.final_values[0], expected[0], kStiffnessTolerance, 0.0)) << "k_p";
  EXPECT_TRUE(test::is_close(r.final_values[1], expected[1], kDampingTolerance, 0.0)) << "c_p";
  EXPECT_TRUE(test::is_close(r.final_values[2], expected[2], kStiffnessTolerance, 0.0)) << "k_b";
  EXPECT_TRUE(test::is_close(r.final_values[3], expected[3], kDampingTolerance, 0.0)) << "c_b";
  EXPECT_TRUE(r.converged) << r.termination_message;
  EXPECT_FALSE(r.poor_fit) << r.poor_fit_reason;
  EXPECT_TRUE(r.covariance_ok);
  for (std::size_t j = 0; j < r.identifiable.size(); ++j)
    EXPECT_TRUE(r.identifiable[j]) << r.parameter_names[j];
  EXPECT_GE(r.runs_at_best, 1);
  EXPECT_EQ(r.runs, options.multistart_count);
  EXPECT_EQ(r.frequency_count, static_cast<int>(f.size()));
  EXPECT_LE(r.wall_time_s, kMaxFitWallTime_s);
}

INSTANTIATE_TEST_SUITE_P(
    TrackFit, RecoversTheSupport,
    ::testing::Values(RecoveryCase{1.5, InitialGuess::from_data}, RecoveryCase{0.5, InitialGuess::from_data},
                      RecoveryCase{1.5, InitialGuess::from_start},
                      RecoveryCase{0.5, InitialGuess::from_start}),
    [](const ::testing::TestParamInfo<RecoveryCase>& param_info) {
      return std::string(param_info.param.start_factor > 1.0 ? "StartTimes1p5" : "StartTimes0p5") +
             (param_info.param.initial_guess == InitialGuess::from_data ? "GuessFromData" : "GuessFromStart");
    });

/// The same over the sleeper (the other measurement position), start ×1.5. Measured: errors
/// −0.45 %, +0.77 %, +0.84 %, −0.71 % (σ 1.1 %, 0.5 %, 0.6 %, 1.5 %), 0.55 s.
TEST(TrackFit, RecoversTheSupportOverASleeper) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data =
      synthetic_receptance(truth, ReceptancePosition::sleeper, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, kNoiseSeed);
  TrackFitOptions options;
  options.position = ReceptancePosition::sleeper;
  const TrackFitResult r = fit_track(scaled_support(truth, 1.5), f, data, options);
  print_fit("over a sleeper, start x1.5", r, truth);
  const std::vector<double> expected = support_values(truth);
  EXPECT_TRUE(test::is_close(r.final_values[0], expected[0], kStiffnessTolerance, 0.0)) << "k_p";
  EXPECT_TRUE(test::is_close(r.final_values[1], expected[1], kDampingTolerance, 0.0)) << "c_p";
  EXPECT_TRUE(test::is_close(r.final_values[2], expected[2], kStiffnessTolerance, 0.0)) << "k_b";
  EXPECT_TRUE(test::is_close(r.final_values[3], expected[3], kDampingTolerance, 0.0)) << "c_b";
  EXPECT_FALSE(r.poor_fit) << r.poor_fit_reason;
  EXPECT_LE(r.wall_time_s, kMaxFitWallTime_s);
}

/// With m_s fitted too (start ×1.5 on all five), k_b and m_s trade off (both set the sleeper's
/// bounce frequency): their correlation exceeds 0.95 and both must be reported as not
/// identifiable; the truth stays within 3 σ of every estimate (the linearised σ is honest).
/// Measured (seed 1): correlation(k_b, m_s) = 0.966, (k_p, k_b) = −0.89; errors −0.6 %, +0.4 %,
/// +1.4 %, −0.7 %, +0.6 % (σ 2.1 %, 0.35 %, 2.4 %, 1.5 %, 2.4 %).
TEST(TrackFit, FlagsTheBallastSleeperMassTradeOff) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, kNoiseSeed);
  TrackFitOptions options;
  options.fit_sleeper_mass = true;
  const TrackFitResult r = fit_track(scaled_support(truth, 1.5, true), f, data, options);
  print_fit("with the sleeper mass, start x1.5", r, truth);
  ASSERT_EQ(r.final_values.size(), 5U);
  EXPECT_GT(std::abs(r.correlation(2, 4)), 0.95);
  EXPECT_FALSE(r.identifiable[2]);
  EXPECT_FALSE(r.identifiable[4]);
  const std::vector<double> expected = support_values(truth);
  for (std::size_t j = 0; j < 5; ++j) {
    EXPECT_LE(std::abs(r.final_values[j] - expected[j]), 3.0 * r.standard_deviations[j])
        << r.parameter_names[j];
  }
  EXPECT_FALSE(r.poor_fit) << r.poor_fit_reason;
}

/// Thinning to at most 60 log-spaced frequencies keeps the band's ends and never more points;
/// the estimates stay within 3 σ (σ grows by about √(397/n_f)). Measured: 54 frequencies, errors
/// +0.2 %, +0.4 %, +0.6 %, +0.7 % (σ 1.5 %, 1.1 %, 1.0 %, 2.4 %), 0.1–0.2 s.
TEST(TrackFit, ThinsToLogSpacedFrequencies) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, kNoiseSeed);
  TrackFitOptions options;
  options.max_points = 60;
  const TrackFitResult r = fit_track(scaled_support(truth, 1.5), f, data, options);
  print_fit("thinned to <= 60 frequencies", r, truth);
  EXPECT_LE(r.frequency_count, options.max_points);
  EXPECT_GE(r.frequency_count, options.max_points / 2);  // duplicates at the low end merge
  EXPECT_EQ(r.band_min_hz, kFmin_hz);
  EXPECT_EQ(r.band_max_hz, kFmax_hz);
  const std::vector<double> expected = support_values(truth);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_LE(std::abs(r.final_values[j] - expected[j]), 3.0 * r.standard_deviations[j])
        << r.parameter_names[j];
  }
}

// ---------------------------------------------------------------------------------------------
// Control: a model structure the fit cannot represent

/// The measured receptance of a track whose seat stiffness follows `law(ω)` instead of eq. (1),
/// with exactly the noise draws of synthetic_receptance(truth, …, seed).
template <class SeatLaw>
std::vector<Complex> receptance_with_seat_law(const TrackModel& truth, const std::vector<double>& f,
                                              SeatLaw law, unsigned seed) {
  const TrackReceptanceModel model(truth, ReceptancePosition::midspan);
  std::vector<double> w;
  std::vector<Complex> seat;
  for (double x : f) {
    w.push_back(2.0 * std::numbers::pi * x);
    seat.push_back(law(w.back()));
  }
  std::vector<Complex> alpha;
  model.evaluate(w, seat, alpha);
  const std::vector<Complex> clean =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, 0.0, 0.0, seed);
  const std::vector<Complex> noisy =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, seed);
  for (std::size_t i = 0; i < f.size(); ++i) alpha[i] *= noisy[i] / clean[i];
  return alpha;
}

/// Two-layer ballast (Zhai et al. 2004 via TTB-2D, metrics-and-formats.md §2.2): the sleeper on
/// the ballast k_b, c_b, a vibrating ballast mass m_B = 531.4 kg, then the subgrade
/// k_g = 77.5 MN/m, c_g = 31.15 kN s/m. Condensing the ballast mass,
///   Z_B = Z_b (Z_g − ω² m_B)/(Z_b + Z_g − ω² m_B),  s = Z_p (Z_B − ω² m_s)/(Z_p + Z_B − ω² m_s).
Complex two_layer_ballast_seat(const TrackModel& t, double w) {
  constexpr double kBallastMass_kg = 531.4;
  constexpr double kSubgradeStiffness_n_per_m = 7.75e7;
  constexpr double kSubgradeDamping_n_s_per_m = 3.115e4;
  const Complex iw(0.0, w);
  const Complex pad = t.railpad_stiffness_n_per_m + iw * t.railpad_damping_n_s_per_m;
  const Complex ballast = t.ballast_stiffness_n_per_m + iw * t.ballast_damping_n_s_per_m;
  const Complex below =
      kSubgradeStiffness_n_per_m + iw * kSubgradeDamping_n_s_per_m - w * w * kBallastMass_kg;
  const Complex sleeper = ballast * below / (ballast + below) - w * w * t.sleeper_mass_kg;
  return pad * sleeper / (pad + sleeper);
}

/// Frequency-dependent railpad k_p(f) = k_p0 (1 + 0.5 log10(f/100 Hz)).
Complex frequency_dependent_pad_seat(const TrackModel& t, double w) {
  const double f_hz = w / (2.0 * std::numbers::pi);
  const Complex iw(0.0, w);
  const Complex pad =
      t.railpad_stiffness_n_per_m * (1.0 + 0.5 * std::log10(f_hz / 100.0)) + iw * t.railpad_damping_n_s_per_m;
  const Complex sleeper =
      t.ballast_stiffness_n_per_m + iw * t.ballast_damping_n_s_per_m - w * w * t.sleeper_mass_kg;
  return pad * sleeper / (pad + sleeper);
}

/// Without a noise level the two-layer data must be flagged by the whiteness test (the residual
/// follows the missing ballast-mass resonance), with the noise given also by χ²; the clean data
/// with the same noise draws must not be flagged in either set-up.
/// Measured (seed 1): two-layer RMS 1.03 dB, 6.9°, lag-1 autocorrelation 0.86 / 0.81 (noise
/// unknown), reduced χ² 23.6 (noise given); clean 0.18 dB, 1.9°, −0.04 / 0.01, χ² 0.99. The
/// wrong-model fits take 2.9–3.4 s (their runs need up to 74 iterations); the 2 s budget is for
/// data the model can explain.
TEST(TrackFit, PoorFitFlagsAMissingBallastLayer) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> two_layer = receptance_with_seat_law(
      truth, f, [&](double w) { return two_layer_ballast_seat(truth, w); }, kNoiseSeed);
  const std::vector<Complex> clean =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, kNoiseSeed);
  TrackFitOptions unknown_noise;
  TrackFitOptions known_noise;
  known_noise.magnitude_noise = kTypicalReceptanceMagnitudeNoise;
  known_noise.phase_noise_rad = kTypicalReceptancePhaseNoiseRad;
  known_noise.magnitude_weight = 1.0 / kTypicalReceptanceMagnitudeNoise;
  known_noise.phase_weight = 1.0 / kTypicalReceptancePhaseNoiseRad;

  const TrackFitResult wrong = fit_track(truth, f, two_layer, unknown_noise);
  std::printf("two-layer ballast, noise unknown\n%s", wrong.brief_report().c_str());
  EXPECT_TRUE(wrong.poor_fit);
  EXPECT_TRUE(contains(wrong.poor_fit_reason, "autocorrelation")) << wrong.poor_fit_reason;
  EXPECT_GT(wrong.rms_magnitude_residual_db, 3.0 * 0.18);  // visibly above the 0.18 dB of the clean fit

  const TrackFitResult wrong_known = fit_track(truth, f, two_layer, known_noise);
  std::printf("two-layer ballast, noise given\n%s", wrong_known.brief_report().c_str());
  EXPECT_TRUE(wrong_known.poor_fit);
  EXPECT_TRUE(contains(wrong_known.poor_fit_reason, "chi-square")) << wrong_known.poor_fit_reason;

  const TrackFitResult right = fit_track(truth, f, clean, unknown_noise);
  std::printf("clean, noise unknown\n%s", right.brief_report().c_str());
  EXPECT_FALSE(right.poor_fit) << right.poor_fit_reason;
  const TrackFitResult right_known = fit_track(truth, f, clean, known_noise);
  std::printf("clean, noise given\n%s", right_known.brief_report().c_str());
  EXPECT_FALSE(right_known.poor_fit) << right_known.poor_fit_reason;
  // For a correct model χ²/(m − n) = 1 ± √(2/(m − n)) = 1 ± 0.05.
  EXPECT_TRUE(test::is_close(right_known.reduced_chi_square, 1.0, 0.0, 0.2));
}

/// A frequency-dependent railpad is a subtler structural error: the constant-k_p fit absorbs most
/// of it (measured RMS 0.31 dB against 0.18 dB), so only the noise-aware χ² separates it clearly
/// from the clean fit (measured 2.3 against 1.0). This bounds what poor_fit can see.
TEST(TrackFit, ChiSquareSeesAFrequencyDependentRailpad) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data = receptance_with_seat_law(
      truth, f, [&](double w) { return frequency_dependent_pad_seat(truth, w); }, kNoiseSeed);
  TrackFitOptions options;
  options.magnitude_noise = kTypicalReceptanceMagnitudeNoise;
  options.phase_noise_rad = kTypicalReceptancePhaseNoiseRad;
  options.magnitude_weight = 1.0 / kTypicalReceptanceMagnitudeNoise;
  options.phase_weight = 1.0 / kTypicalReceptancePhaseNoiseRad;
  const TrackFitResult r = fit_track(truth, f, data, options);
  std::printf("frequency-dependent railpad, noise given\n%s", r.brief_report().c_str());
  EXPECT_GT(r.reduced_chi_square, 1.5);  // > 10 σ above the 1 ± 0.05 of a correct model
  EXPECT_TRUE(r.poor_fit) << "reduced chi-square " << r.reduced_chi_square;
}

// ---------------------------------------------------------------------------------------------
// The synthetic measurement

/// ln(|α_noisy|/|α|) and arg(α_noisy/α) have the documented normal statistics, and the draws are
/// reproducible per seed. With n = 4000 samples the sample σ is within 5 · σ/√(2n) (5.6 %) and
/// the mean within 5 σ/√n.
TEST(TrackFit, SyntheticNoiseHasTheDocumentedStatistics) {
  const TrackModel truth;
  std::vector<double> f;
  for (int i = 1; i <= 4000; ++i) f.push_back(0.5 * i);
  const std::vector<Complex> clean = synthetic_receptance(truth, ReceptancePosition::midspan, f, 0.0, 0.0, 7);
  const std::vector<Complex> noisy =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, 7);
  const auto n = static_cast<double>(f.size());
  double mean_m = 0.0, mean_p = 0.0, square_m = 0.0, square_p = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Complex ratio = noisy[i] / clean[i];
    const double m = std::log(std::abs(ratio)), p = std::arg(ratio);
    mean_m += m / n;
    mean_p += p / n;
    square_m += m * m / n;
    square_p += p * p / n;
  }
  const double sigma_m = std::sqrt(square_m - mean_m * mean_m),
               sigma_p = std::sqrt(square_p - mean_p * mean_p);
  std::printf("noise: ln|.| mean %.2e sigma %.5f (%.5f); phase mean %.2e sigma %.5f rad (%.5f)\n", mean_m,
              sigma_m, kTypicalReceptanceMagnitudeNoise, mean_p, sigma_p, kTypicalReceptancePhaseNoiseRad);
  EXPECT_TRUE(test::is_close(sigma_m, kTypicalReceptanceMagnitudeNoise, 5.0 / std::sqrt(2.0 * n), 0.0));
  EXPECT_TRUE(test::is_close(sigma_p, kTypicalReceptancePhaseNoiseRad, 5.0 / std::sqrt(2.0 * n), 0.0));
  EXPECT_LE(std::abs(mean_m), 5.0 * kTypicalReceptanceMagnitudeNoise / std::sqrt(n));
  EXPECT_LE(std::abs(mean_p), 5.0 * kTypicalReceptancePhaseNoiseRad / std::sqrt(n));

  const std::vector<Complex> again =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, 7);
  const std::vector<Complex> other =
      synthetic_receptance(truth, ReceptancePosition::midspan, f, kTypicalReceptanceMagnitudeNoise,
                           kTypicalReceptancePhaseNoiseRad, 8);
  EXPECT_EQ(again, noisy);
  EXPECT_NE(other, noisy);
}

// ---------------------------------------------------------------------------------------------
// Bad options and data

TEST(TrackFit, RejectsBadOptionsAndData) {
  const TrackModel truth;
  const std::vector<double> f = measurement_frequencies();
  const std::vector<Complex> data = synthetic_receptance(truth, ReceptancePosition::midspan, f, 0.0, 0.0, 1);
  const TrackFitOptions defaults;

  TrackFitOptions outside = defaults;
  outside.fmin_hz = 2500.0;
  outside.fmax_hz = 4000.0;
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(truth, f, data, outside); }),
                       "lies outside the data"));

  TrackFitOptions narrow = defaults;  // 20 and 25 Hz only
  narrow.fmin_hz = 20.0;
  narrow.fmax_hz = 27.0;
  const std::string few = invalid_input_message([&] { (void)fit_track(truth, f, data, narrow); });
  EXPECT_TRUE(contains(few, "only 2 frequencies")) << few;
  EXPECT_TRUE(contains(few, "need at least n + 1 = 5")) << few;

  TrackFitOptions thin = defaults;  // thinned below n + 1 = 6 with the sleeper mass
  thin.max_points = 5;
  thin.fit_sleeper_mass = true;
  EXPECT_TRUE(
      contains(invalid_input_message([&] { (void)fit_track(truth, f, data, thin); }), "after thinning"));

  std::vector<double> non_positive = f;
  non_positive[0] = 0.0;
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(truth, non_positive, data, defaults); }),
                       "frequency_hz[0] = 0 Hz: must be finite and > 0 Hz"));
  non_positive[0] = -20.0;
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(truth, non_positive, data, defaults); }),
                       "must be finite and > 0 Hz"));

  std::vector<double> unordered = f;
  std::swap(unordered[3], unordered[4]);
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(truth, unordered, data, defaults); }),
                       "strictly increasing"));

  const std::vector<Complex> short_data(data.begin(), data.end() - 1);
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(truth, f, short_data, defaults); }),
                       "must be equal"));

  std::vector<Complex> with_zero = data;
  with_zero[10] = 0.0;
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(truth, f, with_zero, defaults); }),
                       "receptance_m_per_n[10]"));

  TrackFitOptions bad = defaults;
  bad.multistart_count = 0;
  bad.magnitude_weight = 0.0;
  bad.phase_weight = 0.0;
  bad.fmax_hz = 10.0;
  const std::string all = invalid_input_message([&] { (void)fit_track(truth, f, data, bad); });
  EXPECT_TRUE(contains(all, "multistart_count = 0: must be >= 1")) << all;
  EXPECT_TRUE(contains(all, "both 0")) << all;
  EXPECT_TRUE(contains(all, "fmax_hz = 10 Hz: must be finite and > fmin_hz = 20 Hz")) << all;

  TrackModel undamped = truth;
  undamped.railpad_damping_n_s_per_m = 0.0;
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)fit_track(undamped, f, data, defaults); }),
                       "start.railpad_damping_n_s_per_m = 0: must be finite and > 0"));

  EXPECT_TRUE(contains(invalid_input_message([&] {
                         (void)synthetic_receptance(truth, ReceptancePosition::midspan, f, -0.1, 0.0, 1);
                       }),
                       "magnitude_noise = -0.1"));
  EXPECT_TRUE(
      contains(invalid_input_message([&] {
                 (void)synthetic_receptance(truth, ReceptancePosition::midspan, {0.0, 1.0}, 0.0, 0.0, 1);
               }),
               "must be finite and > 0 Hz"));
  EXPECT_TRUE(
      contains(invalid_input_message([&] { (void)evaluate_track_fit_residuals(truth, f, data, outside); }),
               "lies outside the data"));
}

}  // namespace
}  // namespace railvib::identification
