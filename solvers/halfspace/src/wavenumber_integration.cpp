#include "railvib/halfspace/wavenumber_integration.hpp"

#include <fmt/format.h>
#include <math.h>  // POSIX j1 (glibc): the disc's shape factor

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "railvib/common/errors.hpp"
#include "railvib/halfspace/bessel_sums.hpp"
#include "railvib/halfspace/gauss_legendre.hpp"
#include "railvib/halfspace/lamb_closed_form.hpp"
#include "railvib/halfspace/static_closed_form.hpp"

namespace railvib::halfspace {

namespace detail {

/// One Gauss–Kronrod panel: its nodes' integrands (zz, xz, ½(xx + yy), ½(xx − yy), zx) and its
/// error estimate.
struct Panel {
  double a = 0.0, b = 0.0;
  std::array<std::array<std::complex<double>, 5>, 15> values;
  double error = 0.0, l1 = 0.0;
};

}  // namespace detail

namespace {

using Complex = std::complex<double>;
using Kernel = std::array<Complex, 5>;  // zz, xz, ½(xx + yy), ½(xx − yy), zx integrands
const Complex kI(0.0, 1.0);
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Gauss–Kronrod 7–15 on [−1, 1] (QUADPACK qk15): Kronrod abscissae from the end inwards; the
// odd ones (1, 3, 5, 7) are the Gauss nodes.
constexpr std::array<double, 8> kKronrodNodes = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kKronrodWeights = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kGaussWeights = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
constexpr int kPanelNodes = 15;

/// Largest Gauss–Legendre order of one receiver-quadrature sub-panel.
constexpr int kMaxGaussOrder = 128;

/// Gauss–Legendre order that integrates P periods of an oscillation times a kernel resolved by
/// Kronrod-15 to ~1e-12 (measured: 13 nodes for 2 periods, 43 for 16, 72 for 32).
int oscillation_order(double periods) { return static_cast<int>(std::ceil(2.2 * periods + 12.0)); }

/// The integrands of the five ring integrals at one wavenumber, before quadrature weights.
class KernelFunction {
 public:
  KernelFunction(const std::vector<SoilLayer>& profile, ComplexFrequency omega, AxisymmetricShape shape,
                 double disc_radius, RingComponents components)
      : profile_(profile), omega_(omega), shape_(shape), a_(disc_radius), components_(components) {
    const SoilLayer& top = profile.front();
    nu_ = top.poisson_ratio;
    mu_ = top.shear_modulus_pa() * Complex(1.0, 2.0 * top.damping_ratio);
  }

  /// The flexibility of the profile at k (SH only when horizontal loads are wanted).
  [[nodiscard]] SurfaceFlexibility flexibility(double k) const {
    return surface_flexibility(profile_, k, omega_, components_.horizontal);
  }

  /// (G − G⁰)(k) for the five integrals (no shape factor, no tail term, no k).
  [[nodiscard]] Kernel remainder(double k) const {
    const SurfaceFlexibility f = flexibility(k);
    const Complex mk = mu_ * k;
    const Complex zz0 = (1.0 - nu_) / mk, xz0 = -kI * (1.0 - 2.0 * nu_) / (2.0 * mk);
    const Complex sum0 = (2.0 - nu_) / (2.0 * mk), difference0 = -nu_ / (2.0 * mk);
    return {f.zz - zz0, f.xz - xz0, 0.5 * (f.xx + f.yy) - sum0, 0.5 * (f.xx - f.yy) - difference0,
            f.zx + xz0};
  }

  /// The full integrand: (G − G⁰ − T) S k / (2π), with −i on the J₁ terms.
  [[nodiscard]] Kernel integrand(double k, const Complex tail[5], double kappa) const {
    Kernel c = remainder(k);
    const double q = k * k + kappa * kappa;
    if (kappa > 0.0) {
      const double t_j0 = 1.0 / (q * std::sqrt(q)), t_j1 = k / (q * q), t_j2 = k * k / (q * q * std::sqrt(q));
      c[0] -= tail[0] * t_j0;
      c[1] -= tail[1] * t_j1;
      c[2] -= tail[2] * t_j0;
      c[3] -= tail[3] * t_j2;
      c[4] -= tail[4] * t_j1;
    }
    double s = 1.0;
    if (shape_ == AxisymmetricShape::disc) {
      const double x = k * a_;
      s = x < 1e-4 ? 1.0 - x * x / 8.0 : 2.0 * ::j1(x) / x;
    }
    const double scale = s * k / kTwoPi;
    c[0] *= scale;
    c[1] *= -kI * scale;
    c[2] *= scale;
    c[3] *= scale;
    c[4] *= -kI * scale;
    if (!components_.vertical) c[0] = 0.0;
    if (!components_.radial) c[1] = 0.0;
    if (!components_.horizontal) c[2] = c[3] = c[4] = 0.0;
    return c;
  }

 private:
  const std::vector<SoilLayer>& profile_;
  ComplexFrequency omega_;
  AxisymmetricShape shape_;
  double a_;
  RingComponents components_;
  double nu_ = 0.0;
  Complex mu_;
};

using detail::Panel;

double panel_node(const Panel& p, int i) {
  const double centre = 0.5 * (p.a + p.b), half = 0.5 * (p.b - p.a);
  return i < 7 ? centre - half * kKronrodNodes[static_cast<std::size_t>(i)]
               : centre + half * kKronrodNodes[static_cast<std::size_t>(14 - i)];
}

double panel_weight(const Panel& p, int i) {
  return 0.5 * (p.b - p.a) * kKronrodWeights[static_cast<std::size_t>(i < 7 ? i : 14 - i)];
}

/// Barycentric weights of the 15 Kronrod nodes of a panel (in panel order, t ∈ [−1, 1]).
const std::array<double, kPanelNodes>& kronrod_barycentric_weights() {
  static const std::array<double, kPanelNodes> weights = [] {
    std::array<double, kPanelNodes> t{}, w{};
    for (int i = 0; i < kPanelNodes; ++i) {
      t[static_cast<std::size_t>(i)] = i < 7 ? -kKronrodNodes[static_cast<std::size_t>(i)]
                                             : kKronrodNodes[static_cast<std::size_t>(14 - i)];
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
      double product = 1.0;
      for (std::size_t j = 0; j < t.size(); ++j) {
        if (j != i) product *= t[i] - t[j];
      }
      w[i] = 1.0 / product;
    }
    return w;
  }();
  return weights;
}

/// The integrand inside a converged panel from its 15 Kronrod values: the degree-14
/// interpolating polynomial in the second barycentric form (Berrut & Trefethen 2004), for the
/// listed components (the others zero). The adaptivity has resolved the integrand on the panel
/// to the Kronrod–Gauss estimate, so this costs ~0.1 µs where an evaluation of the layered
/// kernel costs ~3 µs.
Kernel interpolate_in_panel(const Panel& p, double k, const std::vector<int>& components) {
  const double t = (k - 0.5 * (p.a + p.b)) / (0.5 * (p.b - p.a));
  const auto& w = kronrod_barycentric_weights();
  std::array<double, kPanelNodes> c{};
  double denominator = 0.0;
  for (int i = 0; i < kPanelNodes; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const double ti = i < 7 ? -kKronrodNodes[ii] : kKronrodNodes[static_cast<std::size_t>(14 - i)];
    if (t == ti) return p.values[ii];
    c[ii] = w[ii] / (t - ti);
    denominator += c[ii];
  }
  Kernel out{};
  for (int m : components) {
    const auto mm = static_cast<std::size_t>(m);
    Complex numerator = 0.0;
    for (std::size_t i = 0; i < kPanelNodes; ++i) numerator += c[i] * p.values[i][mm];
    out[mm] = numerator / denominator;
  }
  return out;
}

template <class Integrand>
Panel evaluate_panel(double a, double b, const Integrand& f) {
  Panel p;
  p.a = a;
  p.b = b;
  for (int i = 0; i < kPanelNodes; ++i) p.values[static_cast<std::size_t>(i)] = f(panel_node(p, i));
  const double half = 0.5 * (b - a);
  for (std::size_t m = 0; m < 5; ++m) {
    Complex kronrod = 0.0, gauss = 0.0;
    for (int i = 0; i < kPanelNodes; ++i) {
      const Complex v = p.values[static_cast<std::size_t>(i)][m];
      const int j = i < 7 ? i : 14 - i;  // index into the half-tables
      kronrod += kKronrodWeights[static_cast<std::size_t>(j)] * v;
      p.l1 += half * kKronrodWeights[static_cast<std::size_t>(j)] * std::abs(v);
      if (j % 2 == 1) gauss += kGaussWeights[static_cast<std::size_t>(j / 2)] * v;
    }
    p.error += half * std::abs(kronrod - gauss);
  }
  return p;
}

/// A surface-wave pole k_p (Im k_p < 0) near the sample k0 of a scan with spacing h, from a
/// secant fit of 1/G, which is linear in k near a simple pole; nullopt unless it is sharp.
template <class Scalar>
std::optional<Complex> refine_pole(double k0, double h, const Scalar& g) {
  double k1 = k0, dk = 0.25 * h;
  Complex pole(k0, 0.0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    const Complex g1 = 1.0 / g(k1), g2 = 1.0 / g(k1 + dk);
    const Complex slope = (g2 - g1) / dk;
    if (!(std::abs(slope) > 0.0)) return std::nullopt;
    pole = k1 - g1 / slope;
    const double step = std::abs(pole.real() - k1);
    k1 = pole.real();
    dk = std::max(std::abs(pole.imag()), 1e-12 * std::abs(k1));
    if (!(k1 > 0.0) || std::abs(k1 - k0) > 2.0 * h) return std::nullopt;
    if (step < 1e-3 * dk) break;
  }
  if (std::abs(pole.imag()) > 4.0 * h) return std::nullopt;
  return pole;
}

}  // namespace

double wavenumber_limit_rad_per_m(const std::vector<SoilLayer>& profile, ComplexFrequency omega,
                                  AxisymmetricShape shape, double disc_radius_m,
                                  const WavenumberIntegrationOptions& options) {
  double slowest_shear = INFINITY;
  for (const SoilLayer& layer : profile)
    slowest_shear = std::min(slowest_shear, layer.shear_wave_speed_m_per_s());
  double kmax = options.kmax_factor * std::abs(omega) / slowest_shear;
  if (profile.size() > 1) kmax = std::max(kmax, 12.0 / profile.front().thickness_m);
  if (shape == AxisymmetricShape::disc) kmax = std::max(kmax, options.disc_kmax_radii / disc_radius_m);
  return kmax;
}

RingIntegrator::RingIntegrator(const std::vector<SoilLayer>& profile, ComplexFrequency omega,
                               double max_distance_m, AxisymmetricShape shape, double disc_radius_m,
                               RingComponents components, const WavenumberIntegrationOptions& options)
    : components_(components), shape_(shape), disc_radius_m_(disc_radius_m), max_distance_m_(max_distance_m) {
  RAILVIB_VERIFY(!profile.empty(), "the soil profile has no layer");
  RAILVIB_VERIFY(max_distance_m > 0.0, "the largest distance must be > 0");
  RAILVIB_VERIFY(shape == AxisymmetricShape::point || disc_radius_m > 0.0, "the disc radius must be > 0");
  const SoilLayer& top = profile.front();
  poisson_ratio_ = top.poisson_ratio;
  mu_ = top.shear_modulus_pa() * Complex(1.0, 2.0 * top.damping_ratio);
  for (auto& b : tail_) b = 0.0;

  // Wave speeds and the wavenumber range.
  const double w = std::abs(omega.real());
  double fastest_shear = 0.0, slowest_rayleigh = INFINITY;
  std::vector<double> breakpoints{0.0};
  for (const SoilLayer& layer : profile) {
    const double cs = layer.shear_wave_speed_m_per_s(), cp = layer.compression_wave_speed_m_per_s();
    fastest_shear = std::max(fastest_shear, cs);
    slowest_rayleigh = std::min(slowest_rayleigh, cs * rayleigh_to_shear_speed_ratio(layer.poisson_ratio));
    if (w > 0.0) {
      breakpoints.push_back(w / cp);
      breakpoints.push_back(w / cs);
    }
  }
  double kmax = wavenumber_limit_rad_per_m(profile, omega, shape, disc_radius_m, options);
  if (!(kmax > 0.0)) kmax = 1.0 / max_distance_m;  // homogeneous and static: nothing to integrate
  summary_.kmax_rad_per_m = kmax;

  const KernelFunction kernel(profile, omega, shape, disc_radius_m, components);

  // Tail terms (point load): B such that T(k_max) equals the remainder there.
  if (shape == AxisymmetricShape::point) {
    kappa_ = kmax / 8.0;
    const Kernel r = kernel.remainder(kmax);
    const double q = kmax * kmax + kappa_ * kappa_;
    tail_[0] = r[0] * q * std::sqrt(q);
    tail_[1] = r[1] * q * q / kmax;
    tail_[2] = r[2] * q * std::sqrt(q);
    tail_[3] = r[3] * q * q * std::sqrt(q) / (kmax * kmax);
    tail_[4] = r[4] * q * q / kmax;
  }

  // Sharp surface-wave poles (Rayleigh/P–SV and Love/SH) from a scan of |G| on the real axis.
  if (w > 0.0) {
    const double lo = w / (1.001 * fastest_shear), hi = std::min(w / (0.85 * slowest_rayleigh), kmax);
    const int samples = options.pole_scan_samples;
    const double h = (hi - lo) / samples;
    std::vector<SurfaceFlexibility> scan(static_cast<std::size_t>(samples + 1));
    for (int i = 0; i <= samples; ++i) scan[static_cast<std::size_t>(i)] = kernel.flexibility(lo + i * h);
    auto add_poles = [&](auto component, std::vector<Complex>& found) {
      for (int i = 1; i < samples; ++i) {
        const double m = std::abs(component(scan[static_cast<std::size_t>(i)]));
        if (!(m > std::abs(component(scan[static_cast<std::size_t>(i - 1)])) &&
              m >= std::abs(component(scan[static_cast<std::size_t>(i + 1)]))))
          continue;
        const auto pole =
            refine_pole(lo + i * h, h, [&](double k) { return component(kernel.flexibility(k)); });
        if (!pole) continue;
        found.push_back(*pole);
        const double gamma = std::abs(pole->imag());
        for (double s : {0.0, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0}) {
          for (double sign : {-1.0, 1.0}) {
            const double k = pole->real() + sign * s * gamma;
            if (k > 0.0 && k < kmax) breakpoints.push_back(k);
          }
        }
      }
    };
    add_poles([](const SurfaceFlexibility& f) { return f.zz; }, summary_.rayleigh_poles);
    if (components.horizontal)
      add_poles([](const SurfaceFlexibility& f) { return f.yy; }, summary_.love_poles);
  }
  breakpoints.push_back(kmax);
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(
      std::remove_if(breakpoints.begin(), breakpoints.end(), [&](double k) { return k > kmax; }),
      breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end(),
                                [&](double a, double b) { return b - a <= 1e-14 * kmax; }),
                    breakpoints.end());
  if (breakpoints.back() < kmax) breakpoints.push_back(kmax);

  // Initial panels: no wider than kmax / 16; the oscillation of J(k r) is handled afterwards.
  const double widest = kmax / 8.0;
  const auto f = [&](double k) { return kernel.integrand(k, tail_, kappa_); };
  std::vector<Panel> panels;
  for (std::size_t i = 0; i + 1 < breakpoints.size(); ++i) {
    const double a = breakpoints[i], b = breakpoints[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / widest)));
    for (int j = 0; j < n; ++j)
      panels.push_back(evaluate_panel(a + (b - a) * j / n, a + (b - a) * (j + 1) / n, f));
  }

  // Global adaptivity: bisect the panel with the largest error until the sum meets the target.
  auto by_error = [](const Panel& x, const Panel& y) { return x.error < y.error; };
  std::make_heap(panels.begin(), panels.end(), by_error);
  double error = 0.0, l1 = 0.0;
  for (const Panel& p : panels) {
    error += p.error;
    l1 += p.l1;
  }
  while (error > options.relative_tolerance * l1) {
    if (static_cast<int>(panels.size()) >= options.max_panels) {
      throw NumericalError(fmt::format(
          "wavenumber integration at {:.6g} Hz did not reach the relative tolerance {:.1e} within "
          "max_panels = {} (estimate {:.2e}); raise max_panels, loosen the tolerance, or give the soil "
          "some damping (damping_ratio >= 1e-4)",
          omega.real() / kTwoPi, options.relative_tolerance, options.max_panels, error / l1));
    }
    std::pop_heap(panels.begin(), panels.end(), by_error);
    const Panel worst = panels.back();
    panels.pop_back();
    const double middle = 0.5 * (worst.a + worst.b);
    Panel left = evaluate_panel(worst.a, middle, f), right = evaluate_panel(middle, worst.b, f);
    error += left.error + right.error - worst.error;
    l1 += left.l1 + right.l1 - worst.l1;
    for (Panel* p : {&left, &right}) {
      panels.push_back(*p);
      std::push_heap(panels.begin(), panels.end(), by_error);
    }
  }
  summary_.panels = static_cast<int>(panels.size());
  summary_.error_estimate = l1 > 0.0 ? error / l1 : 0.0;

  build_receiver_quadrature(panels, options);
  summary_.nodes = static_cast<int>(node_count_);
}

void RingIntegrator::build_receiver_quadrature(const std::vector<Panel>& panels,
                                               const WavenumberIntegrationOptions& options) {
  // A panel spanning P < 0.5 periods of J(k r_max) (the narrow panels around poles, where the
  // kernel varies fast and J slowly) keeps the 7 Gauss nodes of its Kronrod rule, whose error the
  // adaptivity has just bounded; one of P < 1.36 keeps its 15 Kronrod nodes; a wider one gets
  // Gauss–Legendre nodes of order 2.2 P + 12 (at most 128 per sub-panel) from the interpolated
  // kernel; `oversampling` scales P (tests double it). (Gauss nodes up to P = 1, or one
  // Gauss–Legendre rule over runs of wide panels, save under 10 % of the tram superposition's
  // time and move the ring integrals at r_max by 1–7e-7 of the near response: not worth it.)
  // One sum per component asked for, with its Bessel order; the nodes come out ascending, panel
  // by panel in order of k.
  BesselSumTerms terms;
  auto want = [&](int component, int order) {
    sum_components_.push_back(component);
    terms.order.push_back(order);
  };
  if (components_.vertical) want(0, 0);
  if (components_.radial || components_.horizontal) want(1, 1);
  if (components_.horizontal) {
    want(2, 0);
    want(3, 2);
    want(4, 1);
  }
  const std::size_t sums = sum_components_.size();
  terms.coefficients.resize(sums);
  auto add = [&](double k, double weight, const Kernel& value) {
    terms.wavenumber_rad_per_m.push_back(k);
    for (std::size_t q = 0; q < sums; ++q)
      terms.coefficients[q].push_back(weight * value[static_cast<std::size_t>(sum_components_[q])]);
  };
  std::size_t expected = 0;
  for (const Panel& p : panels)
    expected += kPanelNodes + 3 * static_cast<std::size_t>((p.b - p.a) / (kTwoPi / max_distance_m_));
  terms.wavenumber_rad_per_m.reserve(expected);
  for (auto& c : terms.coefficients) c.reserve(expected);
  std::vector<const Panel*> ordered;
  for (const Panel& p : panels) ordered.push_back(&p);
  std::sort(ordered.begin(), ordered.end(), [](const Panel* x, const Panel* y) { return x->a < y->a; });
  const double period = kTwoPi / max_distance_m_;
  for (const Panel* panel : ordered) {
    const Panel& p = *panel;
    const double periods = options.oscillation_oversampling * (p.b - p.a) / period;
    if (oscillation_order(periods) <= kPanelNodes) {
      const bool gauss_only = periods < 0.5;
      for (int i = 0; i < kPanelNodes; ++i) {
        const int j = i < 7 ? i : 14 - i;
        if (gauss_only && j % 2 == 0) continue;
        const double weight = gauss_only ? 0.5 * (p.b - p.a) * kGaussWeights[static_cast<std::size_t>(j / 2)]
                                         : panel_weight(p, i);
        add(panel_node(p, i), weight, p.values[static_cast<std::size_t>(i)]);
      }
      continue;
    }
    const int pieces = static_cast<int>(std::ceil(periods / 48.0));
    const int order = std::min(kMaxGaussOrder, oscillation_order(periods / pieces));
    const GaussLegendreRule& rule = gauss_legendre(order);
    for (int j = 0; j < pieces; ++j) {
      const double a = p.a + (p.b - p.a) * j / pieces, b = p.a + (p.b - p.a) * (j + 1) / pieces;
      const double centre = 0.5 * (a + b), half = 0.5 * (b - a);
      for (int i = 0; i < order; ++i) {
        const double k = centre + half * rule.nodes[static_cast<std::size_t>(i)];
        add(k, half * rule.weights[static_cast<std::size_t>(i)], interpolate_in_panel(p, k, sum_components_));
      }
    }
  }
  node_count_ = terms.wavenumber_rad_per_m.size();
  sums_ = std::make_shared<const PointBesselSums>(std::move(terms));
}

RingResponse RingIntegrator::static_part(double r) const {
  if (shape_ == AxisymmetricShape::point) {
    RAILVIB_VERIFY(r > 0.0, "a point load's static response is singular at r = 0");
    const double nu = poisson_ratio_;
    const Complex s = 1.0 / (4.0 * std::numbers::pi * mu_ * r);
    return {2.0 * (1.0 - nu) * s, -(1.0 - 2.0 * nu) * s, (2.0 - nu) * s, -nu * s, (1.0 - 2.0 * nu) * s};
  }
  const Eigen::Matrix3d f = static_disc_flexibility(1.0, poisson_ratio_, disc_radius_m_, r, 0.0);
  return {f(2, 2) / mu_, f(0, 2) / mu_, 0.5 * (f(0, 0) + f(1, 1)) / mu_, 0.5 * (f(1, 1) - f(0, 0)) / mu_,
          f(2, 0) / mu_};
}

RingResponse RingIntegrator::at(double r, bool include_static) const {
  RAILVIB_VERIFY(r >= 0.0 && r <= max_distance_m_ * (1.0 + 1e-12),
                 fmt::format("distance {} m outside [0, {}] m", r, max_distance_m_));
  const std::vector<Complex> sums = sums_->at(r);
  Complex values[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  for (std::size_t q = 0; q < sum_components_.size(); ++q) values[sum_components_[q]] = sums[q];
  RingResponse ring{values[0], values[1], values[2], values[3], values[4]};
  add_closed_forms(ring, r, include_static);
  return ring;
}

void RingIntegrator::add_closed_forms(RingResponse& ring, double r, bool include_static) const {
  // Closed-form transforms of the tail terms; beyond κr = 45 they are below 3e-20 of their value
  // at r = 0 (e^{−x}, and K₀(x) < e^{−x} for x > 1), far below the integration tolerance.
  if (kappa_ > 0.0 && kappa_ * r < 45.0) {
    const double e = std::exp(-kappa_ * r) / kTwoPi;
    const double k0 = r > 0.0 ? r * std::cyl_bessel_k(0.0, kappa_ * r) / (2.0 * kTwoPi) : 0.0;
    ring.vertical_z += tail_[0] * e / kappa_;
    ring.vertical_r += -kI * tail_[1] * k0;
    ring.horizontal_sum += tail_[2] * e / kappa_;
    ring.horizontal_difference += tail_[3] * r * e / 3.0;
    ring.horizontal_z += -kI * tail_[4] * k0;
  }
  if (include_static) {
    const RingResponse s = static_part(r);
    ring.vertical_z += s.vertical_z;
    ring.vertical_r += s.vertical_r;
    ring.horizontal_sum += s.horizontal_sum;
    ring.horizontal_difference += s.horizontal_difference;
    ring.horizontal_z += s.horizontal_z;
  }
  if (!components_.vertical) ring.vertical_z = 0.0;
  if (!components_.radial) ring.vertical_r = 0.0;
  if (!components_.horizontal) ring.horizontal_sum = ring.horizontal_difference = ring.horizontal_z = 0.0;
}

std::vector<RingResponse> RingIntegrator::on_grid(double spacing, std::size_t count,
                                                  bool include_static) const {
  RAILVIB_VERIFY(spacing > 0.0, "the grid spacing must be > 0");
  const double last = count > 0 ? static_cast<double>(count - 1) * spacing : 0.0;
  RAILVIB_VERIFY(last <= max_distance_m_ * (1.0 + 1e-12),
                 fmt::format("distance {} m outside [0, {}] m", last, max_distance_m_));
  const auto sums = uniform_bessel_sums(sums_->terms(), spacing, count);
  std::vector<RingResponse> out(count);
  for (std::size_t j = 0; j < count; ++j) {
    Complex values[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
    for (std::size_t q = 0; q < sum_components_.size(); ++q) values[sum_components_[q]] = sums[j][q];
    RingResponse ring{values[0], values[1], values[2], values[3], values[4]};
    add_closed_forms(ring, static_cast<double>(j) * spacing, include_static);
    out[j] = ring;
  }
  return out;
}

Eigen::Matrix3cd ring_flexibility(const RingResponse& ring, double dx, double dy) {
  const double r = std::hypot(dx, dy);
  const double c = r > 0.0 ? dx / r : 1.0, s = r > 0.0 ? dy / r : 0.0;
  const double c2 = c * c - s * s, s2 = 2.0 * s * c;  // cos 2θ, sin 2θ
  Eigen::Matrix3cd f;
  // Columns: load along x, y, z (down); rows: u_x, u_y, u_z (down).
  f(0, 0) = ring.horizontal_sum - ring.horizontal_difference * c2;
  f(1, 0) = -ring.horizontal_difference * s2;
  f(2, 0) = ring.horizontal_z * c;
  f(0, 1) = -ring.horizontal_difference * s2;
  f(1, 1) = ring.horizontal_sum + ring.horizontal_difference * c2;
  f(2, 1) = ring.horizontal_z * s;
  f(0, 2) = ring.vertical_r * c;
  f(1, 2) = ring.vertical_r * s;
  f(2, 2) = ring.vertical_z;
  return f;
}

}  // namespace railvib::halfspace
