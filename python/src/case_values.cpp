#include "case_values.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <sstream>

#include "railvib/common/case_editor.hpp"
#include "railvib/common/errors.hpp"

namespace py = pybind11;

namespace railvib::python {

namespace {

py::object to_python(const toml::node& node) {
  if (const auto* v = node.as_floating_point()) return py::float_(v->get());
  if (const auto* v = node.as_integer()) return py::int_(v->get());
  if (const auto* v = node.as_boolean()) return py::bool_(v->get());
  if (const auto* v = node.as_string()) return py::str(v->get());
  if (const auto* a = node.as_array()) {
    py::list out;
    for (const auto& e : *a) out.append(to_python(e));
    return out;
  }
  if (const auto* t = node.as_table()) {
    py::dict out;
    for (const auto& [k, v] : *t) out[py::str(std::string(k.str()))] = to_python(v);
    return out;
  }
  return py::none();
}

toml::table parse_text(const pipeline::Case& c) {
  try {
    return toml::parse(c.text, c.source);
  } catch (const toml::parse_error& e) {
    throw InvalidInput(fmt::format("{}: {}", c.source, e.description()));
  }
}

/// The integer of a Python int; InvalidInput when TOML cannot hold it (64 bits).
long long toml_integer(const std::string& key, const py::handle& value) {
  try {
    return value.cast<long long>();
  } catch (const py::cast_error&) {
    throw InvalidInput(
        fmt::format("case: {} = {}: an integer beyond 64 bits", key, py::repr(value).cast<std::string>()));
  }
}

/// One element of a list: a string, a bool, an integer or a float; InvalidInput otherwise.
void append_element(toml::array& a, const std::string& key, const py::handle& e) {
  if (py::isinstance<py::bool_>(e))
    a.push_back(e.cast<bool>());
  else if (py::isinstance<py::str>(e))
    a.push_back(e.cast<std::string>());
  else if (py::isinstance<py::int_>(e))
    a.push_back(toml_integer(key, e));
  else if (py::isinstance<py::float_>(e))
    a.push_back(e.cast<double>());
  else {
    throw InvalidInput(fmt::format("case: {}: the list element {} is not a number, a string or a bool", key,
                                   py::repr(e).cast<std::string>()));
  }
}

/// A TOML value of a Python bool, str or list of numbers and strings.
template <class Insert>
void insert_python_value(const std::string& key, const py::object& value, Insert&& insert) {
  if (py::isinstance<py::bool_>(value)) {
    insert(toml::value<bool>(value.cast<bool>()));
  } else if (py::isinstance<py::str>(value)) {
    insert(toml::value<std::string>(value.cast<std::string>()));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    toml::array a;
    for (const auto& e : value) append_element(a, key, e);
    insert(std::move(a));
  } else {
    throw InvalidInput(fmt::format("case: {} = {}: give a number, a string, a bool or a list", key,
                                   py::repr(value).cast<std::string>()));
  }
}

/// Sets a bool, string or list at `key` of an existing table or array entry.
void set_node(toml::table& root, const std::string& key, const py::object& value) {
  const std::size_t dot = key.find_last_of('.'), bracket = key.find_last_of('[');
  const bool indexed = !key.empty() && key.back() == ']' && bracket != std::string::npos &&
                       (dot == std::string::npos || bracket > dot);
  if (indexed) {  // "a.b[2]": an entry of an array
    toml::array* array = root.at_path(key.substr(0, bracket)).as_array();
    const std::string digits = key.substr(bracket + 1, key.size() - bracket - 2);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw InvalidInput(fmt::format("case: '{}': [{}] must be an index 0, 1, 2, ...", key, digits));
    const std::size_t index = std::stoul(digits);
    if (!array || index >= array->size()) throw InvalidInput(fmt::format("case: no key '{}' to set", key));
    insert_python_value(key, value,
                        [&](auto&& v) { array->replace(array->begin() + static_cast<long>(index), v); });
    return;
  }
  toml::table* table = dot == std::string::npos ? &root : root.at_path(key.substr(0, dot)).as_table();
  if (!table) throw InvalidInput(fmt::format("case: no table for '{}'", key));
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  insert_python_value(key, value, [&](auto&& v) { table->insert_or_assign(name, v); });
}

}  // namespace

py::object case_value(const pipeline::Case& c, const std::string& key) {
  const toml::table root = parse_text(c);
  const auto view = root.at_path(key);
  if (!view) throw InvalidInput(fmt::format("{}: no key '{}' in the case", c.source, key));
  return to_python(*view.node());
}

void set_case_value(pipeline::Case& c, const std::string& key, const py::object& value) {
  std::string text;
  const bool number = (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) &&
                      !py::isinstance<py::bool_>(value);
  if (number) {
    const bool integer = py::isinstance<py::int_>(value);
    const double x = integer ? static_cast<double>(toml_integer(key, value)) : value.cast<double>();
    text = with_case_values(c.text, c.source, {{key, x, integer, true}});
  } else {
    toml::table root = parse_text(c);
    set_node(root, key, value);
    std::ostringstream o;
    o << root << '\n';
    text = o.str();
  }
  c = pipeline::parse_case(text, c.source, c.base_directory);
}

}  // namespace railvib::python
