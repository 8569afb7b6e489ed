#include "railvib/validation/domain_size_study.hpp"
#include "railvib/common/json_number.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/halfspace/lamb_closed_form.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/soil/axisymmetric.hpp"

namespace railvib::validation {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The paper's boundary in a dynamic analysis. Its ABAQUS infinite elements act on the FE/IE
/// border as Lysmer dashpots only: in a dynamic step they hold the static force of the start of
/// the step constant (reference/infinite-elements-and-boundaries.md §2.3), so their static
/// stiffness takes no part in the response. railvib's `infinite_elements` border keeps that
/// stiffness active next to the dashpots (a Kelvin–Voigt border), a variant the study also runs.
constexpr DomainBorder kPaperBorder = DomainBorder::dashpots;

/// The axisymmetric model of a square domain of size `domain_m` with `border`, elements of
/// `element_m` and of at most `load_element_m` near the load (0: no refinement).
soil::AxisymmetricMeshSpec mesh_spec(const DomainSizeStudySpec& spec, double domain_m, double element_m,
                                     double load_element_m, DomainBorder border, double matched_layer_m) {
  soil::AxisymmetricMeshSpec mesh;
  mesh.radius_m = mesh.depth_m = domain_m;
  mesh.element_size_m = element_m;
  mesh.load_radius_m = spec.load_radius_m;
  mesh.load_element_size_m = load_element_m;
  mesh.infinite_elements = border == DomainBorder::infinite_elements;
  mesh.pml_thickness_m = border == DomainBorder::matched_layer ? matched_layer_m : 0.0;
  return mesh;
}

std::vector<bool> receivers_inside(const std::vector<double>& receivers_m, double domain_m) {
  std::vector<bool> inside;
  for (double r : receivers_m) inside.push_back(r < domain_m * (1.0 - 1e-9));
  return inside;
}

/// f_c = ∫ f |F(f)|² df / ∫ |F(f)|² df of a force history sampled at dt, by the trapezoidal
/// rule on the one-sided spectrum (half weight at 0 and at the Nyquist frequency), zero-padded
/// to eight times its length (a Hann pulse gives 0.4656/T_p to 0.1 %).
double energy_centroid_hz(const std::vector<double>& force_n, double dt_s) {
  const Spectrum s = real_fourier_transform(force_n, dt_s, 8 * force_n.size());
  double weighted = 0.0, total = 0.0;
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    const double w = (k == 0 || k + 1 == s.value.size()) ? 0.5 : 1.0;
    const double e = w * std::norm(s.value[k]);
    weighted += s.frequency_hz[k] * e;
    total += e;
  }
  return weighted / total;
}

/// `fe` (sampled at `times_s`) linearly interpolated at t_i = i Δt, i < count; 0 before its first sample.
std::vector<double> resampled(const std::vector<double>& times_s, const std::vector<double>& fe, double dt_s,
                              std::size_t count) {
  std::vector<double> out(count, 0.0);
  std::size_t j = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) * dt_s;
    if (t < times_s.front()) continue;
    while (j + 2 < times_s.size() && times_s[j + 1] < t) ++j;
    const double w = std::clamp((t - times_s[j]) / (times_s[j + 1] - times_s[j]), 0.0, 1.0);
    out[i] = (1.0 - w) * fe[j] + w * fe[j + 1];
  }
  return out;
}

struct Comparison {
  double peak_ratio = kNaN, correlation = kNaN, spectrum_error = kNaN;
};

/// Peak ratio, zero-lag normalised cross-correlation Σab / √(Σa² Σb²), and the largest
/// | |A(f)|/|B(f)| − 1 | over the bins where |B| ≥ 10 % of its maximum (A = FE, B = reference).
Comparison compare(const std::vector<double>& fe, const std::vector<double>& ref, double dt_s) {
  Comparison c;
  double ab = 0.0, aa = 0.0, bb = 0.0, peak_a = 0.0, peak_b = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ab += fe[i] * ref[i];
    aa += fe[i] * fe[i];
    bb += ref[i] * ref[i];
    peak_a = std::max(peak_a, std::abs(fe[i]));
    peak_b = std::max(peak_b, std::abs(ref[i]));
  }
  c.peak_ratio = peak_a / peak_b;
  c.correlation = ab / std::sqrt(aa * bb);
  const Spectrum a = real_fourier_transform(fe, dt_s, 4 * ref.size());
  const Spectrum b = real_fourier_transform(ref, dt_s, 4 * ref.size());
  double largest = 0.0;
  for (const auto& v : b.value) largest = std::max(largest, std::abs(v));
  c.spectrum_error = 0.0;
  for (std::size_t k = 0; k < b.value.size(); ++k) {
    if (std::abs(b.value[k]) < 0.1 * largest) continue;
    c.spectrum_error =
        std::max(c.spectrum_error, std::abs(std::abs(a.value[k]) / std::abs(b.value[k]) - 1.0));
  }
  return c;
}

void require_spec(const DomainSizeStudySpec& spec) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput("domain-size study: " + what);
  };
  require(!spec.profile.empty(), "the soil profile has no layer");
  require(spec.load_radius_m > 0.0, fmt::format("load_radius_m = {}: must be > 0", spec.load_radius_m));
  require(!spec.receivers_m.empty(), "no receiver");
  for (double r : spec.receivers_m) require(r >= 0.0, fmt::format("receiver at {} m: must be >= 0", r));
  for (double n : spec.domain_sizes_in_rayleigh_wavelengths)
    require(n > 0.0, fmt::format("domain size {} λ_R: must be > 0", n));
  for (double f : spec.frequencies_hz) require(f > 0.0, fmt::format("frequency {} Hz: must be > 0", f));
  require(spec.elements_per_rayleigh_wavelength >= 2.0,
          fmt::format("elements_per_rayleigh_wavelength = {}: must be >= 2",
                      spec.elements_per_rayleigh_wavelength));
  require(spec.max_element_size_m > 0.0,
          fmt::format("max_element_size_m = {}: must be > 0", spec.max_element_size_m));
  require(spec.pulse_duration_s > 0.0,
          fmt::format("pulse_duration_s = {}: must be > 0", spec.pulse_duration_s));
  require(spec.time_element_size_m > 0.0,
          fmt::format("time_element_size_m = {}: must be > 0", spec.time_element_size_m));
  require(spec.pulse_force_n != 0.0 && std::isfinite(spec.pulse_force_n),
          fmt::format("pulse_force_n = {}: must be finite and not 0", spec.pulse_force_n));
  require(spec.matched_layer_rayleigh_wavelengths > 0.0,
          fmt::format("matched_layer_rayleigh_wavelengths = {}: must be > 0",
                      spec.matched_layer_rayleigh_wavelengths));
  require(spec.load_element_size_m >= 0.0,
          fmt::format("load_element_size_m = {}: must be >= 0", spec.load_element_size_m));
  require(std::is_sorted(spec.domain_sizes_in_rayleigh_wavelengths.begin(),
                         spec.domain_sizes_in_rayleigh_wavelengths.end()),
          "the domain sizes must be given in ascending order");
  for (DomainBorder b : spec.time_borders)
    require(b != DomainBorder::matched_layer,
            "a matched layer in the time domain: it is for the frequency domain only");
}

}  // namespace

void read_domain_size_block(CaseTable& root, bool quick, DomainSizeStudySpec& spec) {
  if (auto block = root.table("domain_size")) {
    CaseTable& b = *block;
    spec.load_radius_m = b.number("load_radius_m", spec.load_radius_m, Bounds::positive());
    const double receiver = b.number("receiver_m", spec.receivers_m.back(), Bounds::positive());
    spec.receivers_m = {0.0, 0.25 * receiver, receiver};
    const double fmin = b.number("fmin_hz", 5.0, Bounds::positive());
    const double fmax = b.number("fmax_hz", 100.0, Bounds::positive());
    const double df = b.number("df_hz", 5.0, Bounds::positive());
    if (fmax < fmin)
      b.error("fmax_hz", fmt::format("fmax_hz = {} is below fmin_hz = {}: must be >= fmin_hz", fmax, fmin));
    spec.frequencies_hz.clear();
    if (quick) {
      for (int k = 0; k < 4; ++k) spec.frequencies_hz.push_back(fmin + (fmax - fmin) * k / 3.0);
    } else {
      for (double f = fmin; f <= fmax * (1.0 + 1e-12); f += df) spec.frequencies_hz.push_back(f);
    }
    spec.elements_per_rayleigh_wavelength = b.number(
        "elements_per_rayleigh_wavelength", spec.elements_per_rayleigh_wavelength, Bounds::at_least(2.0));
    spec.max_element_size_m = b.number("max_element_size_m", spec.max_element_size_m, Bounds::positive());
    spec.load_element_size_m =
        b.number("load_element_size_m", spec.load_element_size_m, Bounds::non_negative());
    spec.matched_layer_rayleigh_wavelengths = b.number(
        "matched_layer_rayleigh_wavelengths", spec.matched_layer_rayleigh_wavelengths, Bounds::positive());
    spec.time_domain = b.boolean("time_domain", spec.time_domain);
    spec.pulse_duration_s = b.number("pulse_duration_s", spec.pulse_duration_s, Bounds::positive());
    spec.time_element_size_m = b.number("time_element_size_m", spec.time_element_size_m, Bounds::positive());
    b.reject_unknown_keys();
  }
}

const char* border_name(DomainBorder border) {
  switch (border) {
    case DomainBorder::dashpots:
      return "dashpots";
    case DomainBorder::infinite_elements:
      return "infinite_elements";
    case DomainBorder::matched_layer:
      return "matched_layer";
  }
  return "?";
}

std::vector<SoilLayer> DomainSizeStudySpec::paper_validation_soil() {
  SoilLayer s;
  s.youngs_modulus_pa = 250e6;
  s.poisson_ratio = 0.3;
  s.density_kg_per_m3 = 1500.0;
  s.damping_ratio = 0.0002;
  return {s};
}

std::vector<double> DomainSizeStudySpec::every_5_hz_from_5_to_100() {
  std::vector<double> f;
  for (int k = 1; k <= 20; ++k) f.push_back(5.0 * k);
  return f;
}

DomainSizeStudySpec DomainSizeStudySpec::quick() {
  DomainSizeStudySpec spec;
  spec.frequencies_hz = {10.0, 35.0, 60.0, 85.0};
  spec.domain_sizes_in_rayleigh_wavelengths = {0.5, 1.0, 3.0};
  return spec;
}

DomainSizeStudy run_domain_size_study(const DomainSizeStudySpec& spec,
                                      const std::function<void(const std::string&)>& progress) {
  require_spec(spec);
  DomainSizeStudy study;
  study.spec = spec;
  const SoilLayer& top = spec.profile.front();
  study.rayleigh_speed_m_per_s =
      halfspace::rayleigh_to_shear_speed_ratio(top.poisson_ratio) * top.shear_wave_speed_m_per_s();
  const double c_r = study.rayleigh_speed_m_per_s;
  auto report = [&](const std::string& line) {
    if (progress) {
#pragma omp critical(domain_size_progress)
      progress(line);
    }
  };

  // ---- Frequency domain: the reference, then one FE model per (f, T_d, border).
  const auto frequency_start = Clock::now();
  halfspace::SurfaceLoad disc;
  disc.shape = halfspace::SurfaceLoad::Shape::disc;
  disc.radius_m = spec.load_radius_m;
  std::vector<Eigen::Vector2d> offsets;
  for (double r : spec.receivers_m) offsets.emplace_back(r, 0.0);
  std::vector<halfspace::ComplexFrequency> omegas;
  for (double f : spec.frequencies_hz) omegas.emplace_back(2.0 * std::numbers::pi * f, 0.0);
  const auto reference =
      spec.frequencies_hz.empty()
          ? std::vector<std::vector<Eigen::Matrix3cd>>{}
          : halfspace::frequency_sweep(spec.profile, omegas, disc, offsets, {true, false, false});
  for (std::size_t k = 0; k < spec.frequencies_hz.size(); ++k) {
    for (DomainBorder border : spec.frequency_borders) {
      for (double n : spec.domain_sizes_in_rayleigh_wavelengths) {
        FrequencyRun run;
        run.frequency_hz = spec.frequencies_hz[k];
        const double wavelength = c_r / run.frequency_hz;
        run.domain_size_in_rayleigh_wavelengths = n;
        run.domain_size_m = n * wavelength;
        run.element_size_m =
            std::min(wavelength / spec.elements_per_rayleigh_wavelength, spec.max_element_size_m);
        run.border = border;
        run.receiver_inside = receivers_inside(spec.receivers_m, run.domain_size_m);
        for (std::size_t j = 0; j < spec.receivers_m.size(); ++j)
          run.reference_m_per_n.push_back(reference[k][j](2, 2));
        study.frequency.push_back(std::move(run));
      }
    }
  }
  // The largest models first, so that the dynamic schedule ends with the small ones.
  std::vector<std::size_t> order(study.frequency.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto cost = [&](const FrequencyRun& r) {
    const double extent =
        r.domain_size_m + (r.border == DomainBorder::matched_layer
                               ? spec.matched_layer_rayleigh_wavelengths * c_r / r.frequency_hz
                               : 0.0);
    return std::pow(extent / r.element_size_m, 2);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cost(study.frequency[a]) > cost(study.frequency[b]);
  });
  std::exception_ptr failure;
  const auto jobs = static_cast<long>(order.size());
#pragma omp parallel for schedule(dynamic)
  for (long i = 0; i < jobs; ++i) {
    FrequencyRun& run = study.frequency[order[static_cast<std::size_t>(i)]];
    try {
      const auto start = Clock::now();
      const double wavelength = c_r / run.frequency_hz;
      const soil::AxisymmetricModel model = soil::axisymmetric_model(
          mesh_spec(spec, run.domain_size_m, run.element_size_m, spec.load_element_size_m, run.border,
                    spec.matched_layer_rayleigh_wavelengths * wavelength),
          spec.profile);
      run.dofs = static_cast<std::size_t>(model.mass_kg_per_rad.size());
      run.fe_m_per_n = soil::axisymmetric_vertical_flexibility(
          model, spec.profile, 2.0 * std::numbers::pi * run.frequency_hz, spec.receivers_m);
      run.seconds = seconds_since(start);
      report(fmt::format("frequency domain {:5.1f} Hz, T_d {:.1f} λ_R = {:.2f} m, {}: {} DOFs, {:.2f} s",
                         run.frequency_hz, run.domain_size_in_rayleigh_wavelengths, run.domain_size_m,
                         border_name(run.border), run.dofs, run.seconds));
    } catch (...) {
#pragma omp critical(domain_size_failure)
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  study.frequency_seconds = seconds_since(frequency_start);
  if (!spec.time_domain) return study;

  // ---- Time domain: the impact, its reference, one FE model per T_d.
  const auto time_start = Clock::now();
  const double r_max = *std::max_element(spec.receivers_m.begin(), spec.receivers_m.end());
  const double window =
      spec.time_window_s > 0.0 ? spec.time_window_s : 2.0 * (spec.pulse_duration_s + r_max / c_r) + 0.05;
  const double band_limit_hz = std::max(10.0 / spec.pulse_duration_s, 100.0);
  study.reference_dt_s = 0.25 / band_limit_hz;
  const auto samples = static_cast<std::size_t>(std::ceil(window / study.reference_dt_s)) + 1;
  study.pulse_force_n.assign(samples, 0.0);
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) * study.reference_dt_s;
    if (t < spec.pulse_duration_s)
      study.pulse_force_n[i] =
          spec.pulse_force_n * std::pow(std::sin(std::numbers::pi * t / spec.pulse_duration_s), 2);
  }
  study.pulse_centroid_hz = energy_centroid_hz(study.pulse_force_n, study.reference_dt_s);
  study.pulse_rayleigh_wavelength_m = c_r / study.pulse_centroid_hz;
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = study.reference_dt_s;
  loads.centres_m = {Eigen::Vector2d::Zero()};
  loads.footprint = disc;
  loads.forces_n = {study.pulse_force_n};
  std::vector<Receiver> receivers;
  for (std::size_t j = 0; j < spec.receivers_m.size(); ++j)
    receivers.push_back({fmt::format("R{}", j), spec.receivers_m[j], 0.0, 0.0});
  const auto ref = halfspace::receiver_velocities(spec.profile, loads, receivers, band_limit_hz);
  for (std::size_t j = 0; j < receivers.size(); ++j) {
    std::vector<double> v = ref.velocity_m_per_s[j][2];
    v.resize(samples, 0.0);
    study.reference_velocity_m_per_s.push_back(std::move(v));
  }
  for (DomainBorder border : spec.time_borders) {
    for (double n : spec.domain_sizes_in_rayleigh_wavelengths) {
      TimeRun run;
      run.domain_size_in_rayleigh_wavelengths = n;
      run.domain_size_m = n * study.pulse_rayleigh_wavelength_m;
      run.border = border;
      run.receiver_inside = receivers_inside(spec.receivers_m, run.domain_size_m);
      study.time.push_back(std::move(run));
    }
  }
  std::vector<std::size_t> time_order(study.time.size());
  for (std::size_t i = 0; i < time_order.size(); ++i) time_order[i] = i;
  std::stable_sort(time_order.begin(), time_order.end(), [&](std::size_t a, std::size_t b) {
    return study.time[a].domain_size_m > study.time[b].domain_size_m;
  });
  const auto time_jobs = static_cast<long>(study.time.size());
#pragma omp parallel for schedule(dynamic)
  for (long i = 0; i < time_jobs; ++i) {  // the largest first
    TimeRun& run = study.time[time_order[static_cast<std::size_t>(i)]];
    try {
      const auto start = Clock::now();
      const soil::AxisymmetricModel model = soil::axisymmetric_model(
          mesh_spec(spec, run.domain_size_m, spec.time_element_size_m, 0.0, run.border, 0.0), spec.profile);
      const double n = run.domain_size_in_rayleigh_wavelengths;
      const DomainBorder border = run.border;
      run = evaluate_time_model(study, model, run.domain_size_m);
      run.domain_size_in_rayleigh_wavelengths = n;
      run.border = border;
      run.seconds = seconds_since(start);
      report(fmt::format("time domain T_d {:.1f} λ_R = {:.2f} m, {}: {} DOFs, Δt {:.3g} s, {:.2f} s",
                         run.domain_size_in_rayleigh_wavelengths, run.domain_size_m, border_name(run.border),
                         run.dofs, run.time_step_s, run.seconds));
    } catch (...) {
#pragma omp critical(domain_size_failure)
      failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  study.time_seconds = seconds_since(time_start);
  return study;
}

TimeRun evaluate_time_model(const DomainSizeStudy& study, const soil::AxisymmetricModel& model,
                            double domain_size_m) {
  RAILVIB_VERIFY(!study.reference_velocity_m_per_s.empty(), "the study has no time-domain reference");
  const auto& receivers_m = study.spec.receivers_m;
  const std::size_t samples = study.pulse_force_n.size();
  const double dt = study.reference_dt_s;
  TimeRun run;
  run.domain_size_m = domain_size_m;
  run.receiver_inside = receivers_inside(receivers_m, domain_size_m);
  run.dofs = static_cast<std::size_t>(model.mass_kg_per_rad.size());
  const auto fe = soil::axisymmetric_time_response(model, study.pulse_force_n, dt, receivers_m,
                                                   dt * static_cast<double>(samples));
  run.time_step_s = fe.time_step_s;
  for (std::size_t j = 0; j < receivers_m.size(); ++j) {
    run.velocity_m_per_s.push_back(resampled(fe.time_s, fe.velocity_m_per_s[j], dt, samples));
    const Comparison c = run.receiver_inside[j]
                             ? compare(run.velocity_m_per_s[j], study.reference_velocity_m_per_s[j], dt)
                             : Comparison{};
    run.peak_ratio.push_back(c.peak_ratio);
    run.correlation.push_back(c.correlation);
    run.spectrum_error.push_back(c.spectrum_error);
  }
  return run;
}

double worst_frequency_error(const DomainSizeStudy& study, DomainBorder border,
                             double domain_size_in_rayleigh_wavelengths, std::size_t receiver) {
  double worst = kNaN;
  for (const FrequencyRun& run : study.frequency) {
    if (run.border != border ||
        run.domain_size_in_rayleigh_wavelengths != domain_size_in_rayleigh_wavelengths ||
        !run.receiver_inside[receiver])
      continue;
    const double error =
        std::abs(std::abs(run.fe_m_per_n[receiver]) / std::abs(run.reference_m_per_n[receiver]) - 1.0);
    worst = std::isnan(worst) ? error : std::max(worst, error);
  }
  return worst;
}

bool time_run_passes(const TimeRun& run, std::size_t receiver) {
  return run.receiver_inside[receiver] && std::abs(run.peak_ratio[receiver] - 1.0) <= kPeakTolerance &&
         run.correlation[receiver] >= kMinimumCorrelation;
}

DomainSizeVerdict judge_domain_size_study(const DomainSizeStudy& study) {
  const DomainSizeStudySpec& spec = study.spec;
  const std::size_t last = spec.receivers_m.size() - 1;
  const auto& sizes = spec.domain_sizes_in_rayleigh_wavelengths;  // ascending
  DomainSizeVerdict v;
  // Worst frequency-domain error at the last receiver over the domain sizes in [from, to).
  auto worst_over = [&](DomainBorder border, double from, double to) {
    double worst = kNaN;
    for (double n : sizes) {
      if (n < from || n >= to) continue;
      const double e = worst_frequency_error(study, border, n, last);
      if (!std::isnan(e)) worst = std::isnan(worst) ? e : std::max(worst, e);
    }
    return worst;
  };
  const double inf = std::numeric_limits<double>::infinity();
  v.best_border_worst_error = kNaN;
  for (DomainBorder b : spec.frequency_borders) {
    const double e = worst_over(b, 3.0, inf);
    if (!std::isnan(e) && !(e >= v.best_border_worst_error)) {
      v.best_border_worst_error = e;
      v.best_border = b;
    }
  }
  v.frequency_large_domain_within_5_percent = v.best_border_worst_error < kFrequencyTolerance;
  v.paper_frequency_large_error = worst_over(kPaperBorder, 3.0, inf);
  v.paper_frequency_small_error = worst_over(kPaperBorder, 0.0, 3.0);
  v.paper_frequency_claim_holds = v.paper_frequency_large_error < kFrequencyTolerance;
  v.paper_frequency_fails_below_3 = v.paper_frequency_small_error > kFrequencyTolerance;

  // Time domain: the paper's border at every size (a receiver outside the domain fails: the
  // claim cannot be checked there), and per border the smallest size from which on every larger
  // one passes.
  bool any = false;
  v.time_every_domain_passes = true;
  for (const TimeRun& run : study.time) {
    if (run.border != kPaperBorder) continue;
    any = true;
    v.time_every_domain_passes = v.time_every_domain_passes && time_run_passes(run, last);
    if (!run.receiver_inside[last]) continue;
    v.time_worst_peak_error = std::max(v.time_worst_peak_error, std::abs(run.peak_ratio[last] - 1.0));
    v.time_lowest_correlation = std::min(v.time_lowest_correlation, run.correlation[last]);
  }
  v.time_every_domain_passes = v.time_every_domain_passes && any;
  auto find_run = [&](DomainBorder b, double n) {
    const auto it = std::find_if(study.time.begin(), study.time.end(), [&](const TimeRun& r) {
      return r.border == b && r.domain_size_in_rayleigh_wavelengths == n;
    });
    return it == study.time.end() ? nullptr : &*it;
  };
  auto passes_from = [&](DomainBorder b, const std::function<bool(const TimeRun&)>& passes) {
    double from = kNaN;
    for (auto it = sizes.rbegin(); it != sizes.rend(); ++it) {
      const TimeRun* run = find_run(b, *it);
      if (run == nullptr || !passes(*run)) break;
      from = *it;
    }
    return from;
  };
  for (DomainBorder b : spec.time_borders) {
    v.time_passes_from.push_back(passes_from(b, [&](const TimeRun& r) { return time_run_passes(r, last); }));
  }
  v.time_spectrum_within_5_percent_from = passes_from(kPaperBorder, [&](const TimeRun& r) {
    return r.receiver_inside[last] && r.spectrum_error[last] <= kSpectrumTolerance;
  });
  const double time_from =
      passes_from(kPaperBorder, [&](const TimeRun& r) { return time_run_passes(r, last); });

  const double r = spec.receivers_m[last];
  auto percent = [](double x) {
    return std::isnan(x) ? std::string("n/a") : fmt::format("{:.1f} %", 100.0 * x);
  };
  auto from_text = [](double n) {
    return std::isnan(n) ? std::string("no size") : fmt::format("{:g} λ_R", n);
  };
  v.conclusion = fmt::format(
      "Frequency domain, |u_z| at {} m: with the paper's border (Lysmer dashpots, as its infinite elements "
      "act "
      "in a dynamic step) the worst error is {} for T_d >= 3 λ_R and {} below: the paper's claim that "
      "T_d >= 3 λ_R suffices is {}.",
      r, percent(v.paper_frequency_large_error), percent(v.paper_frequency_small_error),
      v.paper_frequency_claim_holds ? "confirmed" : "refuted");
  if (!std::isnan(v.best_border_worst_error)) {
    v.conclusion += fmt::format(" The best border ({}) is within {} for T_d >= 3 λ_R.",
                                border_name(v.best_border), percent(v.best_border_worst_error));
  }
  if (study.time.empty()) {
    v.conclusion += " Time domain not run.";
  } else {
    v.conclusion += fmt::format(
        " Time domain at {} m with the paper's border, T_d from {} to {} λ_R of the pulse's centroid: worst "
        "peak "
        "error {}, lowest correlation {:.4f}; within the criteria (peak 5 %, correlation 0.98) from {} on, "
        "its "
        "spectrum within 5 % from {} on; the paper's claim that the time domain is accurate whatever T_d {}.",
        r, sizes.front(), sizes.back(), percent(v.time_worst_peak_error), v.time_lowest_correlation,
        from_text(time_from), from_text(v.time_spectrum_within_5_percent_from),
        v.time_every_domain_passes ? "holds" : "does not hold at the smaller sizes");
  }
  return v;
}

namespace {

std::string receiver_tag(double r) { return fmt::format("{:g}m", r); }

}  // namespace

void write_domain_size_study(const DomainSizeStudy& study, const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  const DomainSizeStudySpec& spec = study.spec;
  const std::size_t receivers = spec.receivers_m.size();
  StagedOutput out(directory);
  std::set<std::string> written;  // the per-border files of this run

  // frequency_<border>.csv: one row per (frequency, T_d, receiver inside the domain).
  for (DomainBorder border : spec.frequency_borders) {
    std::vector<std::vector<double>> cols(12);
    for (const FrequencyRun& run : study.frequency) {
      if (run.border != border) continue;
      for (std::size_t j = 0; j < receivers; ++j) {
        if (!run.receiver_inside[j]) continue;
        const auto fe = run.fe_m_per_n[j], ref = run.reference_m_per_n[j];
        const double row[] = {run.frequency_hz,
                              run.domain_size_in_rayleigh_wavelengths,
                              run.domain_size_m,
                              run.element_size_m,
                              static_cast<double>(run.dofs),
                              spec.receivers_m[j],
                              fe.real(),
                              fe.imag(),
                              ref.real(),
                              ref.imag(),
                              std::abs(fe) / std::abs(ref),
                              run.seconds};
        for (std::size_t c = 0; c < cols.size(); ++c) cols[c].push_back(row[c]);
      }
    }
    written.insert(fmt::format("frequency_{}.csv", border_name(border)));
    out.add(fmt::format("frequency_{}.csv", border_name(border)), [cols](std::ostream& o) {
      std::vector<const std::vector<double>*> p;
      for (const auto& c : cols) p.push_back(&c);
      write_csv(o,
                {"frequency_hz", "domain_size_rayleigh_wavelengths", "domain_size_m", "element_size_m",
                 "dofs", "receiver_m", "fe_uz_re_m_per_n", "fe_uz_im_m_per_n", "reference_uz_re_m_per_n",
                 "reference_uz_im_m_per_n", "magnitude_ratio", "seconds"},
                p);
    });
  }

  // table_frequency.csv: worst error per T_d, per border and receiver (NaN: never inside).
  {
    std::vector<std::string> header{"domain_size_rayleigh_wavelengths"};
    std::vector<std::vector<double>> cols(1);
    for (double n : spec.domain_sizes_in_rayleigh_wavelengths) cols[0].push_back(n);
    for (DomainBorder border : spec.frequency_borders) {
      for (std::size_t j = 0; j < receivers; ++j) {
        header.push_back(
            fmt::format("worst_error_{}_{}", border_name(border), receiver_tag(spec.receivers_m[j])));
        std::vector<double> c;
        for (double n : spec.domain_sizes_in_rayleigh_wavelengths)
          c.push_back(worst_frequency_error(study, border, n, j));
        cols.push_back(std::move(c));
      }
    }
    out.add("table_frequency.csv", [header, cols](std::ostream& o) {
      std::vector<const std::vector<double>*> p;
      for (const auto& c : cols) p.push_back(&c);
      write_csv(o, header, p);
    });
  }

  for (DomainBorder border : spec.time_borders) {
    std::vector<const TimeRun*> runs;
    for (const TimeRun& run : study.time)
      if (run.border == border) runs.push_back(&run);
    if (runs.empty()) continue;
    // time_response_<border>.csv: the force, the reference and each T_d's velocity at every receiver.
    std::vector<std::string> header{"time_s", "force_n"};
    std::vector<std::vector<double>> cols;
    std::vector<double> t;
    for (std::size_t i = 0; i < study.pulse_force_n.size(); ++i)
      t.push_back(static_cast<double>(i) * study.reference_dt_s);
    cols.push_back(t);
    cols.push_back(study.pulse_force_n);
    for (std::size_t j = 0; j < receivers; ++j) {
      const std::string tag = receiver_tag(spec.receivers_m[j]);
      header.push_back(fmt::format("reference_vz_{}_m_per_s", tag));
      cols.push_back(study.reference_velocity_m_per_s[j]);
      for (const TimeRun* run : runs) {
        header.push_back(
            fmt::format("fe_vz_{}_{:g}_wavelengths_m_per_s", tag, run->domain_size_in_rayleigh_wavelengths));
        cols.push_back(run->velocity_m_per_s[j]);
      }
    }
    written.insert(fmt::format("time_response_{}.csv", border_name(border)));
    out.add(fmt::format("time_response_{}.csv", border_name(border)), [header, cols](std::ostream& o) {
      std::vector<const std::vector<double>*> p;
      for (const auto& c : cols) p.push_back(&c);
      write_csv(o, header, p);
    });
    // table_time_<border>.csv: one row per T_d (NaN where the receiver lies outside).
    std::vector<std::string> theader{"domain_size_rayleigh_wavelengths", "domain_size_m", "dofs",
                                     "time_step_s", "seconds"};
    std::vector<std::vector<double>> tcols(5);
    for (const TimeRun* run : runs) {
      tcols[0].push_back(run->domain_size_in_rayleigh_wavelengths);
      tcols[1].push_back(run->domain_size_m);
      tcols[2].push_back(static_cast<double>(run->dofs));
      tcols[3].push_back(run->time_step_s);
      tcols[4].push_back(run->seconds);
    }
    for (std::size_t j = 0; j < receivers; ++j) {
      const std::string tag = receiver_tag(spec.receivers_m[j]);
      std::vector<double> peak, correlation, spectrum;
      for (const TimeRun* run : runs) {
        peak.push_back(run->peak_ratio[j]);
        correlation.push_back(run->correlation[j]);
        spectrum.push_back(run->spectrum_error[j]);
      }
      theader.push_back("peak_ratio_" + tag);
      tcols.push_back(std::move(peak));
      theader.push_back("correlation_" + tag);
      tcols.push_back(std::move(correlation));
      theader.push_back("spectrum_error_" + tag);
      tcols.push_back(std::move(spectrum));
    }
    written.insert(fmt::format("table_time_{}.csv", border_name(border)));
    out.add(fmt::format("table_time_{}.csv", border_name(border)), [theader, tcols](std::ostream& o) {
      std::vector<const std::vector<double>*> p;
      for (const auto& c : tcols) p.push_back(&c);
      write_csv(o, theader, p);
    });
  }

  // domain_size.json: the set-up, the table, the criteria and the verdict.
  const DomainSizeVerdict verdict = judge_domain_size_study(study);
  nlohmann::json j;
  j["case"] = "domain-size";
  j["reference"] = "Kouroussis, Verlinden & Conti (2009), Proc. IMechE F 223:405-413, Fig. 4";
  nlohmann::json soil = nlohmann::json::array();
  for (const SoilLayer& l : spec.profile) {
    soil.push_back({{"youngs_modulus_pa", l.youngs_modulus_pa},
                    {"poisson_ratio", l.poisson_ratio},
                    {"density_kg_per_m3", l.density_kg_per_m3},
                    {"damping_ratio", l.damping_ratio},
                    {"thickness_m", finite_or_null(l.thickness_m)}});
  }
  j["soil"] = soil;
  j["load_radius_m"] = spec.load_radius_m;
  j["receivers_m"] = spec.receivers_m;
  j["rayleigh_speed_m_per_s"] = study.rayleigh_speed_m_per_s;
  j["frequency_domain"] = {{"frequencies_hz", spec.frequencies_hz},
                           {"elements_per_rayleigh_wavelength", spec.elements_per_rayleigh_wavelength},
                           {"max_element_size_m", spec.max_element_size_m},
                           {"matched_layer_rayleigh_wavelengths", spec.matched_layer_rayleigh_wavelengths},
                           {"models", study.frequency.size()},
                           {"wall_time_s", study.frequency_seconds}};
  nlohmann::json rows = nlohmann::json::array();
  const std::size_t last = receivers - 1;
  for (std::size_t k = 0; k < spec.domain_sizes_in_rayleigh_wavelengths.size(); ++k) {
    const double n = spec.domain_sizes_in_rayleigh_wavelengths[k];
    nlohmann::json row{{"domain_size_rayleigh_wavelengths", n}};
    nlohmann::json freq;
    for (DomainBorder b : spec.frequency_borders) {
      nlohmann::json per;
      for (std::size_t r = 0; r < receivers; ++r)
        per[receiver_tag(spec.receivers_m[r])] = finite_or_null(worst_frequency_error(study, b, n, r));
      freq[border_name(b)] = per;
    }
    row["frequency_worst_error"] = freq;
    nlohmann::json time;
    for (const TimeRun& run : study.time) {
      if (run.domain_size_in_rayleigh_wavelengths != n) continue;
      time[border_name(run.border)] = {{"domain_size_m", run.domain_size_m},
                                       {"peak_ratio", finite_or_null(run.peak_ratio[last])},
                                       {"correlation", finite_or_null(run.correlation[last])},
                                       {"spectrum_error", finite_or_null(run.spectrum_error[last])},
                                       {"dofs", run.dofs},
                                       {"time_step_s", run.time_step_s},
                                       {"seconds", run.seconds}};
    }
    if (!time.is_null()) row["time"] = time;
    rows.push_back(row);
  }
  j["table"] = rows;
  if (!study.time.empty()) {
    j["time_domain"] = {
        {"pulse", "Hann"},
        {"pulse_duration_s", spec.pulse_duration_s},
        {"pulse_centroid_hz", study.pulse_centroid_hz},
        {"rayleigh_wavelength_at_centroid_m", study.pulse_rayleigh_wavelength_m},
        {"element_size_m", spec.time_element_size_m},
        {"borders",
         [&] {
           std::vector<std::string> names;
           for (DomainBorder b : spec.time_borders) names.push_back(border_name(b));
           return names;
         }()},
        {"window_s", study.reference_dt_s * static_cast<double>(study.pulse_force_n.size() - 1)},
        {"wall_time_s", study.time_seconds}};
  }
  j["criteria"] = {
      {"frequency_large_domain_within_5_percent",
       {{"pass", verdict.frequency_large_domain_within_5_percent},
        {"border", border_name(verdict.best_border)},
        {"worst_error", finite_or_null(verdict.best_border_worst_error)},
        {"rule",
         "|u_z| at the last receiver within 5 % of the halfspace for every frequency, T_d >= 3 λ_R"}}},
      {"time_every_domain",
       {{"pass", verdict.time_every_domain_passes},
        {"border", border_name(kPaperBorder)},
        {"worst_peak_error", verdict.time_worst_peak_error},
        {"lowest_correlation", verdict.time_lowest_correlation},
        {"passes_from_rayleigh_wavelengths",
         [&] {
           nlohmann::json from;
           for (std::size_t b = 0; b < spec.time_borders.size(); ++b)
             from[border_name(spec.time_borders[b])] = finite_or_null(verdict.time_passes_from[b]);
           return from;
         }()},
        {"spectrum_within_5_percent_from_rayleigh_wavelengths",
         finite_or_null(verdict.time_spectrum_within_5_percent_from)},
        {"rule", "peak within 5 % and correlation >= 0.98 at the last receiver for every T_d"}}}};
  j["paper_claims"] = {{"frequency_needs_3_rayleigh_wavelengths",
                        {{"border", border_name(kPaperBorder)},
                         {"holds_with_the_papers_border", verdict.paper_frequency_claim_holds},
                         {"worst_error_from_3", finite_or_null(verdict.paper_frequency_large_error)},
                         {"worst_error_below_3", finite_or_null(verdict.paper_frequency_small_error)},
                         {"fails_below_3", verdict.paper_frequency_fails_below_3}}},
                       {"time_domain_accurate_whatever_the_domain", verdict.time_every_domain_passes}};
  j["conclusion"] = verdict.conclusion;
  out.add("domain_size.json", [j](std::ostream& o) { o << j.dump(2) << "\n"; });
  // Per-border files of an earlier run that this one does not rewrite (another border set, or no
  // time domain) would sit beside the new JSON as if they belonged to it.
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    const bool per_border = name.starts_with("frequency_") || name.starts_with("time_response_") ||
                            name.starts_with("table_time_");
    if (per_border && entry.path().extension() == ".csv" && !written.contains(name))
      stale.push_back(entry.path());
  }
  out.commit();
  for (const auto& path : stale) std::filesystem::remove(path);
}

}  // namespace railvib::validation
