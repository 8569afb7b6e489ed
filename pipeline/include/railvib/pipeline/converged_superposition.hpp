// The halfspace superposition of a tram case (sleeper forces → receiver velocities) at a band limit
// chosen by convergence rather than fixed by hand.
//
// A run's headline numbers (the PPV of every receiver, its one-third-octave levels) depend on the
// band limit f_B of the synthesis until f_B is high enough: the step's impact carries force up to
// kilohertz, and a lightly damped soil passes it. converged_superposition() therefore raises f_B
// through the sequence
//   f_0 = f₂(band_max) / 0.8,   f_{n+1} = 1.5 f_n   (f₂: the upper edge of the assessment's highest
//   one-third-octave band; 0.8: the synthesis is flat up to 0.8 f_B, tapered above),
// evaluating only the new frequency bins at each step (halfspace::SuperpositionSpectra), until a
// raise changes every receiver's PPV of the velocity vector by less than ppv_tolerance (1 %) and
// every judged one-third-octave level of the assessment's range, per receiver and component, by
// less than level_tolerance_db (0.2 dB). The band used is the f_n that passed (the velocities
// returned are those at f_n; the step to 1.5 f_n is its check). A level is judged when its band
// holds more than 1e-6 of its component's energy over the range (within 60 dB of the total): the
// levels far below carry no weight and are as uncertain as the synthesis' error floor. When no
// raise passes before the ceiling, the velocities at the ceiling are returned with converged =
// false and the receivers still moving named.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/metrics/third_octave.hpp"

namespace railvib::pipeline {

/// The convergence rules and the bands they judge.
struct BandConvergenceOptions {
  /// Largest relative change of a receiver's PPV on a raise; in (0, 1).
  double ppv_tolerance = 0.01;
  /// Largest change of a judged one-third-octave level on a raise [dB]; > 0.
  double level_tolerance_db = 0.2;
  /// The factor of each raise; > 1.
  double raise_factor = 1.5;
  /// The highest band limit tried [Hz]; > 0 (capped at the loads' Nyquist frequency).
  double ceiling_hz = 2500.0;
  /// The assessment's one-third-octave bands (their first and last numbers) and how levels form.
  int first_band_number = 0;
  int last_band_number = 25;
  metrics::BandMethod band_method = metrics::BandMethod::filter_bank;
  /// A band is judged when it holds more than this share of its component's energy over the
  /// assessment's range; in [0, 1).
  double judged_energy_share = 1e-6;

  /// Throws InvalidInput naming the field when a value breaks its rule.
  void validate() const;
};

/// One band limit of the sequence and what it changed against the one before.
struct BandStep {
  double band_limit_hz = 0.0;
  std::vector<double> ppv_m_per_s;  ///< per receiver, of the velocity vector
  /// Against the previous step (0 for the first): the largest relative PPV change and its receiver,
  /// the largest judged level change [dB] and where (receiver, component, band).
  double largest_ppv_change = 0.0;
  std::string largest_ppv_change_receiver;
  double largest_level_change_db = 0.0;
  std::string largest_level_change_at;
  double wall_time_s = 0.0;  ///< since the start of the sequence
};

struct ConvergedSuperposition {
  halfspace::ReceiverVelocities velocities;  ///< at band_limit_hz
  double band_limit_hz = 0.0;                ///< the band used
  bool converged = false;
  /// With converged = false: the receivers whose PPV or levels still changed on the last raise.
  std::vector<std::string> unconverged_receivers;
  std::vector<BandStep> sequence;
  double ceiling_hz = 0.0;  ///< the ceiling in force (after the Nyquist cap)
};

/// The superposition of `loads` at the receivers, at a converged band limit (see the file comment).
/// Throws InvalidInput for bad options or inputs (halfspace::SuperpositionSpectra's rules). With a
/// `cache`, the Green's functions of an earlier call on the same soil, receivers, sleepers and
/// time grid are reused (halfspace::SuperpositionGreensCache).
[[nodiscard]] ConvergedSuperposition converged_superposition(
    const std::vector<SoilLayer>& profile, const halfspace::VerticalLoads& loads,
    const std::vector<Receiver>& receivers, const BandConvergenceOptions& options,
    const halfspace::WavenumberIntegrationOptions& integration = {},
    std::shared_ptr<halfspace::SuperpositionGreensCache> cache = nullptr);

/// The first band limit of the sequence for the options' bands: f₂(last band) / 0.8 [Hz].
[[nodiscard]] double first_band_limit_hz(const BandConvergenceOptions& options);

}  // namespace railvib::pipeline
