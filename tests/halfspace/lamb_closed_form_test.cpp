// The closed-form oracles of the halfspace: the Rayleigh root and Lamb's problem (Pekeris 1955,
// Kausel 2012). Checked against exact values for the Poisson solid (ν = 1/4), against each other
// (the Rayleigh equation and the cubic are two formulations), and against the identities the
// solution must satisfy (quiet before the P wave, continuous at the P and S arrivals,
// Boussinesq's static settlement after the Rayleigh wave).
#include <cmath>
#include <numbers>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/lamb_closed_form.hpp"
#include "railvib_test.hpp"

namespace railvib::halfspace {
namespace {

using railvib::test::is_close;
constexpr double kPi = std::numbers::pi;
const double kSqrt3 = std::sqrt(3.0);
constexpr double kPoissonRatios[] = {0.0, 0.1, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.49};

TEST(Rayleigh, PoissonSolidHasTheExactRoot) {
  // ν = 1/4: (c_R/c_S)² = 2 − 2/√3 (Rayleigh 1885).
  EXPECT_TRUE(is_close(rayleigh_to_shear_speed_ratio(0.25), std::sqrt(2.0 - 2.0 / kSqrt3), 1e-13, 0.0));
}

TEST(Rayleigh, EquationAndCubicAgree) {
  // Two formulations: bisection on the Rayleigh equation, and the real root x_3 = (c_S/c_R)² of
  // the cubic from the companion-matrix eigenvalues; both are exact to rounding (1e-10).
  for (double nu : kPoissonRatios) {
    const double from_cubic = 1.0 / std::sqrt(lamb_cubic_roots(nu)[2].real());
    EXPECT_TRUE(is_close(rayleigh_to_shear_speed_ratio(nu), from_cubic, 1e-10, 0.0)) << "nu " << nu;
  }
}

TEST(Rayleigh, PaperSoilGives234Point8NotThe252PrintedInThePaper) {
  // ρ = 1500 kg/m³, E = 250 MPa, ν = 0.3: c_R = 234.8 m/s (parameters.md §3a, rounded to 0.1 m/s,
  // hence 2e-4). The 252 m/s quoted by K2009 cannot come from these moduli.
  SoilLayer soil;
  soil.youngs_modulus_pa = 250e6;
  soil.poisson_ratio = 0.3;
  soil.density_kg_per_m3 = 1500;
  const double c_r = rayleigh_to_shear_speed_ratio(0.3) * soil.shear_wave_speed_m_per_s();
  EXPECT_TRUE(is_close(c_r, 234.8, 2e-4, 0.0)) << c_r;
  EXPECT_FALSE(is_close(c_r, 252.0, 1e-2, 0.0));
}

TEST(LambCubic, PoissonSolidRootsAreExact) {
  // ν = 1/4: x = 1/4, (3 − √3)/4, (3 + √3)/4 (Pekeris 1955).
  const auto x = lamb_cubic_roots(0.25);
  EXPECT_TRUE(is_close(x[0].real(), 0.25, 1e-12, 0.0));
  EXPECT_TRUE(is_close(x[1].real(), (3.0 - kSqrt3) / 4.0, 1e-12, 0.0));
  EXPECT_TRUE(is_close(x[2].real(), (3.0 + kSqrt3) / 4.0, 1e-12, 0.0));
  for (const auto& z : x) EXPECT_EQ(z.imag(), 0.0);
  // Above ν ≈ 0.2631 the two false roots are a complex pair (Kausel 2012).
  const auto y = lamb_cubic_roots(0.4);
  EXPECT_GT(std::abs(y[0].imag()), 0.0);
  EXPECT_TRUE(is_close(y[0].real(), y[1].real(), 1e-12, 0.0));
  EXPECT_TRUE(is_close(y[0].imag(), -y[1].imag(), 1e-12, 0.0));
}

TEST(Lamb, QuietBeforeThePWaveAndContinuousAtItsArrival) {
  for (double nu : kPoissonRatios) {
    const double tau_p = std::sqrt((1.0 - 2.0 * nu) / (2.0 - 2.0 * nu));
    const double f = (1.0 - nu) / (2.0 * kPi);
    EXPECT_EQ(lamb_vertical_step_response(0.9 * tau_p, nu), 0.0);
    // u(τ_P⁺) → 0: Σ_i (x_i − ½)²/Π_{j≠i}(x_i − x_j) = 1 (Lagrange), so the bracket vanishes.
    EXPECT_TRUE(is_close(lamb_vertical_step_response(tau_p * (1.0 + 1e-12), nu), 0.0, 0.0, 1e-4 * f))
        << "nu " << nu;
  }
}

TEST(Lamb, ContinuousAtTheShearArrival) {
  // The two expressions meet at τ = 1: the displacement has a kink there, no jump. Left and
  // right of τ = 1 ± 1e-9 the slope (< 10 f) moves the value by < 1e-8 f.
  for (double nu : kPoissonRatios) {
    const double f = (1.0 - nu) / (2.0 * kPi);
    const double left = lamb_vertical_step_response(1.0 - 1e-9, nu),
                 right = lamb_vertical_step_response(1.0 + 1e-9, nu);
    EXPECT_TRUE(is_close(left, right, 0.0, 1e-6 * f)) << "nu " << nu;
  }
}

TEST(Lamb, SettlesToBoussinesqAfterTheRayleighWave) {
  for (double nu : kPoissonRatios) {
    const double f = (1.0 - nu) / (2.0 * kPi);  // (1 − ν) P / (2π μ r) with μ = r = P = 1
    const double tau_r = 1.0 / rayleigh_to_shear_speed_ratio(nu);
    EXPECT_EQ(lamb_vertical_step_response(1.01 * tau_r, nu), f);
    // The Rayleigh arrival is singular: approaching it, |u| grows as 1/√(τ_R − τ).
    const double near = lamb_vertical_step_response(tau_r * (1.0 - 1e-10), nu);
    EXPECT_GT(std::abs(near), 100.0 * f) << "nu " << nu;
  }
}

/// Pekeris (1955), ν = 1/4, written out separately (μ r u_z / P):
///   (1/32π) [6 − √3/√(τ² − ¼) + √(3√3 − 5)/√(τ² − (3 − √3)/4) − √(3√3 + 5)/√((3 + √3)/4 − τ²)]
///       for 1/√3 < τ < 1,
///   (1/16π) [6 − √(3√3 + 5)/√((3 + √3)/4 − τ²)]   for 1 < τ < √(3 + √3)/2.
double pekeris(double tau) {
  const double t2 = tau * tau, s3 = kSqrt3;
  const double rayleigh = std::sqrt(3 * s3 + 5) / std::sqrt((3 + s3) / 4 - t2);
  if (tau < 1.0) {
    return (6 - s3 / std::sqrt(t2 - 0.25) + std::sqrt(3 * s3 - 5) / std::sqrt(t2 - (3 - s3) / 4) - rayleigh) /
           (32 * kPi);
  }
  return (6 - rayleigh) / (16 * kPi);
}

TEST(Lamb, ReducesToPekerisForThePoissonSolid) {
  // Same expressions evaluated two ways: agreement to rounding (1e-12 of the static value).
  const double f = 0.75 / (2 * kPi);
  for (double tau : {0.6, 0.7, 0.8, 0.9, 0.99, 1.01, 1.03, 1.06, 1.08}) {
    EXPECT_TRUE(is_close(lamb_vertical_step_response(tau, 0.25), pekeris(tau), 0.0, 1e-12 * f))
        << "tau " << tau;
  }
  // Control: the general formula at ν = 0.26 is off Pekeris's ν = 1/4 curve by far more.
  EXPECT_FALSE(is_close(lamb_vertical_step_response(0.8, 0.26), pekeris(0.8), 0.0, 1e-3 * f));
}

TEST(Lamb, ControlAWrongPoissonRatioMovesTheArrivals) {
  // ν = 0.3 against ν = 0.25: the static values differ by 7 %, and at τ = 0.56 the P wave has
  // reached the receiver in the first solid only: the oracle tells the solids apart.
  EXPECT_FALSE(
      is_close(lamb_vertical_step_response(5.0, 0.3), lamb_vertical_step_response(5.0, 0.25), 0.01, 0.0));
  const double tau = 0.56;  // between τ_P(0.3) = 0.535 and τ_P(0.25) = 0.577
  EXPECT_EQ(lamb_vertical_step_response(tau, 0.25), 0.0);
  EXPECT_NE(lamb_vertical_step_response(tau, 0.3), 0.0);
}

TEST(Lamb, PhysicalUnitsScaleAsPOverMuR) {
  const double mu = 96.15e6, cs = 253.2, nu = 0.3, p = 1e3, r = 8.0;
  const double t = 2.0 * r / cs;  // τ = 2, after the Rayleigh wave
  EXPECT_TRUE(is_close(lamb_vertical_step_displacement_m(p, r, t, mu, cs, nu),
                       (1 - nu) * p / (2 * kPi * mu * r), 1e-14, 0.0));
}

}  // namespace
}  // namespace railvib::halfspace
