// The validation suite (suite.hpp): the cases that run the whole chain (the tram case: simulate with
// both soil methods; the calibration round trip: synthesize, then calibrate), the domain-size
// case, and the suite's loop and record.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "railvib/common/case_editor.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/common/fft.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/common/timing.hpp"
#include "railvib/metrics/peak.hpp"
#include "railvib/metrics/third_octave.hpp"
#include "railvib/pipeline/calibration.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/simulate.hpp"
#include "railvib/pipeline/track_stage.hpp"
#include "railvib/validation/case_report.hpp"
#include "railvib/validation/domain_size_study.hpp"
#include "railvib/validation/soil_cases.hpp"
#include "railvib/validation/suite.hpp"

namespace railvib::validation {

namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& o) { o << text; });
}

/// A number of a case text's table (e.g. "track", "railpad_stiffness_n_per_m").
double case_number(const std::string& text, const std::string& name, const std::string& table,
                   const std::string& key) {
  CaseDocument document = CaseDocument::parse_string(text, name);
  CaseTable root = document.root();
  auto t = root.table(table);
  if (!t) throw NumericalError(fmt::format("{}: [{}] is missing", name, table));
  return t->required_number(key, Bounds{});
}

/// The same, `fallback` when the table or the key is absent (a default of the block).
double case_number(const std::string& text, const std::string& name, const std::string& table,
                   const std::string& key, double fallback) {
  CaseDocument document = CaseDocument::parse_string(text, name);
  CaseTable root = document.root();
  auto t = root.table(table);
  return t ? t->number(key, fallback, Bounds{}) : fallback;
}

// ---------------------------------------------------------------------------------------------
// The tram case (the paper's Figs. 6–9)

/// Criteria of the tram case (issue: the two soil methods on the default case).
constexpr double kTramPpvTolerance = 0.15;    ///< |PPV_FE / PPV_halfspace − 1|
constexpr double kTramBandToleranceDb = 3.0;  ///< |ΔL| per 1/3-octave band, 4–80 Hz
/// Bands more than this below the record's strongest band carry < 1e-4 of its energy; there the
/// two methods' differences (the dashpot border's low-frequency echoes, the FFT's leakage) are compared
/// against a level that no criterion or perception threshold reaches: reported, not judged.
constexpr double kTramSignificantBandDb = 40.0;
/// The first band of the comparison (4 Hz) and the last (80 Hz): IEC numbers 6 and 19.
constexpr int kTramFirstBand = 6, kTramLastBand = 19;

struct Velocities {
  std::vector<double> time_s;
  double dt_s = 0.0;
  CsvTable table;
};

Velocities read_velocities(const fs::path& file) {
  Velocities v;
  v.table = read_csv(file, {"time_s"});
  v.time_s = v.table.column("time_s");
  v.dt_s = v.time_s.size() > 1 ? v.time_s[1] - v.time_s[0] : 0.0;
  return v;
}

double vector_peak(const Velocities& v, const std::string& receiver) {
  return metrics::vector_sum_peak(v.table.column(receiver + "_vx_m_per_s"),
                                  v.table.column(receiver + "_vy_m_per_s"),
                                  v.table.column(receiver + "_vz_m_per_s"))
      .value_m_per_s;
}

/// 1/3-octave band levels [dB re 1e-9 m/s] over the record (ideal FFT bands: exact energies).
std::vector<double> band_levels_db(const std::vector<double>& v, double dt_s,
                                   const std::vector<metrics::ThirdOctaveBand>& bands) {
  const auto analysis = metrics::third_octave_analysis(v, dt_s, bands, metrics::BandMethod::fft);
  const double duration = dt_s * static_cast<double>(v.size());
  std::vector<double> levels;
  for (double e : analysis.energy_m2_per_s) levels.push_back(10.0 * std::log10(e / duration / 1e-18));
  return levels;
}

/// The time of the largest value of a column.
double time_of_peak(const CsvTable& table, const std::string& column) {
  const auto& t = table.column("time_s");
  const auto& v = table.column(column);
  return t[static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin())];
}

/// The vehicle's spectra of Fig. 7, from runs of kVehicleSpectraRecordS on a track long enough for
/// them, at integration tolerances tight enough for the bounce's 1e-5 m/s² at the motor (at the
/// case's rtol 1e-4 the low-frequency content of the motor's acceleration changed by a factor of 2
/// between two track lengths; at these, an rtol of 1e-7 instead of 1e-6 moves the bounce peak by 3 %).
constexpr double kVehicleSpectraRecordS = 6.0;
constexpr double kSpectraRelativeTolerance = 1e-6;
constexpr double kSpectraDisplacementToleranceM = 1e-10;
constexpr double kSpectraVelocityToleranceMPerS = 1e-7;
/// The heavy-carbody control's velocity atol: at 1e-7 m/s its runs need 100 000 steps and 70 000-
/// 80 000 error-test failures (126-144 s each, against 20 s for the shipped vehicle); at 1e-6 m/s
/// 14 000-23 000 steps (4-7 s), and its peak is 1.21 Hz for the bounce's 1.20 Hz (1.16 Hz at 1e-7).
/// The shipped vehicle keeps 1e-7: at 1e-6 its peak moves from 1.67 Hz to 1.76 Hz (+5 %), away from
/// the damped frequency f_n sqrt(1 - zeta^2) = 1.67 Hz; the control's peak carries the same bias,
/// about half of its 10 % (docs/theory.md). It still tells 1.20 Hz from the nominal 1.70 Hz.
constexpr double kControlSpectraVelocityToleranceMPerS = 1e-6;
constexpr double kModeFrequencyTolerance = 0.1;  ///< |f_peak / f_mode − 1| of the vehicle's spectra
constexpr double kVehicleSpectraFmaxHz = 100.0;  ///< the figures' upper frequency
struct VehicleSpectra {
  /// The motor's (front wheel's) free vibration after the defect: the run minus the same run
  /// without the defect (the model is linear with the linear contact law, so this is the response
  /// to the defect alone, without the sleeper-passing lines: 2 V/d = 27.8 Hz lies 5 % from the
  /// pitch), from the rear wheel's impact to the end, Blackman–Harris window (its sidelobes stay
  /// 92 dB down: the bounce is 1e-3 of the pitch here).
  Spectrum motor_free;
  Spectrum motor_raw;  ///< the same window of the run itself, sleeper-passing lines included
  Spectrum carbody;    ///< the carbody, Hann window over the whole record
  double bounce_hz = 0.0, pitch_hz = 0.0;  ///< the vehicle's modes, wheels held (summary.json)
};

/// Runs the track twice (with and without the defect) in dir/<folder> and dir/<folder>_reference and
/// returns the spectra and the vehicle's modes; `t_free_s` is the start of the free vibration (the
/// rear wheel's impact), `velocity_tolerance_m_per_s` the runs' IDA atol of the velocities.
VehicleSpectra vehicle_spectra(const std::string& original, const std::string& name, const fs::path& dir,
                               const std::string& folder, double t_free_s,
                               double velocity_tolerance_m_per_s) {
  const double speed = case_number(original, name, "vehicle", "speed_m_per_s");
  const double x0 = case_number(original, name, "vehicle", "front_axle_start_x_m", 0.0);
  const double spacing = case_number(original, name, "track", "sleeper_spacing_m");
  // The track spans the run's travel and 10 m beyond the front axle at both ends.
  const double half_length_m = std::abs(x0) + speed * kVehicleSpectraRecordS + 10.0;
  const double sleepers = std::max(case_number(original, name, "track", "sleeper_count", 100.0),
                                   2.0 * std::ceil(half_length_m / spacing));
  const std::string long_text =
      with_case_values(original, name,
                       {{"simulation.duration_s", kVehicleSpectraRecordS},
                        {"track.sleeper_count", sleepers, true},
                        {"simulation.relative_tolerance", kSpectraRelativeTolerance},
                        {"simulation.displacement_tolerance_m", kSpectraDisplacementToleranceM},
                        {"simulation.velocity_tolerance_m_per_s", velocity_tolerance_m_per_s}});
  const std::string reference_text = without_table(long_text, "defect") + "\n[defect]\nkind = \"none\"\n";
  const std::string reference = folder + "_reference";
  CaseDocument document = CaseDocument::parse_string(original, name);
  CaseTable root = document.root();
  auto contact = root.table("contact");
  const std::string law = contact ? contact->optional_string("law").value_or("linear") : "linear";
  if (law != "linear") {
    spdlog::warn(
        "tram: contact.law = \"{}\": the run minus the run without the defect is then the defect's effect on "
        "a nonlinear model, not its response alone (exact with the linear law)",
        law);
  }
  write_text(dir / (folder + ".toml"), long_text);
  write_text(dir / (reference + ".toml"), reference_text);
  for (const std::string& run : {folder, reference}) {
    spdlog::info("tram: track over {} s for the vehicle's spectra ({})", kVehicleSpectraRecordS, run);
    const pipeline::Case c =
        pipeline::read_case((dir / (run + ".toml")).string(), pipeline::CaseBlocks::vehicle_track);
    const pipeline::TrackRun track = pipeline::run_track(c);
    pipeline::write_track_folder(c, track, "railvib track", track.wall_time_s, dir / run);
  }
  const nlohmann::json summary = nlohmann::json::parse(read_text_file(dir / folder / "summary.json"));
  const auto modes = summary["vehicle_modes_hz"].get<std::vector<double>>();  // bounce, bogie bounce, pitch
  const std::vector<std::string> columns{"time_s", "front_wheel_az_m_per_s2", "carbody_az_m_per_s2"};
  const CsvTable with_defect = read_csv(dir / folder / "vehicle.csv", columns);
  const CsvTable without = read_csv(dir / reference / "vehicle.csv", columns);
  const auto& t = with_defect.column("time_s");
  const auto& t_reference = without.column("time_s");
  if (t.size() != t_reference.size() || t.size() < 2) {
    throw NumericalError(
        fmt::format("tram: the {} s track runs {} and {} wrote {} and {} samples: they must match",
                    kVehicleSpectraRecordS, folder, reference, t.size(), t_reference.size()));
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    RAILVIB_VERIFY(std::abs(t[i] - t_reference[i]) <= 1e-9, "the two track runs share their output times");
  }
  // The spectra need the vehicle alone: the long runs' sleeper forces (some 190 MB each at the
  // 0.1 ms output) are dropped to keep the suite's folder small. `railvib track` on the kept case
  // file (dir/<run>.toml) writes them again.
  for (const std::string& run : {folder, reference}) {
    std::error_code ignored;
    fs::remove(dir / run / "sleeper_forces.csv", ignored);
  }
  const double dt = t[1] - t[0];
  std::vector<double> free, raw;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_free_s) continue;
    raw.push_back(with_defect.column("front_wheel_az_m_per_s2")[i]);
    free.push_back(raw.back() - without.column("front_wheel_az_m_per_s2")[i]);
  }
  if (free.size() < 2) {
    throw NumericalError(fmt::format("tram: the free vibration from {} s holds no record within the {} s run",
                                     t_free_s, kVehicleSpectraRecordS));
  }
  const auto spectrum = [dt](std::vector<double> x, bool hann) {
    double mean = 0.0;
    for (double v : x) mean += v / static_cast<double>(x.size());
    for (double& v : x) v -= mean;
    const std::size_t padded = 8 * x.size();
    return real_fourier_transform(hann ? hann_windowed(x) : blackman_harris_windowed(x), dt, padded);
  };
  VehicleSpectra out;
  out.bounce_hz = modes.front();
  out.pitch_hz = modes.back();
  out.motor_free = spectrum(free, false);
  out.motor_raw = spectrum(raw, false);
  out.carbody = spectrum(with_defect.column("carbody_az_m_per_s2"), true);
  return out;
}

/// A time-history figure of columns of one CSV against time_s, the wheels' instants on the step marked.
FigureSpec time_history_figure(std::string id, std::string title, std::string csv, std::vector<std::string> y,
                               std::vector<std::string> labels, std::string ylabel,
                               const std::vector<double>& defect_times_s) {
  FigureSpec f;
  f.id = std::move(id);
  f.title = std::move(title);
  f.csv = std::move(csv);
  f.x = "time_s";
  f.y = std::move(y);
  f.labels = std::move(labels);
  f.xlabel = "time [s]";
  f.ylabel = std::move(ylabel);
  f.markers_x = defect_times_s;
  f.markers_label = "contact-force peaks (wheels on the step)";
  return f;
}

}  // namespace

CaseReport run_tram_case(const std::string& case_file, const fs::path& suite_dir, bool quick) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "tram";
  report.title =
      "The tram over the rail step: vehicle, sleeper forces and ground velocity, both soil methods";
  report.paper_figure = "Figs. 6-9";
  report.folder = "tram";
  const fs::path dir = suite_dir / report.folder;
  fs::create_directories(dir);
  const std::string name = case_file.empty() ? pipeline::default_case_name() : case_file;
  const std::string original = pipeline::case_text_or_default(case_file);
  // Both soil methods band-limited alike: the FE keeps its loads flat to f_max and rolls them off
  // to 1.25 f_max, the halfspace method's filter at the band limit 1.25 f_max
  // (soil::load_band_limit_hz). The shipped case is so (80 and 100 Hz: flat over the whole
  // 1/3-octave range of the criterion, 4-80 Hz); --quick runs a shorter record at 40 Hz.
  const double fe_fmax_hz = quick ? 40.0 : case_number(original, name, "soil_fe", "fmax_hz", 80.0);
  const double band_hz = 1.25 * fe_fmax_hz;
  std::vector<CaseValue> edits{{"soil_fe.fmax_hz", fe_fmax_hz}, {"halfspace.fmax_hz", band_hz}};
  if (quick) edits.push_back({"simulation.duration_s", 0.45});
  const std::string text = with_case_values(original, name, edits);
  write_text(dir / "case.toml", text);
  const double speed = case_number(text, name, "vehicle", "speed_m_per_s");
  const double wheelbase = case_number(text, name, "vehicle", "wheelbase_m");
  const double sleeper_spacing = case_number(text, name, "track", "sleeper_spacing_m");
  for (const char* method : {"halfspace", "fe"}) {
    spdlog::info("tram: simulate --soil-method {}", method);
    pipeline::SimulateOptions options;
    options.out_dir = dir / method;
    options.soil_method = method;
    (void)pipeline::simulate(pipeline::read_case((dir / "case.toml").string()), options);
  }
  // (1) The two soil methods at 2 m and 8 m: PPV and 1/3-octave levels of each component.
  const Velocities hs = read_velocities(dir / "halfspace" / "soil" / "receivers.csv");
  const Velocities fe = read_velocities(dir / "fe" / "soil" / "receivers.csv");
  const auto bands = metrics::third_octave_bands(kTramFirstBand, quick ? 15 : kTramLastBand);
  std::vector<double> band_centres;
  for (const auto& b : bands)
    band_centres.push_back(std::stod(b.nominal_label));  // computed at the exact centre
  std::vector<std::string> level_header{"band_nominal_hz"};
  std::vector<std::vector<double>> level_columns;
  for (const std::string receiver : {"R2", "R8"}) {
    report.criteria.push_back(ratio_within(fmt::format("{}: vector-sum PPV FE/halfspace", receiver),
                                           vector_peak(fe, receiver) / vector_peak(hs, receiver),
                                           kTramPpvTolerance));
    for (const char axis : {'z', 'y'}) {
      const std::string key = fmt::format("{}_v{}_m_per_s", receiver, axis);
      const auto& a = fe.table.column(key);
      const auto& b = hs.table.column(key);
      report.criteria.push_back(ratio_within(fmt::format("{}: PPV v_{} FE/halfspace", receiver, axis),
                                             metrics::peak_value(a) / metrics::peak_value(b),
                                             kTramPpvTolerance));
      const auto la = band_levels_db(a, fe.dt_s, bands);
      const auto lb = band_levels_db(b, hs.dt_s, bands);
      const double strongest = *std::max_element(lb.begin(), lb.end());
      double worst = 0.0, worst_all = 0.0;
      for (std::size_t k = 0; k < bands.size(); ++k) {
        const double d = std::abs(la[k] - lb[k]);
        worst_all = std::max(worst_all, d);
        if (lb[k] >= strongest - kTramSignificantBandDb) worst = std::max(worst, d);
      }
      report.criteria.push_back(at_most(
          fmt::format(
              "{}: largest |ΔL| of v_{} over the 1/3-octave bands {}-{} Hz within {} dB of the strongest "
              "(every band: {:.1f} dB)",
              receiver, axis, bands.front().nominal_label, bands.back().nominal_label, kTramSignificantBandDb,
              worst_all),
          worst, kTramBandToleranceDb, "dB"));
      level_header.push_back(fmt::format("{}_v{}_fe_db", receiver, axis));
      level_header.push_back(fmt::format("{}_v{}_halfspace_db", receiver, axis));
      level_columns.push_back(la);
      level_columns.push_back(lb);
    }
  }
  // (2) The wheels on the defect: the instants of the contact-force peaks of the two axles are
  // the wheelbase over the speed apart (within two output steps).
  const CsvTable vehicle = read_csv(dir / "halfspace" / "track" / "vehicle.csv",
                                    {"time_s", "front_contact_force_n", "rear_contact_force_n"});
  const double t_front = time_of_peak(vehicle, "front_contact_force_n");
  const double t_rear = time_of_peak(vehicle, "rear_contact_force_n");
  const double step = vehicle.column("time_s")[1] - vehicle.column("time_s")[0];
  report.criteria.push_back(at_most(
      fmt::format(
          "|(t_rear - t_front) - L/V| of the contact-force peaks ({:.4f} s - {:.4f} s; L/V = {:.4f} s)",
          t_rear, t_front, wheelbase / speed),
      std::abs((t_rear - t_front) - wheelbase / speed), 2.0 * step, "s"));
  // (3) The vehicle's spectra (Fig. 7). The motor is fixed to the unsprung front wheel, which
  // follows the rail: the carbody's bounce reaches it only through the track's compliance (the
  // contact force swings by some 70 N), about 1e-5 m/s² against the pitch's 1e-2. It shows in the
  // motor's free vibration after the defect (free_vibration_spectra). The carbody's spectrum
  // (Hann over the whole record) shows the bounce for comparison.
  const VehicleSpectra spectra =
      vehicle_spectra(original, name, dir, "track_long", t_rear, kSpectraVelocityToleranceMPerS);
  const double bounce = spectra.bounce_hz, pitch = spectra.pitch_hz;
  const SpectralPeak motor_pitch = spectral_peak(spectra.motor_free, 0.7 * pitch, 1.3 * pitch);
  const SpectralPeak motor_bounce = spectral_peak(spectra.motor_free, 0.5 * bounce, 1.5 * bounce);
  const SpectralPeak body_bounce = spectral_peak(spectra.carbody, 0.5 * bounce, 1.5 * bounce);
  const std::string motor_window = fmt::format("free vibration from {:.3f} s to {:.1f} s, Blackman-Harris",
                                               t_rear, kVehicleSpectraRecordS);
  report.criteria.push_back(ratio_within(
      fmt::format("motor acceleration ({}): spectral peak near the pitch mode ({:.2f} Hz) / {:.2f} Hz "
                  "(standing {:.1f}x above the interval's ends)",
                  motor_window, motor_pitch.frequency_hz, pitch, motor_pitch.prominence),
      motor_pitch.frequency_hz / pitch, kModeFrequencyTolerance));
  report.criteria.push_back(ratio_within(
      fmt::format("motor acceleration ({}): spectral peak near the bounce mode ({:.2f} Hz) / {:.2f} Hz "
                  "(standing {:.1f}x above the interval's ends)",
                  motor_window, motor_bounce.frequency_hz, bounce, motor_bounce.prominence),
      motor_bounce.frequency_hz / bounce, kModeFrequencyTolerance));
  report.criteria.push_back(ratio_within(
      fmt::format(
          "carbody acceleration (Hann over {:.1f} s): spectral peak near the bounce mode ({:.2f} Hz) / "
          "{:.2f} Hz (standing {:.1f}x above the interval's ends)",
          kVehicleSpectraRecordS, body_bounce.frequency_hz, bounce, body_bounce.prominence),
      body_bounce.frequency_hz / bounce, kModeFrequencyTolerance));
  // Control: with the carbody's mass doubled the bounce falls by √2, and the motor's peak must
  // follow it (a window artefact or a mode of the track would stay put): within 10 % of the new
  // bounce, which lies 29 % below the nominal one. Its runs use a looser velocity atol
  // (kControlSpectraVelocityToleranceMPerS): at 1e-7 m/s its runs take 20-30 times as long.
  const double carbody_mass = case_number(original, name, "vehicle", "carbody_mass_kg");
  const VehicleSpectra heavy =
      vehicle_spectra(with_case_values(original, name, {{"vehicle.carbody_mass_kg", 2.0 * carbody_mass}}),
                      name, dir, "track_long_heavy_carbody", t_rear, kControlSpectraVelocityToleranceMPerS);
  const SpectralPeak heavy_bounce =
      spectral_peak(heavy.motor_free, 0.5 * heavy.bounce_hz, 1.5 * heavy.bounce_hz);
  report.criteria.push_back(ratio_within(
      fmt::format("control, carbody mass doubled (velocity atol {:g} m/s): the motor's peak near the bounce "
                  "({:.2f} Hz) follows the new bounce {:.2f} Hz (the nominal bounce is {:.2f} Hz)",
                  kControlSpectraVelocityToleranceMPerS, heavy_bounce.frequency_hz, heavy.bounce_hz, bounce),
      heavy_bounce.frequency_hz / heavy.bounce_hz, kModeFrequencyTolerance));
  std::vector<double> f_motor, a_motor_free, a_motor_raw, f_body, a_body;
  for (std::size_t k = 0; k < spectra.motor_free.frequency_hz.size(); ++k) {
    if (spectra.motor_free.frequency_hz[k] > kVehicleSpectraFmaxHz) break;
    f_motor.push_back(spectra.motor_free.frequency_hz[k]);
    a_motor_free.push_back(std::abs(spectra.motor_free.value[k]));
    a_motor_raw.push_back(std::abs(spectra.motor_raw.value[k]));
  }
  for (std::size_t k = 0; k < spectra.carbody.frequency_hz.size(); ++k) {
    if (spectra.carbody.frequency_hz[k] > kVehicleSpectraFmaxHz) break;
    f_body.push_back(spectra.carbody.frequency_hz[k]);
    a_body.push_back(std::abs(spectra.carbody.value[k]));
  }
  // Outputs for the figures.
  StagedOutput out(dir);
  std::vector<const std::vector<double>*> columns{&band_centres};
  for (const auto& c : level_columns) columns.push_back(&c);
  out.add("third_octave_comparison.csv", [&](std::ostream& o) { write_csv(o, level_header, columns); });
  out.add("motor_spectrum.csv", [&](std::ostream& o) {
    write_csv(
        o, {"frequency_hz", "motor_free_vibration_amplitude_m_per_s", "motor_same_window_amplitude_m_per_s"},
        {&f_motor, &a_motor_free, &a_motor_raw});
  });
  out.add("carbody_spectrum.csv", [&](std::ostream& o) {
    write_csv(o, {"frequency_hz", "carbody_acceleration_amplitude_m_per_s"}, {&f_body, &a_body});
  });
  // Both methods' velocities on one time base (the halfspace record's samples).
  std::vector<std::string> vh{"time_s"};
  std::vector<std::vector<double>> vc;
  const std::size_t n = std::min(hs.time_s.size(), fe.time_s.size());
  for (const std::string key : {"R2_vz_m_per_s", "R2_vy_m_per_s", "R8_vz_m_per_s", "R8_vy_m_per_s"}) {
    for (const auto* source : {&fe, &hs}) {
      std::vector<double> c = source->table.column(key);
      c.resize(n);
      vc.push_back(c);
      vh.push_back(key.substr(0, key.size() - 8) + (source == &fe ? "_fe_m_per_s" : "_halfspace_m_per_s"));
    }
  }
  std::vector<double> t(hs.time_s.begin(), hs.time_s.begin() + static_cast<std::ptrdiff_t>(n));
  std::vector<const std::vector<double>*> vcols{&t};
  for (const auto& c : vc) vcols.push_back(&c);
  out.add("ground_velocity.csv", [&](std::ostream& o) { write_csv(o, vh, vcols); });
  out.commit();
  const std::vector<double> defects{t_front, t_rear};
  for (const std::string receiver : {"R2", "R8"}) {
    for (const char axis : {'z', 'y'}) {
      report.figures.push_back(time_history_figure(
          fmt::format("tram_{}_v{}", receiver, axis),
          fmt::format("Ground velocity v_{} at {} ({} m from the track), both soil methods", axis, receiver,
                      receiver.substr(1)),
          "tram/ground_velocity.csv",
          {fmt::format("{}_v{}_fe_m_per_s", receiver, axis),
           fmt::format("{}_v{}_halfspace_m_per_s", receiver, axis)},
          {"3D FE", "layered halfspace"}, "velocity [m/s]", defects));
      FigureSpec b;
      b.id = fmt::format("tram_{}_v{}_third_octave", receiver, axis);
      b.title =
          fmt::format("1/3-octave levels of v_{} at {} (dB re 1e-9 m/s, over the record)", axis, receiver);
      b.csv = "tram/third_octave_comparison.csv";
      b.x = "band_nominal_hz";
      b.y = {fmt::format("{}_v{}_fe_db", receiver, axis), fmt::format("{}_v{}_halfspace_db", receiver, axis)};
      b.labels = {"3D FE", "layered halfspace"};
      b.xlabel = "1/3-octave band (nominal centre) [Hz]";
      b.ylabel = "L_v [dB re 1e-9 m/s]";
      b.xscale = "log";
      b.kind = "bar";
      report.figures.push_back(b);
    }
  }
  // Fig. 6 and 7 of the paper: the sleeper forces near the step and the motor acceleration, from
  // the vehicle–track stage (the same for both soil methods).
  report.figures.push_back(time_history_figure(
      "tram_sleeper_forces", "Forces of the five sleepers nearest the step on the soil (s050 under the step)",
      "tram/halfspace/track/sleeper_forces.csv", {"s048_n", "s049_n", "s050_n", "s051_n", "s052_n"},
      {"s048", "s049", "s050", "s051", "s052"}, "sleeper force on the soil [N]", defects));
  report.figures.push_back(
      time_history_figure("tram_motor_acceleration", "Motor (front wheel) vertical acceleration",
                          "tram/halfspace/track/vehicle.csv", {"front_wheel_az_m_per_s2"}, {"motor"},
                          "acceleration [m/s²]", defects));
  FigureSpec m;
  m.id = "tram_motor_spectrum";
  m.title = fmt::format(
      "Motor (front wheel) acceleration after the defect ({:.3f}-{:.0f} s, Blackman-Harris; sleeper passing "
      "V/d "
      "= {:.1f} Hz)",
      t_rear, kVehicleSpectraRecordS, speed / sleeper_spacing);
  m.csv = "tram/motor_spectrum.csv";
  m.x = "frequency_hz";
  m.y = {"motor_free_vibration_amplitude_m_per_s", "motor_same_window_amplitude_m_per_s"};
  m.labels = {"response to the defect (run minus run without it)", "the run itself"};
  m.xlabel = "frequency [Hz]";
  m.ylabel = "|A(f)| [m/s]";
  m.xscale = "log";
  m.yscale = "log";
  m.markers_x = {bounce, pitch};
  m.markers_label = "vehicle modes (bounce, pitch)";
  report.figures.push_back(m);
  FigureSpec c = m;
  c.id = "tram_carbody_spectrum";
  c.title = fmt::format("Carbody acceleration spectrum, Hann window over {:.0f} s", kVehicleSpectraRecordS);
  c.csv = "tram/carbody_spectrum.csv";
  c.y = {"carbody_acceleration_amplitude_m_per_s"};
  c.labels = {"|A(f)|"};
  report.figures.push_back(c);
  report.summary = fmt::format(
      "{}: `railvib simulate` with both soil methods, band-limited alike (the FE resolves {} Hz, the "
      "halfspace band limit is {} Hz: both flat to {} Hz and rolled off by the same raised cosine). PPV of "
      "each component and of the vector sum within {:.0f} %, 1/3-octave levels within {} dB in every band "
      "within {} dB of the strongest (bands below carry less than 1e-4 of the energy; their largest "
      "difference is given in each criterion's name). The wheels reach the step {:.4f} s apart "
      "(contact-force peaks), the wheelbase over the speed is {:.4f} s. The motor is fixed to the unsprung "
      "front wheel, which follows the rail: its free vibration after the defect (a {:.0f} s run minus the "
      "same "
      "run without the defect, Blackman-Harris window) shows the pitch at {:.2f} Hz and the bounce at {:.2f} "
      "Hz, "
      "which reaches the wheel only through the track's compliance, some 1e-3 of the pitch's amplitude "
      "({:.1e} against {:.1e} m/s); the carbody shows the bounce at {:.2f} Hz.",
      name, fe_fmax_hz, band_hz, fe_fmax_hz, 100 * kTramPpvTolerance, kTramBandToleranceDb,
      kTramSignificantBandDb, t_rear - t_front, wheelbase / speed, kVehicleSpectraRecordS,
      motor_pitch.frequency_hz, motor_bounce.frequency_hz, motor_bounce.amplitude, motor_pitch.amplitude,
      body_bounce.frequency_hz);
  report.wall_time_s = seconds_since(start);
  return report;
}

// ---------------------------------------------------------------------------------------------
// The calibration round trip

/// The damping ratio of the calibration case's soil (every layer) [-].
constexpr double kCalibrationSoilDamping = 0.03;

CaseReport run_calibration_case(const fs::path& suite_dir) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "calibration";
  report.title = "Calibration round trip: SYNTHETIC measurements of known parameters fitted back";
  report.folder = "calibration";
  const fs::path dir = suite_dir / report.folder;
  fs::create_directories(dir);
  const std::string name = pipeline::default_case_name();
  const std::string truth = pipeline::default_case_text();
  // Track: receptance with 2 % / 2° noise (seed 1), the start 50 % off in every parameter.
  pipeline::SynthesizeOptions synth;
  synth.what = "track";
  synth.out_dir = (dir / "track" / "data").string();
  fs::create_directories(dir / "track");
  (void)pipeline::synthesize(synth);
  const char* track_keys[] = {"railpad_stiffness_n_per_m", "railpad_damping_n_s_per_m",
                              "ballast_stiffness_n_per_m", "ballast_damping_n_s_per_m"};
  std::vector<CaseValue> off;
  for (const char* k : track_keys)
    off.push_back({fmt::format("track.{}", k), 1.5 * case_number(truth, name, "track", k)});
  write_text(dir / "track" / "start.toml", with_case_values(truth, name, off));
  pipeline::CalibrateTrackOptions track;
  track.case_file = (dir / "track" / "start.toml").string();
  track.receptance_file = (dir / "track" / "data" / "receptance.csv").string();
  track.out_file = (dir / "track" / "calibrated.toml").string();
  (void)pipeline::calibrate_track(track);
  const std::string track_cal = read_text_file(dir / "track" / "calibrated.toml");
  for (const char* k : track_keys) {
    const bool damping = std::string(k).find("damping") != std::string::npos;
    report.criteria.push_back(ratio_within(
        fmt::format("track: fitted/true {} (from 50 % off)", k),
        case_number(track_cal, "calibrated.toml", "track", k) / case_number(truth, name, "track", k),
        damping ? 0.10 : 0.03));
  }
  // Soil: the shipped site with β = 0.03 in every layer (a soil at small strain: under the
  // shipped 0.0003 the falling-weight band does not converge below the record's, and the fit takes
  // minutes); broadband PPV of the independent reference at 7 distances with 5 % noise (seed 1);
  // the start 30 % thicker and 40 % stiffer top layer and a 30 % softer halfspace.
  fs::create_directories(dir / "soil");
  CaseDocument document = CaseDocument::parse_string(truth, name);
  CaseTable root = document.root();
  const auto layers = read_soil_layers(root);
  std::vector<CaseValue> damped;
  for (std::size_t l = 0; l < layers.size(); ++l)
    damped.push_back({fmt::format("soil.layers[{}].damping_ratio", l), kCalibrationSoilDamping});
  const std::string soil_truth = with_case_values(truth, name, damped);
  write_text(dir / "soil" / "truth_case.toml", soil_truth);
  synth.what = "soil";
  synth.case_file = (dir / "soil" / "truth_case.toml").string();
  synth.out_dir = (dir / "soil" / "data").string();
  (void)pipeline::synthesize(synth);
  write_text(dir / "soil" / "start.toml",
             with_case_values(soil_truth, name,
                              {{"soil.layers[0].thickness_m", 1.3 * layers[0].thickness_m},
                               {"soil.layers[0].youngs_modulus_pa", 1.4 * layers[0].youngs_modulus_pa},
                               {"soil.layers[1].youngs_modulus_pa", 0.7 * layers[1].youngs_modulus_pa}}));
  pipeline::CalibrateSoilOptions soil;
  soil.case_file = (dir / "soil" / "start.toml").string();
  soil.ppv_file = (dir / "soil" / "data" / "ppv.csv").string();
  soil.force_file = (dir / "soil" / "data" / "force.csv").string();
  soil.out_file = (dir / "soil" / "calibrated.toml").string();
  (void)pipeline::calibrate_soil(soil);
  CaseDocument calibrated =
      CaseDocument::parse_string(read_text_file(dir / "soil" / "calibrated.toml"), "calibrated.toml");
  CaseTable calibrated_root = calibrated.root();
  const auto fitted = read_soil_layers(calibrated_root);
  report.criteria.push_back(ratio_within("soil: fitted/true top-layer modulus",
                                         fitted[0].youngs_modulus_pa / layers[0].youngs_modulus_pa, 0.05));
  report.criteria.push_back(ratio_within("soil: fitted/true top-layer thickness",
                                         fitted[0].thickness_m / layers[0].thickness_m, 0.10));
  report.criteria.push_back(ratio_within("soil: fitted/true halfspace modulus",
                                         fitted[1].youngs_modulus_pa / layers[1].youngs_modulus_pa, 0.10));
  report.summary =
      "`railvib synthesize` makes SYNTHETIC measurements of the shipped case (track receptance with 2 % "
      "magnitude and 2 degree phase noise; falling-weight PPV of the independent broadband reference, the "
      "shipped soil with damping ratio 0.03, 5 % noise; seed 1); `railvib calibrate` fits them from a start "
      "50 % off (track) and 30-40 % off (soil; the model's band converged). Bounds: stiffness 3 %, damping "
      "10 %, top-layer modulus 5 %, thickness and halfspace modulus 10 %. The fits' records (fit.json) hold "
      "the standard deviations and the soil model's band; the coverage of the soil fit over noise draws is "
      "in "
      "docs/theory.md.";
  report.wall_time_s = seconds_since(start);
  return report;
}

// ---------------------------------------------------------------------------------------------
// The domain-size study as a case of the suite

CaseReport run_domain_size_case(const std::string& case_file, const fs::path& suite_dir, bool quick) {
  const auto start = std::chrono::steady_clock::now();
  CaseReport report;
  report.name = "domain-size";
  report.title =
      "Domain size of the FE/IE model against the halfspace (axisymmetric; frequency and time domain)";
  report.paper_figure = "Fig. 4";
  report.folder = "domain_size";
  const auto spec = domain_size_spec(case_file, quick);
  const auto study =
      run_domain_size_study(spec, [](const std::string& line) { spdlog::info("domain-size: {}", line); });
  write_domain_size_study(study, suite_dir / report.folder);
  print_domain_size_tables(spec, study);
  const auto verdict = judge_domain_size_study(study);
  report.criteria.push_back(
      at_most(fmt::format("frequency domain, T_d >= 3 lambda_R: worst |u_z| error of the best border ({})",
                          border_name(verdict.best_border)),
              verdict.best_border_worst_error, kFrequencyTolerance));
  if (!study.time.empty()) {  // a [domain_size] block may switch the time domain off
    const double dashpots_from =
        verdict.time_passes_from.empty() ? std::nan("") : verdict.time_passes_from.front();
    report.criteria.push_back(at_most(
        "time domain, the paper's border (dashpots): smallest T_d / lambda_R from which every larger domain "
        "passes",
        std::isnan(dashpots_from) ? std::numeric_limits<double>::infinity() : dashpots_from, 2.0));
  }
  const double far = spec.receivers_m.back();
  FigureSpec f;
  f.id = "domain_size_frequency";
  f.title = fmt::format(
      "Frequency domain: worst |u_z| error at {:g} m against the domain size (the paper's Fig. 4)", far);
  f.csv = "domain_size/table_frequency.csv";
  f.x = "domain_size_rayleigh_wavelengths";
  for (const auto b : spec.frequency_borders) {
    f.y.push_back(fmt::format("worst_error_{}_{:g}m", border_name(b), far));
    f.labels.push_back(border_name(b));
  }
  f.xlabel = "domain size T_d / lambda_R";
  f.ylabel = "worst | |u_FE| / |u_ref| - 1 |";
  f.yscale = "log";
  f.kind = "scatter";
  f.hlines = {{kFrequencyTolerance, "5 % criterion"}};
  report.figures.push_back(f);
  if (!study.time.empty()) {
    FigureSpec t;
    t.id = "domain_size_time";
    t.title = fmt::format(
        "Time domain, dashpots: correlation and peak ratio at {:g} m against the domain size", far);
    t.csv = "domain_size/table_time_dashpots.csv";
    t.x = "domain_size_rayleigh_wavelengths";
    t.y = {fmt::format("correlation_{:g}m", far), fmt::format("peak_ratio_{:g}m", far)};
    t.labels = {"correlation", "peak ratio"};
    t.xlabel = "domain size T_d / lambda_R";
    t.ylabel = "ratio";
    t.kind = "scatter";
    t.hlines = {{kMinimumCorrelation, "correlation criterion"}};
    report.figures.push_back(t);
  }
  report.summary = verdict.conclusion;
  report.wall_time_s = seconds_since(start);
  return report;
}

const std::vector<std::string>& validation_case_names() {
  static const std::vector<std::string> names{
      "lamb", "fe-halfspace", "domain-size", "lysmer-absorption", "falling-weight", "tram", "calibration"};
  return names;
}

int run_validation_suite(const SuiteOptions& args) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(args.out_dir);
  ensure_output_folder(dir);
  const auto progress = [](const std::string& line) { spdlog::info("{}", line); };
  const std::vector<std::pair<std::string, std::function<CaseReport()>>> cases{
      {"lamb", [&] { return run_lamb_case(dir, args.quick, progress); }},
      {"fe-halfspace", [&] { return run_fe_halfspace_case(dir, args.quick, progress); }},
      {"domain-size", [&] { return run_domain_size_case(args.case_file, dir, args.quick); }},
      {"lysmer-absorption", [&] { return run_lysmer_absorption_case(dir, args.quick); }},
      {"falling-weight", [&] { return run_falling_weight_case(dir, args.quick, progress); }},
      {"tram", [&] { return run_tram_case(args.case_file, dir, args.quick); }},
      {"calibration", [&] { return run_calibration_case(dir); }}};
  std::vector<CaseReport> reports;
  for (const auto& [name, run] : cases) {
    if (!args.case_name.empty() && args.case_name != name) continue;
    spdlog::info("validation case {}{}", name, args.quick ? " (quick)" : "");
    const auto case_start = std::chrono::steady_clock::now();
    CaseReport r;
    try {
      r = run();
    } catch (const InvalidInput&) {
      throw;  // bad input (a case file, a folder): the user's to fix, not a validation result
    } catch (const std::exception& e) {
      // A numerical failure of one case is its result; the other cases still run.
      r.name = name;
      r.title = name;
      r.summary = fmt::format("the case did not run to completion: {}", e.what());
      r.criteria.push_back(at_least("ran to completion", 0.0, 1.0));
      r.wall_time_s = seconds_since(case_start);
      spdlog::error("validation case {}: {}", name, e.what());
    }
    spdlog::info("validation case {}: {} ({:.1f} s)", name, r.passed() ? "passed" : "FAILED", r.wall_time_s);
    for (const auto& c : r.criteria) {
      spdlog::info("  {} {} = {:.4g} ({} {:.4g} {})", c.passed ? "pass" : "FAIL", c.name, c.value,
                   c.comparison, c.limit, c.unit);
    }
    reports.push_back(std::move(r));
  }
  SuiteInfo info;
  info.version = pipeline::program_version();
  info.git_revision = pipeline::git_revision();
  info.quick = args.quick;
  info.wall_time_s = seconds_since(start);
  write_validation_json(reports, info, dir);
  std::size_t passed = 0;
  std::printf("%-20s %-10s %-8s %s\n", "case", "figure", "result", "wall time");
  for (const auto& r : reports) {
    passed += r.passed() ? 1 : 0;
    std::printf("%-20s %-10s %-8s %.1f s\n", r.name.c_str(), r.paper_figure.c_str(),
                r.passed() ? "passed" : "FAILED", r.wall_time_s);
  }
  std::printf("%zu of %zu validation cases passed (%.0f s); validation.json in %s\n", passed, reports.size(),
              info.wall_time_s, args.out_dir.c_str());
  return passed == reports.size() ? 0 : 1;
}

}  // namespace railvib::validation
