#include "railvib/identification/falling_weight_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <optional>
#include <random>

#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/halfspace/lamb_closed_form.hpp"
#include "railvib/halfspace/site_response.hpp"

namespace railvib::identification {

namespace {

using Complex = std::complex<double>;

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

namespace detail {

/// The rules of a profile the forward model accepts, all violations joined.
std::string profile_violations(const std::vector<SoilLayer>& profile) {
  std::string out;
  if (profile.empty()) return "profile: no layer (the last layer is the halfspace)\n";
  for (std::size_t l = 0; l < profile.size(); ++l) {
    const SoilLayer& s = profile[l];
    const bool last = l + 1 == profile.size();
    if (!last && !positive_finite(s.thickness_m)) {
      out += fmt::format(
          "profile[{}].thickness_m = {}: a layer above the halfspace needs a finite thickness > 0 m\n", l,
          s.thickness_m);
    }
    if (!positive_finite(s.youngs_modulus_pa)) {
      out += fmt::format("profile[{}].youngs_modulus_pa = {}: must be > 0 Pa\n", l, s.youngs_modulus_pa);
    }
    if (!(s.poisson_ratio >= 0.0 && s.poisson_ratio < 0.5)) {
      out += fmt::format("profile[{}].poisson_ratio = {}: must be in [0, 0.5)\n", l, s.poisson_ratio);
    }
    if (!positive_finite(s.density_kg_per_m3)) {
      out += fmt::format("profile[{}].density_kg_per_m3 = {}: must be > 0 kg/m³\n", l, s.density_kg_per_m3);
    }
    if (!(s.damping_ratio >= 0.0 && s.damping_ratio < 0.5)) {
      out += fmt::format("profile[{}].damping_ratio = {}: must be in [0, 0.5)\n", l, s.damping_ratio);
    }
    if (last && !(s.damping_ratio > 0.0)) {
      out += fmt::format(
          "profile[{}].damping_ratio = {}: the halfspace needs damping > 0 (e.g. 0.02) for the wavenumber "
          "integration\n",
          l, s.damping_ratio);
    }
  }
  return out;
}

std::string load_violations(const FallingWeightLoad& load) {
  std::string out;
  if (!positive_finite(load.plate_radius_m)) {
    out += fmt::format("FallingWeightLoad::plate_radius_m = {}: must be > 0 m\n", load.plate_radius_m);
  }
  if (load.force_n.empty()) {
    if (!positive_finite(load.drop_mass_kg)) {
      out += fmt::format("FallingWeightLoad::drop_mass_kg = {}: must be > 0 kg\n", load.drop_mass_kg);
    }
    if (!positive_finite(load.drop_height_m)) {
      out += fmt::format("FallingWeightLoad::drop_height_m = {}: must be > 0 m\n", load.drop_height_m);
    }
    if (!positive_finite(load.contact_stiffness_n_per_m)) {
      out += fmt::format("FallingWeightLoad::contact_stiffness_n_per_m = {}: must be > 0 N/m\n",
                         load.contact_stiffness_n_per_m);
    }
    if (!positive_finite(load.gravity_m_per_s2)) {
      out +=
          fmt::format("FallingWeightLoad::gravity_m_per_s2 = {}: must be > 0 m/s²\n", load.gravity_m_per_s2);
    }
  } else {
    if (!positive_finite(load.dt_s)) {
      out += fmt::format(
          "FallingWeightLoad::dt_s = {}: a measured force history needs a sampling interval > 0 s\n",
          load.dt_s);
    }
    if (load.force_n.size() < 3) {
      out += fmt::format("FallingWeightLoad::force_n has {} samples: a force history needs at least 3\n",
                         load.force_n.size());
    }
    bool finite = true, nonzero = false;
    for (double f : load.force_n) {
      finite = finite && std::isfinite(f);
      nonzero = nonzero || f != 0.0;
    }
    if (!finite) out += "FallingWeightLoad::force_n: every sample must be finite\n";
    if (!nonzero) out += "FallingWeightLoad::force_n: the force history is zero everywhere\n";
  }
  return out;
}

std::string observation_violations(const std::vector<PpvObservation>& observations, RowNames names) {
  const bool as_distances = names == RowNames::distances;
  std::string out;
  if (observations.empty()) {
    out += as_distances ? "distances_m: empty: at least one distance is needed\n"
                        : "observations: empty: at least one PPV observation is needed\n";
  }
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const double d = observations[i].distance_m;
    if (!positive_finite(d)) {
      out +=
          fmt::format("{}[{}]{} = {}: every distance must be a finite number > 0 m\n",
                      as_distances ? "distances_m" : "observations", i, as_distances ? "" : ".distance_m", d);
    }
  }
  return out;
}

std::string model_option_violations(const PpvModelOptions& o) {
  std::string out;
  if (!(o.band_limit_hz >= 0.0 && std::isfinite(o.band_limit_hz))) {
    out +=
        fmt::format("PpvModelOptions::band_limit_hz = {}: must be >= 0 Hz (0: converged)\n", o.band_limit_hz);
  }
  if (!(o.band_energy_fraction > 0.0 && o.band_energy_fraction <= 0.1)) {
    out += fmt::format("PpvModelOptions::band_energy_fraction = {}: must be in (0, 0.1]\n",
                       o.band_energy_fraction);
  }
  if (!(o.band_ppv_tolerance > 0.0 && o.band_ppv_tolerance < 0.5)) {
    out +=
        fmt::format("PpvModelOptions::band_ppv_tolerance = {}: must be in (0, 0.5)\n", o.band_ppv_tolerance);
  }
  if (!(o.band_ceiling_hz > 0.0) || !std::isfinite(o.band_ceiling_hz)) {
    out += fmt::format("PpvModelOptions::band_ceiling_hz = {}: must be > 0 Hz\n", o.band_ceiling_hz);
  }
  if (!(o.lowpass_hz >= 0.0) || !std::isfinite(o.lowpass_hz)) {
    out += fmt::format("PpvModelOptions::lowpass_hz = {}: must be >= 0 Hz (0: none)\n", o.lowpass_hz);
  }
  if (!(o.highpass_hz >= 0.0) || !std::isfinite(o.highpass_hz)) {
    out += fmt::format("PpvModelOptions::highpass_hz = {}: must be >= 0 Hz (0: none)\n", o.highpass_hz);
  } else if (o.highpass_hz > 0.0 && o.lowpass_hz > 0.0 && !(o.highpass_hz < o.lowpass_hz)) {
    out += fmt::format("PpvModelOptions::highpass_hz = {}: must be below lowpass_hz = {}\n", o.highpass_hz,
                       o.lowpass_hz);
  }
  if (o.samples_per_pulse < 20) {
    out += fmt::format("PpvModelOptions::samples_per_pulse = {}: must be >= 20\n", o.samples_per_pulse);
  }
  return out;
}

void throw_if(const std::string& violations, const std::string& where) {
  if (!violations.empty()) {
    std::string text = violations;
    if (text.back() == '\n') text.pop_back();
    throw InvalidInput(where + ": " + text);
  }
}

}  // namespace detail

namespace {

using namespace detail;  // NOLINT(google-build-using-namespace): this file's own rules

/// The largest of the non-negative samples q, refined by the parabola through it and its two
/// neighbours (exact for a quadratic peak; q_max itself when the peak is at an end).
double refined_peak(const std::vector<double>& q) {
  const auto it = std::max_element(q.begin(), q.end());
  const auto i = static_cast<std::size_t>(it - q.begin());
  if (i == 0 || i + 1 >= q.size()) return *it;
  const double a = q[i - 1], b = q[i], c = q[i + 1];
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return b;
  return b - (c - a) * (c - a) / (8.0 * curvature);
}

/// The disc may be replaced by its point-load cubature only when every receiver is at least this
/// many plate radii away and the band's shortest shear wavenumber k_S,max satisfies k_S,max a <=
/// kCubatureMaxKa: there the point-load response, smooth over the disc on the scale of the
/// shortest wavelength and of r, is integrated by the degree-3 rule to ~(k a)⁴/400 (2.5e-5 of the
/// PPV, measured in falling_weight_model_test.cpp).
constexpr double kCubatureMinimumDistanceRadii = 5.0;
constexpr double kCubatureMaxKa = 0.6;

/// A 4th-order Butterworth low-pass H(p) = 1/[(p² + 2 sin(π/8) p + 1)(p² + 2 cos(π/8) p + 1)] at
/// p = iω_c/ω₀ (ω_c complex: the causal filter's transfer function holds off the real axis too).
Complex butterworth4(Complex p) {
  const double a = 2.0 * std::sin(std::numbers::pi / 8.0), b = 2.0 * std::cos(std::numbers::pi / 8.0);
  return 1.0 / ((p * p + a * p + 1.0) * (p * p + b * p + 1.0));
}

/// The recorder's filters of the options as one transfer function of ω_c; empty when none.
std::function<Complex(Complex)> recorder_filter(const PpvModelOptions& o) {
  if (!(o.lowpass_hz > 0.0) && !(o.highpass_hz > 0.0)) return nullptr;
  const double low = 2.0 * std::numbers::pi * o.lowpass_hz, high = 2.0 * std::numbers::pi * o.highpass_hz;
  return [low, high](Complex omega) {
    const Complex s = Complex(0.0, 1.0) * omega;
    Complex h = 1.0;
    if (low > 0.0) h *= butterworth4(s / low);
    if (high > 0.0 && std::abs(s) > 0.0) h *= butterworth4(high / s);  // p → 1/p: the high-pass
    if (high > 0.0 && !(std::abs(s) > 0.0)) h = 0.0;
    return h;
  };
}

/// The slowest Rayleigh speed of the profile [m/s].
double slowest_rayleigh_speed(const std::vector<SoilLayer>& profile) {
  double slowest = INFINITY;
  for (const SoilLayer& s : profile)
    slowest = std::min(
        slowest, halfspace::rayleigh_to_shear_speed_ratio(s.poisson_ratio) * s.shear_wave_speed_m_per_s());
  return slowest;
}

/// The superposition of one profile's falling-weight test at the observations' distinct distances,
/// evaluated up to a growing band limit (its bins shared by every band up to `ceiling_hz`).
class PpvModel {
 public:
  struct Numerics {
    bool exact_disc = false;
    halfspace::WavenumberIntegrationOptions integration;
    halfspace::SuperpositionSynthesis synthesis;
  };

  PpvModel(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
           const std::vector<PpvObservation>& observations, const PpvModelOptions& options, double ceiling_hz,
           const Numerics& numerics)
      : observations_(observations), filter_(recorder_filter(options)) {
    for (const PpvObservation& o : observations) distances_m_.push_back(o.distance_m);
    std::sort(distances_m_.begin(), distances_m_.end());
    distances_m_.erase(std::unique(distances_m_.begin(), distances_m_.end()), distances_m_.end());
    const ForceHistory force = drop_force_history(load, options.samples_per_pulse);
    loads_.start = halfspace::VerticalLoads::Start::from_rest;
    loads_.dt_s = force.dt_s;
    double slowest_shear = INFINITY;
    for (const SoilLayer& s : profile) slowest_shear = std::min(slowest_shear, s.shear_wave_speed_m_per_s());
    const double ka = 2.0 * std::numbers::pi * ceiling_hz / slowest_shear * load.plate_radius_m;
    const bool cubature = !numerics.exact_disc && options.disc_by_cubature && ka <= kCubatureMaxKa &&
                          distances_m_.front() >= kCubatureMinimumDistanceRadii * load.plate_radius_m;
    if (cubature) {
      // Stroud's degree-3 rule S2:3-1 on the disc: four points at radius a/√2 with weight 1/4
      // each, here at (±a/2, ±a/2). The receivers are on the x axis, so the points at ±y give them
      // the same v_x and v_z (their v_y cancel): each pair is one point of weight 1/2 at +y.
      loads_.footprint.shape = halfspace::SurfaceLoad::Shape::point;
      const double half = 0.5 * load.plate_radius_m;
      const std::pair<Eigen::Vector2d, double> rule[] = {{{half, half}, 0.5}, {{-half, half}, 0.5}};
      for (const auto& [centre, weight] : rule) {
        loads_.centres_m.push_back(centre);
        loads_.forces_n.push_back(force.force_n);
        for (double& f : loads_.forces_n.back()) f *= weight;
      }
    } else {
      loads_.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
      loads_.footprint.radius_m = load.plate_radius_m;
      loads_.centres_m = {Eigen::Vector2d::Zero()};
      loads_.forces_n = {force.force_n};
    }
    for (std::size_t i = 0; i < distances_m_.size(); ++i)
      receivers_.push_back({fmt::format("r{}", i), distances_m_[i], 0.0, 0.0});
    const double record_s = static_cast<double>(force.force_n.size()) * force.dt_s;
    full_window_ = numerics.synthesis;
    kept_window_ = numerics.synthesis;
    if (kept_window_.kept_duration_s == 0.0)
      kept_window_.kept_duration_s =
          1.5 * distances_m_.back() / slowest_rayleigh_speed(profile) + 2.0 * record_s + 0.05;
    spectra_.emplace(profile, loads_, receivers_, ceiling_hz, numerics.integration, kept_window_);
    profile_ = profile;
    ceiling_hz_ = ceiling_hz;
    integration_ = numerics.integration;
  }

  /// Each observation's PPV at `band_limit_hz` (<= the ceiling).
  std::vector<double> ppv(double band_limit_hz) {
    spectra_->extend_to(band_limit_hz);
    bool late = false;
    std::vector<double> out = peaks(spectra_->velocities(band_limit_hz, filter_), late);
    if (!late) return out;
    // A peak near the end of the kept window: the whole settled window instead.
    halfspace::SuperpositionSpectra whole(profile_, loads_, receivers_, ceiling_hz_, integration_,
                                          full_window_);
    whole.extend_to(band_limit_hz);
    return peaks(whole.velocities(band_limit_hz, filter_), late);
  }

 private:
  /// The observations' peaks; `late` when one lies in the last tenth of the record.
  std::vector<double> peaks(const halfspace::ReceiverVelocities& v, bool& late) const {
    std::vector<double> ppv, q;
    late = false;
    for (const PpvObservation& o : observations_) {
      const auto receiver = static_cast<std::size_t>(
          std::lower_bound(distances_m_.begin(), distances_m_.end(), o.distance_m) - distances_m_.begin());
      const auto& history = v.velocity_m_per_s.at(receiver);
      const auto& vx = history[0];
      const auto& vz = history[2];
      q.resize(vz.size());
      for (std::size_t i = 0; i < q.size(); ++i) {
        switch (o.component) {
          case PpvComponent::vertical:
            q[i] = std::abs(vz[i]);
            break;
          case PpvComponent::radial:
            q[i] = std::abs(vx[i]);
            break;
          case PpvComponent::vector_sum:
            q[i] = std::sqrt(vx[i] * vx[i] + vz[i] * vz[i]);  // v_y = 0 on the x axis
            break;
          default:
            throw NotImplemented("PpvComponent " + std::to_string(static_cast<int>(o.component)));
        }
      }
      const auto at = static_cast<std::size_t>(std::max_element(q.begin(), q.end()) - q.begin());
      late = late || 10 * at > 9 * q.size();
      ppv.push_back(refined_peak(q));
    }
    return ppv;
  }

  std::vector<PpvObservation> observations_;
  std::vector<double> distances_m_;
  std::function<Complex(Complex)> filter_;
  halfspace::VerticalLoads loads_;
  std::vector<Receiver> receivers_;
  std::vector<SoilLayer> profile_;
  double ceiling_hz_ = 0.0;
  halfspace::WavenumberIntegrationOptions integration_;
  halfspace::SuperpositionSynthesis full_window_, kept_window_;
  std::optional<halfspace::SuperpositionSpectra> spectra_;
};

/// The model's numerics of PpvModelOptions.
PpvModel::Numerics fit_numerics(const PpvModelOptions& options) {
  PpvModel::Numerics n;
  n.integration = options.integration;
  return n;
}

std::string all_violations(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                           const std::vector<PpvObservation>& observations, const PpvModelOptions& options) {
  return profile_violations(profile) + load_violations(load) +
         observation_violations(observations, RowNames::observations) + model_option_violations(options);
}

}  // namespace

double impact_speed_m_per_s(const FallingWeightLoad& load) {
  return std::sqrt(2.0 * load.gravity_m_per_s2 * load.drop_height_m);
}

double pulse_duration_s(const FallingWeightLoad& load) {
  return std::numbers::pi * std::sqrt(load.drop_mass_kg / load.contact_stiffness_n_per_m);
}

ForceHistory drop_force_history(const FallingWeightLoad& load, int samples_per_pulse) {
  throw_if(load_violations(load), "drop_force_history");
  if (samples_per_pulse < 2) {
    throw InvalidInput(
        fmt::format("drop_force_history: samples_per_pulse = {}: must be >= 2", samples_per_pulse));
  }
  if (!load.force_n.empty()) return {"measured", load.dt_s, load.force_n};
  const double omega = std::sqrt(load.contact_stiffness_n_per_m / load.drop_mass_kg);
  const double peak = load.drop_mass_kg * impact_speed_m_per_s(load) * omega;
  const double duration = std::numbers::pi / omega;
  ForceHistory f;
  f.source = "modelled drop";
  f.dt_s = duration / samples_per_pulse;
  for (int i = 0; i <= samples_per_pulse; ++i) {
    f.force_n.push_back(i == samples_per_pulse ? 0.0 : peak * std::sin(omega * i * f.dt_s));
  }
  return f;
}

PpvComponent ppv_component(char code) {
  switch (code) {
    case 'z':
    case 'Z':
      return PpvComponent::vertical;
    case 'x':
    case 'X':
      return PpvComponent::radial;
    case 'v':
    case 'V':
    case 's':
    case 'S':
      return PpvComponent::vector_sum;
    default:
      throw InvalidInput(
          fmt::format("PPV component '{}': must be 'z' (vertical), 'x' (radial, along the line of receivers) "
                      "or 'v' (vector "
                      "sum); 'y' is zero on the axis of the drop",
                      code));
  }
}

char ppv_component_code(PpvComponent component) {
  switch (component) {
    case PpvComponent::vertical:
      return 'z';
    case PpvComponent::radial:
      return 'x';
    case PpvComponent::vector_sum:
      return 'v';
    default:
      throw NotImplemented("PpvComponent " + std::to_string(static_cast<int>(component)));
  }
}

std::vector<PpvObservation> ppv_observations(const std::vector<double>& distances_m, PpvComponent component) {
  std::vector<PpvObservation> out;
  out.reserve(distances_m.size());
  for (double d : distances_m) out.push_back({d, component});
  return out;
}

std::vector<double> falling_weight_ppv(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                                       const std::vector<double>& distances_m,
                                       const PpvModelOptions& options) {
  throw_if(profile_violations(profile) + load_violations(load) +
               observation_violations(ppv_observations(distances_m, options.component), RowNames::distances) +
               model_option_violations(options),
           "falling_weight_ppv");
  return falling_weight_ppv(profile, load, ppv_observations(distances_m, options.component), options);
}

std::vector<double> synthetic_ppv(const std::vector<SoilLayer>& truth, const FallingWeightLoad& load,
                                  const std::vector<double>& distances_m, double noise, unsigned seed,
                                  const PpvModelOptions& options) {
  throw_if(observation_violations(ppv_observations(distances_m, options.component), RowNames::distances),
           "synthetic_ppv");
  return synthetic_ppv(truth, load, ppv_observations(distances_m, options.component), noise, seed, options);
}

double ppv_band_limit_hz(const FallingWeightLoad& load, const PpvModelOptions& options) {
  throw_if(load_violations(load) + model_option_violations(options), "ppv_band_limit_hz");
  if (options.band_limit_hz > 0.0) return options.band_limit_hz;
  const ForceHistory f = drop_force_history(load, options.samples_per_pulse);
  // Zero-padded to at least 1 s and 16 record lengths: a fine frequency grid for the cumulative
  // energy.
  const double record_s = static_cast<double>(f.force_n.size()) * f.dt_s;
  const auto padded = static_cast<std::size_t>(std::ceil(std::max(1.0, 16.0 * record_s) / f.dt_s));
  const Spectrum s = real_fourier_transform(f.force_n, f.dt_s, std::max(padded, f.force_n.size()));
  double total = 0.0;
  for (const auto& v : s.value) total += std::norm(v);
  // The synthesis tapers the top 20 % of its band: the energy criterion is applied at the start
  // of the taper, 0.8 f_B.
  double above = total, f_energy = s.frequency_hz.back();
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    above -= std::norm(s.value[k]);
    if (above <= options.band_energy_fraction * total) {
      f_energy = s.frequency_hz[k];
      break;
    }
  }
  const double band = 10.0 * std::ceil(f_energy / 0.8 / 10.0);
  return std::min(band, record_band_hz(load, options));
}

double record_band_hz(const FallingWeightLoad& load, const PpvModelOptions& options) {
  throw_if(load_violations(load) + model_option_violations(options), "record_band_hz");
  const ForceHistory f = drop_force_history(load, options.samples_per_pulse);
  return std::min(0.5 / f.dt_s, options.band_ceiling_hz);
}

PpvBand falling_weight_band(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                            const std::vector<PpvObservation>& observations, const PpvModelOptions& options) {
  throw_if(all_violations(profile, load, observations, options), "falling_weight_band");
  PpvBand out;
  out.record_band_hz = record_band_hz(load, options);
  PpvModelOptions first = options;
  first.band_limit_hz = 0.0;
  std::vector<double> limits;
  for (double f = ppv_band_limit_hz(load, first); f < out.record_band_hz; f *= 1.5) limits.push_back(f);
  limits.push_back(out.record_band_hz);
  PpvModel model(profile, load, observations, options, out.record_band_hz, fit_numerics(options));
  for (std::size_t n = 0; n < limits.size(); ++n) {
    PpvBandStep step;
    step.band_limit_hz = limits[n];
    step.ppv_m_per_s = model.ppv(limits[n]);
    if (n > 0) {
      for (std::size_t i = 0; i < observations.size(); ++i) {
        step.largest_change = std::max(
            step.largest_change, std::abs(step.ppv_m_per_s[i] / out.sequence.back().ppv_m_per_s[i] - 1.0));
      }
    }
    out.sequence.push_back(step);
    if (n > 0 && step.largest_change < options.band_ppv_tolerance) {
      out.converged = true;
      out.band_limit_hz = limits[n - 1];
      out.ppv_m_per_s = out.sequence[n - 1].ppv_m_per_s;
      return out;
    }
  }
  out.band_limit_hz = limits.back();
  out.ppv_m_per_s = out.sequence.back().ppv_m_per_s;
  return out;
}

std::vector<PpvBandStep> falling_weight_ppv_at_bands(const std::vector<SoilLayer>& profile,
                                                     const FallingWeightLoad& load,
                                                     const std::vector<PpvObservation>& observations,
                                                     const std::vector<double>& band_limits_hz,
                                                     const PpvModelOptions& options) {
  throw_if(all_violations(profile, load, observations, options), "falling_weight_ppv_at_bands");
  const double record = record_band_hz(load, options);
  for (std::size_t n = 0; n < band_limits_hz.size(); ++n) {
    if (!(band_limits_hz[n] > 0.0 && band_limits_hz[n] <= record * (1.0 + 1e-12)) ||
        (n > 0 && !(band_limits_hz[n] > band_limits_hz[n - 1]))) {
      throw InvalidInput(
          fmt::format("falling_weight_ppv_at_bands: band_limits_hz[{}] = {}: the band limits must ascend "
                      "within (0, {}] Hz "
                      "(the record's band)",
                      n, band_limits_hz[n], record));
    }
  }
  std::vector<PpvBandStep> out;
  if (band_limits_hz.empty()) return out;
  PpvModel model(profile, load, observations, options, band_limits_hz.back(), fit_numerics(options));
  for (double f : band_limits_hz) {
    PpvBandStep step;
    step.band_limit_hz = f;
    step.ppv_m_per_s = model.ppv(f);
    if (!out.empty()) {
      for (std::size_t i = 0; i < observations.size(); ++i)
        step.largest_change =
            std::max(step.largest_change, std::abs(step.ppv_m_per_s[i] / out.back().ppv_m_per_s[i] - 1.0));
    }
    out.push_back(std::move(step));
  }
  return out;
}

std::vector<double> falling_weight_ppv(const std::vector<SoilLayer>& profile, const FallingWeightLoad& load,
                                       const std::vector<PpvObservation>& observations,
                                       const PpvModelOptions& options) {
  throw_if(all_violations(profile, load, observations, options), "falling_weight_ppv");
  if (!(options.band_limit_hz > 0.0))
    return falling_weight_band(profile, load, observations, options).ppv_m_per_s;
  PpvModel model(profile, load, observations, options, options.band_limit_hz, fit_numerics(options));
  return model.ppv(options.band_limit_hz);
}

std::vector<double> reference_falling_weight_ppv(const std::vector<SoilLayer>& profile,
                                                 const FallingWeightLoad& load,
                                                 const std::vector<PpvObservation>& observations,
                                                 const PpvModelOptions& options) {
  throw_if(all_violations(profile, load, observations, options), "reference_falling_weight_ppv");
  const double band = record_band_hz(load, options);
  PpvModel::Numerics n;
  n.exact_disc = true;
  n.integration.kmax_factor = 8.0;
  n.integration.relative_tolerance = 5e-8;
  n.integration.oscillation_oversampling = 2.0;
  n.integration.footprint_oversampling = 2.0;
  n.synthesis.wrap_around_suppression = 1.0;  // the plain FFT on the real frequency axis
  n.synthesis.settling_factor = 3.0;
  n.synthesis.kept_duration_s = 0.0;
  PpvModel model(profile, load, observations, options, band, n);
  return model.ppv(band);
}

std::vector<double> with_lognormal_noise(std::vector<double> ppv, double noise, unsigned seed) {
  if (!(noise >= 0.0 && std::isfinite(noise))) {
    throw InvalidInput(
        fmt::format("synthetic_ppv: noise = {}: σ of ln PPV must be a finite number >= 0", noise));
  }
  if (noise == 0.0) return ppv;
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, noise);
  for (double& v : ppv) v *= std::exp(normal(generator));
  return ppv;
}

std::vector<double> synthetic_ppv(const std::vector<SoilLayer>& truth, const FallingWeightLoad& load,
                                  const std::vector<PpvObservation>& observations, double noise,
                                  unsigned seed, const PpvModelOptions& options) {
  if (!(noise >= 0.0 && std::isfinite(noise))) {
    throw InvalidInput(
        fmt::format("synthetic_ppv: noise = {}: σ of ln PPV must be a finite number >= 0", noise));
  }
  return with_lognormal_noise(falling_weight_ppv(truth, load, observations, options), noise, seed);
}

}  // namespace railvib::identification
