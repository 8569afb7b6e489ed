// Closed-form references for the homogeneous elastic halfspace (test oracles of the suite):
//   - the Rayleigh-wave speed, the root ξ = c_R/c_S in (0, 1) of the Rayleigh equation
//       (2 − ξ²)² − 4 √(1 − a² ξ²) √(1 − ξ²) = 0,   a² = (c_S/c_P)² = (1 − 2ν)/(2 − 2ν);
//   - Lamb's problem: the vertical surface displacement at distance r caused by a vertical
//     point load P H(t) on the surface (Pekeris 1955 for ν = 1/4; any ν after Kausel 2012,
//     "Lamb's problem at its simplest", Proc. R. Soc. A 469:20120462). In τ = c_S t / r,
//       u_z = 0                                              τ < τ_P = a
//       u_z = ½ f (1 − Σ_{i=1,2} A_i/√(τ² − x_i) − A_3/√(x_3 − τ²))   τ_P < τ < 1
//       u_z = f (1 − A_3/√(x_3 − τ²))                        1 < τ < τ_R = √x_3
//       u_z = f = (1 − ν) P / (2π μ r)   (Boussinesq)        τ > τ_R
//     with x_i the roots of −16(1 − a²) x³ + 8(3 − 2a²) x² − 8x + 1 = 0 (x_3 = (c_S/c_R)²) and
//     A_i = (x_i − ½)² √|a² − x_i| / Π_{j≠i}(x_i − x_j). Displacement and load point the same
//     way (a static settlement under a downward load is positive); the response is singular at
//     the Rayleigh arrival τ_R. When x_1, x_2 are complex (ν > 0.2631) the two terms are one
//     real part, 2 Re(A_1/√(τ² − x_1)).
#pragma once

#include <array>
#include <complex>

namespace railvib::halfspace {

/// c_R / c_S of an elastic solid with Poisson's ratio ν ∈ [0, 0.5), by bisection on the
/// Rayleigh equation to machine precision.
[[nodiscard]] double rayleigh_to_shear_speed_ratio(double poisson_ratio);

/// The three roots x_i of Lamb's characteristic cubic, sorted as in Kausel (2012): real roots
/// ascending; for a complex pair x_1, x_2 = conj(x_1), and x_3 the real (Rayleigh) root.
[[nodiscard]] std::array<std::complex<double>, 3> lamb_cubic_roots(double poisson_ratio);

/// μ r u_z / P of Lamb's problem at dimensionless time τ = c_S t / r (see the file comment);
/// ±infinity at τ = τ_R.
[[nodiscard]] double lamb_vertical_step_response(double tau, double poisson_ratio);

/// The same in SI units: u_z [m] at distance r [m] and time t [s] for a step load of P [N].
[[nodiscard]] double lamb_vertical_step_displacement_m(double load_n, double distance_m, double time_s,
                                                       double shear_modulus_pa,
                                                       double shear_wave_speed_m_per_s, double poisson_ratio);

}  // namespace railvib::halfspace
