// Editing a case file's text while keeping everything else of it (comments, order, layout): the
// calibrated case is the user's case with the fitted values replaced and a record of the fit
// appended.
#pragma once

#include <string>
#include <vector>

namespace railvib {

/// One value to set: a key path such as "track.railpad_stiffness_n_per_m" or
/// "soil.layers[1].youngs_modulus_pa" (array-of-tables entries numbered from 0) and its number.
struct CaseValue {
  std::string key_path;
  double value = 0.0;
  bool integer = false;  ///< written as a TOML integer (the value rounded), e.g. a count
  /// Written in the shortest form that reads back to the same double (else 10 significant digits).
  bool exact = false;
};

/// `text` (a TOML case; `source_name` for messages) with every value of `values` replaced in
/// place: the number is written with 10 significant digits (or exactly) where the old value stood, the rest
/// of its line (a comment) kept. A key that is absent is inserted as a new line right after its
/// table's header, and a table that is absent is appended. Throws InvalidInput when the text is
/// not valid TOML, a path's table is an inline table or a path does not lead to a table.
[[nodiscard]] std::string with_case_values(const std::string& text, const std::string& source_name,
                                           const std::vector<CaseValue>& values);

/// `text` without the table `[header]` and its keys (up to the next table header), e.g.
/// "calibration.track"; unchanged when it has none.
[[nodiscard]] std::string without_table(const std::string& text, const std::string& header);

}  // namespace railvib
