// Timing of the vehicle–track model (railvib::vehicle_track).
//
// BM_VehicleTrack_PaperCase     simulate_track on the Brussels T2000 case of Kouroussis et al.
//                               (2009): 0.6 s simulated, 100 sleepers, N_n = 4 elements per span,
//                               linear contact, 1 mm step filtered by the wheel radius. The
//                               requirement is < 1 s wall time on one core.
// BM_VehicleTrack_SleeperCount  the same case with 50, 100, 200 and 400 sleepers, with a fitted
//                               complexity in the sleeper count N; the 100-sleeper run is the
//                               baseline for the ratios in docs/benchmarks.md.
// BM_VehicleTrack_Receptance    the driving-point receptance of the default track at mid-span,
//                               10–2000 Hz every 5 Hz.
//
// Counters: simulated_seconds_per_wall_second (rate, wall clock), steps (IDA internal steps per
// run), dofs (unknowns of the coupled system), frequencies. Build with the `bench` preset
// (Release) and run as in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <string>

#include "railvib/vehicle_track/coupled_system.hpp"
#include "railvib/vehicle_track/model.hpp"
#include "railvib/vehicle_track/receptance.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"

namespace railvib::vehicle_track {
namespace {

/// The sleeper counts of the sweep; 100 is the paper case and the baseline.
constexpr int kSleeperCounts[] = {50, 100, 200, 400};

/// Receptance grid of `railvib receptance` for the shipped case.
constexpr double kReceptanceFminHz = 10.0;
constexpr double kReceptanceFmaxHz = 2000.0;
constexpr double kReceptanceDfHz = 5.0;

/// Runs simulate_track on `track_case` once per iteration and sets the counters.
void run_track_case(benchmark::State& state, const TrackCase& track_case) {
  const int dofs = CoupledSystem(track_case).dof_count();
  long steps = 0;
  for (auto _ : state) {
    TrackResult result = simulate_track(track_case);
    steps = result.integration.steps;
    benchmark::DoNotOptimize(result);
    benchmark::ClobberMemory();
  }
  const auto iterations = static_cast<double>(state.iterations());
  // kIsRate divides by the benchmark's time, which is the wall time under UseRealTime().
  state.counters["simulated_seconds_per_wall_second"] =
      benchmark::Counter(track_case.integration.duration_s * iterations, benchmark::Counter::kIsRate);
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps));
  state.counters["dofs"] = benchmark::Counter(static_cast<double>(dofs));
  state.counters["sleepers"] = benchmark::Counter(static_cast<double>(track_case.track.sleeper_count));
}

void BM_VehicleTrack_PaperCase(benchmark::State& state) { run_track_case(state, TrackCase{}); }
BENCHMARK(BM_VehicleTrack_PaperCase)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VehicleTrack_SleeperCount(benchmark::State& state) {
  TrackCase track_case;
  track_case.track.sleeper_count = static_cast<int>(state.range(0));
  run_track_case(state, track_case);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_VehicleTrack_SleeperCount)
    ->ArgName("sleepers")
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (int n : kSleeperCounts) b->Arg(n);
    })
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Complexity();

void BM_VehicleTrack_Receptance(benchmark::State& state) {
  const TrackModel track;
  std::size_t frequencies = 0;
  for (auto _ : state) {
    auto samples = track_receptance(track, ReceptancePosition::midspan, kReceptanceFminHz, kReceptanceFmaxHz,
                                    kReceptanceDfHz);
    frequencies = samples.size();
    benchmark::DoNotOptimize(samples.data());
    benchmark::ClobberMemory();
  }
  state.counters["frequencies"] = benchmark::Counter(static_cast<double>(frequencies));
  state.counters["frequencies_per_second"] =
      benchmark::Counter(static_cast<double>(frequencies) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["dofs"] = benchmark::Counter(static_cast<double>(CoupledSystem(track, {}).dof_count()));
}
BENCHMARK(BM_VehicleTrack_Receptance)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace railvib::vehicle_track

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const railvib::vehicle_track::TrackCase paper_case;
  benchmark::AddCustomContext("railvib.case", paper_case.title);
  benchmark::AddCustomContext("railvib.paper_case",
                              "duration_s=" + std::to_string(paper_case.integration.duration_s) +
                                  " sleepers=" + std::to_string(paper_case.track.sleeper_count) +
                                  " elements_per_span=" + std::to_string(paper_case.track.elements_per_span) +
                                  " contact=" + railvib::vehicle_track::to_string(paper_case.contact.law) +
                                  " defect=" + railvib::vehicle_track::to_string(paper_case.defect.kind));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
