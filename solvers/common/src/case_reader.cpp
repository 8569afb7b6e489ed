// TOML case-file reading with toml++; every problem becomes one line of an InvalidInput.
#include "railvib/common/case_reader.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "railvib/common/errors.hpp"

namespace railvib {

// ---- Bounds -------------------------------------------------------------------------------

Bounds Bounds::positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
Bounds Bounds::non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
Bounds Bounds::greater_than(double lower) {
  return {lower, std::numeric_limits<double>::infinity(), false, true};
}
Bounds Bounds::at_least(double lower) { return {lower, std::numeric_limits<double>::infinity(), true, true}; }
Bounds Bounds::closed(double lower, double upper) { return {lower, upper, true, true}; }
Bounds Bounds::left_open(double lower, double upper) { return {lower, upper, false, true}; }
Bounds Bounds::open(double lower, double upper) { return {lower, upper, false, false}; }

bool Bounds::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above = lower_inclusive ? value >= lower : value > lower;
  const bool below = upper_inclusive ? value <= upper : value < upper;
  return above && below;
}

std::string Bounds::describe() const {
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (has_lower && has_upper) {
    return fmt::format("must be a finite number in {}{:g}, {:g}{}", lower_inclusive ? "[" : "(", lower, upper,
                       upper_inclusive ? "]" : ")");
  }
  if (has_lower) return fmt::format("must be a finite number {} {:g}", lower_inclusive ? ">=" : ">", lower);
  if (has_upper) return fmt::format("must be a finite number {} {:g}", upper_inclusive ? "<=" : "<", upper);
  return "must be a finite number";
}

// ---- Document -----------------------------------------------------------------------------

struct CaseDocument::Impl {
  toml::table table;
  std::string source_name;
  std::filesystem::path base_directory;
  std::vector<std::string> errors;
};

namespace {

const toml::table& as_table(const void* p) { return *static_cast<const toml::table*>(p); }

std::size_t line_of(const toml::node& node) { return node.source().begin.line; }

/// The value of a node as it would be written in TOML, for messages.
std::string describe_value(const toml::node& node) {
  if (auto v = node.as_string()) return fmt::format("\"{}\"", v->get());
  if (auto v = node.as_integer()) return fmt::format("{}", v->get());
  if (auto v = node.as_floating_point()) {
    // fmt writes 100.0 as "100", which reads as a TOML integer; keep the float visible.
    std::string text = fmt::format("{}", v->get());
    if (text.find_first_not_of("+-0123456789") == std::string::npos) text += ".0";
    return text;
  }
  if (auto v = node.as_boolean()) return v->get() ? "true" : "false";
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  return "a date/time";
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    case toml::node_type::none:
      return "nothing";
  }
  return "unknown";
}

/// Levenshtein distance, for "did you mean" hints on unknown keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

CaseDocument::CaseDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CaseDocument::CaseDocument(CaseDocument&&) noexcept = default;
CaseDocument& CaseDocument::operator=(CaseDocument&&) noexcept = default;
CaseDocument::~CaseDocument() = default;

CaseDocument CaseDocument::parse_string(std::string_view text, const std::string& source_name,
                                        const std::filesystem::path& base_directory) {
  auto impl = std::make_unique<Impl>();
  impl->source_name = source_name;
  impl->base_directory = base_directory;
  try {
    impl->table = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InvalidInput(
        fmt::format("{}:{}: not valid TOML: {}", source_name, e.source().begin.line, e.description()));
  }
  return CaseDocument(std::move(impl));
}

CaseDocument CaseDocument::parse_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the case file", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  return parse_string(buffer.str(), path.string(), base);
}

CaseTable CaseDocument::root() { return CaseTable(this, &impl_->table, "", 1); }
const std::string& CaseDocument::source_name() const { return impl_->source_name; }
const std::filesystem::path& CaseDocument::base_directory() const { return impl_->base_directory; }
std::filesystem::path CaseDocument::resolve(const std::string& path_in_case) const {
  const std::filesystem::path p(path_in_case);
  return p.is_absolute() ? p : impl_->base_directory / p;
}
void CaseDocument::add_error(std::string message) { impl_->errors.push_back(std::move(message)); }
const std::vector<std::string>& CaseDocument::errors() const { return impl_->errors; }

void CaseDocument::throw_if_errors() const {
  if (impl_->errors.empty()) return;
  std::string message;
  for (const auto& e : impl_->errors) {
    if (!message.empty()) message += '\n';
    message += e;
  }
  throw InvalidInput(message);
}

// ---- Table --------------------------------------------------------------------------------

CaseTable::CaseTable(CaseDocument* document, const void* table, std::string path, std::size_t line)
    : document_(document), table_(table), path_(std::move(path)), line_(line) {}

std::string CaseTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

const void* CaseTable::node(std::string_view key) const { return as_table(table_).get(key); }

bool CaseTable::has(std::string_view key) const { return node(key) != nullptr; }

void CaseTable::mark_read(std::string_view key) {
  if (std::find(read_keys_.begin(), read_keys_.end(), key) == read_keys_.end()) {
    read_keys_.emplace_back(key);
  }
}

void CaseTable::skip(std::string_view key) { mark_read(key); }

void CaseTable::reject_unused(std::string_view key, const std::string& context) {
  mark_read(key);
  if (has(key)) error(key, fmt::format("is not used with {}: remove it", context));
}

void CaseTable::error(std::string_view key, const std::string& message) {
  const auto* n = static_cast<const toml::node*>(node(key));
  const std::size_t line = n ? line_of(*n) : line_;
  document_->add_error(fmt::format("{}:{}: '{}' {}", document_->source_name(), line, key_path(key), message));
}

double CaseTable::required_number(std::string_view key, const Bounds& bounds) {
  if (!has(key)) {
    mark_read(key);
    document_->add_error(fmt::format("{}:{}: missing required key '{}' ({})", document_->source_name(), line_,
                                     key_path(key), bounds.describe()));
    return std::isfinite(bounds.lower) ? bounds.lower : 0.0;
  }
  return optional_number(key, bounds).value_or(std::isfinite(bounds.lower) ? bounds.lower : 0.0);
}

double CaseTable::number(std::string_view key, double default_value, const Bounds& bounds) {
  return optional_number(key, bounds).value_or(default_value);
}

std::optional<double> CaseTable::optional_number(std::string_view key, const Bounds& bounds) {
  mark_read(key);
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  double value = 0.0;
  if (auto f = n->as_floating_point()) {
    value = f->get();
  } else if (auto i = n->as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    error(key, fmt::format("= {}: must be a number, not {}", describe_value(*n), type_name(*n)));
    return std::nullopt;
  }
  if (!bounds.contains(value)) {
    error(key, fmt::format("= {}: {}", describe_value(*n), bounds.describe()));
    return std::nullopt;
  }
  return value;
}

std::optional<double> CaseTable::required_number_or_word(std::string_view key, std::string_view word,
                                                         const Bounds& bounds) {
  if (!has(key)) {
    mark_read(key);
    document_->add_error(fmt::format("{}:{}: missing required key '{}' (\"{}\" or a number that {})",
                                     document_->source_name(), line_, key_path(key), word,
                                     bounds.describe()));
    return std::nullopt;
  }
  const auto* n = static_cast<const toml::node*>(node(key));
  if (const auto s = n->as_string()) {
    mark_read(key);
    if (s->get() != word) {
      error(key, fmt::format("= {}: must be \"{}\" or a number that {}", describe_value(*n), word,
                             bounds.describe()));
    }
    return std::nullopt;
  }
  if (!n->as_floating_point() && !n->as_integer()) {
    mark_read(key);
    error(key,
          fmt::format("= {}: must be \"{}\" or a number, not {}", describe_value(*n), word, type_name(*n)));
    return std::nullopt;
  }
  return optional_number(key, bounds);
}

std::int64_t CaseTable::required_integer(std::string_view key, std::int64_t min, std::int64_t max) {
  if (!has(key)) {
    mark_read(key);
    document_->add_error(fmt::format("{}:{}: missing required key '{}' (an integer in [{}, {}])",
                                     document_->source_name(), line_, key_path(key), min, max));
    return min;
  }
  return integer(key, min, min, max);
}

std::int64_t CaseTable::integer(std::string_view key, std::int64_t default_value, std::int64_t min,
                                std::int64_t max) {
  mark_read(key);
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return default_value;
  const auto i = n->as_integer();
  if (!i) {
    error(key, fmt::format("= {}: must be an integer, not {}", describe_value(*n), type_name(*n)));
    return default_value;
  }
  if (i->get() < min || i->get() > max) {
    error(key, fmt::format("= {}: must be an integer in [{}, {}]", i->get(), min, max));
    return default_value;
  }
  return i->get();
}

bool CaseTable::boolean(std::string_view key, bool default_value) {
  mark_read(key);
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return default_value;
  const auto b = n->as_boolean();
  if (!b) {
    error(key, fmt::format("= {}: must be true or false, not {}", describe_value(*n), type_name(*n)));
    return default_value;
  }
  return b->get();
}

std::string CaseTable::required_choice(std::string_view key, const std::vector<std::string>& choices) {
  if (!has(key)) {
    mark_read(key);
    document_->add_error(fmt::format("{}:{}: missing required key '{}' (one of \"{}\")",
                                     document_->source_name(), line_, key_path(key),
                                     fmt::join(choices, "\", \"")));
    return choices.front();
  }
  return choice(key, choices.front(), choices);
}

std::string CaseTable::choice(std::string_view key, const std::string& default_value,
                              const std::vector<std::string>& choices) {
  mark_read(key);
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return default_value;
  const auto s = n->as_string();
  if (!s || std::find(choices.begin(), choices.end(), s->get()) == choices.end()) {
    error(key, fmt::format("= {}: must be one of \"{}\"", describe_value(*n), fmt::join(choices, "\", \"")));
    return default_value;
  }
  return s->get();
}

std::optional<std::string> CaseTable::optional_string(std::string_view key) {
  mark_read(key);
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  const auto s = n->as_string();
  if (!s || s->get().empty()) {
    error(key, fmt::format("= {}: must be a non-empty string", describe_value(*n)));
    return std::nullopt;
  }
  return s->get();
}

std::string CaseTable::required_string(std::string_view key) {
  if (!has(key)) {
    mark_read(key);
    document_->add_error(fmt::format("{}:{}: missing required key '{}' (a non-empty string)",
                                     document_->source_name(), line_, key_path(key)));
    return {};
  }
  return optional_string(key).value_or(std::string{});
}

std::optional<CaseTable> CaseTable::table(std::string_view key) {
  mark_read(key);
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  if (!t) {
    error(key, fmt::format("is {}: must be a table [{}]", type_name(*n), key_path(key)));
    return std::nullopt;
  }
  return CaseTable(document_, t, key_path(key), line_of(*n));
}

CaseTable CaseTable::required_table(std::string_view key) {
  if (auto t = table(key)) return *t;
  if (!has(key)) {
    document_->add_error(
        fmt::format("{}: missing required block [{}]", document_->source_name(), key_path(key)));
  }
  static const toml::table kEmpty;  // immutable, shared by all documents
  return CaseTable(document_, &kEmpty, key_path(key), line_);
}

std::vector<CaseTable> CaseTable::tables(std::string_view key) {
  mark_read(key);
  std::vector<CaseTable> result;
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return result;
  const auto* array = n->as_array();
  if (!array || !array->is_array_of_tables()) {
    error(key, fmt::format("is {}: must be an array of tables [[{}]]", type_name(*n), key_path(key)));
    return result;
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* t = (*array)[i].as_table();
    result.push_back(CaseTable(document_, t, fmt::format("{}[{}]", key_path(key), i), line_of(*t)));
  }
  return result;
}

void CaseTable::reject_unknown_keys() {
  for (const auto& [k, v] : as_table(table_)) {
    const std::string key(k.str());
    if (std::find(read_keys_.begin(), read_keys_.end(), key) != read_keys_.end()) continue;
    std::string hint;
    std::size_t best = 4;  // suggest only close spellings
    for (const auto& known : read_keys_) {
      const std::size_t d = edit_distance(key, known);
      if (d < best) {
        best = d;
        hint = fmt::format("; did you mean '{}'?", known);
      }
    }
    document_->add_error(
        fmt::format("{}:{}: unknown key '{}'{}", document_->source_name(), line_of(v), key_path(key), hint));
  }
}

}  // namespace railvib
