#include "railvib/pipeline/assess_stage.hpp"

#include <fmt/format.h>

#include <exception>

#include "railvib/common/errors.hpp"

namespace railvib::pipeline {

std::vector<metrics::ReceiverRecord> receiver_records(const SoilResponse& r) {
  RAILVIB_VERIFY(!r.velocity_m_per_s.empty() && r.velocity_m_per_s.size() == r.receivers.size(),
                 "a velocity record per receiver");
  const std::size_t n = r.velocity_m_per_s.front()[0].size();
  RAILVIB_VERIFY(n >= 2, "records of at least two samples");
  // As metrics::read_receiver_records forms them from the time column.
  const double first = r.time_origin_s, last = r.time_origin_s + static_cast<double>(n - 1) * r.dt_s;
  const double dt = (last - first) / static_cast<double>(n - 1);
  std::vector<metrics::ReceiverRecord> records;
  for (std::size_t j = 0; j < r.receivers.size(); ++j) {
    metrics::ReceiverRecord record;
    record.name = r.receivers[j].name;
    record.x_m = r.receivers[j].x_m;
    record.y_m = r.receivers[j].y_m;
    record.z_m = r.receivers[j].z_m;
    record.dt_s = dt;
    record.start_time_s = first;
    record.vx_m_per_s = r.velocity_m_per_s[j][0];
    record.vy_m_per_s = r.velocity_m_per_s[j][1];
    record.vz_m_per_s = r.velocity_m_per_s[j][2];
    records.push_back(std::move(record));
  }
  return records;
}

std::vector<metrics::ReceiverMetrics> assess(const std::vector<metrics::ReceiverRecord>& records,
                                             const metrics::AssessmentOptions& options,
                                             const std::string& source) {
  // The receivers in parallel, each on its own (compute_receiver_metrics is thread-safe); the first
  // failure in the receivers' order is thrown.
  std::vector<metrics::ReceiverMetrics> results(records.size());
  std::vector<std::exception_ptr> failures(records.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < static_cast<long>(records.size()); ++j) {
    const auto i = static_cast<std::size_t>(j);
    try {
      results[i] = metrics::compute_receiver_metrics(records[i], options);
    } catch (...) {
      failures[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& failure : failures) {
    if (!failure) continue;
    try {
      std::rethrow_exception(failure);
    } catch (const InvalidInput& e) {
      throw InvalidInput(fmt::format("{}: {}", source, e.what()));
    }
  }
  return results;
}

std::vector<metrics::ReceiverMetrics> assess(const Case& c, const SoilResponse& response,
                                             const std::string& source) {
  RAILVIB_VERIFY(has(c.blocks, CaseBlocks::assessment), "the case's [assessment] block is read");
  return assess(receiver_records(response), c.assessment, source);
}

}  // namespace railvib::pipeline
