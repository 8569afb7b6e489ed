// `railvib calibrate track|soil` (the site calibration of identification/) and `railvib
// synthesize track|soil` (measured-like data from known parameters, for tests and trials).
//
// The calibrated case is the user's case text with the fitted values replaced in place
// (case_editor.hpp) and a [calibration.track] or [calibration.soil] table appended: the record of
// the fit (measurement, band, initial and fitted values with standard deviations and
// identifiability, cost, residuals, iterations, time). fit.json beside it holds the same and the
// measured and fitted curves for the report. Both are written through temporary names.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "railvib/common/case_editor.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/json_number.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/identification/measurements.hpp"
#include "railvib/identification/soil_fit.hpp"
#include "railvib/identification/track_fit.hpp"
#include "railvib/identification/uff58.hpp"
#include "railvib/pipeline/calibration.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/track_stage.hpp"
#include "railvib/vehicle_track/case_blocks.hpp"
#include "railvib/vehicle_track/receptance.hpp"

namespace railvib::pipeline {

namespace id = railvib::identification;
namespace vt = railvib::vehicle_track;
namespace fs = std::filesystem;

namespace {

/// The case text and its name (the embedded T2000 case without a file).
struct CaseText {
  std::string text, name;
  fs::path directory;
};

CaseText load_case_text(const std::string& case_file) {
  if (case_file.empty()) return {default_case_text(), default_case_name(), fs::current_path()};
  return {read_text_file(case_file), case_file, fs::absolute(case_file).parent_path()};
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

/// A TOML string literal (basic string with escapes).
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string toml_number(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : "nan"; }

/// One fitted parameter of the record.
struct FittedValue {
  std::string key_path;  ///< in the case, e.g. track.railpad_stiffness_n_per_m
  std::string name;      ///< of the record, e.g. railpad_stiffness_n_per_m
  double initial = 0.0, fitted = 0.0, standard_deviation = 0.0;
  bool identifiable = true;
};

/// The record table [calibration.<what>] in TOML.
std::string record_table(const std::string& what,
                         const std::vector<std::pair<std::string, std::string>>& items,
                         const std::vector<FittedValue>& values, const Eigen::MatrixXd& correlation) {
  std::string t = fmt::format("\n[calibration.{}]\n", what);
  for (const auto& [key, value] : items) t += fmt::format("{} = {}\n", key, value);
  std::string names;
  for (const FittedValue& v : values) names += (names.empty() ? "" : ", ") + toml_string(v.name);
  t += fmt::format("parameters = [{}]\n", names);
  for (const FittedValue& v : values) {
    t += fmt::format("{} = {{ initial = {}, fitted = {}, standard_deviation = {}, identifiable = {} }}\n",
                     v.name, toml_number(v.initial), toml_number(v.fitted), toml_number(v.standard_deviation),
                     v.identifiable ? "true" : "false");
  }
  t += "correlation = [";
  for (Eigen::Index i = 0; i < correlation.rows(); ++i) {
    t += i == 0 ? "[" : ", [";
    for (Eigen::Index j = 0; j < correlation.cols(); ++j)
      t += (j ? ", " : "") + toml_number(correlation(i, j));
    t += "]";
  }
  t += "]\n";
  return t;
}

/// fit.json's record: the items of the TOML record (their TOML values read as JSON), the
/// parameters and the correlation matrix.
nlohmann::json fit_record_json(const std::string& kind,
                               const std::vector<std::pair<std::string, std::string>>& items,
                               const std::vector<FittedValue>& values, const Eigen::MatrixXd& correlation) {
  nlohmann::json j;
  j["kind"] = kind;
  for (const auto& [key, value] : items)
    j[key] = nlohmann::json::parse(value == "nan" ? "null" : value, nullptr, false);
  nlohmann::json params = nlohmann::json::array();
  for (const FittedValue& v : values) {
    params.push_back({{"name", v.name},
                      {"initial", v.initial},
                      {"fitted", v.fitted},
                      {"standard_deviation", finite_or_null(v.standard_deviation)},
                      {"identifiable", v.identifiable}});
  }
  j["parameters"] = params;
  nlohmann::json corr = nlohmann::json::array();
  for (Eigen::Index r = 0; r < correlation.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < correlation.cols(); ++k) row.push_back(finite_or_null(correlation(r, k)));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  return j;
}

/// The calibrated case: the fitted values in place, any earlier record of the same fit
/// replaced by the new one.
std::string calibrated_case(const CaseText& c, const std::string& what,
                            const std::vector<FittedValue>& values, const std::string& record) {
  std::vector<CaseValue> edits;
  for (const FittedValue& v : values) edits.push_back({v.key_path, v.fitted});
  std::string text = without_table(with_case_values(c.text, c.name, edits), "calibration." + what);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text + "\n" + record;
}

void write_outputs(const fs::path& out_file, const std::string& case_text, const nlohmann::json& fit) {
  const fs::path dir = out_file.has_parent_path() ? out_file.parent_path() : fs::path(".");
  ensure_output_folder(dir, fmt::format("--out {}: its folder", out_file.string()));
  StagedOutput out(dir);
  out.add(out_file.filename().string(), [&](std::ostream& o) { o << case_text; });
  out.add("fit.json", [&](std::ostream& o) { o << fit.dump(2) << "\n"; });
  out.commit();
}

Eigen::MatrixXd or_nan(const Eigen::MatrixXd& m, std::size_t n) {
  if (m.rows() == static_cast<Eigen::Index>(n) && m.cols() == static_cast<Eigen::Index>(n)) return m;
  return Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n),
                                   std::numeric_limits<double>::quiet_NaN());
}

bool is_uff(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".uff" || ext == ".unv";
}

}  // namespace

namespace {

/// The track fit's options from the command's: band, position, sleeper mass, stated noise.
id::TrackFitOptions track_fit_options(const CalibrateTrackOptions& args, const vt::TrackCase& track_case) {
  id::TrackFitOptions options;
  options.fmin_hz = args.fmin_hz.value_or(options.fmin_hz);
  options.fmax_hz = args.fmax_hz.value_or(options.fmax_hz);
  options.position = track_case.receptance.position;
  if (args.position)
    options.position =
        *args.position == "sleeper" ? vt::ReceptancePosition::sleeper : vt::ReceptancePosition::midspan;
  options.fit_sleeper_mass = args.fit_sleeper_mass;
  if (args.magnitude_noise > 0.0 && args.phase_noise_deg > 0.0) {
    // Maximum likelihood with the stated noise: w = 1/σ.
    options.magnitude_noise = args.magnitude_noise;
    options.phase_noise_rad = args.phase_noise_deg * std::numbers::pi / 180.0;
    options.magnitude_weight = 1.0 / options.magnitude_noise;
    options.phase_weight = 1.0 / options.phase_noise_rad;
  }
  return options;
}

/// The fit's report on stdout and its warnings (a poor fit, parameters the data cannot determine).
void report_track_fit(const id::TrackFitResult& fit) {
  std::printf("%s\n", fit.brief_report().c_str());
  if (fit.poor_fit) spdlog::warn("calibrate track: POOR FIT: {}", fit.poor_fit_reason);
  for (std::size_t j = 0; j < fit.parameter_names.size(); ++j) {
    if (!fit.identifiable[j])
      spdlog::warn("calibrate track: {} is not identifiable from these data (see the correlations)",
                   fit.parameter_names[j]);
  }
}

/// The [calibration.track] record's items.
std::vector<std::pair<std::string, std::string>> track_record_items(const id::TrackFitResult& fit,
                                                                    const id::MeasuredReceptance& measured,
                                                                    vt::ReceptancePosition position) {
  return {
      {"method",
       toml_string("railvib calibrate track: Ceres Levenberg-Marquardt on ln p, log-magnitude and phase "
                   "residuals")},
      {"measurement", toml_string(measured.source)},
      {"date", toml_string(utc_now())},
      {"railvib", toml_string(fmt::format("{} ({})", RAILVIB_VERSION, git_revision()))},
      {"position", toml_string(vt::to_string(position))},
      {"band_hz", fmt::format("[{}, {}]", toml_number(fit.band_min_hz), toml_number(fit.band_max_hz))},
      {"frequencies", std::to_string(fit.frequency_count)},
      {"cost", toml_number(fit.final_cost)},
      {"rms_magnitude_residual_db", toml_number(fit.rms_magnitude_residual_db)},
      {"rms_phase_residual_deg", toml_number(fit.rms_phase_residual_deg)},
      {"reduced_chi_square", toml_number(fit.reduced_chi_square)},
      {"iterations", std::to_string(fit.iterations)},
      {"runs", std::to_string(fit.runs)},
      {"runs_at_best", std::to_string(fit.runs_at_best)},
      {"converged", fit.converged ? "true" : "false"},
      {"wall_time_s", toml_number(fit.wall_time_s)},
      {"poor_fit", fit.poor_fit ? "true" : "false"},
      {"poor_fit_reason", toml_string(fit.poor_fit_reason)},
  };
}

/// fit.json's curves: the measured and the fitted receptance over the measurement's frequencies.
nlohmann::json receptance_curves(const id::TrackFitResult& fit, const id::MeasuredReceptance& measured,
                                 vt::ReceptancePosition position) {
  const id::TrackReceptanceModel model(fit.fitted, position);
  const std::vector<std::complex<double>> fitted_alpha = model.receptance_m_per_n(measured.frequency_hz);
  std::vector<double> mre, mim, fre, fim;
  for (std::size_t i = 0; i < measured.frequency_hz.size(); ++i) {
    mre.push_back(measured.receptance_m_per_n[i].real());
    mim.push_back(measured.receptance_m_per_n[i].imag());
    fre.push_back(fitted_alpha[i].real());
    fim.push_back(fitted_alpha[i].imag());
  }
  return {{"frequency_hz", measured.frequency_hz},
          {"measured_re_m_per_n", mre},
          {"measured_im_m_per_n", mim},
          {"fitted_re_m_per_n", fre},
          {"fitted_im_m_per_n", fim}};
}

}  // namespace

int calibrate_track(const CalibrateTrackOptions& args) {
  // 1. The case's track (the start), the measurement and the fit's options.
  const CaseText c = load_case_text(args.case_file);
  const vt::TrackCase track_case = parse_case(c.text, c.name, c.directory, kCalibrateTrackBlocks).track;
  const fs::path measurement = args.receptance_file;
  const id::MeasuredReceptance measured = is_uff(measurement)
                                              ? id::read_receptance_uff(measurement, args.uff_record)
                                              : id::read_receptance_csv(measurement);
  const id::TrackFitOptions options = track_fit_options(args, track_case);
  spdlog::info("calibrate track: {} points from {}, band {}–{} Hz, receptance at the {}",
               measured.frequency_hz.size(), measured.source, options.fmin_hz, options.fmax_hz,
               vt::to_string(options.position));
  // 2. The fit.
  const id::TrackFitResult fit =
      id::fit_track(track_case.track, measured.frequency_hz, measured.receptance_m_per_n, options);
  report_track_fit(fit);
  // 3. The calibrated case and fit.json.
  std::vector<FittedValue> values;
  for (std::size_t j = 0; j < fit.parameter_names.size(); ++j) {
    values.push_back({"track." + fit.parameter_names[j], fit.parameter_names[j], fit.initial_values[j],
                      fit.final_values[j], fit.standard_deviations[j],
                      static_cast<bool>(fit.identifiable[j])});
  }
  const Eigen::MatrixXd correlation = or_nan(fit.correlation, values.size());
  const auto items = track_record_items(fit, measured, options.position);
  const std::string text =
      calibrated_case(c, "track", values, record_table("track", items, values, correlation));
  nlohmann::json j = fit_record_json("track", items, values, correlation);
  j["termination"] = fit.termination_message;
  j["initial_guess_notes"] = fit.initial_guess_notes;
  j["curves"] = receptance_curves(fit, measured, options.position);
  write_outputs(args.out_file, text, j);
  spdlog::info("wrote {} and fit.json", args.out_file);
  return 0;
}

namespace {

/// The rules of calibrate soil's band options, each naming its flag (InvalidInput, exit 2).
void throw_if_bad_band_options(const CalibrateSoilOptions& args) {
  std::string bad;
  const auto frequency = [&](const char* flag, double v, const char* zero) {
    if (!(v >= 0.0 && std::isfinite(v)))
      bad += fmt::format("{} = {}: must be a frequency >= 0 Hz (0: {})\n", flag, v, zero);
  };
  frequency("--lowpass-hz", args.lowpass_hz, "no low-pass filter");
  frequency("--highpass-hz", args.highpass_hz, "no high-pass filter");
  frequency("--band-hz", args.band_hz, "the band converges");
  if (bad.empty() && args.highpass_hz > 0.0 && args.lowpass_hz > 0.0 &&
      !(args.highpass_hz < args.lowpass_hz)) {
    bad += fmt::format("--highpass-hz = {}: must be below --lowpass-hz = {} (the recorder's pass band)\n",
                       args.highpass_hz, args.lowpass_hz);
  }
  if (!bad.empty()) throw InvalidInput("calibrate soil: " + bad.substr(0, bad.size() - 1));
}

/// The rows of a PPV file as observations (a triaxial geophone gives z and x at each distance:
/// the rows may mix components, all fitted jointly), the components present in the order of their
/// first row, and how many of each ("8 z, 8 x").
struct PpvObservations {
  std::vector<id::PpvObservation> observations;
  std::string components, counts;
};

PpvObservations ppv_observations(const id::PpvMeasurement& ppv) {
  PpvObservations out;
  for (std::size_t i = 0; i < ppv.distance_m.size(); ++i) {
    if (ppv.component[i] == 'y') {
      throw InvalidInput(
          fmt::format("{}:{}: component 'y': the transverse PPV is zero on the line through the drop "
                      "(the model's receivers); give the rows of z (vertical) and x (radial, away from the "
                      "drop) only",
                      ppv.source, ppv.lines[i]));
    }
    const id::PpvObservation o{ppv.distance_m[i], id::ppv_component(ppv.component[i])};
    out.observations.push_back(o);
    const char code = id::ppv_component_code(o.component);
    if (out.components.find(code) == std::string::npos) out.components += code;
  }
  for (char code : out.components) {
    const auto count = std::count_if(
        out.observations.begin(), out.observations.end(),
        [&](const id::PpvObservation& o) { return id::ppv_component_code(o.component) == code; });
    out.counts += fmt::format("{}{} {}", out.counts.empty() ? "" : ", ", count, code);
  }
  return out;
}

/// The drop: the modelled one of the options, or the measured force history (--force).
id::FallingWeightLoad falling_weight_load(const CalibrateSoilOptions& args, std::string& force_source) {
  id::FallingWeightLoad load;
  load.drop_mass_kg = args.drop_mass_kg;
  load.drop_height_m = args.drop_height_m;
  load.contact_stiffness_n_per_m = args.contact_stiffness_n_per_m;
  load.plate_radius_m = args.plate_radius_m;
  force_source = "modelled drop";
  if (!args.force_file.empty()) {
    const id::ForceHistory force = id::read_force_history_csv(args.force_file);
    load.dt_s = force.dt_s;
    load.force_n = force.force_n;
    force_source = force.source;
  }
  return load;
}

/// The soil fit's options: the damping fitted (--fit-damping), the noise, the recorder's filters,
/// the band.
id::SoilFitOptions soil_fit_options(const CalibrateSoilOptions& args) {
  id::SoilFitOptions options;
  if (args.fit_damping == "common") {
    options.parameters.push_back(id::SoilParameter::damping_factor);
  } else if (args.fit_damping == "per-layer") {
    options.parameters.push_back(id::SoilParameter::top_damping_ratio);
    options.parameters.push_back(id::SoilParameter::halfspace_damping_ratio);
  } else if (!args.fit_damping.empty()) {
    throw InvalidInput(
        fmt::format("--fit-damping = \"{}\": must be given alone (or \"common\": one factor "
                    "on every layer's ratio) or be \"per-layer\"",
                    args.fit_damping));
  }
  options.noise_sigma_ln = args.noise;
  throw_if_bad_band_options(args);
  options.model.lowpass_hz = args.lowpass_hz;
  options.model.highpass_hz = args.highpass_hz;
  options.model.band_limit_hz = args.band_hz;
  return options;
}

/// The fit's band and cost in the log, its report on stdout, its warnings.
void report_soil_fit(const id::SoilFitResult& fit) {
  spdlog::info("calibrate soil: the model's band {:.4g} Hz ({}), {} forward evaluations of {:.2f} s",
               fit.band_limit_hz,
               fit.band_automatic
                   ? (fit.band_converged ? "converged" : "NOT converged below the record's band")
                   : "fixed",
               fit.forward_evaluations, fit.forward_evaluation_s);
  std::printf("%s\n", fit.brief_report().c_str());
  if (fit.poor_fit) spdlog::warn("calibrate soil: POOR FIT: {}", fit.poor_fit_reason);
  if (!fit.identifiability_message.empty()) spdlog::warn("calibrate soil: {}", fit.identifiability_message);
}

/// The case key of a fitted soil parameter.
std::string soil_key_path(id::SoilParameter p, std::size_t last_layer) {
  switch (p) {
    case id::SoilParameter::top_youngs_modulus:
      return "soil.layers[0].youngs_modulus_pa";
    case id::SoilParameter::top_thickness:
      return "soil.layers[0].thickness_m";
    case id::SoilParameter::halfspace_youngs_modulus:
      return fmt::format("soil.layers[{}].youngs_modulus_pa", last_layer);
    case id::SoilParameter::damping_factor:  // recorded as the top layer's ratio
    case id::SoilParameter::top_damping_ratio:
      return "soil.layers[0].damping_ratio";
    case id::SoilParameter::halfspace_damping_ratio:
      return fmt::format("soil.layers[{}].damping_ratio", last_layer);
  }
  return {};
}

/// The fitted values with their keys; with a common damping factor also the damping ratios of the
/// layers below the first (`extra`: every layer's ratio is its start value times the factor).
std::vector<FittedValue> soil_fitted_values(const std::vector<SoilLayer>& layers,
                                            const id::SoilFitOptions& options, const id::SoilFitResult& fit,
                                            std::vector<CaseValue>& extra) {
  std::vector<FittedValue> values;
  for (std::size_t k = 0; k < options.parameters.size(); ++k) {
    const std::string path = soil_key_path(options.parameters[k], layers.size() - 1);
    if (options.parameters[k] == id::SoilParameter::damping_factor) {
      for (std::size_t l = 1; l < layers.size(); ++l)
        extra.push_back({fmt::format("soil.layers[{}].damping_ratio", l), fit.profile[l].damping_ratio});
      // The record holds the top layer's ratio, f β₁ (σ of ln β₁ = σ of ln f).
      const double fitted = fit.profile.front().damping_ratio;
      values.push_back({path, "top_damping_ratio_times_common_factor", layers.front().damping_ratio, fitted,
                        fitted * fit.log_standard_deviation[k], static_cast<bool>(fit.identifiable[k])});
      continue;
    }
    values.push_back({path, fit.names[k], fit.initial[k], fit.value[k], fit.standard_deviation[k],
                      static_cast<bool>(fit.identifiable[k])});
  }
  return values;
}

/// The [calibration.soil] record's items.
std::vector<std::pair<std::string, std::string>> soil_record_items(const id::SoilFitResult& fit,
                                                                   const CalibrateSoilOptions& args,
                                                                   const id::PpvMeasurement& ppv,
                                                                   const PpvObservations& observed,
                                                                   const std::string& force_source) {
  return {
      {"method",
       toml_string("railvib calibrate soil: Ceres Levenberg-Marquardt on ln p, residuals ln(PPV_model / "
                   "PPV_measured), layered halfspace forward model")},
      {"measurement", toml_string(ppv.source)},
      {"force", toml_string(force_source)},
      {"component", toml_string(fmt::format("{}", fmt::join(observed.components, "+")))},
      {"points", std::to_string(observed.observations.size())},
      {"band_limit_hz", toml_number(fit.band_limit_hz)},
      {"band",
       toml_string(fit.band_automatic
                       ? fmt::format("converged at the start profile{} (record's band {:.6g} Hz){}",
                                     fit.band_converged ? "" : ": NOT converged below the record's band",
                                     fit.record_band_hz,
                                     fit.band_raised ? "; raised once by 1.5 at the fitted profile" : "")
                       : "fixed (--band-hz)")},
      {"band_check_change", toml_number(fit.band_check_change)},
      {"lowpass_hz", toml_number(args.lowpass_hz)},
      {"highpass_hz", toml_number(args.highpass_hz)},
      {"date", toml_string(utc_now())},
      {"railvib", toml_string(fmt::format("{} ({})", RAILVIB_VERSION, git_revision()))},
      {"cost", toml_number(fit.cost)},
      {"rms_residual_db", toml_number(fit.rms_residual_db)},
      {"iterations", std::to_string(fit.iterations)},
      {"converged", fit.converged ? "true" : "false"},
      {"wall_time_s", toml_number(fit.wall_time_s)},
      {"poor_fit", fit.poor_fit ? "true" : "false"},
      {"poor_fit_reason", toml_string(fit.poor_fit_reason)},
      {"identifiability", toml_string(fit.identifiability_message)},
  };
}

/// fit.json's parts beyond the record: the search, the profile's interval in SI units (the
/// reported σ of ln p is the larger of the covariance's and half the profile's half-widths,
/// soil_fit.hpp "Profile"), and the measured and fitted curves.
void add_soil_fit_details(nlohmann::json& j, const id::SoilFitResult& fit, const id::PpvMeasurement& ppv,
                          const PpvObservations& observed) {
  j["termination"] = fit.ceres_message;
  j["search"] = fit.search_log;
  j["forward_evaluations"] = fit.forward_evaluations;
  nlohmann::json interval = nlohmann::json::array();
  for (std::size_t k = 0; k < fit.profile_lower_ln.size(); ++k) {
    interval.push_back({{"name", fit.names[k]},
                        {"lower", finite_or_null(fit.value[k] * std::exp(-fit.profile_lower_ln[k]))},
                        {"upper", finite_or_null(fit.value[k] * std::exp(fit.profile_upper_ln[k]))}});
  }
  j["profile_interval_delta_chi_square_4"] = interval;
  std::vector<std::string> point_components;
  for (const id::PpvObservation& o : observed.observations)
    point_components.emplace_back(1, id::ppv_component_code(o.component));
  j["curves"] = {{"distance_m", ppv.distance_m},
                 {"component", point_components},
                 {"measured_ppv_m_per_s", ppv.ppv_m_per_s},
                 {"fitted_ppv_m_per_s", fit.model_ppv_m_per_s},
                 {"residual_ln", fit.residual_ln}};
}

}  // namespace

int calibrate_soil(const CalibrateSoilOptions& args) {
  // 1. The case's soil (the start: a top layer over a halfspace), the measurement, the load.
  const CaseText c = load_case_text(args.case_file);
  const std::vector<SoilLayer> layers = parse_case(c.text, c.name, c.directory, kCalibrateSoilBlocks).layers;
  if (layers.size() < 2) {
    throw InvalidInput(
        fmt::format("{}: [[soil.layers]] has {} layer(s): the soil fit needs a top layer over a halfspace "
                    "(at least 2 layers) as its start",
                    c.name, layers.size()));
  }
  const id::PpvMeasurement ppv = id::read_ppv_csv(args.ppv_file);
  const PpvObservations observed = ppv_observations(ppv);
  std::string force_source;
  const id::FallingWeightLoad load = falling_weight_load(args, force_source);
  const id::SoilFitOptions options = soil_fit_options(args);
  spdlog::info("calibrate soil: {} PPV values from {} ({}), load: {}", ppv.distance_m.size(), ppv.source,
               observed.counts, force_source);
  // 2. The fit.
  const id::SoilFitResult fit = id::fit_soil(layers, load, observed.observations, ppv.ppv_m_per_s, options);
  report_soil_fit(fit);
  // 3. The calibrated case and fit.json.
  std::vector<CaseValue> extra;
  const std::vector<FittedValue> values = soil_fitted_values(layers, options, fit, extra);
  const Eigen::MatrixXd correlation = or_nan(fit.correlation, values.size());
  const auto items = soil_record_items(fit, args, ppv, observed, force_source);
  std::string text = calibrated_case(c, "soil", values, record_table("soil", items, values, correlation));
  if (!extra.empty()) text = with_case_values(text, c.name, extra);
  nlohmann::json j = fit_record_json("soil", items, values, correlation);
  add_soil_fit_details(j, fit, ppv, observed);
  write_outputs(args.out_file, text, j);
  spdlog::info("wrote {} and fit.json", args.out_file);
  return 0;
}

namespace {

/// The noise model and grid of `railvib synthesize` (datasets/synthetic/README.md).
constexpr double kSyntheticMagnitudeNoise = 0.02;  ///< σ of ln|α| (2 %)
constexpr double kSyntheticPhaseNoiseDeg = 2.0;    ///< σ of arg α [deg]
constexpr double kSyntheticPpvNoise = 0.05;        ///< σ of ln PPV (5 %)
constexpr double kSyntheticDistancesM[] = {2.0, 4.0, 7.0, 11.0, 16.0, 22.0, 30.0};

void write_readme(StagedOutput& out, const std::string& text) {
  out.add("README.md", [&](std::ostream& o) { o << text; });
}

int synthesize_track(const CaseText& c, const SynthesizeOptions& args) {
  const vt::TrackCase track_case = parse_case(c.text, c.name, c.directory, kSynthesizeTrackBlocks).track;
  const vt::TrackModel& truth = track_case.track;
  const vt::ReceptanceOptions& grid = track_case.receptance;
  std::vector<double> f;
  for (double x = grid.fmin_hz; x <= grid.fmax_hz * (1.0 + 1e-12); x += grid.df_hz) f.push_back(x);
  const double phase_noise = kSyntheticPhaseNoiseDeg * std::numbers::pi / 180.0;
  const auto alpha =
      id::synthetic_receptance(truth, grid.position, f, kSyntheticMagnitudeNoise, phase_noise, args.seed);
  fs::create_directories(args.out_dir);
  StagedOutput out(args.out_dir);
  std::vector<double> re, im;
  for (const auto& a : alpha) {
    re.push_back(a.real());
    im.push_back(a.imag());
  }
  out.add("receptance.csv", [&](std::ostream& o) {
    o << "# SYNTHETIC receptance (railvib synthesize track, seed " << args.seed << "): not a measurement\n";
    write_csv(o, {"frequency_hz", "receptance_re_m_per_n", "receptance_im_m_per_n"}, {&f, &re, &im});
  });
  // The same data as an analyser would export it: UFF 58, accelerance A = −ω² α.
  id::Uff58Record record;
  record.id1 = "SYNTHETIC track accelerance (railvib synthesize track)";
  record.id2 = fmt::format("seed {}, magnitude noise {}, phase noise {} deg", args.seed,
                           kSyntheticMagnitudeNoise, kSyntheticPhaseNoiseDeg);
  record.function_type = id::uff58::kFunctionFrequencyResponse;
  record.response_node = record.reference_node = 1;
  record.response_direction = record.reference_direction =
      -3;  // −Z: the hammer and the accelerometer point down
  record.abscissa_axis.specific_data_type = id::uff58::kDataFrequency;
  record.abscissa_axis.label = "Frequency";
  record.abscissa_axis.units_label = "Hz";
  record.numerator_axis.specific_data_type = id::uff58::kDataAcceleration;
  record.numerator_axis.label = "Acceleration";
  record.numerator_axis.units_label = "m/s^2";
  record.denominator_axis.specific_data_type = id::uff58::kDataExcitationForce;
  record.denominator_axis.force_unit_exponent = 1;
  record.denominator_axis.label = "Force";
  record.denominator_axis.units_label = "N";
  record.abscissa_min = f.front();
  record.abscissa_increment = grid.df_hz;
  record.abscissa = f;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = 2.0 * std::numbers::pi * f[i];
    record.ordinate.push_back(-w * w * alpha[i]);
  }
  const fs::path uff_tmp = fs::path(args.out_dir) / "accelerance.uff.tmp-write";
  id::write_uff58(uff_tmp, {record});
  out.add("accelerance.uff", [&](std::ostream& o) {
    std::ifstream in(uff_tmp, std::ios::binary);
    o << in.rdbuf();
  });
  out.add("truth.toml", [&](std::ostream& o) {
    o << "# The parameters the SYNTHETIC data were made from (railvib synthesize track)\n[track]\n"
      << "railpad_stiffness_n_per_m = " << toml_number(truth.railpad_stiffness_n_per_m) << "\n"
      << "railpad_damping_n_s_per_m = " << toml_number(truth.railpad_damping_n_s_per_m) << "\n"
      << "ballast_stiffness_n_per_m = " << toml_number(truth.ballast_stiffness_n_per_m) << "\n"
      << "ballast_damping_n_s_per_m = " << toml_number(truth.ballast_damping_n_s_per_m) << "\n"
      << "sleeper_mass_kg = " << toml_number(truth.sleeper_mass_kg) << "\n\n[noise]\n"
      << "seed = " << args.seed << "\nmagnitude_sigma_ln = " << kSyntheticMagnitudeNoise
      << "\nphase_sigma_deg = " << kSyntheticPhaseNoiseDeg << "\nposition = \""
      << vt::to_string(grid.position) << "\"\n";
  });
  write_readme(
      out, fmt::format("# SYNTHETIC track receptance\n\nMade by `railvib synthesize track {} --seed {}` from "
                       "the case's track (truth.toml): the model's receptance at the {} times "
                       "exp(σ_m z + i σ_φ y), z, y ~ N(0, 1), σ_m = {}, σ_φ = {}°, std::mt19937({}). Not a "
                       "measurement.\n\n- `receptance.csv`: the design's receptance contract.\n- "
                       "`accelerance.uff`: the same as an analyser exports it, UFF 58 accelerance "
                       "(A = −ω² α).\n",
                       c.name, args.seed, vt::to_string(grid.position), kSyntheticMagnitudeNoise,
                       kSyntheticPhaseNoiseDeg, args.seed));
  out.commit();
  fs::remove(uff_tmp);
  spdlog::info("wrote receptance.csv, accelerance.uff, truth.toml and README.md (SYNTHETIC) in {}",
               args.out_dir);
  return 0;
}

int synthesize_soil(const CaseText& c, const SynthesizeOptions& args) {
  const std::vector<SoilLayer> truth = parse_case(c.text, c.name, c.directory, kSynthesizeSoilBlocks).layers;
  if (truth.empty())
    throw InvalidInput(c.name + ": [[soil.layers]] is missing: `synthesize soil` needs the soil");
  const id::FallingWeightLoad load;  // the modelled drop: 50 kg from 1 m on a buffered plate
  // A triaxial geophone at each distance: the vertical rows first, then the radial ones, with one
  // draw per row in that order (so the vertical data are those of a vertical-only set of the same
  // seed).
  std::vector<id::PpvObservation> observations;
  for (id::PpvComponent component : {id::PpvComponent::vertical, id::PpvComponent::radial}) {
    for (double d : kSyntheticDistancesM) observations.push_back({d, component});
  }
  // The independent reference, not the fit's model (falling_weight_model.hpp): at the record's band,
  // with the exact disc, a finer wavenumber integration and the plain FFT on the real axis.
  const std::vector<double> ppv = id::with_lognormal_noise(
      id::reference_falling_weight_ppv(truth, load, observations), kSyntheticPpvNoise, args.seed);
  const id::ForceHistory force = id::drop_force_history(load);
  const double band_hz = id::record_band_hz(load);
  fs::create_directories(args.out_dir);
  StagedOutput out(args.out_dir);
  out.add("ppv.csv", [&](std::ostream& o) {
    o << "# SYNTHETIC falling-weight PPV (railvib synthesize soil, seed " << args.seed
      << "): not a measurement\n# component: z vertical, x radial (away from the drop)\n"
      << "distance_m,ppv_m_per_s,component\n";
    for (std::size_t i = 0; i < observations.size(); ++i) {
      o << fmt::format("{:.10g},{:.10g},{}\n", observations[i].distance_m, ppv[i],
                       id::ppv_component_code(observations[i].component));
    }
  });
  std::vector<double> t;
  for (std::size_t i = 0; i < force.force_n.size(); ++i) t.push_back(static_cast<double>(i) * force.dt_s);
  out.add("force.csv", [&](std::ostream& o) {
    o << "# SYNTHETIC drop force: 50 kg from 1 m on a buffer of 7.9e5 N/m (half-sine), downward positive\n";
    write_csv(o, {"time_s", "force_n"}, {&t, &force.force_n});
  });
  out.add("truth.toml", [&](std::ostream& o) {
    o << "# The soil the SYNTHETIC data were made from (railvib synthesize soil)\n";
    for (const SoilLayer& l : truth) {
      o << "\n[[soil.layers]]\n";
      if (std::isfinite(l.thickness_m)) o << "thickness_m = " << toml_number(l.thickness_m) << "\n";
      o << "youngs_modulus_pa = " << toml_number(l.youngs_modulus_pa)
        << "\npoisson_ratio = " << toml_number(l.poisson_ratio)
        << "\ndensity_kg_per_m3 = " << toml_number(l.density_kg_per_m3)
        << "\ndamping_ratio = " << toml_number(l.damping_ratio) << "\n";
    }
    o << "\n[noise]\nseed = " << args.seed << "\nppv_sigma_ln = " << kSyntheticPpvNoise
      << "\nppv_components = [\"z\", \"x\"]  # the vertical rows first, then the radial ones\n";
  });
  write_readme(
      out,
      fmt::format("# SYNTHETIC falling-weight PPV\n\nMade by `railvib synthesize soil {} --seed {}` from "
                  "the case's soil (truth.toml): the vertical (`z`) and the radial (`x`, away from the "
                  "drop) PPV under the modelled drop (force.csv) at {} m, as a triaxial geophone at each "
                  "distance records them, each times its own exp(σ z), z ~ N(0, 1), σ = {}, "
                  "std::mt19937({}). Draw order: one draw per row of ppv.csv, in the order of the rows: "
                  "first the {} vertical values by increasing distance, then the {} radial ones (the "
                  "vertical rows are those of a vertical-only set of the same seed).\n\nThe clean values "
                  "come from the independent reference of "
                  "identification/include/railvib/identification/falling_weight_model.hpp, not from the "
                  "model `railvib calibrate soil` fits: broadband to the record's band of {:.6g} Hz (the "
                  "Nyquist frequency of force.csv), the exact disc, a wavenumber integration twice as "
                  "fine, and the plain FFT on the real frequency axis. Not a measurement.\n",
                  c.name, args.seed, fmt::join(kSyntheticDistancesM, ", "), kSyntheticPpvNoise, args.seed,
                  std::size(kSyntheticDistancesM), std::size(kSyntheticDistancesM), band_hz));
  out.commit();
  spdlog::info("wrote ppv.csv, force.csv, truth.toml and README.md (SYNTHETIC) in {}", args.out_dir);
  return 0;
}

}  // namespace

int synthesize(const SynthesizeOptions& args) {
  const CaseText c = load_case_text(args.case_file);
  return args.what == "track" ? synthesize_track(c, args) : synthesize_soil(c, args);
}

}  // namespace railvib::pipeline
