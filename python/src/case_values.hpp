// Reading and setting a case's values by key path for the Python module ("vehicle.speed_m_per_s",
// "soil.layers[1].youngs_modulus_pa", "halfspace.fmax_hz").
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "railvib/pipeline/case.hpp"

namespace railvib::python {

/// The value at `key` as Python: float, int, bool, str, list or dict (a table). InvalidInput
/// (KeyError's message) when the case has no such key.
[[nodiscard]] pybind11::object case_value(const pipeline::Case& c, const std::string& key);

/// Sets the value at `key` and reads the case again, so that a value out of range raises
/// InvalidInput with the program's message and leaves `c` unchanged. A number keeps the case's
/// layout and comments (common/case_editor.hpp); a string, bool or list rewrites the text from
/// its parse (comments dropped).
void set_case_value(pipeline::Case& c, const std::string& key, const pybind11::object& value);

}  // namespace railvib::python
