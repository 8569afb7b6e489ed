#include "railvib/halfspace/site_response.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/halfspace/lamb_closed_form.hpp"
#include "railvib/halfspace/time_synthesis.hpp"

namespace railvib::halfspace {

namespace {
using Complex = std::complex<double>;
}  // namespace

SuperpositionSpectra::SuperpositionSpectra(const std::vector<SoilLayer>& profile, const VerticalLoads& loads,
                                           const std::vector<Receiver>& receivers, double ceiling_hz,
                                           const WavenumberIntegrationOptions& options,
                                           const SuperpositionSynthesis& synthesis)
    : profile_(profile),
      start_(loads.start),
      dt_s_(loads.dt_s),
      ceiling_hz_(ceiling_hz),
      options_(options),
      synthesis_(synthesis) {
  if (!(synthesis.settling_factor >= 1.0) || !std::isfinite(synthesis.settling_factor))
    throw InvalidInput(
        fmt::format("SuperpositionSynthesis::settling_factor = {}: must be >= 1", synthesis.settling_factor));
  if (!(synthesis.kept_duration_s >= 0.0) || !std::isfinite(synthesis.kept_duration_s))
    throw InvalidInput(fmt::format("SuperpositionSynthesis::kept_duration_s = {}: must be >= 0 s",
                                   synthesis.kept_duration_s));
  RAILVIB_VERIFY(!loads.forces_n.empty() && loads.forces_n.size() == loads.centres_m.size(),
                 "one force history per load centre");
  samples_ = loads.forces_n.front().size();
  receivers_ = receivers.size();
  sources_ = loads.centres_m.size();
  for (const Receiver& r : receivers) {
    if (r.z_m != 0.0) {
      throw InvalidInput(
          fmt::format("receiver '{}': z_m = {}: the halfspace method computes the surface "
                      "motion only (z_m = 0)",
                      r.name, r.z_m));
    }
  }
  // The output window is the input's. The loads end where they are (the vehicle has moved): the
  // padding after them must hold the travel of their last changes to the receivers, so that
  // what wraps around is suppressed by ε (time_synthesis.hpp).
  double reach = 0.0, slowest = INFINITY;
  for (const Receiver& r : receivers) {
    for (const auto& c : loads.centres_m) reach = std::max(reach, std::hypot(r.x_m - c.x(), r.y_m - c.y()));
  }
  for (const SoilLayer& s : profile) {
    slowest =
        std::min(slowest, rayleigh_to_shear_speed_ratio(s.poisson_ratio) * s.shear_wave_speed_m_per_s());
  }
  settling_s_ = synthesis.settling_factor * (2.0 * reach / slowest + 0.2);
  const SynthesisPlan plan = plan_for(ceiling_hz);
  omega_ = plan.complex_angular_frequency_rad_per_s();
  for (const auto& f : loads.forces_n) {
    std::vector<double> relative(f.size());
    const double reference = start_ == VerticalLoads::Start::preloaded ? f.front() : 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) relative[i] = f[i] - reference;
    load_spectra_.push_back(damped_spectrum(plan, relative));
    relative_forces_n_.push_back(std::move(relative));
  }
  std::vector<Eigen::Vector2d> offsets;
  for (const Receiver& r : receivers) {
    for (const auto& c : loads.centres_m) offsets.emplace_back(r.x_m - c.x(), r.y_m - c.y());
  }
  flexibilities_ = std::make_shared<const SurfaceFlexibilities>(profile, loads.footprint, offsets,
                                                                RingComponents{true, true, false}, options);
  footprint_ = loads.footprint;
  offsets_ = std::move(offsets);
  spectrum_.resize(receivers_);
  for (auto& s : spectrum_) s.fill(std::vector<Complex>(omega_.size(), 0.0));
}

SynthesisPlan SuperpositionSpectra::plan_for(double band_limit_hz) const {
  // e^{ηT_kept} <= 100 keeps the amplified integration error (~1e-8) far below 1e-4 of the
  // response (lamb_time_domain_test: 2.7 % of the peak at the default 1e4, 0.1 % at 100).
  // The top 20 % of the band is tapered (raised cosine): a load with energy at the band limit
  // then rings far less than with a sharp cut, at the price of that part of the band.
  SynthesisOptions synthesis;
  synthesis.wrap_around_suppression = synthesis_.wrap_around_suppression;
  synthesis.max_amplification = synthesis_.max_amplification;
  synthesis.taper_fraction = synthesis_.taper_fraction;
  // Only the kept samples bound the amplification: preloaded loads keep the record, and the
  // padding need only hold the settling beyond it (half the bins of bounding the whole window).
  synthesis.kept_output_samples = kept_samples();
  return plan_synthesis(dt_s_, samples_, settling_s_, band_limit_hz, synthesis);
}

std::size_t SuperpositionSpectra::kept_samples() const {
  const auto window = samples_ + static_cast<std::size_t>(std::ceil(settling_s_ / dt_s_ - 1e-9));
  std::size_t kept = start_ == VerticalLoads::Start::preloaded ? samples_ : window;
  if (synthesis_.kept_duration_s > 0.0)
    kept = std::min(kept, static_cast<std::size_t>(std::ceil(synthesis_.kept_duration_s / dt_s_)) + 1);
  return std::max<std::size_t>(kept, 1);
}

void SuperpositionSpectra::use_cache(std::shared_ptr<SuperpositionGreensCache> cache) {
  RAILVIB_VERIFY(evaluated_bins_ == 0, "use_cache before the first extend_to");
  cache_ = std::move(cache);
  if (cache_) claim_cache();
}

void SuperpositionSpectra::claim_cache() {
  SuperpositionGreensCache::Key key{profile_, footprint_, offsets_, options_, omega_};
  if (!(cache_->key_ == key)) {
    cache_->key_ = std::move(key);
    cache_->columns_.assign(omega_.size(), {});
    cache_->filled_.assign(omega_.size(), 0);
    ++cache_->generation_;
  }
  cache_generation_ = cache_->generation_;
}

void SuperpositionSpectra::extend_to(double band_limit_hz) {
  if (!(band_limit_hz <= ceiling_hz_ * (1.0 + 1e-12))) {
    throw InvalidInput(fmt::format("the band limit {} Hz exceeds the superposition's ceiling of {} Hz",
                                   band_limit_hz, ceiling_hz_));
  }
  const std::size_t bins = plan_for(band_limit_hz).bins();
  std::exception_ptr failure;
  const auto first = static_cast<long>(evaluated_bins_), last = static_cast<long>(bins);
  if (cache_ && cache_->generation_ != cache_generation_) claim_cache();  // another superposition re-keyed it
  if (cache_) {
    for (long k = first; k < last; ++k) {
      if (cache_->filled_[static_cast<std::size_t>(k)])
        ++cache_->reused_;
      else
        ++cache_->evaluated_;
    }
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = first; k < last; ++k) {
    try {
      const auto kk = static_cast<std::size_t>(k);
      std::vector<Eigen::Vector3cd> computed;
      const bool from_cache = cache_ && cache_->filled_[kk];
      if (!from_cache) {
        const auto flex = flexibilities_->at(omega_[kk]);
        computed.reserve(flex.size());
        for (const auto& f : flex) computed.emplace_back(f.col(2));
        if (cache_) {
          cache_->columns_[kk] = computed;  // a copy: `computed` serves this bin below
          cache_->filled_[kk] = 1;
        }
      }
      const std::vector<Eigen::Vector3cd>& column = from_cache ? cache_->columns_[kk] : computed;
      const Complex i_omega = Complex(0.0, 1.0) * omega_[kk];
      for (std::size_t j = 0; j < receivers_; ++j) {
        Eigen::Vector3cd u = Eigen::Vector3cd::Zero();
        for (std::size_t s = 0; s < sources_; ++s) u += column[j * sources_ + s] * load_spectra_[s][kk];
        spectrum_[j][0][kk] = i_omega * u.x();
        spectrum_[j][1][kk] = i_omega * u.y();
        spectrum_[j][2][kk] = -i_omega * u.z();  // z up in the output, down in the soil
      }
    } catch (...) {
#pragma omp critical(railvib_superposition_spectra)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  evaluated_bins_ = std::max(evaluated_bins_, bins);
  evaluated_hz_ = std::max(evaluated_hz_, band_limit_hz);
}

ReceiverVelocities SuperpositionSpectra::velocities(
    double band_limit_hz, const std::function<std::complex<double>(std::complex<double>)>& filter) const {
  if (!(band_limit_hz > 0.0) || !(band_limit_hz <= evaluated_hz_ * (1.0 + 1e-12))) {
    throw InvalidInput(fmt::format("band limit {} Hz: the superposition is evaluated up to {} Hz only",
                                   band_limit_hz, evaluated_hz_));
  }
  const SynthesisPlan plan = plan_for(band_limit_hz);
  const std::size_t output_samples = std::min(kept_samples(), plan.output_samples());
  ReceiverVelocities out;
  out.dt_s = dt_s_;
  out.decay_rate_per_s = plan.decay_rate_per_s();
  out.frequencies = plan.bins();
  double energy_total = 0.0, energy_above = 0.0;
  for (const auto& f : relative_forces_n_) {
    const Spectrum plain = real_fourier_transform(f, dt_s_);
    for (std::size_t k = 0; k < plain.value.size(); ++k) {
      const double e = std::norm(plain.value[k]);
      energy_total += e;
      if (plain.frequency_hz[k] > band_limit_hz) energy_above += e;
    }
  }
  out.force_energy_above_band = energy_total > 0.0 ? energy_above / energy_total : 0.0;
  for (const auto& s : spectrum_) {
    std::array<std::vector<double>, 3> v;
    for (std::size_t c = 0; c < 3; ++c) {
      std::vector<Complex> bins(s[c].begin(), s[c].begin() + static_cast<long>(plan.bins()));
      if (filter) {
        const auto& w = plan.complex_angular_frequency_rad_per_s();
        for (std::size_t k = 0; k < bins.size(); ++k) bins[k] *= filter(w[k]);
      }
      v[c] = damped_inverse(plan, bins, output_samples);
    }
    out.velocity_m_per_s.push_back(std::move(v));
  }
  return out;
}

ReceiverVelocities receiver_velocities(const std::vector<SoilLayer>& profile, const VerticalLoads& loads,
                                       const std::vector<Receiver>& receivers, double band_limit_hz,
                                       const WavenumberIntegrationOptions& options,
                                       std::shared_ptr<SuperpositionGreensCache> cache) {
  SuperpositionSpectra spectra(profile, loads, receivers, band_limit_hz, options);
  spectra.use_cache(std::move(cache));
  spectra.extend_to(band_limit_hz);
  return spectra.velocities(band_limit_hz);
}

}  // namespace railvib::halfspace
