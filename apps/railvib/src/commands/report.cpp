// `railvib report DIR`: the HTML report of a run folder (`railvib simulate`) or a validation folder
// (`railvib validate`), or of a folder that is both: DIR/report/index.html, self-contained (figures
// embedded as data URIs), with its figures in DIR/report/figures/. The report is drawn by
// reports/railvib_report.py with Debian's python3-matplotlib and python3-numpy; this command finds
// the script and an interpreter that can run it, runs it, and maps its failures to exit codes.
//
// The script: RAILVIB_REPORT_SCRIPT if set, else the installed one beside the program
// (PREFIX/share/railvib/reports/), else the source tree's reports/railvib_report.py (a compile
// definition). The interpreter: RAILVIB_PYTHON if set, else the first of `python3` (PATH)
// and /usr/bin/python3 (Debian's, when PATH holds another one) that imports matplotlib and numpy.
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/errors.hpp"

namespace railvib::app {

namespace {

namespace fs = std::filesystem;

/// Exit codes of the script (reports/railvib_report.py).
constexpr int kScriptBadInput = 2;
constexpr int kScriptMissingDependency = 3;

constexpr const char* kPackages = "python3 python3-matplotlib python3-numpy";

/// `text` in single quotes for the shell.
std::string shell_quoted(const std::string& text) {
  std::string out(1, '\'');
  for (char c : text) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

/// The exit code of a shell command; -1 when it did not exit normally.
int shell_exit_code(const std::string& command) {
  const int status = std::system(command.c_str());
  return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The report script; std::runtime_error when it is missing. Without RAILVIB_REPORT_SCRIPT: the
/// installed script beside the program (PREFIX/share/railvib/reports/, `cmake --install`), else the
/// source tree's.
fs::path report_script() {
  if (const char* chosen = std::getenv("RAILVIB_REPORT_SCRIPT"); chosen != nullptr && *chosen != '\0') {
    if (!fs::is_regular_file(chosen)) {
      throw std::runtime_error(
          std::string("the report script ") + chosen +
          " (RAILVIB_REPORT_SCRIPT) is missing: set it to reports/railvib_report.py of the "
          "railvib sources");
    }
    return chosen;
  }
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed =
      program.parent_path().parent_path() / "share" / "railvib" / "reports" / "railvib_report.py";
  if (!ec && fs::is_regular_file(installed)) return installed;
  const fs::path source_tree = RAILVIB_REPORT_SCRIPT_DEFAULT;
  if (!fs::is_regular_file(source_tree)) {
    throw std::runtime_error("the report script is missing: neither " + installed.string() + " nor " +
                             source_tree.string() +
                             " exists (set RAILVIB_REPORT_SCRIPT to reports/railvib_report.py of the railvib "
                             "sources)");
  }
  return source_tree;
}

/// The Python interpreter that imports matplotlib and numpy; std::runtime_error naming the Debian
/// packages to install when there is none.
std::string python_interpreter() {
  const char* chosen = std::getenv("RAILVIB_PYTHON");
  const std::vector<std::string> candidates = chosen != nullptr && *chosen != '\0'
                                                  ? std::vector<std::string>{chosen}
                                                  : std::vector<std::string>{"python3", "/usr/bin/python3"};
  bool found_python = false;
  for (const std::string& python : candidates) {
    const std::string quiet = " > /dev/null 2>&1";
    if (shell_exit_code(shell_quoted(python) + " -c 'import matplotlib, numpy'" + quiet) == 0) return python;
    found_python = found_python || shell_exit_code(shell_quoted(python) + " -c ''" + quiet) == 0;
  }
  if (!found_python) {
    throw std::runtime_error(std::string("no python3 found: the report needs Python 3 with matplotlib and "
                                         "numpy; install Debian's ") +
                             kPackages + " (apt-get install " + kPackages + ")");
  }
  throw std::runtime_error(std::string("python3 cannot import matplotlib and numpy: install Debian's "
                                       "python3-matplotlib python3-numpy (apt-get install ") +
                           kPackages + ")");
}

/// InvalidInput (exit 2) unless `dir` is a folder holding run.json or validation.json.
void check_report_folder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InvalidInput("DIR = \"" + dir.string() + "\": not a folder");
  if (!fs::is_regular_file(dir / "run.json") && !fs::is_regular_file(dir / "validation.json")) {
    throw InvalidInput("DIR = \"" + dir.string() +
                       "\": holds neither run.json (a `railvib simulate` run folder) nor validation.json (a "
                       "`railvib validate` output folder)");
  }
}

}  // namespace

int run_report(const ReportArgs& args) {
  const fs::path dir(args.dir);
  check_report_folder(dir);
  const fs::path script = report_script();
  const std::string python = python_interpreter();
  spdlog::info("report: {} {} {}", python, script.string(), dir.string());
  const int code = shell_exit_code(shell_quoted(python) + " " + shell_quoted(script.string()) + " " +
                                   shell_quoted(dir.string()));
  // The script has printed its own message for every failure.
  if (code == 0) return 0;
  if (code == kScriptBadInput) return 2;
  if (code == kScriptMissingDependency) {
    spdlog::error("install Debian's {} (apt-get install {})", kPackages, kPackages);
  }
  return 1;
}

VerbAction define_report(CLI::App& command) {
  auto args = std::make_shared<ReportArgs>();
  command
      .add_option("DIR", args->dir,
                  "A `railvib simulate` run folder (run.json) and/or a `railvib validate` folder "
                  "(validation.json)")
      ->required();
  return [args] { return run_report(*args); };
}

}  // namespace railvib::app
