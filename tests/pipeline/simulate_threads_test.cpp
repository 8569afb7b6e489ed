// The chain in memory on one and on four threads: the halfspace bins, the band's convergence
// checks and the metrics are computed in parallel, each item on its own, so the numbers must be
// the same bit for bit whatever the thread count (the test suite otherwise runs single-threaded,
// OMP_NUM_THREADS=1). The shipped case at a fixed band of 150 Hz (about 5 s).
#include <gtest/gtest.h>
#include <omp.h>

#include "railvib/common/case_editor.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/simulate.hpp"

namespace railvib::pipeline {
namespace {

Case fixed_band_case() {
  const std::string text =
      with_case_values(default_case_text(), default_case_name(), {{"halfspace.fmax_hz", 150.0}});
  return parse_case(text, default_case_name(), ".");
}

TEST(SimulateThreads, OneAndFourThreadsGiveTheSameNumbers) {
  const Case c = fixed_band_case();
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  const SimulateResult one = simulate(c);
  omp_set_num_threads(4);
  const SimulateResult four = simulate(c);
  omp_set_num_threads(threads_before);
  ASSERT_EQ(one.soil->velocity_m_per_s.size(), four.soil->velocity_m_per_s.size());
  for (std::size_t j = 0; j < one.soil->velocity_m_per_s.size(); ++j) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(one.soil->velocity_m_per_s[j][k], four.soil->velocity_m_per_s[j][k]) << "receiver " << j;
    }
  }
  ASSERT_EQ(one.metrics.size(), four.metrics.size());
  for (std::size_t j = 0; j < one.metrics.size(); ++j) {
    EXPECT_EQ(one.metrics[j].ppv_vector_sum_m_per_s, four.metrics[j].ppv_vector_sum_m_per_s);
    EXPECT_EQ(one.metrics[j].kb_fmax, four.metrics[j].kb_fmax);
    EXPECT_EQ(one.metrics[j].components[2].band_rms_m_per_s, four.metrics[j].components[2].band_rms_m_per_s);
  }
  // Control: the test sees a change of the input (a faster vehicle).
  Case faster = c;
  faster.track.vehicle.speed_m_per_s *= 1.2;
  EXPECT_NE(simulate(faster).metrics[0].ppv_vector_sum_m_per_s, one.metrics[0].ppv_vector_sum_m_per_s);
}

}  // namespace
}  // namespace railvib::pipeline
