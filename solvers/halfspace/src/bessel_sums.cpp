#include "railvib/halfspace/bessel_sums.hpp"

#include <fmt/format.h>
#include <math.h>  // POSIX j0, j1, y0, y1 (glibc)

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include "railvib/common/errors.hpp"

namespace railvib::halfspace {

namespace {

using Complex = std::complex<double>;

/// Hankel's form is used from x = kHankelFrom on; below it, down to kSeriesBelow, with a
/// second interpolant; below that, the power series.
constexpr double kHankelFrom = 8.0;
constexpr double kSeriesBelow = 4.0;
/// Degrees of the interpolants of P_ν and x Q_ν above 8 and between 4 and 8.
constexpr int kFarDegree = 8;
/// Beyond x = kDistantFrom (nearly every pair of a long grid) a degree-4 interpolant suffices.
constexpr double kDistantFrom = 24.0;
constexpr int kDistantDegree = 4;
constexpr int kNearDegree = 10;
constexpr int kMaxDegree = kNearDegree;
/// Terms of the power series of J₀ and J₁ for x < 4: the first omitted one is below 1e-17.
constexpr int kSeriesTerms = 16;
/// The phase recurrence restarts from sin and cos every this many grid steps.
constexpr std::size_t kPhaseRestart = 2048;
static_assert(kPhaseRestart % 4 == 0, "the row blocks of the fused loop must divide the restart interval");

/// P₀, x Q₀, P₁, x Q₁ (index 0 … 3) on s = (8/x)² ∈ [s_lo, s_hi], each a polynomial in
/// u = (2s − s_lo − s_hi)/(s_hi − s_lo) ∈ [−1, 1], lowest power first.
struct HankelInterpolants {
  int degree = 0;
  double s_lo = 0.0, s_hi = 1.0;
  std::array<std::array<double, kMaxDegree + 1>, 4> c{};
};

/// P_ν(x) and x Q_ν(x) from glibc's J_ν and Y_ν (the file comment of the header).
std::array<double, 2> hankel_p_xq(int order, double x) {
  const double chi = x - (2.0 * order + 1.0) * std::numbers::pi / 4.0;
  const double j = order == 0 ? ::j0(x) : ::j1(x), y = order == 0 ? ::y0(x) : ::y1(x);
  const double scale = std::sqrt(std::numbers::pi * x / 2.0);
  const double c = std::cos(chi), s = std::sin(chi);
  return {scale * (j * c + y * s), x * scale * (y * c - j * s)};
}

/// The interpolants of the given degree at the Chebyshev points of [s_lo, s_hi], in powers of u.
HankelInterpolants make_interpolants(int degree, double s_lo, double s_hi) {
  HankelInterpolants out;
  out.degree = degree;
  out.s_lo = s_lo;
  out.s_hi = s_hi;
  const int n = degree + 1;
  // T_k(u) in powers of u, by T_{k+1} = 2u T_k − T_{k−1}.
  std::array<std::array<long double, kMaxDegree + 1>, kMaxDegree + 1> t{};
  t[0][0] = 1.0L;
  t[1][1] = 1.0L;
  for (int k = 1; k + 1 < n; ++k) {
    for (int p = 0; p < n; ++p) t[k + 1][p] = (p > 0 ? 2.0L * t[k][p - 1] : 0.0L) - t[k - 1][p];
  }
  for (int order = 0; order < 2; ++order) {
    std::array<std::array<long double, kMaxDegree + 1>, 2> samples{};
    for (int i = 0; i < n; ++i) {
      const long double u = std::cos(std::numbers::pi_v<long double> * (i + 0.5L) / n);
      const double s = static_cast<double>(0.5L * (s_lo + s_hi) + 0.5L * (s_hi - s_lo) * u);
      const auto pq = hankel_p_xq(order, kHankelFrom / std::sqrt(s));
      samples[0][i] = pq[0];
      samples[1][i] = pq[1];
    }
    for (int f = 0; f < 2; ++f) {
      std::array<long double, kMaxDegree + 1> monomial{};
      for (int k = 0; k < n; ++k) {
        long double chebyshev = 0.0L;
        for (int i = 0; i < n; ++i)
          chebyshev += samples[f][i] * std::cos(std::numbers::pi_v<long double> * k * (i + 0.5L) / n);
        chebyshev *= (k == 0 ? 1.0L : 2.0L) / n;
        for (int p = 0; p < n; ++p) monomial[p] += chebyshev * t[k][p];
      }
      for (int p = 0; p < n; ++p) out.c[2 * order + f][p] = static_cast<double>(monomial[p]);
    }
  }
  return out;
}

/// x >= 8 (s ∈ (0, 1]: degree 8, within 1e-14) and 4 <= x < 8 (s ∈ (1, 4]: degree 10).
const HankelInterpolants& far_interpolants() {
  static const HankelInterpolants interpolants = make_interpolants(kFarDegree, 0.0, 1.0);
  return interpolants;
}
/// x >= 24 (s ∈ (0, 1/9]: degree 4, within 1e-14).
const HankelInterpolants& distant_interpolants() {
  static const HankelInterpolants interpolants =
      make_interpolants(kDistantDegree, 0.0, (kHankelFrom / kDistantFrom) * (kHankelFrom / kDistantFrom));
  return interpolants;
}
const HankelInterpolants& near_interpolants() {
  static const HankelInterpolants interpolants = make_interpolants(kNearDegree, 1.0, 4.0);
  return interpolants;
}

/// Power-series coefficients of J₀ and of 2J₁/x in y = x²/4: (−1)^m/(m!)², (−1)^m/(m!(m+1)!).
const std::array<std::array<double, kSeriesTerms>, 2>& series_coefficients() {
  static const auto coefficients = [] {
    std::array<std::array<double, kSeriesTerms>, 2> c{};
    long double a = 1.0L, b = 1.0L;
    for (int m = 0; m < kSeriesTerms; ++m) {
      c[0][m] = static_cast<double>(a);
      c[1][m] = static_cast<double>(b);
      a *= -1.0L / ((m + 1.0L) * (m + 1.0L));
      b *= -1.0L / ((m + 1.0L) * (m + 2.0L));
    }
    return c;
  }();
  return coefficients;
}

template <std::size_t N>
inline double horner(const std::array<double, N>& c, int degree, double u) {
  double v = c[static_cast<std::size_t>(degree)];
  for (int p = degree - 1; p >= 0; --p) v = v * u + c[static_cast<std::size_t>(p)];
  return v;
}

/// The same with the degree known at compile time (unrolled in the vector loops), on a double or
/// on a vector of them.
template <int Degree, std::size_t N, class T>
inline T horner(const std::array<double, N>& c, T u) {
  static_assert(Degree < static_cast<int>(N));
  T v = u * 0.0 + c[Degree];
#pragma GCC unroll 16
  for (int p = Degree - 1; p >= 0; --p) v = v * u + c[static_cast<std::size_t>(p)];
  return v;
}

/// sin x and cos x for 0 <= x < 2^30 without a library call, so that a loop of them vectorises:
/// x = n π/2 + y with n rounded by the 1.5·2^52 trick and π/2 split in three parts (Cody & Waite;
/// the constants of Cephes' sin.c: each product n × part is exact), then the Taylor polynomials of
/// sin y and cos y on |y| <= π/4 to y¹⁵ and y¹⁶ (remainders below 5e-17) and the quadrant of n.
inline void fast_sincos(double x, double& sine, double& cosine) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kRound = 6755399441055744.0;  // 1.5 · 2^52
  constexpr double kPart1 = 1.57079625129699707031e+00, kPart2 = 7.54978941586159635335e-08,
                   kPart3 = 5.39030252995776476554e-15;
  const double shifted = x * kTwoOverPi + kRound;
  const double n = shifted - kRound;
  const double y = ((x - n * kPart1) - n * kPart2) - n * kPart3;
  const double y2 = y * y;
  const double sy =
      y + y * y2 *
              (-1.0 / 6 +
               y2 * (1.0 / 120 + y2 * (-1.0 / 5040 +
                                       y2 * (1.0 / 362880 +
                                             y2 * (-1.0 / 39916800 +
                                                   y2 * (1.0 / 6227020800 + y2 * (-1.0 / 1307674368000)))))));
  const double cy =
      1.0 +
      y2 * (-0.5 +
            y2 * (1.0 / 24 +
                  y2 * (-1.0 / 720 +
                        y2 * (1.0 / 40320 + y2 * (-1.0 / 3628800 +
                                                  y2 * (1.0 / 479001600 + y2 * (-1.0 / 87178291200 +
                                                                                y2 / 20922789888000.0)))))));
  std::uint64_t bits;
  __builtin_memcpy(&bits, &shifted, sizeof bits);
  const std::uint64_t q = bits & 3u;  // n mod 4 in the low bits of the shifted mantissa
  const bool odd = (q & 1u) != 0, negate_sine = (q & 2u) != 0, negate_cosine = ((q + 1u) & 2u) != 0;
  const double s_abs = odd ? cy : sy, c_abs = odd ? sy : cy;
  sine = negate_sine ? -s_abs : s_abs;
  cosine = negate_cosine ? -c_abs : c_abs;
}

/// Scratch of one evaluation: the phases and the Bessel values of every wavenumber.
struct Workspace {
  Workspace() = default;
  explicit Workspace(const std::vector<double>& k) { resize(k.size()); }
  void resize(std::size_t n) {
    for (auto* v : {&inverse_k, &amplitude_k, &cos_step, &sin_step, &cos_phase, &sin_phase, &j0, &j1})
      v->resize(n);
  }
  std::vector<double> inverse_k, amplitude_k, cos_step, sin_step, cos_phase, sin_phase, j0, j1;
};

/// J₀ and J₁ at x_n = k_n r for first <= n < last (all with k_n r in the interpolants' range),
/// from the phases e^{i k_n r} in the workspace.
template <int Degree>
void hankel_block(Workspace& w, const HankelInterpolants& hi, std::size_t first, std::size_t last, double r) {
  RAILVIB_VERIFY(hi.degree == Degree, "interpolant degree");
  const auto p0 = hi.c[0], q0 = hi.c[1], p1 = hi.c[2], q1 = hi.c[3];
  const double u_scale = 2.0 * kHankelFrom * kHankelFrom / (hi.s_hi - hi.s_lo);
  const double u_shift = (hi.s_lo + hi.s_hi) / (hi.s_hi - hi.s_lo);
  const double inverse_r = 1.0 / r, amplitude_r = 1.0 / std::sqrt(r);
  double* const j0 = w.j0.data();
  double* const j1 = w.j1.data();
  const double* const ik = w.inverse_k.data();
  const double* const ak = w.amplitude_k.data();
  const double* const zc = w.cos_phase.data();
  const double* const zs = w.sin_phase.data();
#pragma omp simd
  for (std::size_t i = first; i < last; ++i) {
    const double inverse_x = ik[i] * inverse_r;
    const double u = u_scale * inverse_x * inverse_x - u_shift;
    const double amplitude = ak[i] * amplitude_r;  // 1/√(πx)
    const double pp0 = horner<Degree>(p0, u), qq0 = horner<Degree>(q0, u) * inverse_x;
    const double pp1 = horner<Degree>(p1, u), qq1 = horner<Degree>(q1, u) * inverse_x;
    // J₀ = [(P₀ + Q₀) cos x + (P₀ − Q₀) sin x]/√(πx), J₁ = [(Q₁ − P₁) cos x + (P₁ + Q₁) sin x]/√(πx).
    j0[i] = amplitude * ((pp0 + qq0) * zc[i] + (pp0 - qq0) * zs[i]);
    j1[i] = amplitude * ((qq1 - pp1) * zc[i] + (pp1 + qq1) * zs[i]);
  }
}

/// J₀ and J₁ at x_n = k_n r < 4 for n < last, by their power series.
void series_block(Workspace& w, const std::vector<double>& k, std::size_t last, double r) {
  const auto& c = series_coefficients();
  double* const j0 = w.j0.data();
  double* const j1 = w.j1.data();
  const double* const kk = k.data();
#pragma omp simd
  for (std::size_t i = 0; i < last; ++i) {
    const double x = kk[i] * r, y = 0.25 * x * x;
    j0[i] = horner<kSeriesTerms - 1>(c[0], y);
    j1[i] = 0.5 * x * horner<kSeriesTerms - 1>(c[1], y);
  }
}

/// The coefficients of one sum as separate real and imaginary parts (for the vector loop).
struct SplitCoefficients {
  explicit SplitCoefficients(const std::vector<Complex>& c) : re(c.size()), im(c.size()) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      re[i] = c[i].real();
      im[i] = c[i].imag();
    }
  }
  std::vector<double> re, im;
};

/// Σ_n c_n J_n (J the Bessel values of the order asked for) as one complex number.
Complex dot(const SplitCoefficients& coefficients, const double* bessel, std::size_t n) {
  const double* const c_re = coefficients.re.data();
  const double* const c_im = coefficients.im.data();
  double re = 0.0, im = 0.0;
#pragma omp simd reduction(+ : re, im)
  for (std::size_t i = 0; i < n; ++i) {
    re += c_re[i] * bessel[i];
    im += c_im[i] * bessel[i];
  }
  return {re, im};
}

/// The sums grouped by Bessel order, for the fused loop: at most two of order 0, two of order 1
/// and one of order 2 (the five ring integrals); other layouts take the two-pass path.
struct SumLayout {
  std::vector<std::size_t> of_order[3];
  [[nodiscard]] bool fused() const {
    return of_order[0].size() <= 2 && of_order[1].size() <= 2 && of_order[2].size() <= 1;
  }
};

/// Rows of the grid summed together by the fused loop: each node's data is loaded once for this
/// many distances (the loop is bound by memory traffic otherwise).
constexpr std::size_t kRowBlock = 4;

/// A vector of doubles of the machine's widest vector unit (GCC vector extension; on a target
/// without one, the compiler splits it into narrower operations).
#if defined(__AVX512F__)
constexpr std::size_t kLanes = 8;
#elif defined(__AVX__)
constexpr std::size_t kLanes = 4;
#else
constexpr std::size_t kLanes = 2;
#endif
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));

inline Lanes load(const double* p) {
  Lanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, Lanes v) { __builtin_memcpy(p, &v, sizeof v); }
inline double horizontal_sum(Lanes v) {
  double t = 0.0;
  for (std::size_t l = 0; l < kLanes; ++l) t += v[l];
  return t;
}

/// For the rows r_b = r + b h, b < Rows, and the wavenumbers first <= n < last (all with
/// k_n r >= 8): J₀ and J₁ by the far interpolants, accumulated into the sums of each row
/// (J₂ = 2J₁/x − J₀), the phases advanced by Rows steps in the same pass. Whole vectors of
/// wavenumbers go through the vector loop, the remainder through the scalar one.
template <int N0, int N1, int N2, std::size_t Rows, int Degree>
void fused_far_block(Workspace& w, const HankelInterpolants& hi,
                     const std::vector<SplitCoefficients>& coefficients, const SumLayout& layout,
                     std::size_t first, std::size_t last, double r, double h, std::vector<Complex>* out) {
  RAILVIB_VERIFY(hi.degree == Degree, "interpolant degree");
  const auto p0 = hi.c[0], q0 = hi.c[1], p1 = hi.c[2], q1 = hi.c[3];
  const double u_scale = 2.0 * kHankelFrom * kHankelFrom / (hi.s_hi - hi.s_lo);
  const double u_shift = (hi.s_lo + hi.s_hi) / (hi.s_hi - hi.s_lo);
  double inverse_r[Rows], amplitude_r[Rows];
  for (std::size_t b = 0; b < Rows; ++b) {
    inverse_r[b] = 1.0 / (r + static_cast<double>(b) * h);
    amplitude_r[b] = std::sqrt(inverse_r[b]);
  }
  const double* const ik = w.inverse_k.data();
  const double* const ak = w.amplitude_k.data();
  double* const zc = w.cos_phase.data();
  double* const zs = w.sin_phase.data();
  const double* const sc = w.cos_step.data();
  const double* const ss = w.sin_step.data();
  // Sum q's real and imaginary coefficients: order 0 (q < N0), order 1, order 2.
  constexpr int kSums = N0 + N1 + N2;
  static_assert(kSums > 0);
  const double* c_re[kSums];
  const double* c_im[kSums];
  std::size_t target[kSums];
  for (int q = 0; q < kSums; ++q) {
    const int order = q < N0 ? 0 : q < N0 + N1 ? 1 : 2;
    const int index = q - (order == 0 ? 0 : order == 1 ? N0 : N0 + N1);
    target[q] = layout.of_order[order][static_cast<std::size_t>(index)];
    c_re[q] = coefficients[target[q]].re.data();
    c_im[q] = coefficients[target[q]].im.data();
  }
  // The same arithmetic on vectors and on scalars (the remainder), T = Lanes or double.
  auto rows_at = [&](auto c, auto s, auto ikv, auto akv, auto step_c, auto step_s, auto coefficient,
                     auto& acc_re, auto& acc_im) {
#pragma GCC unroll 8
    for (std::size_t b = 0; b < Rows; ++b) {
      const auto inverse_x = ikv * inverse_r[b];
      const auto u = u_scale * inverse_x * inverse_x - u_shift;
      const auto amplitude = akv * amplitude_r[b];  // 1/√(πx)
      const auto pp0 = horner<Degree>(p0, u), qq0 = horner<Degree>(q0, u) * inverse_x;
      const auto pp1 = horner<Degree>(p1, u), qq1 = horner<Degree>(q1, u) * inverse_x;
      // J₀ = [(P₀ + Q₀) cos x + (P₀ − Q₀) sin x]/√(πx), J₁ = [(Q₁ − P₁) cos x + (P₁ + Q₁) sin x]/√(πx).
      const auto j0 = amplitude * ((pp0 + qq0) * c + (pp0 - qq0) * s);
      const auto j1 = amplitude * ((qq1 - pp1) * c + (pp1 + qq1) * s);
      const auto j2 = 2.0 * j1 * inverse_x - j0;
#pragma GCC unroll 8
      for (int q = 0; q < kSums; ++q) {
        const auto bessel = q < N0 ? j0 : q < N0 + N1 ? j1 : j2;
        acc_re[b * kSums + q] += coefficient(c_re[q]) * bessel;
        acc_im[b * kSums + q] += coefficient(c_im[q]) * bessel;
      }
      const auto next_c = c * step_c - s * step_s;
      s = c * step_s + s * step_c;
      c = next_c;
    }
    return std::pair(c, s);
  };
  Lanes acc_re[Rows * kSums], acc_im[Rows * kSums];
  for (std::size_t a = 0; a < Rows * kSums; ++a) acc_re[a] = acc_im[a] = Lanes{} * 0.0;
  std::size_t i = first;
  for (; i + kLanes <= last; i += kLanes) {
    const auto [c, s] = rows_at(
        load(zc + i), load(zs + i), load(ik + i), load(ak + i), load(sc + i), load(ss + i),
        [&](const double* p) { return load(p + i); }, acc_re, acc_im);
    store(zc + i, c);
    store(zs + i, s);
  }
  double rest_re[Rows * kSums] = {}, rest_im[Rows * kSums] = {};
  for (; i < last; ++i) {
    const auto [c, s] = rows_at(
        zc[i], zs[i], ik[i], ak[i], sc[i], ss[i], [&](const double* p) { return p[i]; }, rest_re, rest_im);
    zc[i] = c;
    zs[i] = s;
  }
  for (std::size_t b = 0; b < Rows; ++b) {
    for (int q = 0; q < kSums; ++q) {
      const std::size_t a = b * kSums + static_cast<std::size_t>(q);
      out[b][target[q]] +=
          Complex(horizontal_sum(acc_re[a]) + rest_re[a], horizontal_sum(acc_im[a]) + rest_im[a]);
    }
  }
}

/// fused_far_block for the layout's sum counts (each combination its own instance): the
/// wavenumbers up to `distant` with the far interpolants, the others with the distant ones.
template <std::size_t Rows, int N0 = 0, int N1 = 0>
void far_block(Workspace& w, const std::vector<SplitCoefficients>& coefficients, const SumLayout& layout,
               std::size_t first, std::size_t distant, std::size_t last, double r, double h,
               std::vector<Complex>* out) {
  if constexpr (N0 < 2) {
    if (static_cast<int>(layout.of_order[0].size()) > N0)
      return far_block<Rows, N0 + 1, N1>(w, coefficients, layout, first, distant, last, r, h, out);
  }
  if constexpr (N1 < 2) {
    if (static_cast<int>(layout.of_order[1].size()) > N1)
      return far_block<Rows, N0, N1 + 1>(w, coefficients, layout, first, distant, last, r, h, out);
  }
  auto both = [&]<int N2>() {
    if constexpr (N0 + N1 + N2 > 0) {
      fused_far_block<N0, N1, N2, Rows, kFarDegree>(w, far_interpolants(), coefficients, layout, first,
                                                    distant, r, h, out);
      fused_far_block<N0, N1, N2, Rows, kDistantDegree>(w, distant_interpolants(), coefficients, layout,
                                                        distant, last, r, h, out);
    }
  };
  if (layout.of_order[2].empty()) {
    both.template operator()<0>();
  } else {
    both.template operator()<1>();
  }
}

/// Advances the phases of first <= n < last from r to r + h.
void advance_phases(Workspace& w, std::size_t first, std::size_t last) {
  double* const zc = w.cos_phase.data();
  double* const zs = w.sin_phase.data();
  const double* const sc = w.cos_step.data();
  const double* const ss = w.sin_step.data();
#pragma omp simd
  for (std::size_t i = first; i < last; ++i) {
    const double c = zc[i] * sc[i] - zs[i] * ss[i];
    zs[i] = zc[i] * ss[i] + zs[i] * sc[i];
    zc[i] = c;
  }
}

/// The phases e^{i k_n r} at r from sin and cos (the restart of the recurrence).
void restart_phases(Workspace& w, const std::vector<double>& k, double r) {
  for (std::size_t i = 0; i < k.size(); ++i) {
    w.cos_phase[i] = std::cos(k[i] * r);
    w.sin_phase[i] = std::sin(k[i] * r);
  }
}

void validate_terms(const BesselSumTerms& terms, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InvalidInput(fmt::format("uniform_bessel_sums: spacing_m = {}: must be > 0 and finite", spacing));
  if (terms.coefficients.size() != terms.order.size())
    throw InvalidInput("uniform_bessel_sums: one order per coefficient list is needed");
  const auto& k = terms.wavenumber_rad_per_m;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!(k[i] >= 0.0) || !std::isfinite(k[i]) || (i > 0 && k[i] < k[i - 1]))
      throw InvalidInput(fmt::format(
          "uniform_bessel_sums: wavenumber {} = {}: the wavenumbers must be finite, >= 0 and ascending", i,
          k[i]));
  }
  for (std::size_t q = 0; q < terms.order.size(); ++q) {
    if (terms.order[q] < 0 || terms.order[q] > 2)
      throw InvalidInput(
          fmt::format("uniform_bessel_sums: order {} = {}: must be 0, 1 or 2", q, terms.order[q]));
    if (terms.coefficients[q].size() != k.size())
      throw InvalidInput(
          fmt::format("uniform_bessel_sums: coefficient list {} has {} values for {} wavenumbers", q,
                      terms.coefficients[q].size(), k.size()));
  }
}

}  // namespace

std::array<double, 2> fast_bessel_j0_j1(double x) {
  RAILVIB_VERIFY(x >= 0.0, "fast_bessel_j0_j1 needs x >= 0");
  if (x < kSeriesBelow) {
    const auto& c = series_coefficients();
    const double y = 0.25 * x * x;
    return {horner(c[0], kSeriesTerms - 1, y), 0.5 * x * horner(c[1], kSeriesTerms - 1, y)};
  }
  const HankelInterpolants& hi = x < kHankelFrom    ? near_interpolants()
                                 : x < kDistantFrom ? far_interpolants()
                                                    : distant_interpolants();
  const double inverse_x = 1.0 / x;
  const double u =
      (2.0 * kHankelFrom * kHankelFrom * inverse_x * inverse_x - hi.s_lo - hi.s_hi) / (hi.s_hi - hi.s_lo);
  const double amplitude = 1.0 / std::sqrt(std::numbers::pi * x);
  const double p0 = horner(hi.c[0], hi.degree, u), q0 = horner(hi.c[1], hi.degree, u) * inverse_x;
  const double p1 = horner(hi.c[2], hi.degree, u), q1 = horner(hi.c[3], hi.degree, u) * inverse_x;
  const double c = std::cos(x), s_x = std::sin(x);
  return {amplitude * ((p0 + q0) * c + (p0 - q0) * s_x), amplitude * ((q1 - p1) * c + (p1 + q1) * s_x)};
}

std::vector<std::vector<Complex>> uniform_bessel_sums(const BesselSumTerms& terms, double spacing,
                                                      std::size_t count) {
  validate_terms(terms, spacing);
  const std::vector<double>& k = terms.wavenumber_rad_per_m;
  const std::size_t n = k.size(), sums = terms.order.size();
  const bool need_j2 = std::find(terms.order.begin(), terms.order.end(), 2) != terms.order.end();
  Workspace w(k);
  for (std::size_t i = 0; i < n; ++i) {
    w.inverse_k[i] = k[i] > 0.0 ? 1.0 / k[i] : 0.0;
    w.amplitude_k[i] = k[i] > 0.0 ? 1.0 / std::sqrt(std::numbers::pi * k[i]) : 0.0;
    w.cos_step[i] = std::cos(k[i] * spacing);
    w.sin_step[i] = std::sin(k[i] * spacing);
    w.cos_phase[i] = 1.0;
    w.sin_phase[i] = 0.0;
  }
  std::vector<SplitCoefficients> coefficients;
  for (const auto& c : terms.coefficients) coefficients.emplace_back(c);
  SumLayout layout;
  for (std::size_t q = 0; q < sums; ++q) layout.of_order[terms.order[q]].push_back(q);
  const bool fused = layout.fused();
  std::vector<double> j2(n);
  std::vector<std::vector<Complex>> out(count, std::vector<Complex>(sums, 0.0));
  auto first_at = [&](double x, double r) {
    return r == 0.0 ? n : static_cast<std::size_t>(std::lower_bound(k.begin(), k.end(), x / r) - k.begin());
  };
  // Rows in blocks of kRowBlock (which divides kPhaseRestart). The ascending k_n fall in three
  // ranges of x = k_n r: the series below 4, the near interpolants up to 8, the far ones above.
  // The wavenumbers in the far range at the block's first row (nearly every pair of a long grid)
  // are summed for the whole block in one fused pass; the others are tabulated row by row.
  for (std::size_t j0 = 0; j0 < count; j0 += kRowBlock) {
    const std::size_t rows = std::min(kRowBlock, count - j0);
    const double r_first = static_cast<double>(j0) * spacing;
    const std::size_t fused_from = fused ? first_at(kHankelFrom, r_first) : n;
    const std::size_t distant_from = std::max(fused_from, first_at(kDistantFrom, r_first));
    for (std::size_t j = j0; j < j0 + rows; ++j) {
      const double r = static_cast<double>(j) * spacing;
      const std::size_t first_near = std::min(first_at(kSeriesBelow, r), fused_from);
      const std::size_t first_far = std::min(first_at(kHankelFrom, r), fused_from);
      series_block(w, k, first_near, r);
      if (first_near < first_far) hankel_block<kNearDegree>(w, near_interpolants(), first_near, first_far, r);
      if (first_far < fused_from) hankel_block<kFarDegree>(w, far_interpolants(), first_far, fused_from, r);
      if (need_j2) {
        for (std::size_t i = 0; i < fused_from; ++i) {
          const double x = k[i] * r;
          j2[i] = std::abs(x) < 1e-2 ? x * x / 8.0 * (1.0 - x * x / 12.0) : 2.0 * w.j1[i] / x - w.j0[i];
        }
      }
      for (std::size_t q = 0; q < sums; ++q) {
        const double* bessel = terms.order[q] == 0   ? w.j0.data()
                               : terms.order[q] == 1 ? w.j1.data()
                                                     : j2.data();
        out[j][q] = dot(coefficients[q], bessel, fused_from);
      }
      advance_phases(w, 0, fused_from);
    }
    if (fused_from < n) {  // also advances the phases of these wavenumbers by `rows` steps
      const double r0 = static_cast<double>(j0) * spacing;
      if (rows == kRowBlock) {
        far_block<kRowBlock>(w, coefficients, layout, fused_from, distant_from, n, r0, spacing, &out[j0]);
      } else {
        for (std::size_t b = 0; b < rows; ++b)
          far_block<1>(w, coefficients, layout, fused_from, distant_from, n,
                       r0 + static_cast<double>(b) * spacing, spacing, &out[j0 + b]);
      }
    }
    if ((j0 + rows) % kPhaseRestart == 0) restart_phases(w, k, static_cast<double>(j0 + rows) * spacing);
  }
  return out;
}

PointBesselSums::PointBesselSums(BesselSumTerms terms) : terms_(std::move(terms)) {
  validate_terms(terms_, 1.0);
  const auto& k = terms_.wavenumber_rad_per_m;
  inverse_k_.resize(k.size());
  amplitude_k_.resize(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    inverse_k_[i] = k[i] > 0.0 ? 1.0 / k[i] : 0.0;
    amplitude_k_[i] = k[i] > 0.0 ? 1.0 / std::sqrt(std::numbers::pi * k[i]) : 0.0;
  }
  for (const auto& c : terms_.coefficients) {
    std::vector<double> re(c.size()), im(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      re[i] = c[i].real();
      im[i] = c[i].imag();
    }
    coefficients_re_.push_back(std::move(re));
    coefficients_im_.push_back(std::move(im));
  }
}

std::vector<Complex> PointBesselSums::at(double r) const {
  RAILVIB_VERIFY(r >= 0.0 && std::isfinite(r), "PointBesselSums::at needs a finite r >= 0");
  const std::vector<double>& k = terms_.wavenumber_rad_per_m;
  const std::size_t n = k.size(), sums = terms_.order.size();
  // Scratch kept per thread: the calls come by the thousand (receivers × frequencies), and
  // fresh buffers each time cost more in page faults than the sums themselves.
  thread_local Workspace w;
  w.resize(n);
  std::copy(inverse_k_.begin(), inverse_k_.end(), w.inverse_k.begin());
  std::copy(amplitude_k_.begin(), amplitude_k_.end(), w.amplitude_k.begin());
  auto first_at = [&](double x) {
    return r == 0.0 ? n : static_cast<std::size_t>(std::lower_bound(k.begin(), k.end(), x / r) - k.begin());
  };
  const std::size_t first_near = first_at(kSeriesBelow), first_far = first_at(kHankelFrom),
                    first_distant = std::max(first_far, first_at(kDistantFrom));
  double* const zc = w.cos_phase.data();
  double* const zs = w.sin_phase.data();
  const double* const kk = k.data();
#pragma omp simd
  for (std::size_t i = first_near; i < n; ++i) fast_sincos(kk[i] * r, zs[i], zc[i]);
  series_block(w, k, first_near, r);
  if (first_near < first_far) hankel_block<kNearDegree>(w, near_interpolants(), first_near, first_far, r);
  if (first_far < first_distant) hankel_block<kFarDegree>(w, far_interpolants(), first_far, first_distant, r);
  if (first_distant < n) hankel_block<kDistantDegree>(w, distant_interpolants(), first_distant, n, r);
  std::vector<Complex> out(sums);
  std::vector<double> j2;
  for (std::size_t q = 0; q < sums; ++q) {
    const double* bessel = w.j0.data();
    if (terms_.order[q] == 1) bessel = w.j1.data();
    if (terms_.order[q] == 2) {
      if (j2.empty()) {
        j2.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
          const double x = k[i] * r;
          j2[i] = std::abs(x) < 1e-2 ? x * x / 8.0 * (1.0 - x * x / 12.0) : 2.0 * w.j1[i] / x - w.j0[i];
        }
      }
      bessel = j2.data();
    }
    const double* const c_re = coefficients_re_[q].data();
    const double* const c_im = coefficients_im_[q].data();
    double re = 0.0, im = 0.0;
#pragma omp simd reduction(+ : re, im)
    for (std::size_t i = 0; i < n; ++i) {
      re += c_re[i] * bessel[i];
      im += c_im[i] * bessel[i];
    }
    out[q] = {re, im};
  }
  return out;
}

}  // namespace railvib::halfspace
