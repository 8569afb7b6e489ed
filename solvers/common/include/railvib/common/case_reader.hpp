// Reading and validating TOML case files.
//
// A CaseDocument owns one parsed file and the list of every problem found in it. Each block of
// the case is read through a CaseTable, which hands out typed values checked against a rule and
// remembers which keys were read, so that any key left over is reported as unknown. All problems
// are collected and reported together by throw_if_errors(); each names the file, the line, the
// full key, the offending value and the rule it breaks, e.g.
//   case.toml:14: 'track.sleeper_count' = 2: must be an integer in [5, 100000]
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace railvib {

/// The rule a number must satisfy: an interval whose ends are open or closed.
struct Bounds {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_inclusive = true;
  bool upper_inclusive = true;

  static Bounds positive();                             ///< > 0
  static Bounds non_negative();                         ///< >= 0
  static Bounds greater_than(double lower);             ///< > lower
  static Bounds at_least(double lower);                 ///< >= lower
  static Bounds closed(double lower, double upper);     ///< [lower, upper]
  static Bounds left_open(double lower, double upper);  ///< (lower, upper]
  static Bounds open(double lower, double upper);       ///< (lower, upper)

  [[nodiscard]] bool contains(double value) const;
  /// The rule in words for error messages, e.g. "must be > 0" or "must be in [0, 0.5)".
  [[nodiscard]] std::string describe() const;
};

class CaseDocument;

/// One table of a case file (the root, a block such as [track], or one [[receivers]] entry).
/// Values that break their rule are recorded as errors in the document and replaced by the
/// default (or a neutral value) so that reading can go on and report every problem at once.
class CaseTable {
 public:
  /// Full key path of this table, e.g. "track" or "soil.layers[1]"; empty for the root.
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] bool has(std::string_view key) const;

  /// A required number (TOML float or integer) within bounds.
  double required_number(std::string_view key, const Bounds& bounds);
  /// An optional number within bounds, `default_value` when absent.
  double number(std::string_view key, double default_value, const Bounds& bounds);
  std::optional<double> optional_number(std::string_view key, const Bounds& bounds);
  /// A required key that is either a number within bounds or the string `word` (fmax_hz = "auto"):
  /// the number, or nullopt for the word (also, after recording the error, for a bad value).
  std::optional<double> required_number_or_word(std::string_view key, std::string_view word,
                                                const Bounds& bounds);

  /// A required or optional integer in [min, max].
  std::int64_t required_integer(std::string_view key, std::int64_t min, std::int64_t max);
  std::int64_t integer(std::string_view key, std::int64_t default_value, std::int64_t min, std::int64_t max);

  bool boolean(std::string_view key, bool default_value);

  /// A string that must be one of `choices`.
  std::string required_choice(std::string_view key, const std::vector<std::string>& choices);
  std::string choice(std::string_view key, const std::string& default_value,
                     const std::vector<std::string>& choices);

  /// Any non-empty string.
  std::optional<std::string> optional_string(std::string_view key);
  std::string required_string(std::string_view key);

  /// A sub-table ([track] under the root, or [soil] …); nullopt when absent or not a table.
  std::optional<CaseTable> table(std::string_view key);
  /// A required sub-table; records an error and returns an empty table when absent.
  CaseTable required_table(std::string_view key);
  /// An array of tables ([[receivers]]); empty when absent.
  std::vector<CaseTable> tables(std::string_view key);

  /// Marks a key as known without reading it (a block another subcommand reads).
  void skip(std::string_view key);
  /// Marks a key as known, and records an error if it is present: it is not used when
  /// `context` holds (e.g. load = "point"), so the user must not think it has an effect.
  void reject_unused(std::string_view key, const std::string& context);
  /// Records an error for every key of this table that was neither read nor skipped.
  void reject_unknown_keys();

  /// Records an error about `key` of this table (the line of the key when it exists).
  void error(std::string_view key, const std::string& message);
  /// Full key path of `key` in this table.
  [[nodiscard]] std::string key_path(std::string_view key) const;

 private:
  friend class CaseDocument;
  CaseTable(CaseDocument* document, const void* table, std::string path, std::size_t line);
  const void* node(std::string_view key) const;
  void mark_read(std::string_view key);

  CaseDocument* document_;
  const void* table_;  // toml::table owned by the document
  std::string path_;
  std::size_t line_;
  std::vector<std::string> read_keys_;
};

/// A parsed case file and the problems found in it.
class CaseDocument {
 public:
  /// Parses a file. A missing file or a TOML syntax error throws InvalidInput at once.
  static CaseDocument parse_file(const std::filesystem::path& path);
  /// Parses text; `source_name` stands for the file name in messages.
  static CaseDocument parse_string(std::string_view text, const std::string& source_name,
                                   const std::filesystem::path& base_directory = ".");
  CaseDocument(CaseDocument&&) noexcept;
  CaseDocument& operator=(CaseDocument&&) noexcept;
  ~CaseDocument();

  CaseTable root();
  /// The file name used in messages.
  [[nodiscard]] const std::string& source_name() const;
  /// The folder that relative paths in the case (profiles, force histories) are relative to.
  [[nodiscard]] const std::filesystem::path& base_directory() const;
  /// Resolves a path given in the case relative to base_directory().
  [[nodiscard]] std::filesystem::path resolve(const std::string& path_in_case) const;

  void add_error(std::string message);
  [[nodiscard]] const std::vector<std::string>& errors() const;
  /// Throws InvalidInput listing every recorded problem, one per line; no-op when there is none.
  void throw_if_errors() const;

 private:
  struct Impl;
  explicit CaseDocument(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace railvib
