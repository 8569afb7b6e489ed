// One-third-octave bands of IEC 61260-1:2014 (base 10) and the band levels of a velocity record.
//
// Bands: octave ratio G = 10^(3/10); band n has the exact mid-band frequency f_m = 10^(n/10) Hz
// (n = x + 30 with f_r = 1000 Hz) and the edges f₁ = f_m·10^(−1/20), f₂ = f_m·10^(+1/20), so
// f₂/f₁ = 10^(1/10). Computations use the exact frequencies; outputs print the nominal ISO 266
// labels (1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8 times a power of ten).
//
// Band levels, two methods:
//  - BandMethod::filter_bank (the default): a bank of 3rd-order Butterworth band-pass filters with
//    their −3 dB points on the band edges, the IEC 61260-1 class-1 practice of measuring analysers,
//      H_b(s) = 1 / [(S + 1)(S² + S + 1)],   S = (s² + ω_m²) / (s (ω₂ − ω₁)),   ω_m² = ω₁ ω₂,
//    applied in the frequency domain to the zero-padded record (exact analog response, causal
//    phase, no warping; the padding holds each band's ring-out). Chosen so that predicted spectra
//    compare with measured ones band by band, and because the band signals it gives also yield the
//    Max-Hold-Fast spectrum (max over t of each band's τ = 0.125 s running RMS) that
//    DIN 45672-2 and E DIN 45672-3 work with. Adjacent Butterworth bands overlap: the bank's power
//    sum Σ_b |H_b(f)|² is not 1 but lies between about 1.00 and 1.07 inside the bank (bank_power_sum),
//    so a broadband signal reads up to 0.3 dB more in the sum of its bands than in its broadband
//    level (the band-edge leakage; the noise bandwidth of a 3rd-order Butterworth is
//    (π/6)/sin(π/6) = 1.047 times the nominal bandwidth).
//  - BandMethod::fft: ideal (brick-wall) bands: the one-sided density 2|X(f)|² of the record's
//    zero-padded Fourier transform, constant over each line's cell, integrated from f₁ to f₂ (an edge
//    line shared between two bands in proportion; DIN 45672-2 sums narrow-band lines the same way).
//    Energy is conserved exactly: the bands partition the spectrum. The transform has at least 10 lines
//    across the lowest band. No band time signals, so no Max-Hold-Fast spectrum.
// A band's level over a duration T is L = 10 lg[(E_b / T) / v_ref²] with E_b = ∫ v_b² dt, the band
// energy of the whole record including the filter ring-out (see levels.hpp).
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace railvib::metrics {

struct ThirdOctaveBand {
  int number = 0;             ///< n: f_m = 10^(n/10) Hz (n = 0: 1 Hz, n = 10: 10 Hz, n = 25: 315 Hz)
  double centre_hz = 1.0;     ///< exact mid-band frequency 10^(n/10) [Hz]
  double lower_hz = 0.0;      ///< f₁ = f_m 10^(−1/20) [Hz]
  double upper_hz = 0.0;      ///< f₂ = f_m 10^(+1/20) [Hz]
  std::string nominal_label;  ///< ISO 266 nominal frequency, e.g. "31.5"
};

/// Band n (n in [−30, 60]: 1 mHz to 1 MHz); throws std::invalid_argument outside.
[[nodiscard]] ThirdOctaveBand third_octave_band(int number);
/// Bands first … last (inclusive).
[[nodiscard]] std::vector<ThirdOctaveBand> third_octave_bands(int first_number, int last_number);
/// The band number of a nominal or exact centre frequency, n = round(10 lg f). Printed variants such
/// as 6, 12 or 62.5 Hz (E DIN 45672-3 annex tables) map to their bands (6.3, 12.5, 63 Hz). Throws
/// std::invalid_argument when f is more than a quarter band from every centre.
[[nodiscard]] int third_octave_band_number(double frequency_hz);

/// H_b(i2πf) of the bank's 3rd-order Butterworth band-pass filter of `band`.
[[nodiscard]] std::complex<double> band_filter_response(const ThirdOctaveBand& band, double frequency_hz);
/// Σ_b |H_b(f)|² over `bands`: 1 for an ideal, power-complementary bank.
[[nodiscard]] double bank_power_sum(const std::vector<ThirdOctaveBand>& bands, double frequency_hz);

enum class BandMethod { filter_bank, fft };
[[nodiscard]] const char* to_string(BandMethod method);

/// Band energies of one record.
struct BandAnalysis {
  std::vector<ThirdOctaveBand> bands;
  BandMethod method = BandMethod::filter_bank;
  /// E_b = ∫ v_b² dt over the record and the filter ring-out [(m/s)²·s].
  std::vector<double> energy_m2_per_s;
  /// max_t of the band's exponential running RMS (τ = fast_time_constant_s) [m/s]; NaN for
  /// BandMethod::fft (no band signals).
  std::vector<double> fast_max_rms_m_per_s;
};

/// The band energies E_b alone (BandAnalysis::energy_m2_per_s, the same values), without the band
/// signals the Max-Hold-Fast spectrum needs: one transform of the record for all bands. The same
/// rules as third_octave_analysis.
[[nodiscard]] std::vector<double> third_octave_band_energies(const std::vector<double>& velocity_m_per_s,
                                                             double dt_s,
                                                             const std::vector<ThirdOctaveBand>& bands,
                                                             BandMethod method);

/// The band analysis of a velocity record sampled at dt_s. Throws railvib::InvalidInput (naming
/// dt_s, the band and the rule) when the highest band's upper edge lies above the Nyquist
/// frequency 1/(2 dt_s).
[[nodiscard]] BandAnalysis third_octave_analysis(const std::vector<double>& velocity_m_per_s, double dt_s,
                                                 const std::vector<ThirdOctaveBand>& bands, BandMethod method,
                                                 double fast_time_constant_s = 0.125);

}  // namespace railvib::metrics
