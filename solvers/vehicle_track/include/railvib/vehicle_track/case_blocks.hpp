// Reading the vehicle–track blocks of a case file: [vehicle], [track], [contact], [defect],
// [simulation] and [receptance]. Every key is checked (docs/input.md lists them with their units,
// defaults and rules); problems are recorded in the document, not thrown one by one.
#pragma once

#include "railvib/common/case_reader.hpp"
#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

/// Reads the vehicle–track blocks of `root` (other blocks are left to their readers) and the
/// cross-block rules (wheels stay on the modelled rail, the defect lies on it). A measured
/// defect profile is read from its CSV, relative to the case file. Call
/// document.throw_if_errors() afterwards.
TrackCase read_track_case(CaseDocument& document, CaseTable& root);

}  // namespace railvib::vehicle_track
