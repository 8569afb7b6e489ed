// Error types of railvib. Bad user input is InvalidInput (exit code 2); numerical failure
// (non-convergence, instability) is NumericalError (exit code 1) and its message says what to
// change. See docs/input.md for the message format of case-file errors.
#pragma once

#include <stdexcept>
#include <string>

namespace railvib {

/// Bad input: a malformed case file, CSV or option. The message names the file, the line or
/// key, the offending value and the rule it breaks.
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A numerical failure: a solver that did not converge, an unstable run. The message says what
/// to change (time step, tolerances, mesh).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A branch of an enum that has no implementation (the defensive default of every switch).
class NotImplemented : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace railvib

#include <source_location>

namespace railvib::detail {
[[noreturn]] inline void verify_failed(const char* condition, const std::string& message,
                                       std::source_location where) {
  throw std::logic_error(std::string(where.file_name()) + ":" + std::to_string(where.line()) +
                         ": internal check '" + condition + "' failed: " + message);
}
}  // namespace railvib::detail

/// An internal invariant checked in every build; throws std::logic_error with the location.
#define RAILVIB_VERIFY(condition, message)                                                      \
  do {                                                                                          \
    if (!(condition)) {                                                                         \
      ::railvib::detail::verify_failed(#condition, (message), std::source_location::current()); \
    }                                                                                           \
  } while (false)
