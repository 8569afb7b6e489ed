// Reads the embedded T2000 case through the installed railvib::pipeline, runs its vehicle–track
// stage and prints what the test checks: the case's title, its sleepers and the static load they
// carry against the vehicle's weight.
#include <cstdio>

#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/track_stage.hpp"

int main() {
  namespace pl = railvib::pipeline;
  const pl::Case c = pl::parse_case(pl::default_case_text(), pl::default_case_name(), ".");
  const pl::TrackRun run = pl::run_track(c);
  double sum_n = 0.0;
  for (const auto& f : run.result.sleeper_force_n) sum_n += f.front();
  std::printf("title: %s\nsleepers: %zu\nstatic sleeper load / vehicle weight: %.6f\n", c.track.title.c_str(),
              run.result.sleeper_x_m.size(), sum_n / run.result.summary.static_vehicle_load_n);
  return 0;
}
