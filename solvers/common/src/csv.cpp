#include "railvib/common/csv.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "railvib/common/errors.hpp"

namespace railvib {

namespace {

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (header[j] == name) return columns[j];
  }
  throw InvalidInput(
      fmt::format("{}: no column '{}' (the header has: {})", source, name, fmt::join(header, ", ")));
}

CsvTable read_csv(const std::filesystem::path& path, const std::vector<std::string>& required_columns) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the CSV file", path.string()));
  CsvTable table;
  table.source = path.string();
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const auto fields = split(content);
    if (table.header.empty()) {
      table.header = fields;
      table.columns.resize(fields.size());
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw InvalidInput(fmt::format("{}:{}: {} fields, the header has {} columns", table.source, line_number,
                                     fields.size(), table.header.size()));
    }
    for (std::size_t j = 0; j < fields.size(); ++j) {
      double value = 0.0;
      const char* begin = fields[j].data();
      const char* end = begin + fields[j].size();
      const auto [ptr, ec] = std::from_chars(begin, end, value);
      if (ec != std::errc() || ptr != end || fields[j].empty()) {
        throw InvalidInput(fmt::format("{}:{}: column '{}' = \"{}\": must be a number", table.source,
                                       line_number, table.header[j], fields[j]));
      }
      if (!std::isfinite(value)) {
        throw InvalidInput(fmt::format("{}:{}: column '{}' = {}: must be finite", table.source, line_number,
                                       table.header[j], fields[j]));
      }
      table.columns[j].push_back(value);
    }
    table.lines.push_back(line_number);
  }
  if (table.header.empty()) throw InvalidInput(fmt::format("{}: empty file, no header", table.source));
  for (const auto& name : required_columns) (void)table.column(name);
  return table;
}

void write_csv(std::ostream& out, const std::vector<std::string>& header,
               const std::vector<const std::vector<double>*>& columns) {
  out << fmt::format("{}\n", fmt::join(header, ","));
  const std::size_t rows = columns.empty() ? 0 : columns.front()->size();
  std::string row;
  for (std::size_t i = 0; i < rows; ++i) {
    row.clear();
    for (std::size_t j = 0; j < columns.size(); ++j) {
      if (j) row += ',';
      row += fmt::format("{}", (*columns[j])[i]);  // shortest text that reads back exactly
    }
    row += '\n';
    out << row;
  }
}

void ensure_output_folder(const std::filesystem::path& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InvalidInput(fmt::format("{} = \"{}\": cannot create the output folder{}", option, dir.string(),
                                   ec ? ": " + ec.message() : std::string()));
  }
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

StagedOutput::StagedOutput(std::filesystem::path directory) : directory_(std::move(directory)) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) {
    throw InvalidInput(
        fmt::format("{}: cannot create the output folder: {}", directory_.string(), ec.message()));
  }
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  }
}

void StagedOutput::add(const std::string& file_name, const std::function<void(std::ostream&)>& write) {
  const auto final_path = directory_ / file_name;
  const auto tmp = directory_ / fmt::format(".{}.tmp-{}", file_name, ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
    staged_.emplace_back(tmp, final_path);
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed (disk full?)", tmp.string()));
  }
}

void StagedOutput::commit() {
  for (const auto& [tmp, final_path] : staged_) std::filesystem::rename(tmp, final_path);
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  auto directory = path.parent_path();
  if (directory.empty()) directory = ".";
  StagedOutput staged(directory);
  staged.add(path.filename().string(), write);
  staged.commit();
}

}  // namespace railvib
