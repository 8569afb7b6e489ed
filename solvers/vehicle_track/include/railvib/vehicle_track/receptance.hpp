// Frequency-domain receptance of the track (no vehicle): with e^{+iωt},
//   (K − ω² M + iω C) u = N F,   α(ω) = Nᵀ u / F   [m/N],
// N the Hermite interpolation at the excitation point, which is also the response point
// (a driving-point receptance; displacement and force in the same direction, so α(0) > 0).
#pragma once

#include <complex>
#include <vector>

#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

struct ReceptanceSample {
  double frequency_hz = 0.0;
  std::complex<double> receptance_m_per_n;
};

/// x of the excitation point: the centre sleeper (x = 0) or mid-span after it (x = d/2).
[[nodiscard]] double receptance_point_x_m(const TrackModel& track, ReceptancePosition position);

/// α(f) at f = fmin, fmin + df, …, <= fmax.
[[nodiscard]] std::vector<ReceptanceSample> track_receptance(const TrackModel& track,
                                                             ReceptancePosition position, double fmin_hz,
                                                             double fmax_hz, double df_hz);

/// Static track stiffness at the point: F / w under a static point load [N/m].
[[nodiscard]] double static_track_stiffness_n_per_m(const TrackModel& track, ReceptancePosition position);

}  // namespace railvib::vehicle_track
