// The metrics stage in memory: the vibration metrics and guideline verdicts of the soil stage's
// receiver velocities (validation/metrics, docs/theory.md "Vibration metrics").
#pragma once

#include <string>
#include <vector>

#include "railvib/metrics/receiver_metrics.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/pipeline/soil_stage.hpp"

namespace railvib::pipeline {

/// The receivers' records of a soil response with their positions, sampled as receivers.csv holds
/// them (t_i = time_origin_s + i dt_s, dt_s the mean step of that time column), so that the
/// metrics of a response in memory and of its receivers.csv agree to the last bit.
[[nodiscard]] std::vector<metrics::ReceiverRecord> receiver_records(const SoilResponse& response);

/// The metrics of each record under `options`; an InvalidInput of the metrics names `source` (the
/// records' file, or the stage that made them).
[[nodiscard]] std::vector<metrics::ReceiverMetrics> assess(
    const std::vector<metrics::ReceiverRecord>& records, const metrics::AssessmentOptions& options,
    const std::string& source);

/// The metrics of a soil response under the case's [assessment] block.
[[nodiscard]] std::vector<metrics::ReceiverMetrics> assess(const Case& c, const SoilResponse& response,
                                                           const std::string& source);

}  // namespace railvib::pipeline
