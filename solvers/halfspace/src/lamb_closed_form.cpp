#include "railvib/halfspace/lamb_closed_form.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace railvib::halfspace {

namespace {

using Complex = std::complex<double>;

double speed_ratio_squared(double nu) { return (1.0 - 2.0 * nu) / (2.0 - 2.0 * nu); }  // a² = (c_S/c_P)²

void check_poisson(double nu) {
  if (!(nu >= 0.0 && nu < 0.5)) throw std::invalid_argument("poisson_ratio must be in [0, 0.5)");
}

}  // namespace

double rayleigh_to_shear_speed_ratio(double nu) {
  check_poisson(nu);
  const double a2 = speed_ratio_squared(nu);
  auto rayleigh = [a2](double xi) {
    const double x2 = xi * xi;
    return (2.0 - x2) * (2.0 - x2) - 4.0 * std::sqrt(1.0 - a2 * x2) * std::sqrt(1.0 - x2);
  };
  // R(0.5) < 0 < R(1) = 1 for every ν in [0, 0.5); the root is the only one in between.
  double lo = 0.5, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon(); ++i) {
    const double mid = 0.5 * (lo + hi);
    (rayleigh(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::array<Complex, 3> lamb_cubic_roots(double nu) {
  check_poisson(nu);
  const double a2 = speed_ratio_squared(nu);
  // Monic form x³ + c₂ x² + c₁ x + c₀ of −16(1 − a²) x³ + 8(3 − 2a²) x² − 8x + 1.
  const double lead = -16.0 * (1.0 - a2);
  const double c2 = 8.0 * (3.0 - 2.0 * a2) / lead, c1 = -8.0 / lead, c0 = 1.0 / lead;
  Eigen::Matrix3d companion;
  companion << 0, 0, -c0, 1, 0, -c1, 0, 1, -c2;
  const Eigen::Vector3cd eig = Eigen::EigenSolver<Eigen::Matrix3d>(companion, false).eigenvalues();
  std::array<Complex, 3> x{eig[0], eig[1], eig[2]};
  const double scale = std::max({std::abs(x[0]), std::abs(x[1]), std::abs(x[2])});
  auto is_real = [scale](const Complex& z) { return std::abs(z.imag()) <= 1e-12 * scale; };
  if (std::all_of(x.begin(), x.end(), is_real)) {
    for (auto& z : x) z = Complex(z.real(), 0.0);
    std::sort(x.begin(), x.end(), [](const Complex& p, const Complex& q) { return p.real() < q.real(); });
  } else {
    // One real root (Rayleigh) and a conjugate pair: pair first, positive imaginary part first.
    std::sort(x.begin(), x.end(), [&](const Complex& p, const Complex& q) {
      if (is_real(p) != is_real(q)) return !is_real(p);
      return p.imag() > q.imag();
    });
    x[2] = Complex(x[2].real(), 0.0);
  }
  return x;
}

double lamb_vertical_step_response(double tau, double nu) {
  const auto x = lamb_cubic_roots(nu);
  const double a2 = speed_ratio_squared(nu);
  const double f = (1.0 - nu) / (2.0 * std::numbers::pi);  // Boussinesq, μ = r = P = 1
  const double tau_p = std::sqrt(a2), tau_r = std::sqrt(x[2].real());
  if (tau <= tau_p) return 0.0;
  if (tau > tau_r) return f;
  const double t2 = tau * tau;
  auto residue = [&](int i) {  // A_i = (x_i − ½)² √(a² − x_i) / Π_{j≠i}(x_i − x_j), principal root
    Complex denominator = 1.0;
    for (int j = 0; j < 3; ++j) {
      if (j != i) denominator *= x[i] - x[j];
    }
    const Complex s = i == 2 ? std::sqrt(x[2] - a2) : std::sqrt(a2 - x[i]);
    return (x[i] - 0.5) * (x[i] - 0.5) * s / denominator;
  };
  const double a3 = residue(2).real();
  if (tau == tau_r) return -std::copysign(std::numeric_limits<double>::infinity(), a3);
  const double rayleigh_term = a3 / std::sqrt(x[2].real() - t2);
  if (tau >= 1.0) return f * (1.0 - rayleigh_term);
  const Complex s1 = std::sqrt(t2 - x[0]), s2 = std::sqrt(t2 - x[1]);
  const double pair = (residue(0) / s1 + residue(1) / s2).real();  // = 2 Re(A_1/S_1) for a conjugate pair
  return 0.5 * f * (1.0 - pair - rayleigh_term);
}

double lamb_vertical_step_displacement_m(double load_n, double distance_m, double time_s,
                                         double shear_modulus_pa, double shear_wave_speed_m_per_s,
                                         double poisson_ratio) {
  const double tau = shear_wave_speed_m_per_s * time_s / distance_m;
  return load_n / (shear_modulus_pa * distance_m) * lamb_vertical_step_response(tau, poisson_ratio);
}

}  // namespace railvib::halfspace
