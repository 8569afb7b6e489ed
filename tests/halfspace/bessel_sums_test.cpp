// Fast Bessel sums on a uniform grid (bessel_sums.hpp) against glibc's j0/j1 (an independent
// implementation: rational approximations of Sun Microsystems' fdlibm) and against the ring
// integrals evaluated one distance at a time.
#include <math.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "railvib/common/errors.hpp"
#include "railvib/halfspace/bessel_sums.hpp"
#include "railvib/halfspace/wavenumber_integration.hpp"
#include "railvib_test.hpp"
#include "soil_fixture.hpp"

namespace railvib::halfspace {
namespace {

using Complex = std::complex<double>;

/// `count` random wavenumbers up to 150 rad/m (ascending) with random complex coefficients in
/// [−0.5, 0.5]² for the orders 0, 1 and 2, from std::mt19937(seed); l1 gets Σ|c| of all three.
BesselSumTerms random_terms(unsigned seed, int count, double& l1) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  BesselSumTerms terms;
  for (int i = 0; i < count; ++i) terms.wavenumber_rad_per_m.push_back(150.0 * unit(random));
  std::sort(terms.wavenumber_rad_per_m.begin(), terms.wavenumber_rad_per_m.end());
  terms.order = {0, 1, 2};
  l1 = 0.0;
  for (int q = 0; q < 3; ++q) {
    std::vector<Complex> c;
    for (std::size_t i = 0; i < terms.wavenumber_rad_per_m.size(); ++i) {
      c.emplace_back(unit(random) - 0.5, unit(random) - 0.5);
      l1 += std::abs(c.back());
    }
    terms.coefficients.push_back(c);
  }
  return terms;
}

/// Σ_n c_qn J_order(k_n r) by glibc's jn, term by term.
Complex direct_sum(const BesselSumTerms& terms, std::size_t q, double r) {
  Complex sum = 0.0;
  for (std::size_t i = 0; i < terms.wavenumber_rad_per_m.size(); ++i)
    sum += terms.coefficients[q][i] * ::jn(terms.order[q], terms.wavenumber_rad_per_m[i] * r);
  return sum;
}
using railvib::halfspace::test::soil;

TEST(BesselSums, FastBesselFunctionsMatchGlibcWithinFourTimesTenToTheMinusFourteenOfTheEnvelope) {
  // x ∈ [0, 10⁴] on a dense irregular set through all three ranges (series below 4, the near
  // interpolants to 8, the far ones above): the error is that of the reference's rounding,
  // relative to the envelope min(1, √(2/(πx))).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 == 0 ? 10.0 * unit(random) : 8.0 * std::pow(1250.0, unit(random));
    const auto j = fast_bessel_j0_j1(x);
    const double envelope = std::min(1.0, std::sqrt(2.0 / (std::numbers::pi * x)));
    worst = std::max({worst, std::abs(j[0] - ::j0(x)) / envelope, std::abs(j[1] - ::j1(x)) / envelope});
  }
  EXPECT_LT(worst, 4e-14);
  // Control: the leading Hankel term alone (P = 1, Q = 0) misses by about 1/(8x) ≈ 1.6e-2 at x = 8.
  const double x = 8.0;
  const double leading = std::sqrt(2.0 / (std::numbers::pi * x)) * std::cos(x - std::numbers::pi / 4.0);
  EXPECT_GT(std::abs(leading - ::j0(x)) / std::sqrt(2.0 / (std::numbers::pi * x)), 1e-2);
}

TEST(BesselSums, UniformSumsEqualTheDirectSumsOfGlibcBesselFunctions) {
  // 3000 random wavenumbers up to 150 rad/m and complex coefficients, 2500 distances up to 40 m
  // (x up to 6000, phases advanced 64 steps between restarts): orders 0, 1 and 2.
  double l1 = 0.0;
  const BesselSumTerms terms = random_terms(11u, 3000, l1);
  const double h = 0.016;
  const std::size_t count = 2500;
  const auto sums = uniform_bessel_sums(terms, h, count);
  double worst = 0.0;
  for (std::size_t j = 0; j < count; j += 7) {
    const double r = static_cast<double>(j) * h;
    for (std::size_t q = 0; q < 3; ++q)
      worst = std::max(worst, std::abs(sums[j][q] - direct_sum(terms, q, r)));
  }
  // Relative to Σ|c_n| of one sum: the rounding of 3000 terms, far below the 1e-7 of the
  // wavenumber integration.
  EXPECT_LT(worst / (l1 / 3.0), 1e-13);
  // Control: the same sums on a grid 0.1 % coarser differ by far more than that.
  const auto coarse = uniform_bessel_sums(terms, 1.001 * h, count);
  EXPECT_GT(std::abs(coarse[count - 1][0] - sums[count - 1][0]) / (l1 / 3.0), 1e-5);
}

TEST(BesselSums, SumsAtSingleDistancesEqualTheDirectSumsOfGlibcBesselFunctions) {
  // The same terms as above at irregular distances, 0 included, up to k r = 6000 (the vectorised
  // sine and cosine there): within the rounding of the sums.
  double l1 = 0.0;
  const BesselSumTerms terms = random_terms(13u, 2000, l1);
  const PointBesselSums sums(terms);
  double worst = 0.0;
  for (double r : {0.0, 1e-3, 0.05, 0.3, 1.7, 4.0, 11.3, 39.9}) {
    const auto fast = sums.at(r);
    for (std::size_t q = 0; q < 3; ++q) worst = std::max(worst, std::abs(fast[q] - direct_sum(terms, q, r)));
  }
  EXPECT_LT(worst / (l1 / 3.0), 1e-13);
  // Control: 0.1 % farther gives a far larger difference.
  EXPECT_GT(std::abs(sums.at(11.3)[0] - direct_sum(terms, 0, 11.3 * 1.001)) / (l1 / 3.0), 1e-5);
}

TEST(BesselSums, RingTablesOnAGridEqualTheRingIntegralsOneDistanceAtATime) {
  // The tram case's layered site at 300 Hz, point load, every component: on_grid against at().
  const std::vector<SoilLayer> site = {soil(120e6, 0.3, 1600, 3e-4, 2.5), soil(704e6, 0.3, 3500, 3e-4)};
  const double omega = 2.0 * std::numbers::pi * 300.0;
  const RingIntegrator ring(site, Complex(omega, -4.0), 35.0, AxisymmetricShape::point, 0.0,
                            {true, true, true});
  const double h = 0.0221;
  const auto grid = ring.on_grid(h, 1500, false);
  double worst = 0.0, scale = 0.0;
  for (std::size_t j = 1; j < grid.size(); j += 13) {
    const RingResponse direct = ring.at(static_cast<double>(j) * h, false);
    const Complex a[5] = {grid[j].vertical_z, grid[j].vertical_r, grid[j].horizontal_sum,
                          grid[j].horizontal_difference, grid[j].horizontal_z};
    const Complex b[5] = {direct.vertical_z, direct.vertical_r, direct.horizontal_sum,
                          direct.horizontal_difference, direct.horizontal_z};
    for (int c = 0; c < 5; ++c) {
      worst = std::max(worst, std::abs(a[c] - b[c]));
      scale = std::max(scale, std::abs(b[c]));
    }
  }
  EXPECT_LT(worst, 1e-9 * scale);
}

template <class Call>
void expect_invalid(const Call& call, const std::string& rule) {
  try {
    call();
    ADD_FAILURE() << "no exception, expected one naming " << rule;
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find(rule), std::string::npos) << error.what();
  }
}

TEST(BesselSums, BadTermsAreRejectedWithTheRule) {
  BesselSumTerms terms;
  terms.wavenumber_rad_per_m = {2.0, 1.0};
  terms.coefficients = {{1.0, 1.0}};
  terms.order = {0};
  expect_invalid([&] { (void)uniform_bessel_sums(terms, 0.1, 4); }, "ascending");
  terms.wavenumber_rad_per_m = {1.0, 2.0};
  expect_invalid([&] { (void)uniform_bessel_sums(terms, 0.0, 4); }, "spacing_m = 0");
  terms.order = {3};
  expect_invalid([&] { (void)uniform_bessel_sums(terms, 0.1, 4); }, "must be 0, 1 or 2");
}

}  // namespace
}  // namespace railvib::halfspace
