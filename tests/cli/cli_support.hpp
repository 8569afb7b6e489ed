// Running the railvib program from tests: the shell call with captured output, files as text,
// and the shipped case with one key changed.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "railvib_test.hpp"

namespace railvib::cli_test {

namespace fs = std::filesystem;

/// Exit codes of railvib (apps/railvib/src/main.cpp).
constexpr int kSuccess = 0;
constexpr int kBadInput = 2;

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The CSV outputs carry 10 significant digits: 5e-10 relative.
constexpr double kTenDigitTolerance = 5e-10;

/// The names of the entries of `dir`, sorted.
inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// `path` in single quotes for the shell (test paths contain no quote).
inline std::string quoted(const fs::path& path) {
  // Appended piecewise: "'" + std::string trips GCC 12's false -Wrestrict (PR 105329).
  std::string text(1, '\'');
  text.append(path.string()).push_back('\'');
  return text;
}

struct RunResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `railvib <arguments>` through the shell, capturing stdout and stderr in `dir`.
inline RunResult run(const std::string& arguments, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt";
  const fs::path err = dir / "stderr.txt";
  const std::string command =
      quoted(RAILVIB_EXE) + " " + arguments + " > " + quoted(out) + " 2> " + quoted(err);
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// `text` with the line that sets `key` replaced by "key = value"; a failed test when no line
/// starts with "key ".
inline std::string with_key(std::string text, const std::string& key, const std::string& value) {
  std::size_t at = text.find('\n' + key + " ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no line sets " << key;
    return text;
  }
  ++at;
  const std::size_t end = text.find('\n', at);
  return text.replace(at, end - at, key + " = " + value);
}

/// The shipped case.
inline std::string shipped_case() { return read_text(test::default_case_path()); }

}  // namespace railvib::cli_test
