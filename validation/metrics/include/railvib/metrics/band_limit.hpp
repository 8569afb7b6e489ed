// Whether a computed record is limited by the band of the model that made it.
//
// Both soil methods band-limit their response with a raised-cosine roll-off over the top fifth of
// their band limit f_B (flat to 0.8 f_B, zero above f_B; docs/theory.md, "Both soil methods
// band-limited alike"). A record whose spectrum has decayed before 0.8 f_B holds little energy in
// the roll-off; one that still carries a good share there was cut by the filter, and its peak
// values (PPV) depend on f_B. The share is
//     s = Σ_{0.8 f_B <= f_k <= f_B} |V_k|² / Σ_k |V_k|²
// over the lines of the record's DFT (Parseval: a share of the record's energy ∫ v² dt).
#pragma once

#include <string>
#include <vector>

#include "railvib/metrics/receiver_metrics.hpp"

namespace railvib::metrics {

/// Share of a record's energy in the lines lo_hz <= f <= hi_hz of its DFT; 0 for a zero record.
[[nodiscard]] double energy_share_between(const std::vector<double>& v, double dt_s, double lo_hz,
                                          double hi_hz);

/// Above this share of its energy in the roll-off a record counts as band-limited: at the shipped
/// T2000 case's 100 Hz the 2 m receiver holds 25 % there and its PPV is half the converged one; at
/// 300 Hz it holds 1.2 % and the PPV has converged to 1 % (docs/theory.md, "The band limit").
inline constexpr double kBandLimitedRolloffShare = 0.05;

/// The roll-off share of the component that has the largest one, per receiver.
struct RolloffShare {
  std::string receiver;
  char component = 'z';
  double share = 0.0;
};
/// For every record: the largest roll-off share [0.8 f_B, f_B] of its three components.
[[nodiscard]] std::vector<RolloffShare> rolloff_shares(const std::vector<ReceiverRecord>& records,
                                                       double band_limit_hz);

}  // namespace railvib::metrics
