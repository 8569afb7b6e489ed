// Timing of the axisymmetric soil model (railvib::soil, axisymmetric.hpp): one frequency of the
// frequency domain (assembly of K* + iωC − ω²M with the matched layer, sparse LU, solve) and
// one explicit time-domain run, against the number of degrees of freedom.
//
// BM_AxisymmetricFrequency/n   a square of n × n elements of 0.25 m (the last quarter a matched
//                              layer), the paper's homogeneous soil at 40 Hz, u_z at 8 m.
// BM_AxisymmetricTime/n        the same square without the layer: 0.08 s of a 30 ms pulse.
// Counter dofs: 2 × nodes. One thread (OMP_NUM_THREADS=1): the frequency sweep parallelises
// over frequencies, not inside one.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "railvib/soil/axisymmetric.hpp"

namespace railvib::soil {
namespace {

std::vector<SoilLayer> soil() {
  SoilLayer s;
  s.youngs_modulus_pa = 250e6;
  s.poisson_ratio = 0.3;
  s.density_kg_per_m3 = 1500.0;
  s.damping_ratio = 0.0002;
  return {s};
}

AxisymmetricMeshSpec square(int n, bool matched_layer) {
  AxisymmetricMeshSpec spec;
  spec.element_size_m = 0.25;
  const double side = 0.25 * n;
  spec.pml_thickness_m = matched_layer ? 0.25 * side : 0.0;
  spec.radius_m = spec.depth_m = side - spec.pml_thickness_m;
  spec.load_radius_m = 0.5;
  return spec;
}

void BM_AxisymmetricFrequency(benchmark::State& state) {
  const auto profile = soil();
  const AxisymmetricModel model = axisymmetric_model(square(static_cast<int>(state.range(0)), true), profile);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        axisymmetric_vertical_flexibility(model, profile, 2.0 * std::numbers::pi * 40.0, {8.0}));
  }
  state.counters["dofs"] = static_cast<double>(model.mass_kg_per_rad.size());
}

void BM_AxisymmetricTime(benchmark::State& state) {
  const auto profile = soil();
  const AxisymmetricModel model =
      axisymmetric_model(square(static_cast<int>(state.range(0)), false), profile);
  std::vector<double> force;
  for (double t = 0.0; t <= 0.08; t += 2.5e-4)
    force.push_back(t < 0.03 ? 1e4 * std::pow(std::sin(std::numbers::pi * t / 0.03), 2) : 0.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(axisymmetric_time_response(model, force, 2.5e-4, {8.0}, 0.08));
  state.counters["dofs"] = static_cast<double>(model.mass_kg_per_rad.size());
}

BENCHMARK(BM_AxisymmetricFrequency)
    ->ArgName("n")
    ->Arg(48)
    ->Arg(96)
    ->Arg(192)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_AxisymmetricTime)
    ->ArgName("n")
    ->Arg(48)
    ->Arg(96)
    ->Arg(192)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace railvib::soil

BENCHMARK_MAIN();
