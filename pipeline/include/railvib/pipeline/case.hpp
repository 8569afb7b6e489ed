// A railvib case read once, in memory: every block the stages read, checked together (DESIGN.md
// "Case files"). The stages of pipeline/ take a Case; the program's verbs and the Python module
// read one with read_case (from a file, or the embedded Brussels T2000 case) and declare which
// blocks they read (CaseBlocks): the others are skipped, so that a case holding only a verb's
// blocks runs that verb, and a misspelt block is still an error.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "railvib/common/case_reader.hpp"
#include "railvib/common/shared_blocks.hpp"
#include "railvib/metrics/assessment_options.hpp"
#include "railvib/soil/fe_simulation.hpp"
#include "railvib/vehicle_track/case_blocks.hpp"

namespace railvib::pipeline {

/// The groups of top-level blocks of a case, as flags: a verb reads a union of them.
enum class CaseBlocks : unsigned {
  none = 0,
  /// [title], [vehicle], [track], [contact], [defect], [simulation], [receptance]
  vehicle_track = 1u << 0,
  soil = 1u << 1,         ///< [[soil.layers]]
  receivers = 1u << 2,    ///< [[receivers]]
  halfspace = 1u << 3,    ///< [halfspace]
  soil_fe = 1u << 4,      ///< [soil_fe]
  domain_size = 1u << 5,  ///< [domain_size] (checked only: the validation case reads it)
  assessment = 1u << 6,   ///< [assessment]
  all = (1u << 7) - 1,
};
[[nodiscard]] constexpr CaseBlocks operator|(CaseBlocks a, CaseBlocks b) {
  return static_cast<CaseBlocks>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}
[[nodiscard]] constexpr bool has(CaseBlocks set, CaseBlocks block) {
  return (static_cast<unsigned>(set) & static_cast<unsigned>(block)) != 0;
}

/// A case as the stages use it. Blocks not read keep their defaults (empty soil, no receivers).
struct Case {
  std::string source;                    ///< the case file, or the embedded case's name (for messages)
  std::string text;                      ///< the TOML text as read (run.json records it verbatim)
  std::filesystem::path base_directory;  ///< relative paths in the case resolve against it
  CaseBlocks blocks = CaseBlocks::none;  ///< the blocks read
  vehicle_track::TrackCase track;
  std::vector<SoilLayer> layers;
  std::vector<Receiver> receivers;
  std::optional<HalfspaceBlock> halfspace;
  soil::FeSoilOptions soil_fe;
  metrics::AssessmentOptions assessment;
};

/// The embedded Brussels T2000 case (datasets/brussels_t2000/case.toml) and its name in messages.
[[nodiscard]] const char* default_case_text();
[[nodiscard]] const char* default_case_name();

/// Reads `blocks` of a case file (the embedded case for an empty name, with a note in the log)
/// and skips the others; [calibration] (the record of a fit) is always skipped. InvalidInput lists
/// every problem found, with its key and line.
[[nodiscard]] Case read_case(const std::string& case_file, CaseBlocks blocks = CaseBlocks::all);
/// The same from text; `source_name` stands for the file in messages.
[[nodiscard]] Case parse_case(const std::string& text, const std::string& source_name,
                              const std::filesystem::path& base_directory,
                              CaseBlocks blocks = CaseBlocks::all);

/// Marks every top-level block outside `read` as known, and [calibration], for a reader that reads
/// the blocks of `read` itself (reject_unknown_keys then catches misspelt blocks only).
void skip_case_blocks(CaseTable& root, CaseBlocks read);

/// The text of a case file, or the embedded case for an empty name; InvalidInput naming the file
/// when it cannot be read.
[[nodiscard]] std::string case_text_or_default(const std::string& case_file);

/// What the halfspace method needs of the case: soil, surface receivers, the [halfspace] grid and
/// damped layers (the response of an undamped soil is singular on the real frequency axis).
/// InvalidInput naming the key otherwise; a warning for damping below 1e-4.
void check_halfspace_inputs(const Case& c);
/// What the FE soil needs of the case: soil and receivers; `who` names the stage in the message
/// ("the FE soil", "`soil`").
void check_fe_inputs(const Case& c, const std::string& who);
/// check_halfspace_inputs or check_fe_inputs for `method` ("halfspace" or "fe").
void check_soil_method_inputs(const Case& c, const std::string& method);

}  // namespace railvib::pipeline
