#include "railvib/pipeline/converged_superposition.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>

#include "railvib/common/errors.hpp"

namespace railvib::pipeline {

namespace {

/// The synthesis is flat up to this fraction of its band limit (halfspace::receiver_velocities).
constexpr double kFlatFraction = 0.8;

/// What the convergence judges of one band limit: each receiver's PPV of the velocity vector and
/// the band energies of each of its components.
struct StepMetrics {
  std::vector<double> ppv_m_per_s;
  std::vector<std::array<std::vector<double>, 3>> band_energy;  ///< [receiver][component][band]
};

StepMetrics step_metrics(const halfspace::ReceiverVelocities& v,
                         const std::vector<metrics::ThirdOctaveBand>& bands, metrics::BandMethod method) {
  StepMetrics out;
  for (const auto& r : v.velocity_m_per_s) {
    double peak = 0.0;
    for (std::size_t i = 0; i < r[0].size(); ++i)
      peak = std::max(peak, std::sqrt(r[0][i] * r[0][i] + r[1][i] * r[1][i] + r[2][i] * r[2][i]));
    out.ppv_m_per_s.push_back(peak);
  }
  // The band energies of every receiver and component, in parallel (each on its own).
  out.band_energy.resize(v.velocity_m_per_s.size());
  const auto tasks = static_cast<long>(3 * v.velocity_m_per_s.size());
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
  for (long t = 0; t < tasks; ++t) {
    const auto j = static_cast<std::size_t>(t / 3), c = static_cast<std::size_t>(t % 3);
    try {
      out.band_energy[j][c] =
          metrics::third_octave_band_energies(v.velocity_m_per_s[j][c], v.dt_s, bands, method);
    } catch (...) {
#pragma omp critical(railvib_step_metrics)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

/// Fills the changes of `step` against `before` and returns the receivers that moved too much.
std::vector<std::string> judge(const StepMetrics& before, const StepMetrics& now,
                               const std::vector<Receiver>& receivers,
                               const std::vector<metrics::ThirdOctaveBand>& bands,
                               const BandConvergenceOptions& options, BandStep& step) {
  std::vector<std::string> moved;
  const char* axis = "xyz";
  for (std::size_t j = 0; j < receivers.size(); ++j) {
    bool receiver_moved = false;
    const double ppv_change = std::abs(now.ppv_m_per_s[j] / before.ppv_m_per_s[j] - 1.0);
    if (!(ppv_change <= step.largest_ppv_change)) {
      step.largest_ppv_change = ppv_change;
      step.largest_ppv_change_receiver = receivers[j].name;
    }
    receiver_moved = !(ppv_change < options.ppv_tolerance);
    for (std::size_t c = 0; c < 3; ++c) {
      const auto &e0 = before.band_energy[j][c], &e1 = now.band_energy[j][c];
      double total = 0.0;
      for (double e : e1) total += e;
      for (std::size_t b = 0; b < bands.size(); ++b) {
        if (!(e1[b] > options.judged_energy_share * total)) continue;
        const double change_db = std::abs(10.0 * std::log10(e1[b] / e0[b]));
        if (!(change_db <= step.largest_level_change_db)) {
          step.largest_level_change_db = change_db;
          step.largest_level_change_at =
              fmt::format("{} v{} {} Hz", receivers[j].name, axis[c], bands[b].nominal_label);
        }
        if (!(change_db < options.level_tolerance_db)) receiver_moved = true;
      }
    }
    if (receiver_moved) moved.push_back(receivers[j].name);
  }
  return moved;
}

}  // namespace

void BandConvergenceOptions::validate() const {
  auto fail = [](const std::string& what) { throw InvalidInput("band convergence: " + what); };
  if (!(ppv_tolerance > 0.0 && ppv_tolerance < 1.0))
    fail(fmt::format("ppv_tolerance = {}: must be in (0, 1)", ppv_tolerance));
  if (!(level_tolerance_db > 0.0) || !std::isfinite(level_tolerance_db))
    fail(fmt::format("level_tolerance_db = {}: must be > 0 dB", level_tolerance_db));
  if (!(raise_factor > 1.0) || !std::isfinite(raise_factor))
    fail(fmt::format("raise_factor = {}: must be > 1", raise_factor));
  if (!(ceiling_hz > 0.0) || !std::isfinite(ceiling_hz))
    fail(fmt::format("ceiling_hz = {}: must be > 0 Hz", ceiling_hz));
  if (first_band_number > last_band_number)
    fail(fmt::format("the band range {}..{} is empty", first_band_number, last_band_number));
  if (!(judged_energy_share >= 0.0 && judged_energy_share < 1.0))
    fail(fmt::format("judged_energy_share = {}: must be in [0, 1)", judged_energy_share));
}

double first_band_limit_hz(const BandConvergenceOptions& options) {
  return metrics::third_octave_band(options.last_band_number).upper_hz / kFlatFraction;
}

ConvergedSuperposition converged_superposition(const std::vector<SoilLayer>& profile,
                                               const halfspace::VerticalLoads& loads,
                                               const std::vector<Receiver>& receivers,
                                               const BandConvergenceOptions& options,
                                               const halfspace::WavenumberIntegrationOptions& integration,
                                               std::shared_ptr<halfspace::SuperpositionGreensCache> cache) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  ConvergedSuperposition out;
  out.ceiling_hz = std::min(options.ceiling_hz, 0.5 / loads.dt_s);
  const auto bands = metrics::third_octave_bands(options.first_band_number, options.last_band_number);
  halfspace::SuperpositionSpectra spectra(profile, loads, receivers, out.ceiling_hz, integration);
  spectra.use_cache(std::move(cache));
  std::vector<double> limits;
  for (double f = first_band_limit_hz(options); f < out.ceiling_hz; f *= options.raise_factor)
    limits.push_back(f);
  limits.push_back(out.ceiling_hz);

  StepMetrics before;
  halfspace::ReceiverVelocities candidate;  // the velocities at the previous limit
  for (std::size_t n = 0; n < limits.size(); ++n) {
    spectra.extend_to(limits[n]);
    halfspace::ReceiverVelocities v = spectra.velocities(limits[n]);
    StepMetrics now = step_metrics(v, bands, options.band_method);
    BandStep step;
    step.band_limit_hz = limits[n];
    step.ppv_m_per_s = now.ppv_m_per_s;
    std::vector<std::string> moved;
    if (n > 0) moved = judge(before, now, receivers, bands, options, step);
    step.wall_time_s = seconds_since(start);
    out.sequence.push_back(step);
    if (n > 0 && moved.empty()) {
      out.converged = true;
      out.unconverged_receivers.clear();
      out.band_limit_hz = limits[n - 1];
      out.velocities = std::move(candidate);
      return out;
    }
    out.unconverged_receivers = n > 0 ? moved : std::vector<std::string>{};
    before = std::move(now);
    candidate = std::move(v);
  }
  // Not converged below the ceiling: the highest limit tried (every receiver when it is the first).
  if (limits.size() == 1)
    for (const Receiver& r : receivers) out.unconverged_receivers.push_back(r.name);
  out.band_limit_hz = limits.back();
  out.velocities = std::move(candidate);
  return out;
}

}  // namespace railvib::pipeline
