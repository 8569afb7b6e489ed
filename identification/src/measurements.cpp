// Readers of measured data (see measurements.hpp for the contracts and the conversions).
#include "railvib/identification/measurements.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <string_view>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/identification/uff58.hpp"

namespace railvib::identification {

namespace {

/// Fewest points of a measured receptance (a resonance needs a few points either side).
constexpr std::size_t kMinReceptancePoints = 5;
/// Fewest rows of a PPV measurement (an attenuation law has two parameters).
constexpr std::size_t kMinPpvRows = 3;
/// Fewest samples of a force history (one step).
constexpr std::size_t kMinForceSamples = 2;
/// Largest relative deviation of a time step from the mean step of a force history.
constexpr double kMaxStepDeviation = 1e-4;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// --- Receptance validation, shared by the CSV and the UFF reader ------------------------------

/// How the messages of one reader name a point and its quantities.
struct PointLocator {
  std::string whole;                              ///< the file (and record), for file-level rules
  std::function<std::string(std::size_t)> at;     ///< "file:line" or "file: record ..., point i"
  std::function<std::string(std::size_t)> where;  ///< short form for "after ... (where)"
  std::string frequency_name;                     ///< e.g. "frequency_hz" or "frequency"
  std::string value_name;                         ///< e.g. "receptance" or "ordinate"
};

void validate_frequencies(const std::vector<double>& f, const PointLocator& locate) {
  if (f.size() < kMinReceptancePoints) {
    throw InvalidInput(fmt::format("{}: {} points: a measured receptance needs at least {}", locate.whole,
                                   f.size(), kMinReceptancePoints));
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(f[i])) {
      throw InvalidInput(
          fmt::format("{}: {} = {}: must be finite", locate.at(i), locate.frequency_name, f[i]));
    }
    if (!(f[i] > 0.0)) {
      throw InvalidInput(
          fmt::format("{}: {} = {} Hz: must be > 0 Hz", locate.at(i), locate.frequency_name, f[i]));
    }
    if (i > 0 && !(f[i] > f[i - 1])) {
      throw InvalidInput(
          fmt::format("{}: {} = {} Hz after {} Hz ({}): frequencies must be strictly increasing",
                      locate.at(i), locate.frequency_name, f[i], f[i - 1], locate.where(i - 1)));
    }
  }
}

void validate_values(const std::vector<std::complex<double>>& values, const PointLocator& locate) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i].real()) || !std::isfinite(values[i].imag())) {
      throw InvalidInput(fmt::format("{}: {} = ({}, {}): must be finite", locate.at(i), locate.value_name,
                                     values[i].real(), values[i].imag()));
    }
  }
}

// --- UFF units -------------------------------------------------------------------------------

const char* data_type_name(int type) {
  switch (type) {
    case 0:
      return "unknown";
    case 1:
      return "general";
    case 2:
      return "stress";
    case 3:
      return "strain";
    case 5:
      return "temperature";
    case 6:
      return "heat flux";
    case 8:
      return "displacement";
    case 9:
      return "reaction force";
    case 11:
      return "velocity";
    case 12:
      return "acceleration";
    case 13:
      return "excitation force";
    case 15:
      return "pressure";
    case 16:
      return "mass";
    case 17:
      return "time";
    case 18:
      return "frequency";
    case 19:
      return "rpm";
    case 20:
      return "order";
    default:
      return "not a specific data type of dataset 58";
  }
}

const char* function_type_name(int type) {
  static constexpr std::array<const char*, 28> kNames = {"general or unknown",
                                                         "time response",
                                                         "auto spectrum",
                                                         "cross spectrum",
                                                         "frequency response function",
                                                         "transmissibility",
                                                         "coherence",
                                                         "auto correlation",
                                                         "cross correlation",
                                                         "power spectral density",
                                                         "energy spectral density",
                                                         "probability density function",
                                                         "spectrum",
                                                         "cumulative frequency distribution",
                                                         "peaks valley",
                                                         "stress/cycles",
                                                         "strain/cycles",
                                                         "orbit",
                                                         "mode indicator function",
                                                         "force pattern",
                                                         "partial power",
                                                         "partial coherence",
                                                         "eigenvalue",
                                                         "eigenvector",
                                                         "shock response spectrum",
                                                         "finite impulse response filter",
                                                         "multiple coherence",
                                                         "order function"};
  if (type < 0 || type >= static_cast<int>(kNames.size())) return "not a function type of dataset 58";
  return kNames[static_cast<std::size_t>(type)];
}

/// Units labels that mean "not given": the SI unit is assumed.
bool is_unset(std::string_view label) {
  const std::string l = lower(trim(label));
  return l.empty() || l == "none";
}

/// The accepted SI spellings of the unit of each quantity (compared without case).
const std::vector<std::string>& si_spellings(int data_type) {
  static const std::vector<std::string> kDisplacement = {"m", "meter", "meters", "metre", "metres"};
  static const std::vector<std::string> kVelocity = {"m/s",    "m/sec", "m*s^-1", "m s^-1",
                                                     "m.s^-1", "m s-1", "m.s-1",  "m*s-1"};
  static const std::vector<std::string> kAcceleration = {"m/s2",    "m/s^2",  "m/s**2", "m/sec2",
                                                         "m/sec^2", "m*s^-2", "m s^-2", "m.s^-2",
                                                         "m s-2",   "m.s-2",  "m*s-2"};
  static const std::vector<std::string> kForce = {"n", "newton", "newtons"};
  static const std::vector<std::string> kFrequency = {"hz", "1/s"};
  static const std::vector<std::string> kNone;
  switch (data_type) {
    case uff58::kDataDisplacement:
      return kDisplacement;
    case uff58::kDataVelocity:
      return kVelocity;
    case uff58::kDataAcceleration:
      return kAcceleration;
    case uff58::kDataExcitationForce:
      return kForce;
    case uff58::kDataFrequency:
      return kFrequency;
    default:
      return kNone;
  }
}

bool matches(std::string_view label, const std::vector<std::string>& spellings) {
  const std::string l = lower(trim(label));
  return std::find(spellings.begin(), spellings.end(), l) != spellings.end();
}

/// A units label of the numerator that is either its own unit or the FRF's quotient unit,
/// e.g. "m/s2", "m/s2/N" or "(m/s^2)/N".
bool numerator_units_ok(std::string_view label, int data_type) {
  if (is_unset(label)) return true;
  const auto& spellings = si_spellings(data_type);
  if (matches(label, spellings)) return true;
  const std::string l = lower(trim(label));
  for (const auto& s : spellings) {
    if (l == s + "/n" || l == "(" + s + ")/n") return true;
  }
  return false;
}

std::string accepted_list(int data_type) {
  std::string list;
  for (const auto& s : si_spellings(data_type)) list += s + ", ";
  return list + "NONE or blank";
}

}  // namespace

MeasuredReceptance read_receptance_csv(const std::filesystem::path& path) {
  const CsvTable table = read_csv(path, {"frequency_hz", "receptance_re_m_per_n", "receptance_im_m_per_n"});
  const auto& f = table.column("frequency_hz");
  const auto& re = table.column("receptance_re_m_per_n");
  const auto& im = table.column("receptance_im_m_per_n");
  MeasuredReceptance m;
  m.source = table.source;
  m.frequency_hz = f;
  m.receptance_m_per_n.reserve(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) m.receptance_m_per_n.emplace_back(re[i], im[i]);
  const PointLocator locate{table.source,
                            [&](std::size_t i) { return fmt::format("{}:{}", table.source, table.lines[i]); },
                            [&](std::size_t i) { return fmt::format("line {}", table.lines[i]); },
                            "frequency_hz", "receptance_m_per_n"};
  validate_frequencies(m.frequency_hz, locate);
  validate_values(m.receptance_m_per_n, locate);
  return m;
}

MeasuredReceptance read_receptance_uff(const std::filesystem::path& path, int record) {
  const std::string file = path.string();
  const std::vector<Uff58Record> records = read_uff58(path);
  std::size_t index = 0;
  if (record == -1) {
    std::vector<std::size_t> frfs;
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (records[i].function_type == uff58::kFunctionFrequencyResponse) frfs.push_back(i);
    }
    if (frfs.size() != 1) {
      std::string list;
      for (const auto i : frfs)
        list += fmt::format("{}#{} (id1 '{}')", list.empty() ? "" : ", ", i, records[i].id1);
      throw InvalidInput(fmt::format(
          "{}: {} frequency response functions (function type 4) among its {} dataset-58 records{}{}: the "
          "receptance is read from exactly one; give the record index",
          file, frfs.size(), records.size(), frfs.empty() ? "" : ": ", list));
    }
    index = frfs.front();
  } else {
    if (record < 0 || static_cast<std::size_t>(record) >= records.size()) {
      throw InvalidInput(
          fmt::format("{}: record index {}: the file has {} dataset-58 records; the index must be "
                      "-1 (the only FRF) or in [0, {})",
                      file, record, records.size(), records.size()));
    }
    index = static_cast<std::size_t>(record);
  }
  const Uff58Record& r = records[index];
  const std::string label =
      fmt::format("{}: dataset-58 record #{} (line {}, id1 '{}')", file, index, r.line, r.id1);

  if (r.function_type != uff58::kFunctionFrequencyResponse) {
    throw InvalidInput(
        fmt::format("{}: function type {} ({}): a receptance is read from a frequency response "
                    "function (function type 4)",
                    label, r.function_type, function_type_name(r.function_type)));
  }
  const int abscissa_type = r.abscissa_axis.specific_data_type;
  if (abscissa_type != uff58::kDataFrequency) {
    throw InvalidInput(fmt::format("{}: abscissa specific data type {} ({}): must be 18 (frequency, Hz)",
                                   label, abscissa_type, data_type_name(abscissa_type)));
  }
  const int denominator_type = r.denominator_axis.specific_data_type;
  if (denominator_type != uff58::kDataExcitationForce) {
    throw InvalidInput(
        fmt::format("{}: ordinate denominator specific data type {} ({}): must be 13 (excitation "
                    "force, N): the FRF must be a response per unit force",
                    label, denominator_type, data_type_name(denominator_type)));
  }
  const int numerator_type = r.numerator_axis.specific_data_type;
  if (numerator_type != uff58::kDataDisplacement && numerator_type != uff58::kDataVelocity &&
      numerator_type != uff58::kDataAcceleration) {
    throw InvalidInput(
        fmt::format("{}: ordinate numerator specific data type {} ({}): must be 8 (displacement: "
                    "receptance), 11 (velocity: mobility) or 12 (acceleration: accelerance)",
                    label, numerator_type, data_type_name(numerator_type)));
  }
  const auto units_error = [&](const char* axis, const std::string& units, const char* quantity, int type,
                               const char* si) {
    return InvalidInput(
        fmt::format("{}: {} units label '{}': not an SI {} unit (accepted: {}); railvib assumes SI "
                    "units and does not convert them: export the FRF in {}",
                    label, axis, units, quantity, accepted_list(type), si));
  };
  if (!is_unset(r.abscissa_axis.units_label) && !matches(r.abscissa_axis.units_label, si_spellings(18))) {
    throw units_error("abscissa", r.abscissa_axis.units_label, "frequency", 18, "Hz");
  }
  if (!is_unset(r.denominator_axis.units_label) &&
      !matches(r.denominator_axis.units_label, si_spellings(13))) {
    throw units_error("ordinate denominator", r.denominator_axis.units_label, "force", 13, "N");
  }
  if (!numerator_units_ok(r.numerator_axis.units_label, numerator_type)) {
    const char* quantity = numerator_type == uff58::kDataDisplacement ? "displacement"
                           : numerator_type == uff58::kDataVelocity   ? "velocity"
                                                                      : "acceleration";
    const char* si = numerator_type == uff58::kDataDisplacement ? "m per N"
                     : numerator_type == uff58::kDataVelocity   ? "m/s per N"
                                                                : "m/s^2 per N";
    throw units_error("ordinate numerator", r.numerator_axis.units_label, quantity, numerator_type, si);
  }

  const PointLocator locate{
      fmt::format("{}", label), [&](std::size_t i) { return fmt::format("{}, point {}", label, i); },
      [&](std::size_t i) { return fmt::format("point {}", i); }, "frequency", "ordinate"};
  validate_frequencies(r.abscissa, locate);
  validate_values(r.ordinate, locate);

  MeasuredReceptance m;
  m.source = fmt::format("{} (dataset-58 record #{}, id1 '{}')", file, index, r.id1);
  m.frequency_hz = r.abscissa;
  m.receptance_m_per_n.reserve(r.ordinate.size());
  for (std::size_t i = 0; i < r.ordinate.size(); ++i) {
    const double omega = 2.0 * std::numbers::pi * r.abscissa[i];
    const std::complex<double> v = r.ordinate[i];
    switch (numerator_type) {
      case uff58::kDataDisplacement:  // α = X/F
        m.receptance_m_per_n.push_back(v);
        break;
      case uff58::kDataVelocity:  // α = Y/(iω) = (Im Y − i Re Y)/ω
        m.receptance_m_per_n.emplace_back(v.imag() / omega, -v.real() / omega);
        break;
      case uff58::kDataAcceleration:  // α = A/(−ω²)
        m.receptance_m_per_n.push_back(-v / (omega * omega));
        break;
      default:
        throw NotImplemented("read_receptance_uff: numerator type not converted");
    }
  }
  return m;
}

// --- PPV -------------------------------------------------------------------------------------

namespace {

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// A finite number in a whole CSV field, or InvalidInput naming the line, the column and the value.
double csv_number(const std::string& source, std::size_t line, const std::string& column,
                  const std::string& field) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = begin + field.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (field.empty() || ec != std::errc() || ptr != end) {
    throw InvalidInput(
        fmt::format("{}:{}: column '{}' = \"{}\": must be a number", source, line, column, field));
  }
  if (!std::isfinite(value)) {
    throw InvalidInput(fmt::format("{}:{}: column '{}' = {}: must be finite", source, line, column, field));
  }
  return value;
}

}  // namespace

PpvMeasurement read_ppv_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the CSV file", path.string()));
  PpvMeasurement m;
  m.source = path.string();
  std::vector<std::string> header;
  std::size_t distance_column = 0, ppv_column = 0, component_column = 0;
  bool has_component = false;
  // Last distance and its line per component x, y, z.
  std::array<double, 3> last_distance{};
  std::array<std::size_t, 3> last_line{};
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const auto fields = split_fields(content);
    if (header.empty()) {
      header = fields;
      const auto find = [&](const char* name) { return std::find(header.begin(), header.end(), name); };
      const auto distance = find("distance_m");
      const auto ppv = find("ppv_m_per_s");
      if (distance == header.end() || ppv == header.end()) {
        throw InvalidInput(
            fmt::format("{}:{}: no column '{}' (the header has: {}); a PPV file has the columns "
                        "distance_m, ppv_m_per_s and optionally component",
                        m.source, line_number, distance == header.end() ? "distance_m" : "ppv_m_per_s",
                        fmt::join(header, ", ")));
      }
      distance_column = static_cast<std::size_t>(distance - header.begin());
      ppv_column = static_cast<std::size_t>(ppv - header.begin());
      const auto component = find("component");
      has_component = component != header.end();
      if (has_component) component_column = static_cast<std::size_t>(component - header.begin());
      continue;
    }
    if (fields.size() != header.size()) {
      throw InvalidInput(fmt::format("{}:{}: {} fields, the header has {} columns", m.source, line_number,
                                     fields.size(), header.size()));
    }
    const double distance = csv_number(m.source, line_number, "distance_m", fields[distance_column]);
    const double ppv = csv_number(m.source, line_number, "ppv_m_per_s", fields[ppv_column]);
    char component = 'z';
    if (has_component) {
      const std::string c = lower(fields[component_column]);
      if (c != "x" && c != "y" && c != "z") {
        throw InvalidInput(fmt::format("{}:{}: column 'component' = \"{}\": must be x, y or z", m.source,
                                       line_number, fields[component_column]));
      }
      component = c.front();
    }
    if (!(distance > 0.0)) {
      throw InvalidInput(
          fmt::format("{}:{}: distance_m = {} m: must be > 0 m", m.source, line_number, distance));
    }
    if (!(ppv > 0.0)) {
      throw InvalidInput(
          fmt::format("{}:{}: ppv_m_per_s = {} m/s: must be > 0 m/s", m.source, line_number, ppv));
    }
    const auto k = static_cast<std::size_t>(component - 'x');
    if (last_line[k] != 0 && !(distance > last_distance[k])) {
      throw InvalidInput(
          fmt::format("{}:{}: distance_m = {} m after {} m (line {}) for component {}: the "
                      "distances of one component must be strictly increasing (sort the rows)",
                      m.source, line_number, distance, last_distance[k], last_line[k], component));
    }
    last_distance[k] = distance;
    last_line[k] = line_number;
    m.distance_m.push_back(distance);
    m.ppv_m_per_s.push_back(ppv);
    m.component.push_back(component);
    m.lines.push_back(line_number);
  }
  if (header.empty()) throw InvalidInput(fmt::format("{}: empty file, no header", m.source));
  if (m.distance_m.size() < kMinPpvRows) {
    throw InvalidInput(fmt::format("{}: {} rows: a PPV measurement needs at least {}", m.source,
                                   m.distance_m.size(), kMinPpvRows));
  }
  return m;
}

// --- Force history ---------------------------------------------------------------------------

ForceHistory read_force_history_csv(const std::filesystem::path& path) {
  const CsvTable table = read_csv(path, {"time_s", "force_n"});
  const auto& t = table.column("time_s");
  ForceHistory h;
  h.source = table.source;
  h.force_n = table.column("force_n");
  const std::size_t n = t.size();
  if (n < kMinForceSamples) {
    throw InvalidInput(
        fmt::format("{}: {} samples: a force history needs at least {}", table.source, n, kMinForceSamples));
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(t[i] > t[i - 1])) {
      throw InvalidInput(
          fmt::format("{}:{}: time_s = {} s after {} s (line {}): times must be strictly increasing",
                      table.source, table.lines[i], t[i], t[i - 1], table.lines[i - 1]));
    }
  }
  h.dt_s = (t.back() - t.front()) / static_cast<double>(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    const double step = t[i] - t[i - 1];
    const double deviation = std::abs(step - h.dt_s) / h.dt_s;
    if (!(deviation < kMaxStepDeviation)) {
      throw InvalidInput(
          fmt::format("{}:{}: time_s = {} s after {} s (line {}): step {:.9g} s deviates from the "
                      "mean step {:.9g} s by {:.3g} of it; the samples must be uniform (deviation < {})",
                      table.source, table.lines[i], t[i], t[i - 1], table.lines[i - 1], step, h.dt_s,
                      deviation, kMaxStepDeviation));
    }
  }
  return h;
}

}  // namespace railvib::identification
