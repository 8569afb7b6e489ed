// Timing of the layered-halfspace Green's functions (railvib::halfspace).
//
// BM_Halfspace_IssueCase          frequency_sweep on a three-layer site over a halfspace
//                                 (E 80/200/400 MPa, h 2/4/6 m, halfspace 704 MPa, ν 0.3,
//                                 ρ 1800–2100 kg/m³, β 0.02), a uniform disc (circle) load of
//                                 radius 0.5 m at the origin, u_z only (RingComponents
//                                 {true,false,false}; `railvib halfspace` also evaluates u_r
//                                 for frf.csv), 64 receivers at 1..64 m, 1024 frequencies
//                                 200 i / 1024 Hz, i = 1..1024. The requirement is
//                                 <= 10 s wall time on 2 cores (OMP_NUM_THREADS=2).
// BM_Halfspace_IssueCasePointLoad the same with a vertical point load.
// BM_Halfspace_Receivers          16 and 64 receivers at 256 frequencies (16 is the baseline).
// BM_Halfspace_Frequencies        256 and 1024 frequencies at 16 receivers (256 is the baseline).
// BM_Halfspace_ShippedTram        the shipped case's tram superposition (its own track run, soil and
//                                 receivers; k_max = 4 ω/c_S as `railvib halfspace --loads`) at
//                                 f_B = 100 … 1600 Hz: the cost against the band limit.
// BM_BesselSums_Fast / _Glibc     the ring table's sums (4 000 wavenumbers × 3 000 distances, J₀
//                                 and J₁) by uniform_bessel_sums and by glibc's j0, j1.
// BM_Halfspace_Tram               receiver_velocities for 100 sleeper loads (2.5 × 0.25 m
//                                 rectangles at 90°, x = (k − 50)·0.6 m), 4 receivers at
//                                 y = 2, 8, 16, 32 m, 0.6 s at Δt = 1e-4 s with smooth synthetic
//                                 forces; band limit 100 Hz (the default) and 200 Hz. The
//                                 requirement is <= 10 s wall time.
//
// The CPU column of Google Benchmark is the main thread's CPU time only; compare wall times.
// Counters: receivers, frequencies, sources, bins (frequencies evaluated by the synthesis).
// Build with the `bench` preset (Release) and run as in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <math.h>  // glibc j0, j1 for the baseline of the Bessel sums

#include <complex>
#include <filesystem>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/bessel_sums.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/halfspace/surface_response.hpp"
#include "railvib/vehicle_track/case_blocks.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"

namespace railvib::halfspace {
namespace {

SoilLayer layer(double thickness_m, double youngs_pa, double density) {
  SoilLayer soil;
  soil.thickness_m = thickness_m;
  soil.youngs_modulus_pa = youngs_pa;
  soil.poisson_ratio = 0.3;
  soil.density_kg_per_m3 = density;
  soil.damping_ratio = 0.02;
  return soil;
}

/// The three-layer site of the issue over a halfspace.
std::vector<SoilLayer> issue_profile() {
  return {layer(2.0, 80e6, 1800.0), layer(4.0, 200e6, 1900.0), layer(6.0, 400e6, 2000.0),
          layer(std::numeric_limits<double>::infinity(), 704e6, 2100.0)};
}

/// `count` receivers evenly spaced on the x axis between 1 and 64 m.
std::vector<Eigen::Vector2d> receiver_offsets(int count) {
  std::vector<Eigen::Vector2d> offsets;
  for (int j = 0; j < count; ++j) {
    const double r = count == 1 ? 1.0 : 1.0 + 63.0 * j / (count - 1);
    offsets.emplace_back(r, 0.0);
  }
  return offsets;
}

/// `count` real angular frequencies evenly spaced up to 200 Hz (excluding 0).
std::vector<ComplexFrequency> frequencies(int count) {
  std::vector<ComplexFrequency> omegas;
  for (int i = 1; i <= count; ++i) omegas.emplace_back(2.0 * std::numbers::pi * 200.0 * i / count, 0.0);
  return omegas;
}

SurfaceLoad circle_load() {
  SurfaceLoad load;
  load.shape = SurfaceLoad::Shape::disc;
  load.radius_m = 0.5;
  return load;
}

void run_sweep(benchmark::State& state, int receivers, int frequency_count,
               SurfaceLoad load = circle_load()) {
  const auto profile = issue_profile();
  const auto offsets = receiver_offsets(receivers);
  const auto omegas = frequencies(frequency_count);
  for (auto _ : state) {
    auto result = frequency_sweep(profile, omegas, load, offsets, RingComponents{true, false, false});
    benchmark::DoNotOptimize(result.data());
    benchmark::ClobberMemory();
  }
  state.counters["receivers"] = benchmark::Counter(receivers);
  state.counters["frequencies"] = benchmark::Counter(frequency_count);
}

void BM_Halfspace_IssueCase(benchmark::State& state) { run_sweep(state, 64, 1024); }
BENCHMARK(BM_Halfspace_IssueCase)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_Halfspace_IssueCasePointLoad(benchmark::State& state) { run_sweep(state, 64, 1024, SurfaceLoad{}); }
BENCHMARK(BM_Halfspace_IssueCasePointLoad)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_Halfspace_Receivers(benchmark::State& state) {
  run_sweep(state, static_cast<int>(state.range(0)), 256);
}
BENCHMARK(BM_Halfspace_Receivers)
    ->ArgName("receivers")
    ->Arg(16)
    ->Arg(64)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_Halfspace_Frequencies(benchmark::State& state) {
  run_sweep(state, 16, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Halfspace_Frequencies)
    ->ArgName("frequencies")
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

/// 100 sleeper loads: a static preload plus a smooth passing-axle pulse per sleeper.
VerticalLoads tram_loads() {
  constexpr int kSleepers = 100;
  constexpr double kDt = 1e-4;
  constexpr int kSamples = 6001;   // 0.6 s
  constexpr double kSpeed = 20.0;  // m/s, the pulse travels along x
  VerticalLoads loads;
  loads.dt_s = kDt;
  loads.footprint.shape = SurfaceLoad::Shape::rectangle;
  loads.footprint.length_m = 2.5;
  loads.footprint.width_m = 0.25;
  loads.footprint.angle_rad = std::numbers::pi / 2.0;
  for (int k = 0; k < kSleepers; ++k) {
    const double x = (k - 50) * 0.6;
    loads.centres_m.emplace_back(x, 0.0);
    std::vector<double> force(kSamples);
    for (int i = 0; i < kSamples; ++i) {
      const double t = i * kDt;
      const double d = x - (-30.0 + kSpeed * t);  // distance to the axle
      force[i] = 2000.0 + 20000.0 * std::exp(-d * d / (2.0 * 0.8 * 0.8));
    }
    loads.forces_n.push_back(std::move(force));
  }
  return loads;
}

void BM_Halfspace_Tram(benchmark::State& state) {
  const auto profile = issue_profile();
  const VerticalLoads loads = tram_loads();
  std::vector<Receiver> receivers;
  receivers.push_back(Receiver{"r2", 0.0, 2.0, 0.0});
  receivers.push_back(Receiver{"r8", 0.0, 8.0, 0.0});
  receivers.push_back(Receiver{"r16", 0.0, 16.0, 0.0});
  receivers.push_back(Receiver{"r32", 0.0, 32.0, 0.0});
  const double band_limit_hz = static_cast<double>(state.range(0));
  std::size_t bins = 0;
  for (auto _ : state) {
    auto result = receiver_velocities(profile, loads, receivers, band_limit_hz);
    bins = result.frequencies;
    benchmark::DoNotOptimize(result.velocity_m_per_s.data());
    benchmark::ClobberMemory();
  }
  state.counters["sources"] = benchmark::Counter(static_cast<double>(loads.centres_m.size()));
  state.counters["receivers"] = benchmark::Counter(static_cast<double>(receivers.size()));
  state.counters["bins"] = benchmark::Counter(static_cast<double>(bins));
}
BENCHMARK(BM_Halfspace_Tram)
    ->ArgName("band_limit_hz")
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

/// The shipped T2000 case: its sleeper forces (the track model run once), soil and receivers.
struct ShippedTram {
  std::vector<SoilLayer> layers;
  std::vector<Receiver> receivers;
  VerticalLoads loads;
};

const ShippedTram& shipped_tram() {
  static const ShippedTram tram = [] {
    ShippedTram t;
    CaseDocument document = CaseDocument::parse_file(std::filesystem::path(RAILVIB_SOURCE_DIR) / "datasets" /
                                                     "brussels_t2000" / "case.toml");
    CaseTable root = document.root();
    const vehicle_track::TrackCase track_case = vehicle_track::read_track_case(document, root);
    t.layers = read_soil_layers(root);
    t.receivers = read_receivers(root);
    const auto block = read_halfspace_block(root);
    const vehicle_track::TrackResult track = vehicle_track::simulate_track(track_case);
    t.loads.dt_s = track.time_s[1] - track.time_s[0];
    for (double x : track.sleeper_x_m) t.loads.centres_m.emplace_back(x, 0.0);
    t.loads.forces_n = track.sleeper_force_n;
    t.loads.footprint.shape = SurfaceLoad::Shape::rectangle;
    t.loads.footprint.length_m = block->sleeper_length_m;
    t.loads.footprint.width_m = block->sleeper_width_m;
    t.loads.footprint.angle_rad = std::numbers::pi / 2.0;
    return t;
  }();
  return tram;
}

/// The superposition of `railvib halfspace --loads` on the shipped case (k_max = 4 ω/c_S) at one
/// band limit: the cost against f_B of docs/benchmarks.md.
void BM_Halfspace_ShippedTram(benchmark::State& state) {
  const ShippedTram& tram = shipped_tram();
  const double band_limit_hz = static_cast<double>(state.range(0));
  const WavenumberIntegrationOptions integration{.kmax_factor = 4.0};
  std::size_t bins = 0;
  for (auto _ : state) {
    auto result = receiver_velocities(tram.layers, tram.loads, tram.receivers, band_limit_hz, integration);
    bins = result.frequencies;
    benchmark::DoNotOptimize(result.velocity_m_per_s.data());
    benchmark::ClobberMemory();
  }
  state.counters["bins"] = benchmark::Counter(static_cast<double>(bins));
}
BENCHMARK(BM_Halfspace_ShippedTram)
    ->ArgName("band_limit_hz")
    ->Arg(100)
    ->Arg(200)
    ->Arg(400)
    ->Arg(800)
    ->Arg(1600)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

/// Σ_n c_n J₀(k_n r_j) and Σ_n c_n J₁(k_n r_j) for 4 000 wavenumbers and 3 000 distances (the tram
/// case's ring table near 1 kHz): uniform_bessel_sums against the same sums with glibc's j0, j1.
BesselSumTerms table_terms() {
  BesselSumTerms terms;
  for (int i = 0; i < 4000; ++i) terms.wavenumber_rad_per_m.push_back(150.0 * (i + 0.5) / 4000.0);
  terms.order = {0, 1};
  for (int q = 0; q < 2; ++q) {
    std::vector<std::complex<double>> c;
    for (int i = 0; i < 4000; ++i) c.emplace_back(std::cos(0.1 * i + q), std::sin(0.07 * i));
    terms.coefficients.push_back(std::move(c));
  }
  return terms;
}
constexpr double kTableSpacing = 0.011;
constexpr std::size_t kTableRows = 3000;

void BM_BesselSums_Fast(benchmark::State& state) {
  const BesselSumTerms terms = table_terms();
  for (auto _ : state) {
    auto sums = uniform_bessel_sums(terms, kTableSpacing, kTableRows);
    benchmark::DoNotOptimize(sums.data());
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(4000.0 * kTableRows, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BesselSums_Fast)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BesselSums_Glibc(benchmark::State& state) {
  const BesselSumTerms terms = table_terms();
  for (auto _ : state) {
    std::vector<std::complex<double>> sums(2 * kTableRows);
    for (std::size_t j = 0; j < kTableRows; ++j) {
      const double r = static_cast<double>(j) * kTableSpacing;
      for (std::size_t n = 0; n < terms.wavenumber_rad_per_m.size(); ++n) {
        const double x = terms.wavenumber_rad_per_m[n] * r;
        sums[2 * j] += terms.coefficients[0][n] * ::j0(x);
        sums[2 * j + 1] += terms.coefficients[1][n] * ::j1(x);
      }
    }
    benchmark::DoNotOptimize(sums.data());
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(4000.0 * kTableRows, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BesselSums_Glibc)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace railvib::halfspace

BENCHMARK_MAIN();
