// Fast forward model of the vertical driving-point track receptance, for identification.
//
// It is the track of vehicle_track::TrackStructure (Euler–Bernoulli rail in Hermite elements on
// discrete railpad–sleeper–ballast supports, free rail ends at the first and last sleeper) with
// the sleeper DOFs condensed out exactly. With e^{+iωt}, sleeper k obeys
//   (Z_p + Z_b) q_k = Z_p w_k,   Z_p = k_p + iω c_p,   Z_b = k_b + iω c_b − ω² m_s,
// so the rail feels at every rail seat the same complex spring
//   s(ω) = Z_p Z_b / (Z_p + Z_b)                                                          (1)
// and the rail-only system
//   A(ω) u = N,   A = (1 + iω 2ζ_r/ω_pp) K_r − ω² M_r + s(ω) Σ_k e_k e_kᵀ,   α = Nᵀ u      (2)
// (N: Hermite interpolation at the excitation point; e_k: the rail deflection DOF at sleeper k).
// It is solved without assembling (2). Every span between two sleepers is the same beam, so
// its interior nodes are condensed out once per frequency (Schur complement
// S = A_bb − A_biᵀ A_ii⁻¹ A_ib, a banded LU of the 2 (N_n − 1) interior DOFs, 4 × 4 result). The
// track on either side of the span that holds the excitation point is then condensed sleeper
// by sleeper onto that span's ends with 2 × 2 blocks (from the left end:
//   L_0 = s P,  L_{k+1} = S_22 + s P − S_21 (L_k + S_11)⁻¹ S_12,  P = e_w e_wᵀ,
// and the same from the right end), the loaded span is solved with these end impedances
// (banded LU with partial pivoting, LAPACK zgbtf2 layout), and the sleeper deflections follow
// by back substitution, u_k = −(L_k + S_11)⁻¹ S_12 u_{k+1}. The cost is O(N) 2 × 2 operations
// per frequency. A is symmetric (not Hermitian), so the same solve gives the sensitivity
//   ∂α/∂s = −uᵀ (∂A/∂s) u = −Σ_k u_k²                                                     (3)
// and, through (1), ∂α/∂p for every support parameter p.
//
// It equals vehicle_track::track_receptance to rounding (tested to 1e-10 relative over
// 10–2000 Hz), at a small fraction of its cost, frequencies in parallel (OpenMP). Limit: the
// block eliminations do not pivot between blocks; they divide by the dynamic stiffness of a
// clamped span (first resonance ≈ 22.4/(2π d²) √(EI/m_r), 3.2 kHz for the defaults) and of the
// condensed track ends, which damping keeps regular, so rounding grows only for very small ζ_r
// and support damping near those resonances. The seat stiffness may be any function of
// ω, so the model also serves support laws the TrackModel cannot express (frequency-dependent
// pads, two-layer ballast).
#pragma once

#include <complex>
#include <vector>

#include "railvib/vehicle_track/model.hpp"

namespace railvib::identification {

using ReceptancePosition = vehicle_track::ReceptancePosition;

/// The seat stiffness s(ω) of (1) [N/m] and its derivatives with respect to the support
/// parameters of the TrackModel (units: [N/m] per unit of the parameter).
struct SeatStiffness {
  std::complex<double> value_n_per_m;
  std::complex<double> d_railpad_stiffness;  ///< ∂s/∂k_p = Z_b²/(Z_p + Z_b)² [-]
  std::complex<double> d_railpad_damping;    ///< ∂s/∂c_p = iω ∂s/∂k_p [1/s]
  std::complex<double> d_ballast_stiffness;  ///< ∂s/∂k_b = Z_p²/(Z_p + Z_b)² [-]
  std::complex<double> d_ballast_damping;    ///< ∂s/∂c_b = iω ∂s/∂k_b [1/s]
  std::complex<double> d_sleeper_mass;       ///< ∂s/∂m_s = −ω² ∂s/∂k_b [1/s²]
};

/// s(ω) of (1) for the railpad, sleeper and ballast of `track`, at ω >= 0 [rad/s]. Throws
/// NumericalError when Z_p + Z_b = 0 (an undamped sleeper resonance exactly at ω).
[[nodiscard]] SeatStiffness seat_stiffness(const vehicle_track::TrackModel& track,
                                           double angular_frequency_rad_per_s);

/// The rail of a TrackModel in band form, ready for (2). Immutable after construction, so one
/// model may be evaluated from several threads.
class TrackReceptanceModel {
 public:
  /// Uses the rail, the sleeper count and spacing, the elements per span and the rail damping of
  /// `track`; its support values (k_p, c_p, k_b, c_b, m_s) are only the default of
  /// `receptance_m_per_n(frequency_hz)`. Throws InvalidInput for a geometry or rail value out of
  /// range (sleeper_count >= 2, spacing, EI, m_r > 0, elements_per_span >= 1, ζ_r >= 0).
  TrackReceptanceModel(const vehicle_track::TrackModel& track, ReceptancePosition position);

  [[nodiscard]] const vehicle_track::TrackModel& track() const { return track_; }
  [[nodiscard]] ReceptancePosition position() const { return position_; }
  /// DOFs of the uncondensed rail, 2 ((N − 1) N_n + 1).
  [[nodiscard]] int rail_dof_count() const { return dof_count_; }

  /// α(ω_i) [m/N] of (2) for seat stiffnesses s_i [N/m] (sizes equal), frequencies in parallel;
  /// with `d_receptance_d_seat` also ∂α/∂s of (3) [m/N per N/m]. Throws NumericalError on a
  /// singular A(ω).
  void evaluate(const std::vector<double>& angular_frequency_rad_per_s,
                const std::vector<std::complex<double>>& seat_stiffness_n_per_m,
                std::vector<std::complex<double>>& receptance_m_per_n,
                std::vector<std::complex<double>>* d_receptance_d_seat = nullptr) const;

  /// α(f) [m/N] with the support of `support` (its rail and geometry are ignored: those of the
  /// constructor are used), frequencies f > 0 [Hz].
  [[nodiscard]] std::vector<std::complex<double>> receptance_m_per_n(
      const vehicle_track::TrackModel& support, const std::vector<double>& frequency_hz) const;

  /// α(f) [m/N] with the support of the constructor's TrackModel.
  [[nodiscard]] std::vector<std::complex<double>> receptance_m_per_n(
      const std::vector<double>& frequency_hz) const {
    return receptance_m_per_n(track_, frequency_hz);
  }

 private:
  vehicle_track::TrackModel track_;
  ReceptancePosition position_;
  int dof_count_ = 0;                     ///< rail DOFs of the uncondensed model
  int elements_per_span_ = 0;             ///< N_n
  int loaded_span_ = 0;                   ///< the span kept uncondensed (holds the load)
  int loaded_element_in_span_ = 0;        ///< the excited element, counted in that span
  double rail_loss_per_rad_per_s_ = 0.0;  ///< 2 ζ_r / ω_pp [s]: C_r = this · K_r
  double element_stiffness_[4][4] = {};   ///< EI/h³ [...] of one rail element [N/m, N, N m]
  double element_mass_[4][4] = {};        ///< m_r h/420 [...] [kg, kg m, kg m²]
  double load_shape_[4] = {};             ///< N at the 4 DOFs of the excited element
};

}  // namespace railvib::identification
