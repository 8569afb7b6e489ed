// Fourier transforms (railvib/common/fft.hpp) against closed forms. The convention of DESIGN.md
// is X(f) = ∫ x(t) e^{−i2πft} dt; for the Gaussian x(t) = exp(−(t − t₀)²/(2s²)) it gives
//   X(f) = s √(2π) exp(−2π² f² s²) e^{−i2π f t₀},
// whose value at f = 0 is the integral s √(2π). A control check proves the comparison fails for
// a transform without the Δt scaling and for one with the opposite sign of the exponent.
#include "railvib/common/fft.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "railvib_test.hpp"

namespace railvib {
namespace {

using ::testing::DoubleEq;
using ::testing::ElementsAre;

constexpr double kPi = std::numbers::pi;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

/// The sampled Gaussian: width s = 10 ms centred at t₀ = 0.25 s, Δt = 1 ms, N = 512 samples.
constexpr double kWidthS = 0.01;
constexpr double kCentreS = 0.25;
constexpr double kDtS = 1.0e-3;
constexpr std::size_t kSamples = 512;

/// The DFT of the samples equals Σₘ X(f − m/Δt) over the infinite signal (Poisson summation).
/// Truncating the Gaussian at t₀ ± 0.25 s drops terms below exp(−0.25²/(2s²)) = e^−312, and the
/// first alias X(1/Δt) is below exp(−2π²s²/Δt²) = e^−1974: both vanish in double precision, so
/// only rounding remains, O(N ε) ≈ 1e-13 of the peak. 1e-11 of the peak leaves a margin of 100.
constexpr double kGaussianTolerance = 1e-11;

/// The peak of |X|, s √(2π) [s].
double gaussian_peak() { return kWidthS * std::sqrt(2.0 * kPi); }

std::complex<double> analytic_gaussian_transform(double frequency_hz) {
  const double magnitude =
      gaussian_peak() * std::exp(-2.0 * kPi * kPi * frequency_hz * frequency_hz * kWidthS * kWidthS);
  return std::polar(magnitude, -2.0 * kPi * frequency_hz * kCentreS);
}

std::vector<double> sampled_gaussian() {
  std::vector<double> x(kSamples);
  for (std::size_t n = 0; n < kSamples; ++n) {
    const double t = static_cast<double>(n) * kDtS - kCentreS;
    x[n] = std::exp(-t * t / (2.0 * kWidthS * kWidthS));
  }
  return x;
}

/// The largest |X(f_k) − X_exact(f_k)| over the spectrum, relative to the peak.
double max_relative_error(const Spectrum& s) {
  double worst = 0.0;
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    worst = std::max(worst, std::abs(s.value[k] - analytic_gaussian_transform(s.frequency_hz[k])));
  }
  return worst / gaussian_peak();
}

TEST(RealFourierTransform, FrequencyGridRunsFromZeroToNyquist) {
  const Spectrum s = real_fourier_transform(sampled_gaussian(), kDtS);
  ASSERT_EQ(s.frequency_hz.size(), kSamples / 2 + 1);
  ASSERT_EQ(s.value.size(), kSamples / 2 + 1);
  const double df_hz = 1.0 / (static_cast<double>(kSamples) * kDtS);
  for (std::size_t k = 0; k < s.frequency_hz.size(); ++k) {
    ASSERT_DOUBLE_EQ(s.frequency_hz[k], static_cast<double>(k) * df_hz) << "bin " << k;
  }
  EXPECT_DOUBLE_EQ(s.frequency_hz.back(), 0.5 / kDtS);
}

TEST(RealFourierTransform, GaussianMatchesItsAnalyticTransform) {
  const Spectrum s = real_fourier_transform(sampled_gaussian(), kDtS);
  EXPECT_LT(max_relative_error(s), kGaussianTolerance);
  // The bins that carry the pulse, one by one, with the phase of the shift t₀.
  for (std::size_t k : {1u, 10u, 30u}) {
    const std::complex<double> expected = analytic_gaussian_transform(s.frequency_hz[k]);
    EXPECT_TRUE(test::is_close(s.value[k].real(), expected.real(), 0.0, kGaussianTolerance * gaussian_peak()))
        << "real part, bin " << k;
    EXPECT_TRUE(test::is_close(s.value[k].imag(), expected.imag(), 0.0, kGaussianTolerance * gaussian_peak()))
        << "imaginary part, bin " << k;
  }
}

TEST(RealFourierTransform, DcValueIsTheIntegral) {
  const Spectrum s = real_fourier_transform(sampled_gaussian(), kDtS);
  ASSERT_FALSE(s.value.empty());
  EXPECT_TRUE(test::is_close(s.value[0].real(), gaussian_peak(), kGaussianTolerance, 0.0));
  EXPECT_EQ(s.value[0].imag(), 0.0);  // the DC bin of a real transform is real
}

TEST(RealFourierTransform, ZeroPaddingRefinesTheGridAndKeepsTheTransform) {
  const std::size_t padded = 4 * kSamples;
  const Spectrum s = real_fourier_transform(sampled_gaussian(), kDtS, padded);
  ASSERT_EQ(s.value.size(), padded / 2 + 1);
  EXPECT_DOUBLE_EQ(s.frequency_hz[1], 1.0 / (static_cast<double>(padded) * kDtS));
  EXPECT_LT(max_relative_error(s), kGaussianTolerance);
}

TEST(RealFourierTransform, ControlTransformsFailTheCheck) {
  const Spectrum s = real_fourier_transform(sampled_gaussian(), kDtS);
  // FFTW's unnormalised output (no Δt factor) is 1000 times too large.
  Spectrum unscaled = s;
  for (auto& v : unscaled.value) v /= kDtS;
  EXPECT_GT(max_relative_error(unscaled), 100.0);
  // e^{+i2πft} instead of e^{−i2πft}: the phase of the shift t₀ is reversed.
  Spectrum conjugated = s;
  for (auto& v : conjugated.value) v = std::conj(v);
  EXPECT_GT(max_relative_error(conjugated), 0.1);
}

TEST(RealFourierTransform, EmptySignalGivesAnEmptySpectrum) {
  const Spectrum s = real_fourier_transform({}, kDtS);
  EXPECT_TRUE(s.value.empty());
  EXPECT_TRUE(s.frequency_hz.empty());
}

/// x(t) = sin(2π 50 t) + 0.5 sin(2π 120 t) sampled at 1 kHz for 1 s: whole periods, so each sine
/// falls on one bin of the 1 Hz grid.
std::vector<double> two_sines(double f1_hz, double f2_hz) {
  std::vector<double> x(1000);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double t = static_cast<double>(n) * kDtS;
    x[n] = std::sin(2.0 * kPi * f1_hz * t) + 0.5 * std::sin(2.0 * kPi * f2_hz * t);
  }
  return x;
}

TEST(DominantFrequencies, FindTheFrequenciesOfTwoSinesLargestFirst) {
  const Spectrum s = real_fourier_transform(two_sines(50.0, 120.0), kDtS);
  EXPECT_THAT(dominant_frequencies_hz(s, 0.0, 500.0, 2), ElementsAre(DoubleEq(50.0), DoubleEq(120.0)));
  EXPECT_THAT(dominant_frequencies_hz(s, 0.0, 500.0, 1), ElementsAre(DoubleEq(50.0)));
  // The band excludes the larger one.
  EXPECT_THAT(dominant_frequencies_hz(s, 60.0, 500.0, 1), ElementsAre(DoubleEq(120.0)));
}

TEST(DominantFrequencies, OffGridSinesAreFoundWithinHalfABin) {
  // 37.3 Hz and 211.6 Hz do not fall on the 1 Hz grid; the Hann window keeps the leakage of the
  // larger sine below the smaller one, so each peak is the bin nearest its frequency.
  const double bin_hz = 1.0;
  const Spectrum s = real_fourier_transform(hann_windowed(two_sines(37.3, 211.6)), kDtS);
  const std::vector<double> f = dominant_frequencies_hz(s, 1.0, 499.0, 2);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(test::is_close(f[0], 37.3, 0.0, 0.5 * bin_hz));
  EXPECT_TRUE(test::is_close(f[1], 211.6, 0.0, 0.5 * bin_hz));
}

TEST(HannWindow, IsZeroAtTheEndsAndOneInTheMiddle) {
  // sin²(π/4) = 0.5 and sin²(π/2) = 1 up to a few rounding errors of sin.
  constexpr double kRounding = 4.0 * kEpsilon;
  const std::vector<double> w = hann_windowed(std::vector<double>(5, 2.0));
  ASSERT_EQ(w.size(), 5u);
  EXPECT_TRUE(test::is_close(w[0], 0.0, 0.0, kRounding));
  EXPECT_TRUE(test::is_close(w[1], 1.0, kRounding, 0.0));
  EXPECT_TRUE(test::is_close(w[2], 2.0, kRounding, 0.0));
  EXPECT_TRUE(test::is_close(w[3], 1.0, kRounding, 0.0));
  EXPECT_TRUE(test::is_close(w[4], 0.0, 0.0, kRounding));
}

TEST(BlackmanHarrisWindow, HasItsCoefficientsAtTheEndsAndTheMiddle) {
  // θ = 0: a₀ − a₁ + a₂ − a₃ = 6.0e-5; θ = π: a₀ + a₁ + a₂ + a₃ = 1 (Harris 1978, Table I);
  // θ = π/2: a₀ − a₂ = 0.21747.
  constexpr double kRounding = 8.0 * kEpsilon;
  const std::vector<double> w = blackman_harris_windowed(std::vector<double>(5, 2.0));
  ASSERT_EQ(w.size(), 5u);
  EXPECT_TRUE(test::is_close(w[0], 2.0 * 6.0e-5, 0.0, 1e-15));
  EXPECT_TRUE(test::is_close(w[1], 2.0 * 0.21747, kRounding, 1e-15));
  EXPECT_TRUE(test::is_close(w[2], 2.0, kRounding, 0.0));
  EXPECT_TRUE(test::is_close(w[3], 2.0 * 0.21747, kRounding, 1e-15));
  EXPECT_TRUE(test::is_close(w[4], 2.0 * 6.0e-5, 0.0, 1e-15));
}

TEST(SpectralPeak, BlackmanHarrisFindsAToneTenThousandTimesWeakerTenBinsAway) {
  // sin 2π·25.1t + 1e-4 sin 2π·22.6t over 4 s at 1 kHz (bins 0.25 Hz, zero-padded ×8): the weak
  // tone (−80 dB) lies 10 bins below the strong one, where the Hann window's sidelobes are about
  // −70 dB (1/(π·10·(10² − 1)) of the peak), some 10 dB above it, and Blackman–Harris's below −92 dB.
  // The peak of |X| within ±1 Hz of 22.6 Hz must be the weak tone's, within half a bin, and stand
  // above the interval's ends. Control: with the Hann window the largest value there is a sidelobe
  // of the strong tone, more than two bins off.
  const double dt = 1e-3, bin_hz = 0.25, weak_hz = 22.6;
  std::vector<double> x(4000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    x[i] = std::sin(2.0 * kPi * 25.1 * t) + 1e-4 * std::sin(2.0 * kPi * weak_hz * t);
  }
  const SpectralPeak bh = spectral_peak(real_fourier_transform(blackman_harris_windowed(x), dt, 8 * x.size()),
                                        weak_hz - 1.0, weak_hz + 1.0);
  EXPECT_TRUE(test::is_close(bh.frequency_hz, weak_hz, 0.0, 0.5 * bin_hz)) << bh.frequency_hz;
  EXPECT_GT(bh.prominence, 5.0);
  const SpectralPeak hann =
      spectral_peak(real_fourier_transform(hann_windowed(x), dt, 8 * x.size()), weak_hz - 1.0, weak_hz + 1.0);
  EXPECT_GT(std::abs(hann.frequency_hz - weak_hz), 2.0 * bin_hz) << "control: " << hann.frequency_hz;
  EXPECT_THROW((void)spectral_peak(real_fourier_transform(x, dt), 600.0, 700.0), std::invalid_argument);
}

TEST(LowPassFiltered, KeepsTheBandRemovesWhatIsAboveAndDoesNotDelay) {
  // cos 2π·10t + cos 2π·200t on 1 s at 1 kHz (whole half-periods: the even extension is smooth):
  // a 100 Hz low-pass returns cos 2π·10t to 1e-10 at every sample, with no delay (zero phase).
  // Control: a 5 Hz cutoff removes the 10 Hz part as well.
  const double dt = 1e-3;
  std::vector<double> x, low;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * dt;
    low.push_back(std::cos(2 * std::numbers::pi * 10 * t));
    x.push_back(low.back() + std::cos(2 * std::numbers::pi * 200 * t));
  }
  const auto y = low_pass_filtered(x, dt, 100.0, 0.2);
  ASSERT_EQ(y.size(), x.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) worst = std::max(worst, std::abs(y[i] - low[i]));
  EXPECT_LT(worst, 1e-10);
  const auto z = low_pass_filtered(x, dt, 5.0, 0.2);
  double largest = 0.0;
  for (double v : z) largest = std::max(largest, std::abs(v));
  EXPECT_LT(largest, 1e-10);
}

}  // namespace
}  // namespace railvib
