// Plain CSV tables of numbers: reading with line-accurate errors, writing through a temporary
// file that is renamed into place only when complete (so an earlier result is never lost).
//
// Reading rules: '#' starts a comment line, the first other line is the header, every further
// non-empty line has one finite number per header column.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace railvib {

/// A numeric CSV table, column-wise.
struct CsvTable {
  std::string source;                        ///< file name, for messages
  std::vector<std::string> header;           ///< column names
  std::vector<std::vector<double>> columns;  ///< columns[j][i]: row i of column j
  std::vector<std::size_t> lines;            ///< file line of each row (1-based)

  [[nodiscard]] std::size_t row_count() const { return lines.size(); }
  /// The column named `name`; throws InvalidInput naming the file and the columns it has.
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
};

/// Reads a numeric CSV file. Throws InvalidInput naming the file, the line, the value and the
/// rule (missing column, wrong field count, non-numeric or non-finite value).
CsvTable read_csv(const std::filesystem::path& path, const std::vector<std::string>& required_columns);

/// Writes `header` and equally long `columns` as CSV, each number in the shortest form that reads
/// back to the same double (up to 17 significant digits), so that a stage that reads another's
/// file (`railvib halfspace --loads`, `railvib assess`) sees exactly the values held in memory.
void write_csv(std::ostream& out, const std::vector<std::string>& header,
               const std::vector<const std::vector<double>*>& columns);

/// Files of one result, written to temporary names and renamed into place together by commit();
/// until then the earlier files of the same names stay untouched. Uncommitted temporaries are
/// removed by the destructor.
class StagedOutput {
 public:
  explicit StagedOutput(std::filesystem::path directory);
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  ~StagedOutput();

  /// Writes `file_name` (relative to the directory) through `write` to a temporary file.
  void add(const std::string& file_name, const std::function<void(std::ostream&)>& write);
  /// Renames every temporary to its final name.
  void commit();

 private:
  std::filesystem::path directory_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // tmp, final
  bool committed_ = false;
};

/// Creates the output folder `dir` (and its parents) before a long run; InvalidInput naming it
/// as `option` (e.g. `--out = "runs/x": cannot create the output folder: Permission denied`) when
/// it cannot be created or is not a folder.
void ensure_output_folder(const std::filesystem::path& dir, const std::string& option = "--out");

/// The whole text of a file (read as bytes); InvalidInput naming the file when it cannot be opened.
[[nodiscard]] std::string read_text_file(const std::filesystem::path& path);

/// Writes one file atomically (temporary name, then rename).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace railvib
