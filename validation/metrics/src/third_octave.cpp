#include "railvib/metrics/third_octave.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "railvib/common/errors.hpp"
#include "railvib/metrics/running_rms.hpp"
#include "spectral_filter.hpp"

namespace railvib::metrics {

namespace {

/// ISO 266 R10 mantissas of the nominal frequencies, in hundredths: band n = 10 d + r has the
/// nominal frequency kMantissa[r] · 10^(d − 2) Hz.
constexpr std::array<int, 10> kMantissa{100, 125, 160, 200, 250, 315, 400, 500, 630, 800};

/// The nominal label, formatted from integers so that 31.5 never prints as 31.499999.
std::string nominal_label(int number) {
  const int decade = number >= 0 ? number / 10 : -((-number + 9) / 10);
  const int r = number - 10 * decade;
  const int exponent = decade - 2;
  std::string digits = std::to_string(kMantissa[static_cast<std::size_t>(r)]);
  if (exponent >= 0) return digits + std::string(static_cast<std::size_t>(exponent), '0');
  const auto places = static_cast<std::size_t>(-exponent);
  if (digits.size() <= places) digits.insert(0, places - digits.size() + 1, '0');
  digits.insert(digits.begin() + static_cast<std::ptrdiff_t>(digits.size() - places), '.');
  while (digits.back() == '0') digits.pop_back();
  if (digits.back() == '.') digits.pop_back();
  return digits;
}

/// Decay rate σ = min |Re p| of the band-pass poles [1/s]: each low-pass prototype pole p of the
/// 3rd-order Butterworth gives s² − p B s + ω_m² = 0.
double slowest_decay_rate_per_s(const ThirdOctaveBand& band) {
  const double b = 2.0 * std::numbers::pi * (band.upper_hz - band.lower_hz);
  const double wm = 2.0 * std::numbers::pi * band.centre_hz;
  double slowest = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 3; ++k) {
    const std::complex<double> p = std::polar(1.0, std::numbers::pi * (2.0 * k + 3.0 - 1.0) / 6.0);
    const std::complex<double> root = std::sqrt(p * p * b * b - 4.0 * wm * wm);
    for (const std::complex<double> s : {(p * b + root) / 2.0, (p * b - root) / 2.0}) {
      slowest = std::min(slowest, std::abs(s.real()));
    }
  }
  return slowest;
}

/// Ring-out appended to the record: 10 time constants of the slowest pole, so that the energy
/// left beyond the padding is below e^{−20} ≈ 2·10⁻⁹ of the band's.
constexpr double kRingOutTimeConstants = 10.0;

/// Lines per lowest band of the fft method: the brick-wall edges fall within a tenth of its width.
constexpr double kLinesPerLowestBand = 10.0;

}  // namespace

ThirdOctaveBand third_octave_band(int number) {
  if (number < -30 || number > 60) {
    throw std::invalid_argument(fmt::format("third_octave_band: band number {} outside [-30, 60]", number));
  }
  ThirdOctaveBand band;
  band.number = number;
  band.centre_hz = std::pow(10.0, number / 10.0);
  band.lower_hz = band.centre_hz * std::pow(10.0, -0.05);
  band.upper_hz = band.centre_hz * std::pow(10.0, 0.05);
  band.nominal_label = nominal_label(number);
  return band;
}

std::vector<ThirdOctaveBand> third_octave_bands(int first_number, int last_number) {
  std::vector<ThirdOctaveBand> bands;
  for (int n = first_number; n <= last_number; ++n) bands.push_back(third_octave_band(n));
  return bands;
}

int third_octave_band_number(double frequency_hz) {
  if (!(frequency_hz > 0.0) || !std::isfinite(frequency_hz)) {
    throw std::invalid_argument(
        fmt::format("{} Hz: a band centre must be a finite frequency > 0", frequency_hz));
  }
  const double x = 10.0 * std::log10(frequency_hz);
  const double n = std::round(x);
  if (std::abs(x - n) > 0.25) {
    throw std::invalid_argument(
        fmt::format("{} Hz is not a one-third-octave centre (nearest: {} Hz, exact {:.4f} Hz)", frequency_hz,
                    nominal_label(static_cast<int>(n)), std::pow(10.0, n / 10.0)));
  }
  return static_cast<int>(n);
}

std::complex<double> band_filter_response(const ThirdOctaveBand& band, double frequency_hz) {
  if (!(frequency_hz > 0.0)) return 0.0;
  const double f = frequency_hz;
  // S at s = i2πf: (s² + ω_m²)/(s B) = i σ, σ = (f² − f_m²)/(f B_Hz); the denominator
  // (1 + iσ)(1 − σ² + iσ) = (1 − 2σ²) + i(2σ − σ³) has the squared magnitude 1 + σ⁶.
  const double sigma = (f * f - band.centre_hz * band.centre_hz) / (f * (band.upper_hz - band.lower_hz));
  const double sigma2 = sigma * sigma;
  const double re = 1.0 - 2.0 * sigma2, im = sigma * (2.0 - sigma2);
  const double magnitude2 = 1.0 + sigma2 * sigma2 * sigma2;
  return {re / magnitude2, -im / magnitude2};
}

double bank_power_sum(const std::vector<ThirdOctaveBand>& bands, double frequency_hz) {
  double sum = 0.0;
  for (const auto& b : bands) sum += std::norm(band_filter_response(b, frequency_hz));
  return sum;
}

const char* to_string(BandMethod method) {
  switch (method) {
    case BandMethod::filter_bank:
      return "filter_bank";
    case BandMethod::fft:
      return "fft";
  }
  throw NotImplemented("to_string(BandMethod)");
}

namespace {

/// The checks shared by the analyses: dt, a record, every band below the Nyquist frequency.
void check_analysis_inputs(const std::vector<double>& velocity_m_per_s, double dt_s,
                           const std::vector<ThirdOctaveBand>& bands) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw InvalidInput(fmt::format("dt_s = {}: the sampling interval must be > 0 s", dt_s));
  }
  if (velocity_m_per_s.empty()) throw InvalidInput("third_octave_analysis: the record is empty");
  const double nyquist_hz = 0.5 / dt_s;
  for (const auto& b : bands) {
    if (b.upper_hz > nyquist_hz) {
      throw InvalidInput(fmt::format(
          "dt_s = {} s (sample rate {:.6g} Hz): the one-third-octave band {} Hz reaches {:.2f} Hz, above the "
          "Nyquist frequency {:.6g} Hz: the highest band must end below it (sample faster or drop the band)",
          dt_s, 1.0 / dt_s, b.nominal_label, b.upper_hz, nyquist_hz));
    }
  }
}

/// The padded length of each method's transform [s].
double padded_duration_s(BandMethod method, double record_s, const std::vector<ThirdOctaveBand>& bands) {
  const auto lowest = *std::min_element(
      bands.begin(), bands.end(), [](const auto& a, const auto& b) { return a.centre_hz < b.centre_hz; });
  if (method == BandMethod::filter_bank)
    return record_s + kRingOutTimeConstants / slowest_decay_rate_per_s(lowest);
  return std::max(record_s, kLinesPerLowestBand / (lowest.upper_hz - lowest.lower_hz));
}

}  // namespace

std::vector<double> third_octave_band_energies(const std::vector<double>& velocity_m_per_s, double dt_s,
                                               const std::vector<ThirdOctaveBand>& bands, BandMethod method) {
  check_analysis_inputs(velocity_m_per_s, dt_s, bands);
  std::vector<double> energies;
  if (bands.empty()) return energies;
  const double record_s = static_cast<double>(velocity_m_per_s.size()) * dt_s;
  const detail::PaddedSpectrum spectrum(velocity_m_per_s, dt_s, padded_duration_s(method, record_s, bands));
  for (const auto& b : bands) {
    if (method == BandMethod::filter_bank) {
      const detail::FrequencyResponse h = [&b](double f) { return band_filter_response(b, f); };
      energies.push_back(spectrum.filtered_energy(h));
    } else {
      energies.push_back(spectrum.band_energy(b.lower_hz, b.upper_hz));
    }
  }
  return energies;
}

BandAnalysis third_octave_analysis(const std::vector<double>& velocity_m_per_s, double dt_s,
                                   const std::vector<ThirdOctaveBand>& bands, BandMethod method,
                                   double fast_time_constant_s) {
  check_analysis_inputs(velocity_m_per_s, dt_s, bands);
  BandAnalysis result;
  result.bands = bands;
  result.method = method;
  if (bands.empty()) return result;
  const double record_s = static_cast<double>(velocity_m_per_s.size()) * dt_s;
  const detail::PaddedSpectrum spectrum(velocity_m_per_s, dt_s, padded_duration_s(method, record_s, bands));
  switch (method) {
    case BandMethod::filter_bank: {
      if (!(fast_time_constant_s > 0.0) || !std::isfinite(fast_time_constant_s)) {
        throw InvalidInput(fmt::format("fast_time_constant_s = {}: must be > 0 s", fast_time_constant_s));
      }
      for (const auto& b : bands) {
        const detail::FrequencyResponse h = [&b](double f) { return band_filter_response(b, f); };
        const auto band = spectrum.filtered_energy_and_running_rms_max(h, fast_time_constant_s);
        result.energy_m2_per_s.push_back(band.energy);
        result.fast_max_rms_m_per_s.push_back(band.running_rms_max);
      }
      return result;
    }
    case BandMethod::fft: {
      for (const auto& b : bands) {
        result.energy_m2_per_s.push_back(spectrum.band_energy(b.lower_hz, b.upper_hz));
        result.fast_max_rms_m_per_s.push_back(std::numeric_limits<double>::quiet_NaN());
      }
      return result;
    }
  }
  throw NotImplemented("third_octave_analysis: BandMethod");
}

}  // namespace railvib::metrics
