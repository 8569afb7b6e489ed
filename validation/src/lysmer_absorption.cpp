#include "railvib/validation/lysmer_absorption.hpp"
#include "railvib/common/json_number.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/explicit_dynamics.hpp"
#include "railvib/soil/mesh.hpp"

namespace railvib::validation {

namespace {

using Clock = std::chrono::steady_clock;
using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

/// c_P / c_S of an isotropic medium: √(2(1 − ν)/(1 − 2ν)).
double speed_ratio(double nu) { return std::sqrt(2.0 * (1.0 - nu) / (1.0 - 2.0 * nu)); }

void check_medium(double nu, const DashpotCoefficients& c) {
  if (!(nu > -1.0 && nu < 0.5))
    throw InvalidInput(fmt::format("poisson_ratio = {}: must lie in (-1, 0.5)", nu));
  if (!(c.normal >= 0.0) || !std::isfinite(c.normal))
    throw InvalidInput(fmt::format("DashpotCoefficients::normal = {}: must be finite and >= 0", c.normal));
  if (!(c.tangential >= 0.0) || !std::isfinite(c.tangential))
    throw InvalidInput(
        fmt::format("DashpotCoefficients::tangential = {}: must be finite and >= 0", c.tangential));
}

}  // namespace

const char* wave_name(BodyWave wave) {
  switch (wave) {
    case BodyWave::p:
      return "P";
    case BodyWave::sv:
      return "SV";
  }
  throw NotImplemented("wave_name: unknown BodyWave");
}

double critical_angle_rad(double poisson_ratio) {
  check_medium(poisson_ratio, {});
  return std::asin(1.0 / speed_ratio(poisson_ratio));
}

PlaneWaveReflection plane_wave_reflection(BodyWave incident, double angle_rad, double poisson_ratio,
                                          const DashpotCoefficients& coefficients) {
  check_medium(poisson_ratio, coefficients);
  if (!(angle_rad >= 0.0 && angle_rad <= 0.5 * kPi))
    throw InvalidInput(fmt::format("angle of incidence = {} rad: must lie in [0, π/2]", angle_rad));
  PlaneWaveReflection out;
  const double cs = 1.0, cp = speed_ratio(poisson_ratio), rho = 1.0;  // the ratios do not depend on scale
  const double mu = rho * cs * cs, lambda = rho * cp * cp - 2.0 * mu;
  const double ci = incident == BodyWave::p ? cp : cs;
  out.p_evanescent = incident == BodyWave::sv && std::sin(angle_rad) * cp / cs > 1.0;
  if (angle_rad == 0.5 * kPi) {  // grazing: no flux into the boundary; the limit is total reflection
    out.reflected = 1.0;
    (incident == BodyWave::p ? out.energy_p : out.energy_sv) = 1.0;
    out.absorbed = 0.0;
    return out;
  }
  const double p = std::sin(angle_rad) / ci;
  // Vertical slowness of an upgoing wave of speed c: e^{iω(t − p x − q z)} decays with z when
  // q = −i √(p² − 1/c²) (ω > 0).
  auto vertical = [p](double c) {
    const double d = 1.0 / (c * c) - p * p;
    return d >= 0.0 ? Complex(std::sqrt(d), 0.0) : Complex(0.0, -std::sqrt(-d));
  };
  const Complex qp = vertical(cp), qs = vertical(cs);
  out.p_evanescent = qp.imag() != 0.0;  // only an incident SV can be beyond P's critical angle
  // The boundary residual (σ_xz − b ρ c_S v_x, σ_zz − a ρ c_P v_z) of one wave of slowness (sx, sz)
  // and velocity amplitude (vx, vz): σ_ij = −[λ δ_ij (s·V) + μ (s_i V_j + s_j V_i)].
  const double a = coefficients.normal, b = coefficients.tangential;
  auto residual = [&](Complex sx, Complex sz, Complex vx, Complex vz) {
    const Complex divergence = sx * vx + sz * vz;
    const Complex sxz = -mu * (sz * vx + sx * vz);
    const Complex szz = -(lambda * divergence + 2.0 * mu * sz * vz);
    return Eigen::Vector2cd(sxz - b * rho * cs * vx, szz - a * rho * cp * vz);
  };
  // Incident (downgoing) wave of unit velocity amplitude; reflected P along c_P (p, q_P), SV along
  // c_S (q_S, −p).
  const Eigen::Vector2cd incident_residual =
      incident == BodyWave::p ? residual(p, -qp, cp * p, -cp * qp) : residual(p, -qs, cs * qs, cs * p);
  Eigen::Matrix2cd m;
  m.col(0) = residual(p, qp, cp * p, cp * qp);
  m.col(1) = residual(p, qs, cs * qs, -cs * p);
  const Eigen::Vector2cd r = m.fullPivLu().solve(-incident_residual);
  out.amplitude_p = r[0];
  out.amplitude_sv = r[1];
  // Time-averaged energy flux normal to the boundary: ½ ρ c |V|² cos θ_w = ½ ρ c_w² q_w |V|² (unit
  // polarisation); an evanescent wave carries none.
  const double incident_flux = ci * std::cos(angle_rad);
  out.energy_p = qp.imag() == 0.0 ? std::norm(r[0]) * cp * cp * qp.real() / incident_flux : 0.0;
  out.energy_sv = qs.imag() == 0.0 ? std::norm(r[1]) * cs * cs * qs.real() / incident_flux : 0.0;
  out.reflected = out.energy_p + out.energy_sv;
  out.absorbed = 1.0 - out.reflected;
  return out;
}

AbsorptionAverages absorption_averages(BodyWave incident, double poisson_ratio,
                                       const DashpotCoefficients& coefficients, double threshold) {
  constexpr int kIntervals = 9000;
  AbsorptionAverages out;
  out.threshold = threshold;
  out.minimum = 1.0;
  const double d = 0.5 * kPi / kIntervals;
  double uniform = 0.0, flux = 0.0, hemi = 0.0, below = 0.0;
  bool above = true;
  for (int i = 0; i < kIntervals; ++i) {
    const double theta = (i + 0.5) * d;
    const double a = plane_wave_reflection(incident, theta, poisson_ratio, coefficients).absorbed;
    uniform += a * d;
    flux += a * std::cos(theta) * d;
    hemi += 2.0 * a * std::cos(theta) * std::sin(theta) * d;
    out.minimum = std::min(out.minimum, a);
    if (above && a < threshold) above = false;
    if (above) {
      out.threshold_angle_rad = (i + 1) * d;
      below += a * d;
    }
    if (uniform >= threshold * (i + 1) * d) out.mean_threshold_angle_rad = (i + 1) * d;
  }
  out.minimum =
      std::min(out.minimum, plane_wave_reflection(incident, 0.5 * kPi, poisson_ratio, coefficients).absorbed);
  out.uniform_mean = uniform / (0.5 * kPi);
  out.flux_weighted_mean = flux;
  out.hemispherical_mean = hemi;
  out.mean_up_to_threshold_angle =
      out.threshold_angle_rad > 0.0
          ? below / out.threshold_angle_rad
          : plane_wave_reflection(incident, 0.0, poisson_ratio, coefficients).absorbed;
  return out;
}

namespace {

/// The packet's plane waves: wavenumbers k_z along the Gaussian spectrum exp(−(k_z − k_z0)² σ_z² / 2)
/// of the displacement amplitude, k_z0 = k cos θ, at the tangential wavenumber k_x = k sin θ, in
/// units of k (= 1), on [k_z0 − 6/σ_z, k_z0 + 6/σ_z] ∩ (0, ∞) with `count` points.
struct PacketComponent {
  double kz = 0.0, amplitude = 0.0;
};

std::vector<PacketComponent> packet_spectrum(double angle_rad, double sigma_z_k, int count) {
  const double kz0 = std::cos(angle_rad), half = 6.0 / sigma_z_k;
  const double from = std::max(kz0 - half, 0.0), to = kz0 + half;
  std::vector<PacketComponent> out;
  const double dk = (to - from) / count;
  for (int i = 0; i < count; ++i) {
    const double kz = from + (i + 0.5) * dk;
    const double x = (kz - kz0) * sigma_z_k;
    out.push_back({kz, std::exp(-0.5 * x * x)});
  }
  return out;
}

/// The energy-weighted mean reflection of a set of plane waves of the same k_x = sin θ: weights
/// ω² a² ∝ (k_x² + k_z²) a² (the energy of each in the packet), angles atan(k_x / k_z).
double spectrum_reflection(BodyWave incident, double angle_rad, const std::vector<PacketComponent>& spectrum,
                           double poisson_ratio, const DashpotCoefficients& coefficients) {
  const double kx = std::sin(angle_rad);
  double weighted = 0.0, total = 0.0;
  for (const PacketComponent& c : spectrum) {
    const double w = (kx * kx + c.kz * c.kz) * c.amplitude * c.amplitude;
    const double direction = std::atan2(kx, c.kz);
    weighted += w * plane_wave_reflection(incident, direction, poisson_ratio, coefficients).reflected;
    total += w;
  }
  return weighted / total;
}

}  // namespace

double packet_averaged_reflection(BodyWave incident, double angle_rad, double poisson_ratio,
                                  double packet_length_in_wavelengths,
                                  const DashpotCoefficients& coefficients) {
  if (!(packet_length_in_wavelengths > 0.0))
    throw InvalidInput(
        fmt::format("packet_length_in_wavelengths = {}: must be > 0", packet_length_in_wavelengths));
  if (!(angle_rad >= 0.0 && angle_rad < 0.5 * kPi))
    throw InvalidInput(fmt::format("angle of incidence = {} rad: must lie in [0, π/2)", angle_rad));
  const double sigma_z_k = 2.0 * kPi * packet_length_in_wavelengths;
  return spectrum_reflection(incident, angle_rad, packet_spectrum(angle_rad, sigma_z_k, 4000), poisson_ratio,
                             coefficients);
}

double packet_length_in_wavelengths(double angle_rad, double angular_spread_rad, double minimum_wavelengths) {
  // The rms of k_z in the energy spectrum is 1/(√2 σ_z) and dθ/dk_z = −sin θ / k, so the rms spread of
  // angles is sin θ / (√2 k σ_z): σ_z / λ = sin θ / (2π √2 δθ).
  return std::max(minimum_wavelengths,
                  std::sin(angle_rad) / (2.0 * kPi * std::numbers::sqrt2 * angular_spread_rad));
}

// ---------------------------------------------------------------------------------------------
// FE measurement.

SoilLayer LysmerFeSpec::default_soil() {
  SoilLayer s;
  s.youngs_modulus_pa = 180e6;
  s.poisson_ratio = 0.25;
  s.density_kg_per_m3 = 1800.0;
  s.damping_ratio = 0.0;
  return s;
}

void LysmerFeSpec::validate() const {
  std::vector<std::string> problems;
  if (!(soil.youngs_modulus_pa > 0.0))
    problems.push_back(fmt::format("soil.youngs_modulus_pa = {} Pa: must be > 0", soil.youngs_modulus_pa));
  if (!(soil.poisson_ratio >= 0.0 && soil.poisson_ratio < 0.5))
    problems.push_back(fmt::format("soil.poisson_ratio = {}: must lie in [0, 0.5)", soil.poisson_ratio));
  if (!(soil.density_kg_per_m3 > 0.0))
    problems.push_back(fmt::format("soil.density_kg_per_m3 = {} kg/m³: must be > 0", soil.density_kg_per_m3));
  if (soil.damping_ratio != 0.0)
    problems.push_back(fmt::format("soil.damping_ratio = {}: must be 0 (the plane-wave theory is elastic)",
                                   soil.damping_ratio));
  if (!(wavelength_m > 0.0) || !std::isfinite(wavelength_m))
    problems.push_back(fmt::format("wavelength_m = {} m: must be > 0", wavelength_m));
  if (!(elements_per_wavelength >= 4.0))
    problems.push_back(fmt::format("elements_per_wavelength = {}: must be >= 4", elements_per_wavelength));
  if (!(angular_spread_deg > 0.0 && angular_spread_deg <= 10.0))
    problems.push_back(fmt::format("angular_spread_deg = {}°: must lie in (0°, 10°]", angular_spread_deg));
  if (!(minimum_packet_wavelengths > 0.0))
    problems.push_back(
        fmt::format("minimum_packet_wavelengths = {}: must be > 0", minimum_packet_wavelengths));
  if (!(thickness_in_elements > 0.0))
    problems.push_back(fmt::format("thickness_in_elements = {}: must be > 0", thickness_in_elements));
  if (!(time_step_factor > 0.0 && time_step_factor < 1.0))
    problems.push_back(fmt::format("time_step_factor = {}: must lie in (0, 1)", time_step_factor));
  if (!(border.normal >= 0.0 && border.tangential >= 0.0))
    problems.push_back(
        fmt::format("border = (a {}, b {}): both must be >= 0", border.normal, border.tangential));
  if (problems.empty()) return;
  std::string message = "LysmerFeSpec:";
  for (const auto& p : problems) message += " " + p + ";";
  throw InvalidInput(message);
}

double fe_tolerance(double elements_per_wavelength) {
  return kFeWindowAllowance +
         kFeDiscretisationCoefficient / (elements_per_wavelength * elements_per_wavelength);
}

bool fe_run_passes(const LysmerFeRun& run) {
  return std::abs(run.error()) <= fe_tolerance(run.elements_per_wavelength);
}

namespace {

/// A plane-strain slab: nx × nz square cells of size h in (x, z), x ∈ [0, nx h], z from z_min up,
/// one element of `thickness` in y (two node layers). Node (i, j, k) = 2 (j (nx + 1) + i) + k, so
/// the rows from j on are a contiguous block of DOFs. The absorbing faces are the bottom row's
/// lower faces when `absorb_bottom`.
soil::Mesh slab_mesh(std::size_t nx, std::size_t nz, double h, double thickness, double z_min,
                     bool absorb_bottom) {
  soil::Mesh mesh;
  const auto node = [nx](std::size_t i, std::size_t j, std::size_t k) {
    return static_cast<std::int32_t>(2 * (j * (nx + 1) + i) + k);
  };
  mesh.nodes.reserve(2 * (nx + 1) * (nz + 1));
  for (std::size_t j = 0; j <= nz; ++j) {
    for (std::size_t i = 0; i <= nx; ++i) {
      for (std::size_t k = 0; k < 2; ++k) {
        mesh.nodes.emplace_back(static_cast<double>(i) * h, static_cast<double>(k) * thickness,
                                z_min + static_cast<double>(j) * h);
      }
    }
  }
  for (std::size_t j = 0; j < nz; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      mesh.elements.push_back({node(i, j, 0), node(i + 1, j, 0), node(i + 1, j, 1), node(i, j, 1),
                               node(i, j + 1, 0), node(i + 1, j + 1, 0), node(i + 1, j + 1, 1),
                               node(i, j + 1, 1)});
      mesh.element_layer.push_back(0);
    }
  }
  if (absorb_bottom) {
    for (std::size_t i = 0; i < nx; ++i) {
      mesh.absorbing_faces.push_back({{node(i, 0, 0), node(i, 0, 1), node(i + 1, 0, 1), node(i + 1, 0, 0)},
                                      {0.0, 0.0, -1.0},
                                      h * thickness,
                                      0});
    }
  }
  return mesh;
}

/// The dashpots of soil::lysmer_dashpots for a = b = 1; otherwise the same row-sum lumped face
/// formula with the coefficients, C_a = Σ (A/4) ρ [a c_P n nᵀ + b c_S (I − n nᵀ)].
soil::Dashpots border_dashpots(const soil::Mesh& mesh, const SoilLayer& soil,
                               const DashpotCoefficients& coefficients) {
  if (coefficients.normal == 1.0 && coefficients.tangential == 1.0)
    return soil::lysmer_dashpots(mesh, {soil});
  soil::Dashpots out;
  if (coefficients.normal == 0.0 && coefficients.tangential == 0.0) return out;  // a free border
  std::vector<Eigen::Matrix3d> by_node(mesh.nodes.size(), Eigen::Matrix3d::Zero());
  std::vector<char> used(mesh.nodes.size(), 0);
  for (const soil::BoundaryFace& face : mesh.absorbing_faces) {
    const Eigen::Vector3d n = face.outward_normal.normalized();
    const Eigen::Matrix3d nn = n * n.transpose();
    const Eigen::Matrix3d d =
        soil.density_kg_per_m3 *
        (coefficients.normal * soil.compression_wave_speed_m_per_s() * nn +
         coefficients.tangential * soil.shear_wave_speed_m_per_s() * (Eigen::Matrix3d::Identity() - nn));
    for (auto node : face.nodes) {
      by_node[static_cast<std::size_t>(node)] += 0.25 * face.area_m2 * d;
      used[static_cast<std::size_t>(node)] = 1;
    }
  }
  for (std::size_t i = 0; i < by_node.size(); ++i) {
    if (!used[i]) continue;
    out.nodes.push_back(static_cast<std::int32_t>(i));
    out.damping_n_s_per_m.push_back(by_node[i]);
  }
  return out;
}

/// The incident packet: u = Σ_j a_j ê_j cos(k_x x − k_j (z − z0) − ω_j t), ω_j = c √(k_x² + k_j²),
/// travelling down onto z = 0; ê_j is the unit wave vector (k_x, −k_j)/|k| (P) or its normal
/// (k_j, k_x)/|k| (SV), so every plane wave of the packet is a pure wave type.
struct Packet {
  BodyWave wave = BodyWave::p;
  double c = 0.0, kx = 0.0, z0 = 0.0;
  std::vector<PacketComponent> components;  ///< k_z [1/m] and amplitude [m]

  void at(double x, double z, double t, Eigen::Vector2d& u, Eigen::Vector2d& v) const {
    u.setZero();
    v.setZero();
    for (const PacketComponent& p : components) {
      const double k = std::hypot(kx, p.kz), omega = c * k;
      const double phase = kx * x - p.kz * (z - z0) - omega * t;
      const Eigen::Vector2d e =
          wave == BodyWave::p ? Eigen::Vector2d(kx / k, -p.kz / k) : Eigen::Vector2d(p.kz / k, kx / k);
      u += p.amplitude * std::cos(phase) * e;
      v += p.amplitude * omega * std::sin(phase) * e;
    }
  }
};

/// uⁿ, v^{n−½} and v^{n+½} of one step (the terms of the discrete energy).
struct Snapshot {
  Eigen::VectorXd u, v_before, v_after;
};

/// Eⁿ = ½ (v^{n−½})ᵀ M v^{n+½} + ½ (uⁿ)ᵀ K uⁿ (the conserved energy of central differences,
/// explicit_dynamics.hpp) of the operator's DOFs, taken from `s` from DOF `first` on, minus `minus`
/// (on the operator's own DOFs) when given.
double discrete_energy(const soil::ElasticOperator& k, const Snapshot& s, Eigen::Index first,
                       const Snapshot* minus = nullptr) {
  const auto n = static_cast<Eigen::Index>(k.dofs());
  Eigen::VectorXd u = s.u.segment(first, n), va = s.v_before.segment(first, n),
                  vb = s.v_after.segment(first, n);
  if (minus != nullptr) {
    u -= minus->u;
    va -= minus->v_before;
    vb -= minus->v_after;
  }
  Eigen::VectorXd f(n);
  k.apply(u, f);
  return 0.5 * va.dot(k.lumped_mass().cwiseProduct(vb)) + 0.5 * u.dot(f);
}

/// One explicit run on a periodic slab: the end columns of nodes (i = 0 and i = nx) are one node
/// split in two halves of equal mass (and equal dashpot on the border), so the mean of their
/// separate updates is the update of the whole node: after every step u and v are averaged over
/// each pair.
class PeriodicRun {
 public:
  PeriodicRun(const soil::ElasticOperator& k, const soil::Mesh& mesh, soil::Dashpots dashpots, double dt,
              std::size_t nx)
      : cd_(k, std::move(dashpots), dt), force_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()))) {
    std::vector<Eigen::Index> fixed;
    for (std::size_t a = 0; a < mesh.nodes.size(); ++a) fixed.push_back(static_cast<Eigen::Index>(3 * a + 1));
    cd_.set_fixed_dofs(std::move(fixed));
    const std::size_t rows = mesh.nodes.size() / (2 * (nx + 1));
    for (std::size_t j = 0; j < rows; ++j) {
      for (std::size_t k2 = 0; k2 < 2; ++k2) {
        pairs_.emplace_back(static_cast<Eigen::Index>(3 * (2 * (j * (nx + 1)) + k2)),
                            static_cast<Eigen::Index>(3 * (2 * (j * (nx + 1) + nx) + k2)));
      }
    }
  }

  void set_state(Eigen::VectorXd u, Eigen::VectorXd v) {
    tie(u);
    tie(v);
    cd_.set_state(u, v);
  }

  /// One step; with `snapshot`, uⁿ, v^{n−½} and v^{n+½} of it.
  void step(Snapshot* snapshot) {
    if (snapshot != nullptr) {
      snapshot->u = cd_.displacement();
      snapshot->v_before = cd_.velocity();
    }
    cd_.step(force_);
    u_ = cd_.displacement();
    v_ = cd_.velocity();
    tie(u_);
    tie(v_);
    cd_.set_state(u_, v_);
    if (snapshot != nullptr) snapshot->v_after = v_;
  }

 private:
  void tie(Eigen::VectorXd& x) const {
    for (const auto& [a, b] : pairs_) {
      for (int c = 0; c < 3; ++c) x[a + c] = x[b + c] = 0.5 * (x[a + c] + x[b + c]);
    }
  }

  soil::CentralDifference cd_;
  Eigen::VectorXd force_, u_, v_;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs_;  ///< first DOF of each tied pair
};

}  // namespace

LysmerFeRun measure_lysmer_absorption(const LysmerFeSpec& spec, BodyWave wave, double angle_deg) {
  spec.validate();
  if (!(angle_deg >= 0.0 && angle_deg <= 80.0))
    throw InvalidInput(
        fmt::format("angle of incidence = {}°: the FE measurement needs [0°, 80°]", angle_deg));
  const auto start = Clock::now();
  LysmerFeRun run;
  run.wave = wave;
  run.angle_deg = angle_deg;
  run.border = spec.border;
  const SoilLayer& soil = spec.soil;
  const double cp = soil.compression_wave_speed_m_per_s(), cs = soil.shear_wave_speed_m_per_s();
  const double c = wave == BodyWave::p ? cp : cs;
  const double h = spec.element_size_m();
  const double theta = angle_deg * kDeg, st = std::sin(theta), ct = std::cos(theta);
  run.element_size_m = h;

  // The period along the border: one tangential wavelength λ₀ / sin θ rounded to whole elements,
  // the carrier λ = L sin θ (at θ = 0 the field does not depend on x: 4 elements).
  const std::size_t nx =
      theta > 0.0
          ? std::max<std::size_t>(4, static_cast<std::size_t>(std::lround(spec.wavelength_m / (h * st))))
          : 4;
  const double period = static_cast<double>(nx) * h;
  const double wavelength = theta > 0.0 ? period * st : spec.wavelength_m;
  const double k = 2.0 * kPi / wavelength;
  const double sigma_z = wavelength * packet_length_in_wavelengths(theta, spec.angular_spread_deg * kDeg,
                                                                   spec.minimum_packet_wavelengths);
  run.period_m = period;
  run.carrier_wavelength_m = wavelength;
  run.elements_per_wavelength = wavelength / h;
  run.packet_length_m = sigma_z;

  // Geometry and window (docs/theory.md): the envelope reaches 3.5 σ_z (energy beyond: < 1e-6);
  // it starts a margin above z = 0 and the window ends when its far end has crossed, at the
  // packet's normal speed c cos θ, with 10 % to spare for the spread of directions.
  const double margin = std::max(2.0 * h, 0.25 * wavelength);
  const double reach = 3.5 * sigma_z;
  const double z0 = reach + margin;
  const double window = 1.1 * (z0 + reach) / (c * ct);
  const double first_arrival = margin / (c * ct);
  // Nothing reflected may come back from the free top before the window ends: the domain covers
  // half the way the fastest reflected wave climbs during the window (c_w cos θ_w), and the packet.
  double climb = c * ct;
  const double p = st / c;
  for (double cw : {cp, cs}) {
    const double q2 = 1.0 / (cw * cw) - p * p;
    if (q2 > 0.0) climb = std::max(climb, cw * cw * std::sqrt(q2));
  }
  const double height = std::max(z0 + reach + margin, 0.5 * climb * (window - first_arrival) + margin);
  const auto nz = static_cast<std::size_t>(std::ceil(height / h));
  // The reference's extension below z = 0 holds the transmitted packet (dashpots at its bottom) so
  // that nothing comes back up through z = 0 in the window: as deep as the domain.
  const std::size_t nz_extension = nz;
  const double thickness = spec.thickness_in_elements * h;
  const soil::Mesh mesh = slab_mesh(nx, nz, h, thickness, 0.0, true);
  const soil::Mesh reference_mesh =
      slab_mesh(nx, nz + nz_extension, h, thickness, -static_cast<double>(nz_extension) * h, true);
  run.elements = nx * nz;
  run.reference_elements = nx * (nz + nz_extension);

  const std::vector<soil::Elasticity> material = soil::elasticities({soil});
  const soil::ElasticOperator k_run(mesh, material);
  const soil::ElasticOperator k_reference(reference_mesh, material);
  // The stable step of the uniform mesh, from a small slab of the same elements (ω_max is the
  // element's checkerboard mode, the same on any uniform mesh of them).
  const soil::Mesh probe = slab_mesh(24, 24, h, thickness, 0.0, false);
  const soil::ElasticOperator k_probe(probe, material);
  const double dt = spec.time_step_factor * soil::critical_time_step_s(k_probe, 400);
  const long steps = static_cast<long>(std::ceil(window / dt));
  run.time_step_s = dt;
  run.steps = steps;
  run.window_s = static_cast<double>(steps) * dt;

  // The packet: unit peak amplitude scale, k_z on a grid whose period 2π/Δk_z is at least twice
  // the reference's height (no alias of the envelope inside the domain).
  Packet packet{wave, c, k * st, z0, {}};
  {
    const double total_height = static_cast<double>(nz + nz_extension) * h;
    const double dk = 2.0 * kPi / (2.0 * total_height);
    const int count = std::max(16, static_cast<int>(std::ceil(12.0 / (k * sigma_z) * k / dk)));
    packet.components = packet_spectrum(theta, k * sigma_z, count);
    for (PacketComponent& c2 : packet.components) {
      c2.kz *= k;
      c2.amplitude *= 1e-3 * dk * sigma_z;
    }
  }
  auto initial_state = [&](const soil::Mesh& m, Eigen::VectorXd& u, Eigen::VectorXd& v) {
    const auto n = static_cast<Eigen::Index>(3 * m.nodes.size());
    u = Eigen::VectorXd::Zero(n);
    v = Eigen::VectorXd::Zero(n);
    Eigen::Vector2d ua, va, ub, vb;
    for (std::size_t a = 0; a < m.nodes.size(); a += 2) {  // both node layers alike
      const Eigen::Vector3d& x = m.nodes[a];
      packet.at(x.x(), x.z(), 0.0, ua, va);
      packet.at(x.x(), x.z(), -0.5 * dt, ub, vb);
      for (std::size_t layer = 0; layer < 2; ++layer) {
        const auto d = static_cast<Eigen::Index>(3 * (a + layer));
        u[d] = ua.x();
        u[d + 2] = ua.y();
        v[d] = vb.x();
        v[d + 2] = vb.y();
      }
    }
  };
  PeriodicRun with_border(k_run, mesh, border_dashpots(mesh, soil, spec.border), dt, nx);
  PeriodicRun reference(k_reference, reference_mesh, soil::lysmer_dashpots(reference_mesh, {soil}), dt, nx);
  {
    Eigen::VectorXd u, v;
    initial_state(mesh, u, v);
    with_border.set_state(u, v);
    initial_state(reference_mesh, u, v);
    reference.set_state(u, v);
  }
  Snapshot start_run, start_reference, end_run, end_reference;
  with_border.step(&start_run);
  reference.step(&start_reference);
  for (long n = 1; n < steps; ++n) {
    with_border.step(nullptr);
    reference.step(nullptr);
  }
  with_border.step(&end_run);
  reference.step(&end_reference);

  // The domain's rows are the reference's from row nz_extension on: a contiguous block of DOFs.
  const auto offset = static_cast<Eigen::Index>(3 * 2 * (nx + 1) * nz_extension);
  const auto n_dofs = static_cast<Eigen::Index>(k_run.dofs());
  const double e0 = discrete_energy(k_run, start_run, 0);
  const double e0_reference_inside = discrete_energy(k_run, start_reference, offset);
  const double e_reference_inside = discrete_energy(k_run, end_reference, offset);
  const double e_run = discrete_energy(k_run, end_run, 0);
  Snapshot reference_inside;
  reference_inside.u = end_reference.u.segment(offset, n_dofs);
  reference_inside.v_before = end_reference.v_before.segment(offset, n_dofs);
  reference_inside.v_after = end_reference.v_after.segment(offset, n_dofs);
  const double e_reflected = discrete_energy(k_run, end_run, 0, &reference_inside);

  run.initial_energy_j = e0;
  run.incident_energy_j = e0_reference_inside - e_reference_inside;
  run.reflected_energy_j = e_reflected;
  RAILVIB_VERIFY(run.incident_energy_j > 0.0, "no incident energy crossed the border's plane");
  run.reflected_fe = e_reflected / run.incident_energy_j;
  run.absorbed_fe = 1.0 - run.reflected_fe;
  run.absorbed_balance_fe = (e0 - e_run) / run.incident_energy_j;
  const double nz_over = sigma_z / wavelength;
  run.reflected_plane_wave = plane_wave_reflection(wave, theta, soil.poisson_ratio, spec.border).reflected;
  run.reflected_packet = packet_averaged_reflection(wave, theta, soil.poisson_ratio, nz_over, spec.border);
  run.reflected_packet_standard = packet_averaged_reflection(wave, theta, soil.poisson_ratio, nz_over);
  run.seconds = seconds_since(start);
  return run;
}

LysmerAbsorptionSpec LysmerAbsorptionSpec::quick() {
  LysmerAbsorptionSpec spec;
  spec.fe.elements_per_wavelength = 12.0;
  spec.fe_angles_deg = {0.0, 30.0, 60.0};
  spec.convergence_angle_deg = 60.0;
  return spec;
}

namespace {

/// One FE job of the study.
struct FeJob {
  LysmerFeSpec spec;
  BodyWave wave = BodyWave::p;
  double angle_deg = 0.0;
  LysmerFeRun* out = nullptr;
  std::string label;
  /// A rough cost (cells × steps ∝ n³ / (c cos²θ)) to start the longest jobs first.
  [[nodiscard]] double cost() const {
    const double c = std::cos(std::min(angle_deg, 80.0) * kDeg);
    const double n = spec.elements_per_wavelength;
    return n * n * n * (wave == BodyWave::sv ? 1.732 : 1.0) / (c * c);
  }
};

}  // namespace

LysmerAbsorptionStudy run_lysmer_absorption_study(const LysmerAbsorptionSpec& spec,
                                                  const std::function<void(const std::string&)>& progress) {
  spec.fe.validate();
  if (spec.poisson_ratios.empty())
    throw InvalidInput("LysmerAbsorptionSpec::poisson_ratios: must not be empty");
  for (double nu : spec.poisson_ratios) check_medium(nu, {});
  const double steps_per_90 = 90.0 / spec.curve_step_deg;
  if (!(spec.curve_step_deg > 0.0) || std::abs(steps_per_90 - std::round(steps_per_90)) > 1e-9)
    throw InvalidInput(fmt::format("LysmerAbsorptionSpec::curve_step_deg = {}°: must be > 0 and divide 90°",
                                   spec.curve_step_deg));
  for (double a : spec.fe_angles_deg) {
    if (!(a >= 0.0 && a <= 80.0))
      throw InvalidInput(fmt::format("LysmerAbsorptionSpec::fe_angles_deg: {}° must lie in [0°, 80°]", a));
  }
  if (spec.convergence_angle_deg >= 0.0 &&
      (!(spec.convergence_angle_deg <= 80.0) || !(spec.convergence_refinement > 1.0)))
    throw InvalidInput(
        fmt::format("LysmerAbsorptionSpec: convergence_angle_deg = {}° must lie in [0°, 80°] and "
                    "convergence_refinement = {} "
                    "must be > 1",
                    spec.convergence_angle_deg, spec.convergence_refinement));
  LysmerAbsorptionStudy study;
  study.spec = spec;

  // The analytic curves and their averages.
  auto start = Clock::now();
  const auto points = static_cast<int>(std::lround(steps_per_90));
  for (double nu : spec.poisson_ratios) {
    for (int i = 0; i <= points; ++i) {
      const double angle = i * spec.curve_step_deg;
      study.curve.push_back({nu, angle, plane_wave_reflection(BodyWave::p, angle * kDeg, nu),
                             plane_wave_reflection(BodyWave::sv, angle * kDeg, nu)});
    }
    study.averages.push_back({absorption_averages(BodyWave::p, nu), absorption_averages(BodyWave::sv, nu)});
  }
  for (const DashpotCoefficients& c : spec.alternatives) {
    const double nu = spec.poisson_ratios.front();
    study.alternative_averages.push_back(
        {absorption_averages(BodyWave::p, nu, c), absorption_averages(BodyWave::sv, nu, c)});
  }
  study.analytic_seconds = seconds_since(start);

  // The FE runs, the controls and the convergence check: independent jobs, run in parallel (each
  // job's own loops then run on one thread), the longest first.
  start = Clock::now();
  study.fe.resize(spec.fe_waves.size() * spec.fe_angles_deg.size());
  std::vector<FeJob> jobs;
  {
    std::size_t i = 0;
    for (BodyWave w : spec.fe_waves) {
      for (double a : spec.fe_angles_deg) {
        jobs.push_back({spec.fe, w, a, &study.fe[i++], fmt::format("{} at {:g}°", wave_name(w), a)});
      }
    }
  }
  if (spec.controls) {
    const double ratio =
        spec.fe.soil.shear_wave_speed_m_per_s() / spec.fe.soil.compression_wave_speed_m_per_s();
    study.controls.resize(3);
    LysmerFeSpec exchanged = spec.fe, free = spec.fe;
    exchanged.border = {ratio, 1.0 / ratio};
    free.border = {0.0, 0.0};
    jobs.push_back(
        {exchanged, BodyWave::p, 0.0, &study.controls[0], "control: P at 0°, impedances exchanged"});
    jobs.push_back(
        {exchanged, BodyWave::sv, 0.0, &study.controls[1], "control: SV at 0°, impedances exchanged"});
    jobs.push_back({free, BodyWave::p, 30.0, &study.controls[2], "control: P at 30°, free border"});
  }
  // The convergence check's coarse run is the study's own when it has one.
  const LysmerFeRun* coarse = nullptr;
  if (spec.convergence_angle_deg >= 0.0) {
    study.convergence.resize(2);
    LysmerFeSpec fine = spec.fe;
    fine.elements_per_wavelength *= spec.convergence_refinement;
    for (std::size_t w = 0; w < spec.fe_waves.size(); ++w) {
      for (std::size_t a = 0; a < spec.fe_angles_deg.size(); ++a) {
        if (spec.fe_waves[w] == BodyWave::p && spec.fe_angles_deg[a] == spec.convergence_angle_deg)
          coarse = &study.fe[w * spec.fe_angles_deg.size() + a];
      }
    }
    if (coarse == nullptr) {
      jobs.push_back({spec.fe, BodyWave::p, spec.convergence_angle_deg, &study.convergence[0],
                      fmt::format("convergence: P at {:g}°", spec.convergence_angle_deg)});
    }
    jobs.push_back({fine, BodyWave::p, spec.convergence_angle_deg, &study.convergence[1],
                    fmt::format("convergence: P at {:g}°, {:g} elements per wavelength",
                                spec.convergence_angle_deg, fine.elements_per_wavelength)});
  }
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const FeJob& a, const FeJob& b) { return a.cost() > b.cost(); });
  std::exception_ptr failure;
  const auto count = static_cast<long>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < count; ++j) {
    const FeJob& job = jobs[static_cast<std::size_t>(j)];
    try {
      *job.out = measure_lysmer_absorption(job.spec, job.wave, job.angle_deg);
      if (progress) {
        const LysmerFeRun& r = *job.out;
        const std::string line = fmt::format(
            "{}: absorbed {:.5f} (FE) against {:.5f} (the packet's curve), {} cells, {} steps, {:.1f} s",
            job.label, r.absorbed_fe, r.absorbed_packet(), r.elements + r.reference_elements, r.steps,
            r.seconds);
#pragma omp critical(lysmer_absorption_progress)
        progress(line);
      }
    } catch (...) {
#pragma omp critical(lysmer_absorption_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (coarse != nullptr) study.convergence[0] = *coarse;
  study.fe_seconds = seconds_since(start);
  return study;
}

LysmerAbsorptionVerdict judge_lysmer_absorption(const LysmerAbsorptionStudy& study) {
  LysmerAbsorptionVerdict v;
  v.fe_within_tolerance = !study.fe.empty();
  for (const LysmerFeRun& r : study.fe) {
    v.fe_within_tolerance = v.fe_within_tolerance && fe_run_passes(r);
    v.fe_worst_error = std::max(v.fe_worst_error, std::abs(r.error()));
    v.fe_worst_error_over_tolerance = std::max(v.fe_worst_error_over_tolerance,
                                               std::abs(r.error()) / fe_tolerance(r.elements_per_wavelength));
  }
  v.controls_fail = !study.controls.empty();
  v.controls_follow_their_curve = !study.controls.empty();
  v.controls_smallest_miss_over_tolerance =
      study.controls.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const LysmerFeRun& r : study.controls) {
    const double miss = std::abs(r.absorbed_fe - (1.0 - r.reflected_packet_standard));
    v.controls_smallest_miss_over_tolerance =
        std::min(v.controls_smallest_miss_over_tolerance, miss / fe_tolerance(r.elements_per_wavelength));
    v.controls_fail = v.controls_fail && miss > fe_tolerance(r.elements_per_wavelength);
    v.controls_follow_their_curve = v.controls_follow_their_curve && fe_run_passes(r);
  }
  v.observed_order = std::numeric_limits<double>::quiet_NaN();
  v.convergence_passes = true;
  if (study.convergence.size() == 2) {
    const LysmerFeRun &coarse = study.convergence[0], &fine = study.convergence[1];
    v.observed_order = std::log(std::abs(coarse.error()) / std::abs(fine.error())) /
                       std::log(fine.elements_per_wavelength / coarse.elements_per_wavelength);
    v.convergence_passes = v.observed_order > kMinimumObservedOrder;
  }
  v.passes = v.fe_within_tolerance && v.convergence_passes && (study.controls.empty() || v.controls_fail);

  // The paper's claim: P waves, the first ν (0.25), a = b = 1.
  const AbsorptionAverages& a = study.averages.front()[0];
  const double nu = study.spec.poisson_ratios.front();
  v.claim_threshold = a.threshold;
  v.claim_holds_up_to_deg = a.threshold_angle_rad / kDeg;
  v.claim_uniform_mean = a.uniform_mean;
  v.claim_flux_weighted_mean = a.flux_weighted_mean;
  v.claim_hemispherical_mean = a.hemispherical_mean;
  v.claim_mean_up_to_threshold_angle = a.mean_up_to_threshold_angle;
  v.claim_mean_holds_up_to_deg = a.mean_threshold_angle_rad / kDeg;
  v.claim_absorbed_at_60_deg = plane_wave_reflection(BodyWave::p, 60.0 * kDeg, nu).absorbed;
  v.claim_absorbed_at_75_deg = plane_wave_reflection(BodyWave::p, 75.0 * kDeg, nu).absorbed;
  const AbsorptionAverages& sv = study.averages.front()[1];
  auto pct = [](double x) { return fmt::format("{:.1f} %", 100.0 * x); };
  v.claim = fmt::format(
      "P waves at ν = {:g}, a = b = 1: the border absorbs at least {} of the incident energy for every angle "
      "of "
      "incidence up to {:.1f}° (on average {} there), and on average over [0°, {:.1f}°]; beyond, the "
      "absorption "
      "falls to {} at 60°, {} at 75° and 0 at grazing incidence. Over all angles 0–90° it is {} (plain "
      "mean), {} "
      "(weighted by the flux cos θ of a field arriving equally from every direction in a plane) or {} "
      "(hemispherical, 3-D). So '98.5 % effective' holds for incidence within about {:.0f}° of the normal, "
      "not as "
      "an average over all angles; for SV waves the same threshold holds only up to {:.1f}° (plain mean {}).",
      nu, pct(a.threshold), v.claim_holds_up_to_deg, pct(a.mean_up_to_threshold_angle),
      v.claim_mean_holds_up_to_deg, pct(v.claim_absorbed_at_60_deg), pct(v.claim_absorbed_at_75_deg),
      pct(a.uniform_mean), pct(a.flux_weighted_mean), pct(a.hemispherical_mean), v.claim_holds_up_to_deg,
      sv.threshold_angle_rad / kDeg, pct(sv.uniform_mean));
  const double worst_order = std::isnan(v.observed_order) ? 0.0 : v.observed_order;
  v.conclusion = fmt::format(
      "FE (railvib's hex8 explicit solver and its Lysmer dashpots, plane strain) against the curve averaged "
      "over "
      "each packet's angles: {} runs, worst |absorbed_FE − absorbed| = {:.4f} ({:.2f} of the tolerance): {}. "
      "Mesh "
      "convergence: observed order {:.2f} ({}). Controls (impedances exchanged, free border): {}.",
      study.fe.size(), v.fe_worst_error, v.fe_worst_error_over_tolerance,
      v.fe_within_tolerance ? "within" : "OUTSIDE", worst_order,
      std::isnan(v.observed_order) ? "not run" : (v.convergence_passes ? "passes" : "FAILS"),
      study.controls.empty()
          ? std::string("not run")
          : (v.controls_fail ? std::string("every one misses the a = b = 1 curve, as it must")
                             : std::string("one MATCHES the a = b = 1 curve")));
  return v;
}

namespace {

nlohmann::json averages_json(const AbsorptionAverages& a) {
  return {{"uniform_mean", a.uniform_mean},
          {"flux_weighted_mean", a.flux_weighted_mean},
          {"hemispherical_mean", a.hemispherical_mean},
          {"threshold", a.threshold},
          {"threshold_holds_up_to_deg", a.threshold_angle_rad / kDeg},
          {"mean_up_to_threshold_angle", a.mean_up_to_threshold_angle},
          {"mean_holds_threshold_up_to_deg", a.mean_threshold_angle_rad / kDeg},
          {"minimum", a.minimum}};
}

nlohmann::json run_json(const LysmerFeRun& r) {
  return {{"wave", wave_name(r.wave)},
          {"angle_deg", r.angle_deg},
          {"border", {{"a", r.border.normal}, {"b", r.border.tangential}}},
          {"absorbed_fe", r.absorbed_fe},
          {"absorbed_balance_fe", r.absorbed_balance_fe},
          {"absorbed_packet", r.absorbed_packet()},
          {"absorbed_plane_wave", r.absorbed_plane_wave()},
          {"absorbed_packet_a_b_1", 1.0 - r.reflected_packet_standard},
          {"error", r.error()},
          {"tolerance", fe_tolerance(r.elements_per_wavelength)},
          {"pass", fe_run_passes(r)},
          {"element_size_m", r.element_size_m},
          {"carrier_wavelength_m", r.carrier_wavelength_m},
          {"elements_per_wavelength", r.elements_per_wavelength},
          {"packet_length_m", r.packet_length_m},
          {"period_m", r.period_m},
          {"cells", r.elements},
          {"reference_cells", r.reference_elements},
          {"time_step_s", r.time_step_s},
          {"steps", r.steps},
          {"window_s", r.window_s},
          {"incident_over_initial_energy", r.incident_energy_j / r.initial_energy_j},
          {"seconds", r.seconds}};
}

std::string ratio_tag(double nu) { return fmt::format("{:.4f}", nu); }

}  // namespace

void write_lysmer_absorption_study(const LysmerAbsorptionStudy& study,
                                   const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  const LysmerAbsorptionSpec& spec = study.spec;
  StagedOutput out(directory);

  // lysmer_absorption_analytic.csv: the curves (a = b = 1), one row per angle.
  {
    const std::size_t angles = study.curve.size() / spec.poisson_ratios.size();
    std::vector<std::string> header{"angle_deg", "absorbed_p", "absorbed_sv"};
    std::vector<std::vector<double>> cols(3);
    for (std::size_t i = 0; i < angles; ++i) {
      const AnalyticPoint& p = study.curve[i];
      cols[0].push_back(p.angle_deg);
      cols[1].push_back(p.p.absorbed);
      cols[2].push_back(p.sv.absorbed);
    }
    for (std::size_t n = 1; n < spec.poisson_ratios.size(); ++n) {
      std::string tag = fmt::format("{:.2f}", spec.poisson_ratios[n]);
      std::replace(tag.begin(), tag.end(), '.', '_');
      header.push_back("absorbed_p_nu_" + tag);
      header.push_back("absorbed_sv_nu_" + tag);
      std::vector<double> p, sv;
      for (std::size_t i = 0; i < angles; ++i) {
        p.push_back(study.curve[n * angles + i].p.absorbed);
        sv.push_back(study.curve[n * angles + i].sv.absorbed);
      }
      cols.push_back(std::move(p));
      cols.push_back(std::move(sv));
    }
    std::vector<double> pp, ps, sp, ss;
    for (std::size_t i = 0; i < angles; ++i) {
      pp.push_back(study.curve[i].p.energy_p);
      ps.push_back(study.curve[i].p.energy_sv);
      sp.push_back(study.curve[i].sv.energy_p);
      ss.push_back(study.curve[i].sv.energy_sv);
    }
    for (auto* c : {&pp, &ps, &sp, &ss}) cols.push_back(std::move(*c));
    for (const char* name :
         {"reflected_p_to_p", "reflected_p_to_sv", "reflected_sv_to_p", "reflected_sv_to_sv"})
      header.emplace_back(name);
    out.add("lysmer_absorption_analytic.csv", [header, cols](std::ostream& o) {
      std::vector<const std::vector<double>*> p;
      for (const auto& c : cols) p.push_back(&c);
      write_csv(o, header, p);
    });
  }
  // lysmer_absorption_fe.csv: the study's FE measurements (wave 0 = P, 1 = SV).
  {
    std::vector<std::vector<double>> cols(9);
    for (const LysmerFeRun& r : study.fe) {
      const double row[] = {r.angle_deg,
                            r.wave == BodyWave::p ? 0.0 : 1.0,
                            r.absorbed_fe,
                            r.absorbed_packet(),
                            r.absorbed_plane_wave(),
                            r.error(),
                            fe_tolerance(r.elements_per_wavelength),
                            r.absorbed_balance_fe,
                            r.elements_per_wavelength};
      for (std::size_t c = 0; c < cols.size(); ++c) cols[c].push_back(row[c]);
    }
    out.add("lysmer_absorption_fe.csv", [cols](std::ostream& o) {
      std::vector<const std::vector<double>*> p;
      for (const auto& c : cols) p.push_back(&c);
      write_csv(o,
                {"angle_deg", "wave", "absorbed_fe", "absorbed_analytic", "absorbed_plane_wave", "error",
                 "tolerance", "absorbed_balance_fe", "elements_per_wavelength"},
                p);
    });
  }
  // lysmer_absorption.json: set-up, criteria, verdicts.
  const LysmerAbsorptionVerdict v = judge_lysmer_absorption(study);
  nlohmann::json j;
  j["case"] = "lysmer-absorption";
  j["reference"] =
      "Kouroussis, Verlinden & Conti (2009), Proc. IMechE F 223:405-413, Fig. 2; Lysmer & Kuhlemeyer (1969), "
      "J. Eng. "
      "Mech. Div. ASCE 95:859-877";
  j["border"] = "t = -a rho c_P v_n n - b rho c_S v_t, a = b = 1";
  nlohmann::json averages;
  for (std::size_t i = 0; i < spec.poisson_ratios.size(); ++i) {
    averages[ratio_tag(spec.poisson_ratios[i])] = {
        {"P", averages_json(study.averages[i][0])},
        {"SV", averages_json(study.averages[i][1])},
        {"critical_angle_deg", critical_angle_rad(spec.poisson_ratios[i]) / kDeg}};
  }
  j["analytic"] = {{"curve_step_deg", spec.curve_step_deg}, {"averages", averages}};
  nlohmann::json alternatives = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.alternatives.size(); ++i) {
    alternatives.push_back({{"a", spec.alternatives[i].normal},
                            {"b", spec.alternatives[i].tangential},
                            {"poisson_ratio", spec.poisson_ratios.front()},
                            {"P", averages_json(study.alternative_averages[i][0])},
                            {"SV", averages_json(study.alternative_averages[i][1])}});
  }
  j["analytic"]["alternative_coefficients"] = alternatives;
  const SoilLayer& soil = spec.fe.soil;
  j["fe"] = {
      {"model",
       "plane-strain slab of hex8 (one element thick, u_y = 0), periodic along the border, explicit central "
       "differences, soil::lysmer_dashpots on the border; reference run on the domain extended below it"},
      {"soil",
       {{"youngs_modulus_pa", soil.youngs_modulus_pa},
        {"poisson_ratio", soil.poisson_ratio},
        {"density_kg_per_m3", soil.density_kg_per_m3},
        {"shear_wave_speed_m_per_s", soil.shear_wave_speed_m_per_s()},
        {"compression_wave_speed_m_per_s", soil.compression_wave_speed_m_per_s()}}},
      {"wavelength_m", spec.fe.wavelength_m},
      {"elements_per_wavelength", spec.fe.elements_per_wavelength},
      {"angular_spread_deg", spec.fe.angular_spread_deg},
      {"time_step_factor", spec.fe.time_step_factor},
      {"wall_time_s", study.fe_seconds}};
  nlohmann::json runs = nlohmann::json::array(), controls = nlohmann::json::array(),
                 convergence = nlohmann::json::array();
  for (const LysmerFeRun& r : study.fe) runs.push_back(run_json(r));
  for (const LysmerFeRun& r : study.controls) controls.push_back(run_json(r));
  for (const LysmerFeRun& r : study.convergence) convergence.push_back(run_json(r));
  j["fe"]["runs"] = runs;
  j["fe"]["controls"] = controls;
  j["fe"]["convergence"] = convergence;
  j["criteria"] = {
      {"fe_within_tolerance",
       {{"pass", v.fe_within_tolerance},
        {"worst_error", v.fe_worst_error},
        {"worst_error_over_tolerance", v.fe_worst_error_over_tolerance},
        {"rule", fmt::format("|absorbed_fe - absorbed_packet| <= {} + {} / n^2 (n: elements per wavelength)",
                             kFeWindowAllowance, kFeDiscretisationCoefficient)}}},
      {"convergence",
       {{"pass", v.convergence_passes},
        {"observed_order", finite_or_null(v.observed_order)},
        {"rule", fmt::format("observed order of the error > {}", kMinimumObservedOrder)}}},
      {"controls_fail",
       {{"pass", study.controls.empty() || v.controls_fail},
        {"smallest_miss_over_tolerance", finite_or_null(v.controls_smallest_miss_over_tolerance)},
        {"controls_follow_their_own_curve", v.controls_follow_their_curve},
        {"rule", "each control misses the a = b = 1 curve by more than the tolerance"}}}};
  j["pass"] = v.passes;
  j["paper_claim"] = {{"claim", "98.5 % effective for P waves at nu = 0.25"},
                      {"threshold", v.claim_threshold},
                      {"absorbed_at_least_threshold_up_to_deg", v.claim_holds_up_to_deg},
                      {"mean_up_to_that_angle", v.claim_mean_up_to_threshold_angle},
                      {"mean_at_least_threshold_up_to_deg", v.claim_mean_holds_up_to_deg},
                      {"uniform_mean_0_90_deg", v.claim_uniform_mean},
                      {"flux_weighted_mean_0_90_deg", v.claim_flux_weighted_mean},
                      {"hemispherical_mean_0_90_deg", v.claim_hemispherical_mean},
                      {"absorbed_at_60_deg", v.claim_absorbed_at_60_deg},
                      {"absorbed_at_75_deg", v.claim_absorbed_at_75_deg},
                      {"verdict", v.claim}};
  j["conclusion"] = v.conclusion;
  j["analytic_wall_time_s"] = study.analytic_seconds;
  out.add("lysmer_absorption.json", [j](std::ostream& o) { o << j.dump(2) << "\n"; });
  out.commit();
}

}  // namespace railvib::validation
