#include "railvib/halfspace/stiffness_matrices.hpp"

#include <cmath>
#include <stdexcept>

namespace railvib::halfspace {

namespace {

using Complex = std::complex<double>;
const Complex kI(0.0, 1.0);

/// The medium at one frequency: complex moduli and the vertical wavenumbers ν_P, ν_S.
struct Medium {
  Complex mu, p_modulus;  // μ*, λ* + 2μ*
  Complex nu_p, nu_s;     // √(k² − k_P²), √(k² − k_S²), Re >= 0
  double k = 0.0, rho_omega2 = 0.0;
};

Medium medium(const SoilLayer& s, double k, double omega) {
  if (!(k > 0.0)) throw std::invalid_argument("wavenumber must be > 0");
  Medium m;
  const Complex damping(1.0, 2.0 * s.damping_ratio);
  const double mu = s.shear_modulus_pa();
  const double lambda = 2.0 * mu * s.poisson_ratio / (1.0 - 2.0 * s.poisson_ratio);
  m.mu = mu * damping;
  m.p_modulus = (lambda + 2.0 * mu) * damping;
  m.k = k;
  m.rho_omega2 = s.density_kg_per_m3 * omega * omega;
  auto vertical = [&](Complex modulus) {
    Complex v = std::sqrt(Complex(k * k) - m.rho_omega2 / modulus);
    return v.real() < 0.0 ? -v : v;
  };
  m.nu_p = vertical(m.p_modulus);
  m.nu_s = vertical(m.mu);
  return m;
}

/// Displacement (u_x, u_z) and traction (σ_xz, σ_zz) of a partial wave of unit amplitude with
/// depth dependence e^{qz}, at the depth where the exponential equals `e`:
///   P:  φ = e^{qz}: u = (−ik, q) φ,  σ = (−2iμkq, 2μk² − ρω²) φ
///   SV: ψ = e^{qz}: u = (q, ik) ψ,   σ = (μ(q² + k²), 2iμkq) ψ
struct Wave {
  Eigen::Vector2cd displacement, traction;
};

Wave p_wave(const Medium& m, Complex q, Complex e) {
  return {Eigen::Vector2cd(-kI * m.k * e, q * e),
          Eigen::Vector2cd(-2.0 * kI * m.mu * m.k * q * e, (2.0 * m.mu * m.k * m.k - m.rho_omega2) * e)};
}

Wave sv_wave(const Medium& m, Complex q, Complex e) {
  return {Eigen::Vector2cd(q * e, kI * m.k * e),
          Eigen::Vector2cd(m.mu * (q * q + m.k * m.k) * e, 2.0 * kI * m.mu * m.k * q * e)};
}

}  // namespace

Eigen::Matrix2cd halfspace_stiffness(const SoilLayer& soil, double k, double omega) {
  const Medium m = medium(soil, k, omega);
  // Down-going P and SV waves, evaluated at the top (z = 0).
  const Wave p = p_wave(m, -m.nu_p, 1.0), s = sv_wave(m, -m.nu_s, 1.0);
  Eigen::Matrix2cd d, t;
  d << p.displacement, s.displacement;
  t << -p.traction, -s.traction;  // force on the soil at its top face (outward normal −z)
  return t * d.inverse();
}

Eigen::Matrix4cd layer_stiffness(const SoilLayer& soil, double h, double k, double omega) {
  const Medium m = medium(soil, k, omega);
  const Complex ep = std::exp(-m.nu_p * h), es = std::exp(-m.nu_s * h);
  // Columns: down-going P (unit at the top), up-going P (unit at the bottom), the same for SV.
  const Wave waves_top[4] = {p_wave(m, -m.nu_p, 1.0), p_wave(m, m.nu_p, ep), sv_wave(m, -m.nu_s, 1.0),
                             sv_wave(m, m.nu_s, es)};
  const Wave waves_bottom[4] = {p_wave(m, -m.nu_p, ep), p_wave(m, m.nu_p, 1.0), sv_wave(m, -m.nu_s, es),
                                sv_wave(m, m.nu_s, 1.0)};
  Eigen::Matrix4cd d, t;
  for (int j = 0; j < 4; ++j) {
    d.block<2, 1>(0, j) = waves_top[j].displacement;
    d.block<2, 1>(2, j) = waves_bottom[j].displacement;
    t.block<2, 1>(0, j) = -waves_top[j].traction;    // top face, outward normal −z
    t.block<2, 1>(2, j) = waves_bottom[j].traction;  // bottom face, outward normal +z
  }
  return t * d.inverse();
}

std::complex<double> surface_vertical_flexibility(const std::vector<SoilLayer>& profile, double k,
                                                  double omega) {
  if (profile.empty()) throw std::invalid_argument("the soil profile has no layer");
  const auto interfaces = static_cast<Eigen::Index>(profile.size());  // layer tops + halfspace top
  Eigen::MatrixXcd global = Eigen::MatrixXcd::Zero(2 * interfaces, 2 * interfaces);
  for (Eigen::Index i = 0; i + 1 < interfaces; ++i) {
    const auto& layer = profile[static_cast<std::size_t>(i)];
    global.block<4, 4>(2 * i, 2 * i) += layer_stiffness(layer, layer.thickness_m, k, omega);
  }
  global.block<2, 2>(2 * (interfaces - 1), 2 * (interfaces - 1)) +=
      halfspace_stiffness(profile.back(), k, omega);
  Eigen::VectorXcd load = Eigen::VectorXcd::Zero(2 * interfaces);
  load[1] = 1.0;  // unit vertical traction (downward) at the surface
  return global.partialPivLu().solve(load)[1];
}

}  // namespace railvib::halfspace
