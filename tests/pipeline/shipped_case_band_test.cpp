// The shipped case's default band (halfspace.fmax_hz = "auto"): its PPV within 2 % of a reference
// at twice the band it chose, for every receiver. The reference extends the same superposition
// to 2 f_B (the bins below are shared, so the two differ only by the band); the track model runs
// in-process on the shipped case file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/halfspace/site_response.hpp"
#include "railvib/metrics/assessment_options.hpp"
#include "railvib/pipeline/converged_superposition.hpp"
#include "railvib/vehicle_track/case_blocks.hpp"
#include "railvib/vehicle_track/track_simulation.hpp"
#include "railvib_test.hpp"

namespace railvib::pipeline {
namespace {

double vector_ppv(const std::array<std::vector<double>, 3>& v) {
  double peak = 0.0;
  for (std::size_t i = 0; i < v[2].size(); ++i)
    peak = std::max(peak, std::sqrt(v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]));
  return peak;
}

TEST(ShippedCaseBand, DefaultPpvIsWithinTwoPercentOfAReferenceAtTwiceTheChosenBand) {
  CaseDocument document = CaseDocument::parse_file(test::default_case_path());
  CaseTable root = document.root();
  const vehicle_track::TrackCase track_case = vehicle_track::read_track_case(document, root);
  const auto layers = read_soil_layers(root);
  const auto receivers = read_receivers(root);
  const auto block = read_halfspace_block(root);
  const metrics::AssessmentOptions assessment = metrics::read_assessment_block(root);
  ASSERT_TRUE(block && block->fmax_auto) << "the shipped case sets halfspace.fmax_hz = \"auto\"";
  const vehicle_track::TrackResult track = vehicle_track::simulate_track(track_case);

  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::preloaded;
  loads.dt_s = track.time_s[1] - track.time_s[0];
  for (double x : track.sleeper_x_m) loads.centres_m.emplace_back(x, 0.0);
  loads.forces_n = track.sleeper_force_n;
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::rectangle;
  loads.footprint.length_m = block->sleeper_length_m;
  loads.footprint.width_m = block->sleeper_width_m;
  loads.footprint.angle_rad = 0.5 * std::numbers::pi;
  BandConvergenceOptions rule;
  rule.ceiling_hz = block->fmax_ceiling_hz;
  rule.first_band_number = assessment.first_band_number();
  rule.last_band_number = assessment.last_band_number();
  rule.band_method = assessment.band_method;
  const halfspace::WavenumberIntegrationOptions integration{.kmax_factor = 4.0};  // as `railvib halfspace`
  const ConvergedSuperposition chosen = converged_superposition(layers, loads, receivers, rule, integration);
  ASSERT_TRUE(chosen.converged);

  halfspace::SuperpositionSpectra reference(layers, loads, receivers, 2.0 * chosen.band_limit_hz,
                                            integration);
  reference.extend_to(2.0 * chosen.band_limit_hz);
  const halfspace::ReceiverVelocities at_twice = reference.velocities(2.0 * chosen.band_limit_hz);
  for (std::size_t j = 0; j < receivers.size(); ++j) {
    const double ppv = vector_ppv(chosen.velocities.velocity_m_per_s[j]);
    const double ppv_reference = vector_ppv(at_twice.velocity_m_per_s[j]);
    std::printf("%s: PPV %.4f mm/s at %.1f Hz, %.4f mm/s at %.1f Hz (%+.2f %%)\n", receivers[j].name.c_str(),
                1e3 * ppv, chosen.band_limit_hz, 1e3 * ppv_reference, 2.0 * chosen.band_limit_hz,
                100.0 * (ppv / ppv_reference - 1.0));
    EXPECT_TRUE(test::is_close(ppv, ppv_reference, 0.02, 0.0)) << receivers[j].name;
  }
  // Control: the 100 Hz band the shipped case used to have misses the reference at 2 m by far.
  halfspace::SuperpositionSpectra low(layers, loads, receivers, 100.0, integration);
  low.extend_to(100.0);
  const double ppv_100 = vector_ppv(low.velocities(100.0).velocity_m_per_s[0]);
  EXPECT_FALSE(test::is_close(ppv_100, vector_ppv(at_twice.velocity_m_per_s[0]), 0.02, 0.0));
}

}  // namespace
}  // namespace railvib::pipeline
