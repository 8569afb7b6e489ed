// Time histories of the free-field velocity at surface receivers under vertical surface loads
// F_s(t) (one per source, e.g. the sleepers of `railvib track`), by superposition in the
// frequency domain and FFTW synthesis with the complex-frequency technique (time_synthesis.hpp):
//   v_j(ω_c) = iω_c Σ_s F(r_j − c_s, ω_c) e_z F_s(ω_c),   ω_c = ω − iη.
// Two kinds of load history (VerticalLoads::start):
//   - preloaded (the tram's sleeper forces): the soil is in static equilibrium under F_s(0) at
//     t = 0, so the loads are taken relative to their first sample and a preload does not
//     start a spurious transient; the output covers the record only (what follows it is not
//     known);
//   - from rest (a force history): F = 0 before t = 0 and after the last sample, so a nonzero
//     F(0) is a step; the output runs on after the record until the waves have passed the
//     farthest receiver (2 r_max / c_R,min + 0.2 s).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/halfspace/time_synthesis.hpp"
#include "railvib/halfspace/wavenumber_integration.hpp"

namespace railvib::halfspace {

/// Vertical loads sampled at Δt: forces_n[s][i] [N] (downward positive) at the centres [m].
struct VerticalLoads {
  enum class Start { preloaded, from_rest };
  Start start = Start::preloaded;
  double dt_s = 0.0;
  std::vector<Eigen::Vector2d> centres_m;
  std::vector<std::vector<double>> forces_n;
  SurfaceLoad footprint;  ///< the same footprint for every source
};

/// Velocity histories at the receivers: velocity[j][c][i] for receiver j, component c = x, y, z
/// (z up, DESIGN.md axes) [m/s], at t_i = i Δt.
struct ReceiverVelocities {
  double dt_s = 0.0;
  std::vector<std::array<std::vector<double>, 3>> velocity_m_per_s;
  double decay_rate_per_s = 0.0;  ///< η of the synthesis
  std::size_t frequencies = 0;    ///< bins evaluated up to the band limit
  /// The share of the energy of all F_s − F_s(0) that lies above the band limit (Parseval on
  /// the undamped spectra). What lies there is cut sharply: above ~1e-3 the
  /// velocities ring at the band limit and show it before the arrivals; raise the band limit.
  double force_energy_above_band = 0.0;
};

/// The Green's functions of a superposition kept for the next one on the same soil, footprint,
/// receiver-to-centre offsets, integration options and frequency grid: a study that changes only
/// the vehicle or the track (its speed, its pads) changes the loads' spectra and nothing else, so
/// each bin's flexibilities are evaluated once (surface_response.hpp, the bulk of the cost). A
/// SuperpositionSpectra given a cache (use_cache) takes the bins it holds and adds the ones it
/// evaluates; a cache filled for other inputs is emptied and refilled. The values are the same
/// bit for bit as without the cache. Not for concurrent use by two superpositions at once.
class SuperpositionGreensCache {
 public:
  /// Bins taken from the cache and bins evaluated into it, since its creation.
  [[nodiscard]] std::size_t reused_bins() const { return reused_; }
  [[nodiscard]] std::size_t evaluated_bins() const { return evaluated_; }

 private:
  friend class SuperpositionSpectra;
  struct Key {
    std::vector<SoilLayer> profile;
    SurfaceLoad footprint;
    std::vector<Eigen::Vector2d> offsets_m;
    WavenumberIntegrationOptions options;
    std::vector<std::complex<double>> omega;
    bool operator==(const Key&) const = default;
  };
  Key key_;
  std::vector<std::vector<Eigen::Vector3cd>> columns_;  ///< [bin][offset]: the vertical load's column
  std::vector<char> filled_;                            ///< [bin]
  std::size_t reused_ = 0, evaluated_ = 0;
  std::size_t generation_ = 0;  ///< counts the refills: a superposition whose key left re-keys it
};

/// How the spectra of a superposition become time histories. The defaults are those of
/// receiver_velocities: the complex-frequency technique with ε = 1e-4 and an amplification of at
/// most 100, a raised-cosine taper over the top 20 % of the band, the whole window.
struct SuperpositionSynthesis {
  /// ε of time_synthesis.hpp; 1 gives the plain FFT on the real frequency axis (η = 0: the
  /// response must then decay within the window by the soil's own damping; the settling time
  /// is multiplied by settling_factor).
  double wrap_around_suppression = 1e-4;
  double max_amplification = 100.0;
  double taper_fraction = 0.2;
  /// The settling time after the loads' last change, 2 r_max/c_R,min + 0.2 s, times this; >= 1.
  double settling_factor = 1.0;
  /// > 0: only the first kept_duration_s of the output are wanted (the amplification bound
  /// applies there; the window and its padding still hold the settling) [s]; 0: all of it.
  double kept_duration_s = 0.0;
};

/// The superposition's velocity spectra at the receivers, evaluated bin by bin up to a band limit
/// that may be raised (extend_to) without recomputing the bins below it, and synthesised at any
/// band limit up to the one reached: the frequency grid (the padded length, the decay rate η) does
/// not depend on the band limit, so a sequence of band limits costs what its highest does.
class SuperpositionSpectra {
 public:
  /// Checks the inputs (surface receivers, one history per centre, not a point load) and plans
  /// the synthesis; no bin is evaluated yet. `ceiling_hz` (<= the loads' Nyquist frequency) is
  /// the highest band limit extend_to will accept.
  SuperpositionSpectra(const std::vector<SoilLayer>& profile, const VerticalLoads& loads,
                       const std::vector<Receiver>& receivers, double ceiling_hz,
                       const WavenumberIntegrationOptions& options = {},
                       const SuperpositionSynthesis& synthesis = {});

  /// Takes the Green's functions of earlier superpositions from `cache` and keeps this one's there
  /// (SuperpositionGreensCache); call before the first extend_to.
  void use_cache(std::shared_ptr<SuperpositionGreensCache> cache);
  /// Evaluates the bins up to `band_limit_hz` (<= the ceiling) not evaluated yet, in parallel.
  void extend_to(double band_limit_hz);
  /// The highest band limit evaluated so far [Hz] (0 before the first extend_to).
  [[nodiscard]] double band_limit_hz() const { return evaluated_hz_; }
  /// The velocities band-limited to `band_limit_hz` (<= band_limit_hz()), with a raised-cosine
  /// taper over its top 20 % (SuperpositionSynthesis::taper_fraction), each passed through the
  /// causal filter `filter(ω_c)` when given (e.g. a recorder's; evaluated at ω − iη).
  [[nodiscard]] ReceiverVelocities velocities(
      double band_limit_hz,
      const std::function<std::complex<double>(std::complex<double>)>& filter = nullptr) const;

 private:
  [[nodiscard]] SynthesisPlan plan_for(double band_limit_hz) const;
  /// The output samples kept: the record (preloaded) or the settled window (from rest), at most
  /// SuperpositionSynthesis::kept_duration_s.
  [[nodiscard]] std::size_t kept_samples() const;
  /// The cache keyed to this superposition (emptied when it held another's).
  void claim_cache();

  std::vector<SoilLayer> profile_;
  VerticalLoads::Start start_;
  std::size_t samples_ = 0, receivers_ = 0, sources_ = 0;
  double dt_s_ = 0.0, settling_s_ = 0.0, ceiling_hz_ = 0.0, evaluated_hz_ = 0.0;
  WavenumberIntegrationOptions options_;
  SuperpositionSynthesis synthesis_;
  std::vector<std::vector<double>> relative_forces_n_;           ///< F_s − F_s(0) (preloaded) or F_s
  std::vector<std::vector<std::complex<double>>> load_spectra_;  ///< [s][k] on the ceiling's bins
  std::vector<std::complex<double>> omega_;                      ///< the ceiling's bins
  std::shared_ptr<const SurfaceFlexibilities> flexibilities_;
  SurfaceLoad footprint_;
  std::vector<Eigen::Vector2d> offsets_;
  std::shared_ptr<SuperpositionGreensCache> cache_;
  std::size_t cache_generation_ = 0;
  std::size_t evaluated_bins_ = 0;
  std::vector<std::array<std::vector<std::complex<double>>, 3>> spectrum_;  ///< [j][c][k]
};

/// The velocities at `receivers` (surface points only) for the loads, band-limited to
/// `band_limit_hz` with a raised-cosine taper over its top 20 % (SuperpositionSpectra at one
/// band). Throws InvalidInput for receivers below the surface or on a point load.
[[nodiscard]] ReceiverVelocities receiver_velocities(
    const std::vector<SoilLayer>& profile, const VerticalLoads& loads, const std::vector<Receiver>& receivers,
    double band_limit_hz, const WavenumberIntegrationOptions& options = {},
    std::shared_ptr<SuperpositionGreensCache> cache = nullptr);

}  // namespace railvib::halfspace
