#include "railvib/common/case_editor.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "railvib/common/errors.hpp"

namespace railvib {

namespace {

/// One step of a key path: a key, or an index into an array of tables.
struct Step {
  std::string key;
  int index = -1;  ///< >= 0: array entry
};

std::vector<Step> parse_path(const std::string& path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t end = path.find_first_of(".[", i);
    steps.push_back({path.substr(i, end - i), -1});
    i = end == std::string::npos ? path.size() : end;
    if (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw InvalidInput("case key path '" + path + "': unclosed '['");
      const std::string index = path.substr(i + 1, close - i - 1);
      if (index.empty() || index.size() > 9 || index.find_first_not_of("0123456789") != std::string::npos) {
        throw InvalidInput("case key path '" + path + "': [" + index + "] must be an index 0, 1, 2, ...");
      }
      steps.push_back({"", std::stoi(index)});
      i = close + 1;
    }
    if (i < path.size() && path[i] == '.') ++i;
  }
  return steps;
}

/// Offsets of the first character of every line (1-based line l starts at starts[l − 1]).
std::vector<std::size_t> line_starts(const std::string& text) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts.push_back(i + 1);
  return starts;
}

std::size_t offset_of(const std::vector<std::size_t>& starts, const toml::source_position& p) {
  return starts[p.line - 1] + (p.column - 1);
}

std::string number_text(const CaseValue& v) {
  if (v.integer) {
    if (!(std::abs(v.value) < 9.2e18)) {
      throw InvalidInput(
          fmt::format("case key '{}' = {}: not an integer TOML can hold", v.key_path, v.value));
    }
    return fmt::format("{}", std::llround(v.value));
  }
  const double value = v.value;
  std::string s = v.exact ? fmt::format("{}", value) : fmt::format("{:.10g}", value);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // a TOML float, not an integer
  return s;
}

/// A text edit: replace [begin, end) by `text`.
struct Edit {
  std::size_t begin = 0, end = 0;
  std::string text;
};

}  // namespace

std::string with_case_values(const std::string& text, const std::string& source_name,
                             const std::vector<CaseValue>& values) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InvalidInput(fmt::format("{}: {}", source_name, e.description()));
  }
  const std::vector<std::size_t> starts = line_starts(text);
  std::vector<Edit> edits;
  std::string appended;
  for (const CaseValue& v : values) {
    const std::vector<Step> steps = parse_path(v.key_path);
    const toml::node* parent = &root;
    for (std::size_t s = 0; s + 1 < steps.size() && parent; ++s) {
      const Step& step = steps[s];
      if (step.index >= 0) {
        const toml::array* array = parent->as_array();
        parent = array ? array->get(static_cast<std::size_t>(step.index)) : nullptr;
      } else {
        const toml::table* table = parent->as_table();
        parent = table ? table->get(step.key) : nullptr;
      }
    }
    const std::string& key = steps.back().key;
    if (parent == nullptr) {
      // The table is absent: append it (a plain table path only, no array entries).
      if (v.key_path.find('[') != std::string::npos)
        throw InvalidInput(fmt::format("{}: '{}': its array entry does not exist", source_name, v.key_path));
      const std::string table = v.key_path.substr(0, v.key_path.rfind('.'));
      appended += fmt::format("\n[{}]\n{} = {}\n", table, key, number_text(v));
      continue;
    }
    const toml::table* table = parent->as_table();
    if (table == nullptr)
      throw InvalidInput(fmt::format("{}: '{}': the path does not lead to a table", source_name, v.key_path));
    if (table->is_inline())
      throw InvalidInput(fmt::format("{}: '{}': its table is an inline table; write it as a [table] block",
                                     source_name, v.key_path));
    if (const toml::node* old = table->get(key)) {
      const toml::source_region& r = old->source();
      edits.push_back({offset_of(starts, r.begin), offset_of(starts, r.end), number_text(v)});
    } else {
      // Insert after the table's header line (the root: at the top).
      const std::size_t header_line = parent == &root ? 0 : table->source().begin.line;
      const std::size_t at = header_line < starts.size() ? starts[header_line] : text.size();
      edits.push_back({at, at, fmt::format("{} = {}\n", key, number_text(v))});
    }
  }
  std::sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.begin > b.begin; });
  std::string out = text;
  for (const Edit& e : edits) out.replace(e.begin, e.end - e.begin, e.text);
  if (!appended.empty()) {
    if (!out.empty() && out.back() != '\n') out += '\n';
    out += appended;
  }
  return out;
}

std::string without_table(const std::string& text, const std::string& header) {
  std::istringstream in(text);
  std::string line, out;
  bool skipping = false;
  const std::string wanted = "[" + header + "]";
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    const bool is_header = first != std::string::npos && line[first] == '[';
    if (is_header) {
      const auto close = line.find(']', first);
      std::string name =
          line.substr(first, close == std::string::npos ? std::string::npos : close - first + 1);
      name.erase(std::remove(name.begin(), name.end(), ' '), name.end());
      skipping = name == wanted;
    }
    if (!skipping) out += line + '\n';
  }
  if (!text.empty() && text.back() != '\n' && !out.empty()) out.pop_back();
  return out;
}

}  // namespace railvib
