// The verbs of the railvib program in one table: each with its place on the command line, the
// case blocks it reads, and the function that declares its arguments (commands/<verb>.cpp). main
// builds the command line from the table and runs the verb the user named.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "railvib/pipeline/case.hpp"

namespace railvib::app {

/// What runs a parsed verb: its exit code (errors propagate as exceptions; main maps them).
using VerbAction = std::function<int()>;

struct Verb {
  const char* path;     ///< "track", or "calibrate track" for a verb under a group
  const char* summary;  ///< the help line
  /// The case blocks the verb reads (pipeline::read_case skips the others); none for verbs that
  /// read no case or read it their own way (validate, report).
  pipeline::CaseBlocks blocks;
  /// Declares the verb's arguments on its subcommand and returns what runs it.
  VerbAction (*define)(CLI::App& command);
};

/// A group of verbs on the command line ("calibrate") and its help line.
struct VerbGroup {
  const char* name;
  const char* summary;
};
[[nodiscard]] const std::vector<VerbGroup>& verb_groups();

/// The verbs in the order of the help text; groups ("calibrate") first appear with their first verb.
[[nodiscard]] const std::vector<Verb>& verbs();

/// The case blocks `path` reads (its table entry); InvalidInput for an unknown verb.
[[nodiscard]] pipeline::CaseBlocks case_blocks_of(const std::string& path);

// The verbs' argument declarations (commands/<verb>.cpp).
VerbAction define_check(CLI::App& command);
VerbAction define_track(CLI::App& command);
VerbAction define_receptance(CLI::App& command);
VerbAction define_halfspace(CLI::App& command);
VerbAction define_soil(CLI::App& command);
VerbAction define_simulate(CLI::App& command);
VerbAction define_calibrate_track(CLI::App& command);
VerbAction define_calibrate_soil(CLI::App& command);
VerbAction define_synthesize(CLI::App& command);
VerbAction define_validate(CLI::App& command);
VerbAction define_report(CLI::App& command);
VerbAction define_assess(CLI::App& command);

}  // namespace railvib::app
