// Fast sums of Bessel functions on a uniform grid of distances, the inner loop of the ring
// tables (surface_response.hpp):
//   S_ν(r_j) = Σ_n c_n J_ν(k_n r_j),   r_j = j h,  j = 0 … m − 1,  ν = 0, 1 (and J₂ from them).
// A direct evaluation costs one J₀ and one J₁ per (n, j) pair, each a sine and cosine and two
// rational functions inside glibc; here the pair costs a few fused multiply-adds:
//   - Hankel's form for x ≥ x_H = 8 (Abramowitz & Stegun 9.2.5–9.2.6, Watson §7.3):
//       J_ν(x) = √(2/(πx)) [P_ν(x) cos χ − Q_ν(x) sin χ],   χ = x − (2ν + 1)π/4,
//     with P_ν and x Q_ν smooth, non-oscillating functions of s = (x_H/x)² ∈ (0, 1]. Each is
//     replaced by its degree-8 interpolant at the Chebyshev points of s (P, Q sampled from glibc's
//     J and Y: P = √(πx/2)(J cos χ + Y sin χ), Q = √(πx/2)(Y cos χ − J sin χ)), converted to
//     powers of s once per process. Measured against glibc's j0/j1 on x ∈ [8, 10⁴]: within
//     4e-14 of the envelope √(2/(πx)) (bessel_sums_test.cpp);
//   - the phase e^{i k_n r_j} by the recurrence e^{i k_n r_{j+1}} = e^{i k_n r_j} e^{i k_n h},
//     restarted from sin and cos every kPhaseRestart steps (the recurrence's rounding grows
//     like the step count: below 1e-13 over a restart interval);
//   - for x < x_H, glibc's j0 and j1 (the pairs with k_n < x_H / r_j: a short prefix of the
//     ascending k_n for all but the first few r_j).
// The loop over n is vectorised (OpenMP simd); one (n, j) pair costs about 1 ns instead of
// about 60 ns (docs/benchmarks.md).
#pragma once

#include <array>
#include <complex>
#include <cstddef>
#include <vector>

namespace railvib::halfspace {

/// J₀(x) and J₁(x) for x >= 0 by the method of the file comment (Hankel's form above 8, glibc
/// below): the scalar reference of the vectorised sums, for tests.
[[nodiscard]] std::array<double, 2> fast_bessel_j0_j1(double x);

/// The terms of the sums: ascending wavenumbers k_n >= 0 [rad/m] and, per sum, one complex
/// coefficient per wavenumber. Each sum has a Bessel order: 0, 1, or 2 (J₂ = 2 J₁/x − J₀).
struct BesselSumTerms {
  std::vector<double> wavenumber_rad_per_m;
  /// coefficients[q][n] of sum q; each of the length of wavenumber_rad_per_m.
  std::vector<std::vector<std::complex<double>>> coefficients;
  /// order[q] ∈ {0, 1, 2} of sum q.
  std::vector<int> order;
};

/// sums[j][q] = Σ_n coefficients[q][n] J_order[q](k_n · j · spacing_m) for j = 0 … count − 1.
/// spacing_m > 0; the wavenumbers ascending and finite. Throws railvib::InvalidInput otherwise.
[[nodiscard]] std::vector<std::vector<std::complex<double>>> uniform_bessel_sums(const BesselSumTerms& terms,
                                                                                 double spacing_m,
                                                                                 std::size_t count);

/// The sums of `terms` at single distances r (the receivers of a disc or point load): the
/// Bessel functions as in uniform_bessel_sums, the phase of each pair by a vectorised sine and
/// cosine (Cody–Waite reduction, Taylor polynomials; within 1e-15 for k r < 2^30), the factors
/// that depend on k alone computed once. `at` is thread-safe.
class PointBesselSums {
 public:
  /// Throws railvib::InvalidInput for terms uniform_bessel_sums would reject.
  explicit PointBesselSums(BesselSumTerms terms);
  /// sums[q] = Σ_n coefficients[q][n] J_order[q](k_n r), r >= 0 [m].
  [[nodiscard]] std::vector<std::complex<double>> at(double distance_m) const;
  [[nodiscard]] const BesselSumTerms& terms() const { return terms_; }

 private:
  BesselSumTerms terms_;
  std::vector<double> inverse_k_, amplitude_k_;
  std::vector<std::vector<double>> coefficients_re_, coefficients_im_;
};

}  // namespace railvib::halfspace
