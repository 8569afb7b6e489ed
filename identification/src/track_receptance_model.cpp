// Fast track receptance by sleeper and span condensation (equations in the header).
#include "railvib/identification/track_receptance_model.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "railvib/common/errors.hpp"
#include "railvib/vehicle_track/receptance.hpp"
#include "railvib/vehicle_track/track_structure.hpp"

namespace railvib::identification {

namespace {

using Complex = std::complex<double>;

/// Half-bandwidths of the rail matrices in the (w, θ) node numbering: an element couples the
/// DOFs 2e … 2e + 3.
constexpr int kLowerBandwidth = 3;
constexpr int kUpperBandwidth = 3;
/// Rows of the LAPACK band storage with room for the fill-in of partial pivoting.
constexpr int kBandRows = 2 * kLowerBandwidth + kUpperBandwidth + 1;
constexpr int kDiagonalRow = kLowerBandwidth + kUpperBandwidth;

/// Below this many frequencies evaluate() runs serially.
constexpr long kParallelMinimumFrequencies = 32;

/// |re| + |im|, the pivot size of LAPACK's zgbtf2 (cabs1).
double abs1(Complex z) { return std::abs(z.real()) + std::abs(z.imag()); }

/// A(i, j) in the band storage: ab[j · kBandRows + kDiagonalRow + i − j].
inline Complex& band(Complex* ab, int i, int j) { return ab[j * kBandRows + kDiagonalRow + i - j]; }

/// In-place LU with partial pivoting of a band matrix (LAPACK zgbtf2, unblocked). Returns false
/// on an exactly zero pivot.
bool band_lu(int n, Complex* ab, int* pivots) {
  int last_column = 0;  // last column touched by the interchanges so far (LAPACK's ju)
  for (int j = 0; j < n; ++j) {
    const int below = std::min(kLowerBandwidth, n - 1 - j);
    int pivot_offset = 0;
    double largest = abs1(band(ab, j, j));
    for (int r = 1; r <= below; ++r) {
      const double size = abs1(band(ab, j + r, j));
      if (size > largest) {
        largest = size;
        pivot_offset = r;
      }
    }
    pivots[j] = j + pivot_offset;
    if (largest == 0.0) return false;
    last_column = std::max(last_column, std::min(j + kUpperBandwidth + pivot_offset, n - 1));
    if (pivot_offset != 0) {
      for (int c = j; c <= last_column; ++c) std::swap(band(ab, j, c), band(ab, j + pivot_offset, c));
    }
    const Complex inverse_pivot = 1.0 / band(ab, j, j);
    for (int r = 1; r <= below; ++r) band(ab, j + r, j) *= inverse_pivot;
    for (int c = j + 1; c <= last_column; ++c) {
      const Complex u = band(ab, j, c);
      if (u == 0.0) continue;
      for (int r = 1; r <= below; ++r) band(ab, j + r, c) -= band(ab, j + r, j) * u;
    }
  }
  return true;
}

/// Solves A x = b with the factors of band_lu (LAPACK zgbtrs, no transpose); b is overwritten.
void band_solve(int n, Complex* ab, const int* pivots, Complex* b) {
  for (int j = 0; j < n; ++j) {
    const int below = std::min(kLowerBandwidth, n - 1 - j);
    if (pivots[j] != j) std::swap(b[j], b[pivots[j]]);
    const Complex bj = b[j];
    if (bj == 0.0) continue;
    for (int r = 1; r <= below; ++r) b[j + r] -= band(ab, j + r, j) * bj;
  }
  for (int j = n - 1; j >= 0; --j) {
    b[j] /= band(ab, j, j);
    const Complex bj = b[j];
    for (int i = std::max(0, j - kDiagonalRow); i < j; ++i) b[i] -= band(ab, i, j) * bj;
  }
}

/// A 2 × 2 complex matrix (w, θ of one rail node), row-major.
struct Block {
  Complex a = 0.0, b = 0.0, c = 0.0, d = 0.0;  // [[a, b], [c, d]]
};

Block operator+(const Block& x, const Block& y) { return {x.a + y.a, x.b + y.b, x.c + y.c, x.d + y.d}; }
Block operator-(const Block& x, const Block& y) { return {x.a - y.a, x.b - y.b, x.c - y.c, x.d - y.d}; }
Block operator*(const Block& x, const Block& y) {
  return {x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d};
}
Block transpose(const Block& x) { return {x.a, x.c, x.b, x.d}; }

/// x⁻¹ y; false when x is singular.
bool solve_block(const Block& x, const Block& y, Block& out) {
  const Complex det = x.a * x.d - x.b * x.c;
  if (det == 0.0) return false;
  const Complex inv = 1.0 / det;
  const Block inverse{x.d * inv, -x.b * inv, -x.c * inv, x.a * inv};
  out = inverse * y;
  return true;
}

/// Scratch space of one thread.
struct Workspace {
  Workspace(int sleepers, int interior_dofs, int span_dofs)
      : transfer(static_cast<std::size_t>(sleepers)),
        seat_solution(static_cast<std::size_t>(sleepers)),
        interior(static_cast<std::size_t>(interior_dofs) * kBandRows),
        interior_pivots(static_cast<std::size_t>(interior_dofs)),
        coupling(static_cast<std::size_t>(interior_dofs) * 4),
        coupling_solved(static_cast<std::size_t>(interior_dofs) * 4),
        loaded(static_cast<std::size_t>(span_dofs) * kBandRows),
        loaded_pivots(static_cast<std::size_t>(span_dofs)),
        loaded_solution(static_cast<std::size_t>(span_dofs)) {}
  std::vector<Block> transfer;         ///< T_k of the back substitution u_k = −T_k u_{k±1}
  std::vector<Complex> seat_solution;  ///< w at every sleeper
  std::vector<Complex> interior;       ///< A_ii of one span, band storage
  std::vector<int> interior_pivots;
  std::vector<Complex> coupling;         ///< A_ib: column b at [b · n_i]
  std::vector<Complex> coupling_solved;  ///< A_ii⁻¹ A_ib, same layout
  std::vector<Complex> loaded;           ///< the loaded span with its end impedances, band storage
  std::vector<int> loaded_pivots;
  std::vector<Complex> loaded_solution;
};

void validate_rail(const vehicle_track::TrackModel& t) {
  std::string errors;
  auto check = [&errors](bool ok, const std::string& message) {
    if (!ok) errors += (errors.empty() ? "" : "; ") + message;
  };
  check(t.sleeper_count >= 2, fmt::format("track.sleeper_count = {}: must be >= 2", t.sleeper_count));
  check(t.sleeper_spacing_m > 0.0,
        fmt::format("track.sleeper_spacing_m = {} m: must be > 0 m", t.sleeper_spacing_m));
  check(t.elements_per_span >= 1,
        fmt::format("track.elements_per_span = {}: must be >= 1", t.elements_per_span));
  check(t.rail_youngs_modulus_pa > 0.0,
        fmt::format("track.rail_youngs_modulus_pa = {} Pa: must be > 0 Pa", t.rail_youngs_modulus_pa));
  check(t.rail_second_moment_m4 > 0.0,
        fmt::format("track.rail_second_moment_m4 = {} m^4: must be > 0 m^4", t.rail_second_moment_m4));
  check(t.rail_mass_per_length_kg_per_m > 0.0,
        fmt::format("track.rail_mass_per_length_kg_per_m = {} kg/m: must be > 0 kg/m",
                    t.rail_mass_per_length_kg_per_m));
  check(t.rail_damping_ratio >= 0.0,
        fmt::format("track.rail_damping_ratio = {}: must be >= 0", t.rail_damping_ratio));
  if (!errors.empty()) throw InvalidInput("track receptance model: " + errors);
}

}  // namespace

SeatStiffness seat_stiffness(const vehicle_track::TrackModel& t, double w) {
  const Complex iw(0.0, w);
  const Complex pad = t.railpad_stiffness_n_per_m + iw * t.railpad_damping_n_s_per_m;
  const Complex ballast =
      t.ballast_stiffness_n_per_m + iw * t.ballast_damping_n_s_per_m - w * w * t.sleeper_mass_kg;
  const Complex sum = pad + ballast;
  if (sum == 0.0) {
    throw NumericalError(
        fmt::format("seat stiffness: Z_p + Z_b = 0 at ω = {} rad/s (an undamped sleeper resonance); give the "
                    "railpad or the ballast some damping",
                    w));
  }
  SeatStiffness s;
  s.value_n_per_m = pad * ballast / sum;
  s.d_railpad_stiffness = (ballast * ballast) / (sum * sum);
  s.d_ballast_stiffness = (pad * pad) / (sum * sum);
  s.d_railpad_damping = iw * s.d_railpad_stiffness;
  s.d_ballast_damping = iw * s.d_ballast_stiffness;
  s.d_sleeper_mass = -w * w * s.d_ballast_stiffness;
  return s;
}

TrackReceptanceModel::TrackReceptanceModel(const vehicle_track::TrackModel& track,
                                           ReceptancePosition position)
    : track_(track), position_(position) {
  validate_rail(track);
  const vehicle_track::TrackStructure structure(track);  // for the node layout and locate()
  const vehicle_track::RailPoint point =
      structure.locate(vehicle_track::receptance_point_x_m(track, position));
  dof_count_ = 2 * structure.rail_node_count();
  elements_per_span_ = track.elements_per_span;
  loaded_span_ = point.element / elements_per_span_;
  loaded_element_in_span_ = point.element - loaded_span_ * elements_per_span_;
  rail_loss_per_rad_per_s_ = 2.0 * track.rail_damping_ratio / track.pinned_pinned_rad_per_s();
  for (int a = 0; a < 4; ++a) load_shape_[a] = point.shape[static_cast<std::size_t>(a)];

  // Rail element matrices exactly as TrackStructure assembles them (track_structure.cpp).
  const double h = structure.element_length_m();
  const double ke[4][4] = {{12, 6 * h, -12, 6 * h},
                           {6 * h, 4 * h * h, -6 * h, 2 * h * h},
                           {-12, -6 * h, 12, -6 * h},
                           {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
  const double me[4][4] = {{156, 22 * h, 54, -13 * h},
                           {22 * h, 4 * h * h, 13 * h, -3 * h * h},
                           {54, 13 * h, 156, -22 * h},
                           {-13 * h, -3 * h * h, -22 * h, 4 * h * h}};
  const double k_scale = track.rail_youngs_modulus_pa * track.rail_second_moment_m4 / (h * h * h);
  const double m_scale = track.rail_mass_per_length_kg_per_m * h / 420.0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      element_stiffness_[a][b] = k_scale * ke[a][b];
      element_mass_[a][b] = m_scale * me[a][b];
    }
  }
}

void TrackReceptanceModel::evaluate(const std::vector<double>& angular_frequency,
                                    const std::vector<Complex>& seat, std::vector<Complex>& receptance,
                                    std::vector<Complex>* d_receptance_d_seat) const {
  RAILVIB_VERIFY(angular_frequency.size() == seat.size(), "one seat stiffness per frequency");
  const auto count = static_cast<long>(angular_frequency.size());
  receptance.assign(angular_frequency.size(), 0.0);
  if (d_receptance_d_seat != nullptr) d_receptance_d_seat->assign(angular_frequency.size(), 0.0);
  const int nn = elements_per_span_;
  const int sleepers = track_.sleeper_count;
  const int interior_dofs = 2 * (nn - 1);
  const int span_dofs = 2 * (nn + 1);
  const int left = loaded_span_, right = loaded_span_ + 1;  // the sleepers at the loaded span's ends
  // Span DOF l → boundary index 0..3 (left w, θ, right w, θ), or −1 for an interior DOF.
  auto boundary_index = [span_dofs](int l) {
    return l < 2 ? l : (l >= span_dofs - 2 ? l - span_dofs + 4 : -1);
  };
  long singular_at = -1;
  // Frequencies in parallel, unless called from a parallel region (the multi-start of fit_track)
  // or too few to pay for waking the threads.
  const bool parallel = count >= kParallelMinimumFrequencies && omp_in_parallel() == 0;
#pragma omp parallel if (parallel)
  {
    Workspace work(sleepers, interior_dofs, span_dofs);
#pragma omp for schedule(static)
    for (long i = 0; i < count; ++i) {
      const double w = angular_frequency[static_cast<std::size_t>(i)];
      const Complex stiffness_factor(1.0, w * rail_loss_per_rad_per_s_);
      Complex element[4][4];
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          element[a][b] = stiffness_factor * element_stiffness_[a][b] - (w * w) * element_mass_[a][b];
        }
      }
      bool ok = true;

      // 1. The condensed dynamic stiffness of a span, S = A_bb − A_biᵀ A_ii⁻¹ A_ib (A symmetric).
      Complex span[4][4] = {};
      std::fill(work.interior.begin(), work.interior.end(), Complex(0.0));
      std::fill(work.coupling.begin(), work.coupling.end(), Complex(0.0));
      for (int e = 0; e < nn; ++e) {
        for (int a = 0; a < 4; ++a) {
          for (int b = 0; b < 4; ++b) {
            const int la = 2 * e + a, lb = 2 * e + b;
            const int ba = boundary_index(la), bb = boundary_index(lb);
            if (ba < 0 && bb < 0) {
              band(work.interior.data(), la - 2, lb - 2) += element[a][b];
            } else if (ba < 0) {
              work.coupling[static_cast<std::size_t>(bb * interior_dofs + la - 2)] += element[a][b];
            } else if (bb >= 0) {
              span[ba][bb] += element[a][b];
            }
          }
        }
      }
      if (interior_dofs > 0) {
        ok = band_lu(interior_dofs, work.interior.data(), work.interior_pivots.data());
        if (ok) {
          work.coupling_solved = work.coupling;
          for (int b = 0; b < 4; ++b) {
            band_solve(interior_dofs, work.interior.data(), work.interior_pivots.data(),
                       &work.coupling_solved[static_cast<std::size_t>(b * interior_dofs)]);
          }
          for (int a = 0; a < 4; ++a) {
            for (int b = 0; b < 4; ++b) {
              Complex product = 0.0;
              for (int l = 0; l < interior_dofs; ++l) {
                product += work.coupling[static_cast<std::size_t>(a * interior_dofs + l)] *
                           work.coupling_solved[static_cast<std::size_t>(b * interior_dofs + l)];
              }
              span[a][b] -= product;
            }
          }
        }
      }
      const Block s11{span[0][0], span[0][1], span[1][0], span[1][1]};
      const Block s12{span[0][2], span[0][3], span[1][2], span[1][3]};
      const Block s21 = transpose(s12);
      const Block s22{span[2][2], span[2][3], span[3][2], span[3][3]};
      const Block spring{seat[static_cast<std::size_t>(i)], 0.0, 0.0, 0.0};

      // 2. Condense the track left of the loaded span onto sleeper `left`:
      //    L_0 = s P, L_{k+1} = S22 + s P − S21 (L_k + S11)⁻¹ S12, T_k = (L_k + S11)⁻¹ S12.
      Block end_left = spring;
      for (int k = 0; ok && k < left; ++k) {
        ok = solve_block(end_left + s11, s12, work.transfer[static_cast<std::size_t>(k)]);
        end_left = s22 + spring - s21 * work.transfer[static_cast<std::size_t>(k)];
      }
      // 3. And the track right of it onto sleeper `right`:
      //    R_{N−1} = s P, R_{k−1} = S11 + s P − S12 (R_k + S22)⁻¹ S21, T_k = (R_k + S22)⁻¹ S21.
      Block end_right = spring;
      for (int k = sleepers - 1; ok && k > right; --k) {
        ok = solve_block(end_right + s22, s21, work.transfer[static_cast<std::size_t>(k)]);
        end_right = s11 + spring - s12 * work.transfer[static_cast<std::size_t>(k)];
      }

      // 4. The loaded span between the two end impedances: A u = N.
      if (ok) {
        Complex* ab = work.loaded.data();
        std::fill(work.loaded.begin(), work.loaded.end(), Complex(0.0));
        for (int e = 0; e < nn; ++e) {
          for (int a = 0; a < 4; ++a) {
            for (int b = 0; b < 4; ++b) band(ab, 2 * e + a, 2 * e + b) += element[a][b];
          }
        }
        const int last = span_dofs - 2;
        band(ab, 0, 0) += end_left.a;
        band(ab, 0, 1) += end_left.b;
        band(ab, 1, 0) += end_left.c;
        band(ab, 1, 1) += end_left.d;
        band(ab, last, last) += end_right.a;
        band(ab, last, last + 1) += end_right.b;
        band(ab, last + 1, last) += end_right.c;
        band(ab, last + 1, last + 1) += end_right.d;
        ok = band_lu(span_dofs, ab, work.loaded_pivots.data());
      }
      if (!ok) {
#pragma omp critical(railvib_track_receptance_singular)
        singular_at = i;
        continue;
      }
      const int load_first = 2 * loaded_element_in_span_;
      std::fill(work.loaded_solution.begin(), work.loaded_solution.end(), Complex(0.0));
      for (int a = 0; a < 4; ++a)
        work.loaded_solution[static_cast<std::size_t>(load_first + a)] = load_shape_[a];
      band_solve(span_dofs, work.loaded.data(), work.loaded_pivots.data(), work.loaded_solution.data());
      Complex alpha = 0.0;
      for (int a = 0; a < 4; ++a) {
        alpha += load_shape_[a] * work.loaded_solution[static_cast<std::size_t>(load_first + a)];
      }
      receptance[static_cast<std::size_t>(i)] = alpha;

      // 5. ∂α/∂s = −Σ_k w_k², the sleeper deflections by back substitution.
      if (d_receptance_d_seat != nullptr) {
        Complex w_node = work.loaded_solution[0], theta_node = work.loaded_solution[1];
        Complex sum = w_node * w_node;
        for (int k = left - 1; k >= 0; --k) {
          const Block& t = work.transfer[static_cast<std::size_t>(k)];
          const Complex w_k = -(t.a * w_node + t.b * theta_node);
          theta_node = -(t.c * w_node + t.d * theta_node);
          w_node = w_k;
          sum += w_node * w_node;
        }
        w_node = work.loaded_solution[static_cast<std::size_t>(span_dofs - 2)];
        theta_node = work.loaded_solution[static_cast<std::size_t>(span_dofs - 1)];
        sum += w_node * w_node;
        for (int k = right + 1; k < sleepers; ++k) {
          const Block& t = work.transfer[static_cast<std::size_t>(k)];
          const Complex w_k = -(t.a * w_node + t.b * theta_node);
          theta_node = -(t.c * w_node + t.d * theta_node);
          w_node = w_k;
          sum += w_node * w_node;
        }
        (*d_receptance_d_seat)[static_cast<std::size_t>(i)] = -sum;
      }
    }
  }
  if (singular_at >= 0) {
    throw NumericalError(
        fmt::format("track receptance model: the dynamic stiffness is singular at ω = {} rad/s; add damping",
                    angular_frequency[static_cast<std::size_t>(singular_at)]));
  }
}

std::vector<Complex> TrackReceptanceModel::receptance_m_per_n(const vehicle_track::TrackModel& support,
                                                              const std::vector<double>& frequency_hz) const {
  std::vector<double> w(frequency_hz.size());
  std::vector<Complex> s(frequency_hz.size());
  for (std::size_t i = 0; i < frequency_hz.size(); ++i) {
    if (!(frequency_hz[i] > 0.0) || !std::isfinite(frequency_hz[i])) {
      throw InvalidInput(fmt::format(
          "track receptance model: frequency_hz[{}] = {} Hz: must be finite and > 0 Hz", i, frequency_hz[i]));
    }
    w[i] = 2.0 * std::numbers::pi * frequency_hz[i];
    s[i] = seat_stiffness(support, w[i]).value_n_per_m;
  }
  std::vector<Complex> alpha;
  evaluate(w, s, alpha);
  return alpha;
}

}  // namespace railvib::identification
