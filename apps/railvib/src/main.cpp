// railvib: ground vibration from railway vehicles crossing track defects.
// Exit codes: 0 success, 1 runtime or numerical error, 2 bad usage or bad input.
//
// The command line is built from the verb table (commands/verb_table.hpp): each verb declares its
// arguments in commands/<verb>.cpp; main parses, sets up the log and runs the verb named.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "commands/verb_table.hpp"
#include "railvib/common/errors.hpp"

namespace {

using railvib::app::Verb;
using railvib::app::VerbAction;

/// The subcommand of `path` ("calibrate track": "track" under the group "calibrate", which is
/// made on first use and requires one of its verbs).
CLI::App* add_verb(CLI::App& app, std::map<std::string, CLI::App*>& groups, const Verb& verb) {
  const std::string path = verb.path;
  const auto space = path.find(' ');
  if (space == std::string::npos) return app.add_subcommand(path, verb.summary);
  const std::string group = path.substr(0, space);
  auto [it, inserted] = groups.try_emplace(group, nullptr);
  if (inserted) {
    std::string summary;
    for (const auto& g : railvib::app::verb_groups()) {
      if (group == g.name) summary = g.summary;
    }
    it->second = app.add_subcommand(group, summary);
    it->second->require_subcommand(1);
  }
  return it->second->add_subcommand(path.substr(space + 1), verb.summary);
}

/// Runs the verb; the exceptions become messages and exit codes.
int run_verb(const VerbAction& action) {
  try {
    return action();
  } catch (const railvib::InvalidInput& e) {
    std::fprintf(stderr, "railvib: error: %s\n", e.what());
    return 2;
  } catch (const railvib::NumericalError& e) {
    std::fprintf(stderr, "railvib: numerical failure: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "railvib: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "railvib: ground vibration from railway vehicles crossing track defects.\n"
      "Without CASE, a command uses the embedded Brussels T2000 case."};
  app.set_version_flag("--version", std::string("railvib ") + RAILVIB_VERSION);
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "Print only warnings and errors");
  std::map<std::string, CLI::App*> groups;
  std::vector<std::pair<CLI::App*, VerbAction>> commands;
  for (const Verb& verb : railvib::app::verbs()) {
    CLI::App* command = add_verb(app, groups, verb);
    commands.emplace_back(command, verb.define(*command));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  spdlog::set_pattern("railvib: %v");
  spdlog::set_level(quiet ? spdlog::level::warn : spdlog::level::info);
  for (const auto& [command, action] : commands) {
    if (*command) return run_verb(action);
  }
  return 2;
}
