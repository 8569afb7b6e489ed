// Measured data for the site calibration: the track receptance from a hammer test (CSV or a UFF
// dataset-58 FRF), the peak particle velocities of a falling-weight test and the force history
// of the drop. File contracts: DESIGN.md "File contracts"; CSV rules of railvib/common/csv.hpp
// ('#' comment lines, one header line, a dot decimal separator).
//
// Receptance: α(ω) = X(ω)/F(ω) [m/N], the displacement per unit force with the e^{+iωt}
// convention (for a stiffness k at low frequency α → 1/k, real and positive). A UFF FRF is
// converted by its numerator's specific data type, with ω = 2πf:
//   8  displacement/force (receptance)  α = X/F
//   11 velocity/force     (mobility)    α = Y/(iω)
//   12 acceleration/force (accelerance) α = A/(−ω²)
// which keeps the phase of the e^{+iωt} convention (velocity = iω·displacement).
//
// Every reader validates before it returns and throws railvib::InvalidInput naming the file,
// the line (CSV) or the record and point index (UFF), the value and the rule.
#pragma once

#include <complex>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace railvib::identification {

/// A measured track receptance: rail displacement per unit force, e^{+iωt} convention.
struct MeasuredReceptance {
  std::string source;                ///< file (and UFF record) it was read from, for messages
  std::vector<double> frequency_hz;  ///< frequencies [Hz]; finite, > 0, strictly increasing
  std::vector<std::complex<double>> receptance_m_per_n;  ///< α(f) [m/N], finite; same length
};

/// Reads a receptance CSV with the columns frequency_hz, receptance_re_m_per_n,
/// receptance_im_m_per_n (further columns are ignored). At least 5 points; every frequency
/// finite, > 0 and strictly increasing; every value finite. Throws InvalidInput naming the
/// file, the line, the value and the rule.
[[nodiscard]] MeasuredReceptance read_receptance_csv(const std::filesystem::path& path);

/// Reads a receptance from the frequency response function (function type 4) of a universal
/// file. `record` is the 0-based index among the file's dataset-58 records (as returned by
/// read_uff58); −1 selects the only FRF of the file. The record must have a frequency abscissa
/// (specific data type 18, units label Hz or none), a force denominator (13, N or none) and a
/// displacement (8, m), velocity (11, m/s) or acceleration (12, m/s²) numerator; it is
/// converted to receptance as in the file comment. Units are assumed SI: a units label that
/// names another unit (g, mm, in, ...) is rejected, never converted. Validated as
/// read_receptance_csv. Throws InvalidInput naming the file, the record (its index and id1),
/// the point index where there is one, the value and the rule.
[[nodiscard]] MeasuredReceptance read_receptance_uff(const std::filesystem::path& path, int record = -1);

/// Peak particle velocities of a falling-weight test against distance from the drop point.
struct PpvMeasurement {
  std::string source;               ///< file, for messages
  std::vector<double> distance_m;   ///< distance of each receiver from the load [m]; > 0
  std::vector<double> ppv_m_per_s;  ///< peak particle velocity [m/s]; finite, > 0
  std::vector<char> component;      ///< 'x', 'y' or 'z' of each row
  std::vector<std::size_t> lines;   ///< file line of each row (1-based)
};

/// Reads a PPV CSV with the columns distance_m, ppv_m_per_s and an optional component column
/// holding x, y or z (case ignored; 'z' for every row when the column is absent). Further
/// columns are ignored and may hold text. At least 3 rows; distances finite and > 0, strictly
/// increasing within each component; PPV finite and > 0. Throws InvalidInput naming the file,
/// the line, the value and the rule.
[[nodiscard]] PpvMeasurement read_ppv_csv(const std::filesystem::path& path);

/// A uniformly sampled force history, e.g. the drop force of a falling-weight test.
struct ForceHistory {
  std::string source;           ///< file, for messages
  double dt_s = 0.0;            ///< sampling step [s]; > 0
  std::vector<double> force_n;  ///< force at t_0 + i·dt [N], finite; t_0 (the first time) is not kept
};

/// Reads a force-history CSV with the columns time_s, force_n. At least 2 samples, every value
/// finite, times increasing with a uniform step: every step deviates from the mean step
/// (t_last − t_first)/(n − 1) by less than 1e-4 of it (times printed with 10 digits jitter by ~1e-5). Throws
/// InvalidInput naming the file, the line, the value and the rule.
[[nodiscard]] ForceHistory read_force_history_csv(const std::filesystem::path& path);

}  // namespace railvib::identification
