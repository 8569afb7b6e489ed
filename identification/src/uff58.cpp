// Reader and writer of UFF dataset 58 and 58b (see uff58.hpp for the layout and the rules).
#include "railvib/identification/uff58.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <ostream>
#include <string_view>

#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"

namespace railvib::identification {

namespace {

constexpr std::string_view kDelimiter = "    -1";
constexpr int kAsciiHeaderLines = 11;  // records 1-11

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

/// A block delimiter: "    -1" in columns 1-6 (Fortran I6) and nothing but blanks after it.
bool is_delimiter(std::string_view line) {
  return line.substr(0, kDelimiter.size()) == kDelimiter && is_blank(line.substr(kDelimiter.size()));
}

/// The columns [first, first + width) of `line`, shorter or empty where the line is shorter.
std::string_view columns(std::string_view line, std::size_t first, std::size_t width) {
  if (first >= line.size()) return {};
  return line.substr(first, width);
}

/// The file's bytes with a line-counting read position.
class Cursor {
 public:
  explicit Cursor(std::string text) : text_(std::move(text)) {}

  [[nodiscard]] bool at_end() const { return pos_ >= text_.size(); }
  /// Number (1-based) of the line last returned by next_line().
  [[nodiscard]] std::size_t line() const { return line_; }
  /// Number of the line the read position is in.
  [[nodiscard]] std::size_t next_line_number() const { return next_line_; }

  /// The rest of the current line without its terminator ("\n" or "\r\n"); moves to the next.
  std::string_view next_line() {
    line_ = next_line_;
    const auto end = text_.find('\n', pos_);
    std::string_view line(text_);
    if (end == std::string::npos) {
      line = line.substr(pos_);
      pos_ = text_.size();
    } else {
      line = line.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++next_line_;
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }

  /// Up to `count` raw bytes (fewer at the end of the file); lines are counted through them.
  std::string_view take_bytes(std::size_t count) {
    const std::size_t n = std::min(count, text_.size() - pos_);
    const std::string_view bytes = std::string_view(text_).substr(pos_, n);
    next_line_ += static_cast<std::size_t>(std::count(bytes.begin(), bytes.end(), '\n'));
    pos_ += n;
    return bytes;
  }

  /// Skips one line break ("\n" or "\r\n") at the read position, if there is one.
  void skip_line_break() {
    if (text_.compare(pos_, 2, "\r\n") == 0) {
      pos_ += 2;
      ++next_line_;
    } else if (pos_ < text_.size() && text_[pos_] == '\n') {
      pos_ += 1;
      ++next_line_;
    }
  }

 private:
  std::string text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
  std::size_t next_line_ = 1;
};

/// What the messages of one dataset-58 block say about where they are.
struct BlockContext {
  const std::string& file;
  std::size_t block_line;  // line of the opening "    -1"
  bool binary;

  [[nodiscard]] std::string dataset() const { return binary ? "dataset 58b" : "dataset 58"; }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InvalidInput(
        fmt::format("{}:{}: {} (block at line {}): {}", file, line, dataset(), block_line, what));
  }
};

/// A fixed-width header field: 0-based first column, width, record number and meaning.
struct Field {
  std::size_t first;
  std::size_t width;
  int record;
  const char* name;
};

std::string describe(const Field& f) {
  const std::string record = f.record == 0 ? std::string("dataset line") : fmt::format("record {}", f.record);
  return fmt::format("{}, columns {}-{} ({})", record, f.first + 1, f.first + f.width, f.name);
}

enum class RealParse { ok, blank, bad, overflow };

/// A Fortran real field: blanks around it, an optional sign, exponent letters E, D or Q in
/// either case, or an exponent sign without a letter (1.0+101, Fortran's form for 3 digits).
RealParse parse_fortran_real(std::string_view field, double& value) {
  const std::string_view text = trim(field);
  if (text.empty()) return RealParse::blank;
  std::string s;
  s.reserve(text.size() + 1);
  std::size_t start = 0;
  if (text.front() == '+') start = 1;
  for (std::size_t j = start; j < text.size(); ++j) {
    const char c = text[j];
    if (c == 'D' || c == 'd' || c == 'Q' || c == 'q') {
      s += 'E';
    } else if ((c == '+' || c == '-') && j > start &&
               (std::isdigit(static_cast<unsigned char>(text[j - 1])) || text[j - 1] == '.')) {
      s += 'E';
      s += c;
    } else {
      s += c;
    }
  }
  if (s.empty()) return RealParse::bad;
  const char* begin = s.data();
  const char* end = begin + s.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ptr != end) return RealParse::bad;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow to a subnormal or zero as out of range too: keep those.
    value = std::strtod(s.c_str(), nullptr);
    return std::isinf(value) ? RealParse::overflow : RealParse::ok;
  }
  return ec == std::errc() ? RealParse::ok : RealParse::bad;
}

/// An integer header field; blank reads as 0 unless `required`.
int read_integer(const BlockContext& ctx, std::size_t line_number, std::string_view line, const Field& f,
                 bool required = false) {
  const std::string_view raw = columns(line, f.first, f.width);
  std::string_view text = trim(raw);
  if (text.empty()) {
    if (required) ctx.fail(line_number, fmt::format("{} is blank: it must be given", describe(f)));
    return 0;
  }
  if (text.front() == '+') text.remove_prefix(1);
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    ctx.fail(line_number, fmt::format("{}: \"{}\" is not an integer", describe(f), raw));
  }
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    ctx.fail(line_number, fmt::format("{} = {}: out of the range of an integer", describe(f), value));
  }
  return static_cast<int>(value);
}

/// A real header field; blank reads as 0.
double read_real(const BlockContext& ctx, std::size_t line_number, std::string_view line, const Field& f) {
  const std::string_view raw = columns(line, f.first, f.width);
  double value = 0.0;
  switch (parse_fortran_real(raw, value)) {
    case RealParse::ok:
      return value;
    case RealParse::blank:
      return 0.0;
    case RealParse::bad:
      ctx.fail(line_number,
               fmt::format("{}: \"{}\" is not a number (Fortran E or D format, e.g. 1.25000E+01)",
                           describe(f), raw));
    case RealParse::overflow:
      ctx.fail(line_number, fmt::format("{}: \"{}\" is out of the range of a double", describe(f), raw));
  }
  throw NotImplemented("read_real: unknown parse status");
}

std::string read_text(std::string_view line, std::size_t first, std::size_t width) {
  return std::string(trim(columns(line, first, width)));
}

const char* ordinate_type_name(Uff58OrdinateType type) {
  switch (type) {
    case Uff58OrdinateType::real_single:
      return "real single precision";
    case Uff58OrdinateType::real_double:
      return "real double precision";
    case Uff58OrdinateType::complex_single:
      return "complex single precision";
    case Uff58OrdinateType::complex_double:
      return "complex double precision";
  }
  throw NotImplemented("ordinate_type_name: unknown Uff58OrdinateType");
}

bool is_complex(Uff58OrdinateType type) {
  return type == Uff58OrdinateType::complex_single || type == Uff58OrdinateType::complex_double;
}

bool is_single(Uff58OrdinateType type) {
  return type == Uff58OrdinateType::real_single || type == Uff58OrdinateType::complex_single;
}

/// Values stored per point: the abscissa when uneven, then re (and im).
std::size_t values_per_point(Uff58OrdinateType type, bool even) {
  return (even ? 0 : 1) + (is_complex(type) ? 2 : 1);
}

/// Field widths of one record-12 line (the Fortran format of the case).
std::vector<std::size_t> data_line_widths(Uff58OrdinateType type, bool even) {
  switch (type) {
    case Uff58OrdinateType::real_single:
    case Uff58OrdinateType::complex_single:
      return {13, 13, 13, 13, 13, 13};  // 6E13.5
    case Uff58OrdinateType::real_double:
      if (even) return {20, 20, 20, 20};  // 4E20.12
      return {13, 20, 13, 20};            // 2(E13.5,E20.12)
    case Uff58OrdinateType::complex_double:
      if (even) return {20, 20, 20, 20};  // 4E20.12
      return {13, 20, 20};                // E13.5,2E20.12
  }
  throw NotImplemented("data_line_widths: unknown Uff58OrdinateType");
}

std::string format_name(Uff58OrdinateType type, bool even) {
  switch (type) {
    case Uff58OrdinateType::real_single:
    case Uff58OrdinateType::complex_single:
      return "6E13.5";
    case Uff58OrdinateType::real_double:
      return even ? "4E20.12" : "2(E13.5,E20.12)";
    case Uff58OrdinateType::complex_double:
      return even ? "4E20.12" : "E13.5,2E20.12";
  }
  throw NotImplemented("format_name: unknown Uff58OrdinateType");
}

/// Record 6.
void parse_record_6(const BlockContext& ctx, std::size_t n, std::string_view line, Uff58Record& r) {
  r.function_type = read_integer(ctx, n, line, {0, 5, 6, "function type"}, true);
  r.function_id = read_integer(ctx, n, line, {5, 10, 6, "function identification number"});
  r.version_number = read_integer(ctx, n, line, {15, 5, 6, "version number"});
  r.load_case = read_integer(ctx, n, line, {20, 10, 6, "load case identification number"});
  r.response_entity = read_text(line, 31, 10);
  r.response_node = read_integer(ctx, n, line, {41, 10, 6, "response node"});
  r.response_direction = read_integer(ctx, n, line, {51, 4, 6, "response direction"});
  r.reference_entity = read_text(line, 56, 10);
  r.reference_node = read_integer(ctx, n, line, {66, 10, 6, "reference node"});
  r.reference_direction = read_integer(ctx, n, line, {76, 4, 6, "reference direction"});
}

/// Record 7; returns the point count.
std::size_t parse_record_7(const BlockContext& ctx, std::size_t n, std::string_view line, Uff58Record& r) {
  const Field type_field{0, 10, 7, "ordinate data type"};
  const int type = read_integer(ctx, n, line, type_field, true);
  switch (type) {
    case 2:
    case 4:
    case 5:
    case 6:
      r.ordinate_type = static_cast<Uff58OrdinateType>(type);
      break;
    default:
      ctx.fail(n, fmt::format("{} = {}: unknown ordinate type; must be 2 (real single), 4 (real double), "
                              "5 (complex single) or 6 (complex double)",
                              describe(type_field), type));
  }
  const Field count_field{10, 10, 7, "number of points"};
  const int count = read_integer(ctx, n, line, count_field, true);
  if (count < 0) ctx.fail(n, fmt::format("{} = {}: must be >= 0", describe(count_field), count));
  const Field spacing_field{20, 10, 7, "abscissa spacing"};
  const int spacing = read_integer(ctx, n, line, spacing_field, true);
  if (spacing != 0 && spacing != 1) {
    ctx.fail(n, fmt::format("{} = {}: must be 0 (uneven) or 1 (even)", describe(spacing_field), spacing));
  }
  r.even_spacing = spacing == 1;
  r.abscissa_min = read_real(ctx, n, line, {30, 13, 7, "abscissa minimum"});
  r.abscissa_increment = read_real(ctx, n, line, {43, 13, 7, "abscissa increment"});
  r.z_axis_value = read_real(ctx, n, line, {56, 13, 7, "z-axis value"});
  return static_cast<std::size_t>(count);
}

/// Records 8-11.
Uff58Axis parse_axis(const BlockContext& ctx, std::size_t n, std::string_view line, int record) {
  Uff58Axis axis;
  axis.specific_data_type = read_integer(ctx, n, line, {0, 10, record, "specific data type"});
  axis.length_unit_exponent = read_integer(ctx, n, line, {10, 5, record, "length units exponent"});
  axis.force_unit_exponent = read_integer(ctx, n, line, {15, 5, record, "force units exponent"});
  axis.temperature_unit_exponent = read_integer(ctx, n, line, {20, 5, record, "temperature units exponent"});
  axis.label = read_text(line, 26, 20);
  axis.units_label = read_text(line, 47, 20);
  return axis;
}

const char* record_name(int record) {
  switch (record) {
    case 1:
    case 2:
    case 3:
    case 4:
    case 5:
      return "id line";
    case 6:
      return "DOF identification";
    case 7:
      return "data form";
    case 8:
      return "abscissa data characteristics";
    case 9:
      return "ordinate numerator data characteristics";
    case 10:
      return "ordinate denominator data characteristics";
    case 11:
      return "z-axis data characteristics";
    default:
      return "data values";
  }
}

/// Record-12 values in ASCII, up to the closing delimiter.
std::vector<double> read_ascii_values(const BlockContext& ctx, Cursor& cursor, const Uff58Record& r,
                                      std::size_t point_count) {
  const std::size_t per_point = values_per_point(r.ordinate_type, r.even_spacing);
  const std::size_t expected = point_count * per_point;
  const auto widths = data_line_widths(r.ordinate_type, r.even_spacing);
  const std::string format = format_name(r.ordinate_type, r.even_spacing);
  std::vector<double> values;
  values.reserve(std::min<std::size_t>(expected, 1u << 20));
  while (true) {
    if (cursor.at_end()) {
      ctx.fail(cursor.line(),
               fmt::format("ends early: end of file after {} of the {} data values of {} points, "
                           "no closing '    -1' (truncated file?)",
                           values.size(), expected, point_count));
    }
    const std::string_view line = cursor.next_line();
    const std::size_t n = cursor.line();
    if (is_delimiter(line)) break;
    std::size_t column = 0;
    for (const std::size_t width : widths) {
      if (column >= line.size() || is_blank(line.substr(column))) break;
      const std::string_view field = line.substr(column, width);
      const std::string where =
          fmt::format("record 12 (data values, {}), columns {}-{}", format, column + 1, column + width);
      if (is_blank(field)) {
        ctx.fail(n, fmt::format("{} are blank but values follow on the line: each value must fill its "
                                "columns",
                                where));
      }
      double value = 0.0;
      switch (parse_fortran_real(field, value)) {
        case RealParse::ok:
          break;
        case RealParse::blank:
        case RealParse::bad:
          ctx.fail(n, fmt::format("{}: \"{}\" is not a number (Fortran E or D format, e.g. "
                                  "-1.234567890123E+01)",
                                  where, field));
        case RealParse::overflow:
          ctx.fail(n, fmt::format("{}: \"{}\" is out of the range of a double", where, field));
      }
      if (values.size() == expected) {
        ctx.fail(n, fmt::format("more data values than the {} points ({} values) that record 7 declares: "
                                "wrong point count",
                                point_count, expected));
      }
      values.push_back(value);
      column += width;
    }
    if (column < line.size() && !is_blank(line.substr(column))) {
      ctx.fail(n, fmt::format("record 12 (data values, {}): text after column {}: \"{}\"; a line of this "
                              "format holds at most {} values",
                              format, column, trim(line.substr(column)), widths.size()));
    }
  }
  if (values.size() != expected) {
    ctx.fail(cursor.line(),
             fmt::format("the data ends after {} values but record 7 declares {} points ({} values, {}, {} "
                         "abscissa): wrong point count",
                         values.size(), point_count, expected, ordinate_type_name(r.ordinate_type),
                         r.even_spacing ? "even" : "uneven"));
  }
  return values;
}

/// The fields of a 58b dataset line (Format I6,1A1,I6,I6,I12,I12,I6,I6,I12,I12).
struct BinaryLayout {
  bool big_endian = false;
  long long byte_count = 0;
};

BinaryLayout parse_binary_header(const BlockContext& ctx, std::size_t n, std::string_view line) {
  BinaryLayout layout;
  const Field order_field{7, 6, 0, "byte ordering"};
  const int order = read_integer(ctx, n, line, order_field, true);
  if (order != 1 && order != 2) {
    ctx.fail(
        n, fmt::format("{} = {}: must be 1 (little endian) or 2 (big endian)", describe(order_field), order));
  }
  layout.big_endian = order == 2;
  const Field fp_field{13, 6, 0, "floating-point format"};
  const int fp = read_integer(ctx, n, line, fp_field, true);
  if (fp != 2) {
    ctx.fail(n, fmt::format("{} = {}: only 2 (IEEE 754) is supported, not 1 (DEC VMS) or 3 (IBM 5/370)",
                            describe(fp_field), fp));
  }
  const Field lines_field{19, 12, 0, "number of ASCII lines"};
  const int ascii_lines = read_integer(ctx, n, line, lines_field, true);
  if (ascii_lines != kAsciiHeaderLines) {
    ctx.fail(n, fmt::format("{} = {}: must be {} for dataset 58b", describe(lines_field), ascii_lines,
                            kAsciiHeaderLines));
  }
  const Field bytes_field{31, 12, 0, "number of bytes"};
  layout.byte_count = read_integer(ctx, n, line, bytes_field, true);
  if (layout.byte_count < 0) {
    ctx.fail(n, fmt::format("{} = {}: must be >= 0", describe(bytes_field), layout.byte_count));
  }
  return layout;
}

double decode(const char* p, std::size_t size, bool big_endian) {
  std::array<unsigned char, 8> bytes{};
  std::memcpy(bytes.data(), p, size);
  if (big_endian != (std::endian::native == std::endian::big))
    std::reverse(bytes.begin(), bytes.begin() + size);
  if (size == 4) {
    float f = 0.0f;
    std::memcpy(&f, bytes.data(), 4);
    return static_cast<double>(f);
  }
  double d = 0.0;
  std::memcpy(&d, bytes.data(), 8);
  return d;
}

/// Record-12 values in binary (58b), followed by the closing delimiter.
std::vector<double> read_binary_values(const BlockContext& ctx, Cursor& cursor, const Uff58Record& r,
                                       std::size_t point_count, const BinaryLayout& layout) {
  const std::size_t per_point = values_per_point(r.ordinate_type, r.even_spacing);
  const std::size_t value_size = is_single(r.ordinate_type) ? 4 : 8;
  // Every value in the precision of the ordinate (pyuff, most writers); for uneven double data
  // the SDRC cases 6 and 8 keep the abscissa in single precision, which the byte count tells.
  const std::size_t uniform_size = point_count * per_point * value_size;
  const bool mixed_possible = !r.even_spacing && value_size == 8;
  const std::size_t mixed_size = point_count * (4 + (per_point - 1) * 8);
  const bool mixed = mixed_possible && static_cast<long long>(mixed_size) == layout.byte_count &&
                     static_cast<long long>(uniform_size) != layout.byte_count;
  const std::size_t size = mixed ? mixed_size : uniform_size;
  const std::size_t start_line = cursor.next_line_number();
  const std::string_view bytes = cursor.take_bytes(size);
  if (bytes.size() < size) {
    ctx.fail(cursor.next_line_number(),
             fmt::format("ends early: end of file after {} of the {} bytes of binary data of {} points "
                         "(starting at line {}), no closing '    -1' (truncated file?)",
                         bytes.size(), size, point_count, start_line));
  }
  cursor.skip_line_break();
  const std::string_view closing = cursor.at_end() ? std::string_view{} : cursor.next_line();
  if (!is_delimiter(closing)) {
    const std::string count_note =
        static_cast<long long>(size) == layout.byte_count
            ? std::string()
            : fmt::format(" (the dataset line declares {} bytes)", layout.byte_count);
    ctx.fail(cursor.line(),
             fmt::format(
                 "no closing '    -1' after the {} bytes of binary data that record 7 declares ({} points, "
                 "{}){}: wrong point count or byte count",
                 size, point_count, ordinate_type_name(r.ordinate_type), count_note));
  }
  std::vector<double> values;
  values.reserve(point_count * per_point);
  const char* p = bytes.data();
  for (std::size_t i = 0; i < point_count; ++i) {
    for (std::size_t k = 0; k < per_point; ++k) {
      const std::size_t s = (mixed && k == 0) ? 4 : value_size;
      values.push_back(decode(p, s, layout.big_endian));
      p += s;
    }
  }
  return values;
}

/// One dataset-58 or 58b block after its dataset line.
Uff58Record read_block(const BlockContext& ctx, Cursor& cursor, const std::optional<BinaryLayout>& binary) {
  Uff58Record r;
  r.line = ctx.block_line;
  std::array<std::string_view, kAsciiHeaderLines> header;
  std::array<std::size_t, kAsciiHeaderLines> header_lines{};
  for (int k = 0; k < kAsciiHeaderLines; ++k) {
    if (cursor.at_end()) {
      ctx.fail(cursor.line(), fmt::format("ends early: end of file where record {} ({}) was expected", k + 1,
                                          record_name(k + 1)));
    }
    header[k] = cursor.next_line();
    header_lines[k] = cursor.line();
    if (is_delimiter(header[k])) {
      ctx.fail(cursor.line(), fmt::format("ends early: closing '    -1' where record {} ({}) was expected",
                                          k + 1, record_name(k + 1)));
    }
  }
  r.id1 = std::string(trim(header[0]));
  r.id2 = std::string(trim(header[1]));
  r.id3 = std::string(trim(header[2]));
  r.id4 = std::string(trim(header[3]));
  r.id5 = std::string(trim(header[4]));
  parse_record_6(ctx, header_lines[5], header[5], r);
  const std::size_t count = parse_record_7(ctx, header_lines[6], header[6], r);
  r.abscissa_axis = parse_axis(ctx, header_lines[7], header[7], 8);
  r.numerator_axis = parse_axis(ctx, header_lines[8], header[8], 9);
  r.denominator_axis = parse_axis(ctx, header_lines[9], header[9], 10);
  r.z_axis = parse_axis(ctx, header_lines[10], header[10], 11);

  const std::vector<double> values =
      binary ? read_binary_values(ctx, cursor, r, count, *binary) : read_ascii_values(ctx, cursor, r, count);
  const std::size_t per_point = values_per_point(r.ordinate_type, r.even_spacing);
  const bool complex = is_complex(r.ordinate_type);
  r.abscissa.resize(count);
  r.ordinate.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double* v = values.data() + i * per_point;
    if (r.even_spacing) {
      r.abscissa[i] = r.abscissa_min + static_cast<double>(i) * r.abscissa_increment;
    } else {
      r.abscissa[i] = *v++;
    }
    r.ordinate[i] = complex ? std::complex<double>(v[0], v[1]) : std::complex<double>(v[0], 0.0);
  }
  return r;
}

}  // namespace

std::vector<Uff58Record> read_uff58(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(fmt::format("{}: cannot open the universal file", file));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InvalidInput(fmt::format("{}: read error", file));
  Cursor cursor(std::move(text));
  std::vector<Uff58Record> records;
  while (!cursor.at_end()) {
    const std::string_view line = cursor.next_line();
    if (is_blank(line)) continue;
    if (!is_delimiter(line)) {
      throw InvalidInput(
          fmt::format("{}:{}: \"{}\" outside a block: a universal file is made of blocks that begin "
                      "and end with a line '    -1' (Fortran I6)",
                      file, cursor.line(), trim(line)));
    }
    const std::size_t block_line = cursor.line();
    if (cursor.at_end()) {
      throw InvalidInput(
          fmt::format("{}:{}: the block ends early: end of file where the dataset number was expected", file,
                      block_line));
    }
    const std::string_view id_line = cursor.next_line();
    if (is_delimiter(id_line)) continue;  // an empty block
    const std::string_view number_text = trim(columns(id_line, 0, 6));
    int number = 0;
    const auto [ptr, ec] =
        std::from_chars(number_text.data(), number_text.data() + number_text.size(), number);
    if (number_text.empty() || ec != std::errc() || ptr != number_text.data() + number_text.size()) {
      throw InvalidInput(fmt::format("{}:{}: columns 1-6 (dataset number) = \"{}\": must be an integer", file,
                                     cursor.line(), columns(id_line, 0, 6)));
    }
    if (number != 58) {
      // Another dataset: skip to its closing delimiter.
      while (true) {
        if (cursor.at_end()) {
          throw InvalidInput(
              fmt::format("{}:{}: dataset {} (block at line {}) ends early: end of file, no closing "
                          "'    -1' (truncated file?)",
                          file, cursor.line(), number, block_line));
        }
        if (is_delimiter(cursor.next_line())) break;
      }
      continue;
    }
    const bool binary = id_line.size() > 6 && (id_line[6] == 'b' || id_line[6] == 'B');
    const BlockContext ctx{file, block_line, binary};
    std::optional<BinaryLayout> layout;
    if (binary) layout = parse_binary_header(ctx, cursor.line(), id_line);
    records.push_back(read_block(ctx, cursor, layout));
  }
  return records;
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

/// Where the messages of write_uff58 say they are.
struct RecordContext {
  const std::string& file;
  std::size_t index;
  const Uff58Record& record;

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput(
        fmt::format("{}: cannot write dataset-58 record #{} (id1 '{}'): {}", file, index, record.id1, what));
  }
};

std::string text_field(const RecordContext& ctx, const std::string& value, std::size_t width,
                       const char* name) {
  if (value.find_first_of("\r\n") != std::string::npos) {
    ctx.fail(fmt::format("{} \"{}\" holds a line break", name, value));
  }
  if (value.size() > width) {
    ctx.fail(fmt::format("{} \"{}\" has {} characters: at most {} fit its field", name, value, value.size(),
                         width));
  }
  return value.empty() ? std::string("NONE") : value;
}

std::string int_field(const RecordContext& ctx, long long value, std::size_t width, const char* name) {
  std::string s = fmt::format("{:>{}}", value, width);
  if (s.size() > width) ctx.fail(fmt::format("{} = {}: does not fit its I{} field", name, value, width));
  return s;
}

void append_axis(const RecordContext& ctx, std::string& out, const Uff58Axis& axis, const char* which) {
  const std::string label = text_field(ctx, axis.label, 20, "axis label");
  const std::string units = text_field(ctx, axis.units_label, 20, "axis units label");
  out += int_field(ctx, axis.specific_data_type, 10, which);
  out += int_field(ctx, axis.length_unit_exponent, 5, "length units exponent");
  out += int_field(ctx, axis.force_unit_exponent, 5, "force units exponent");
  out += int_field(ctx, axis.temperature_unit_exponent, 5, "temperature units exponent");
  out += fmt::format(" {:<20} {:<20}\n", label, units);
}

void append_binary(std::string& out, double value, bool single) {
  if (single) {
    const auto f = static_cast<float>(value);
    char bytes[4];
    std::memcpy(bytes, &f, 4);
    out.append(bytes, 4);
  } else {
    char bytes[8];
    std::memcpy(bytes, &value, 8);
    out.append(bytes, 8);
  }
}

void append_record(const std::string& file, std::string& out, std::size_t index, const Uff58Record& r,
                   Uff58Encoding encoding) {
  const RecordContext ctx{file, index, r};
  const std::size_t count = r.ordinate.size();
  if (r.abscissa.size() != count) {
    ctx.fail(fmt::format("{} abscissa values for {} ordinate values: they must be equally long",
                         r.abscissa.size(), count));
  }
  const bool complex = is_complex(r.ordinate_type);
  const bool single = is_single(r.ordinate_type);
  const bool binary = encoding == Uff58Encoding::binary;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = r.abscissa[i];
    const std::complex<double> y = r.ordinate[i];
    if (!std::isfinite(x) || !std::isfinite(y.real()) || !std::isfinite(y.imag())) {
      ctx.fail(fmt::format("point {}: abscissa {}, ordinate ({}, {}): every value must be finite", i, x,
                           y.real(), y.imag()));
    }
    if (!complex && y.imag() != 0.0) {
      ctx.fail(fmt::format("point {}: ordinate ({}, {}) has an imaginary part but the ordinate type is {}", i,
                           y.real(), y.imag(), ordinate_type_name(r.ordinate_type)));
    }
    if (r.even_spacing) {
      const double expected = r.abscissa_min + static_cast<double>(i) * r.abscissa_increment;
      const double bound =
          1e-9 * (std::abs(r.abscissa_min) + static_cast<double>(i) * std::abs(r.abscissa_increment));
      if (std::abs(x - expected) > bound) {
        ctx.fail(
            fmt::format("point {}: abscissa {} is not abscissa_min + {}·abscissa_increment = {} (even "
                        "spacing)",
                        i, x, i, expected));
      }
    }
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    if (binary && single &&
        (std::abs(x) > kFloatMax || std::abs(y.real()) > kFloatMax || std::abs(y.imag()) > kFloatMax)) {
      ctx.fail(fmt::format("point {}: a value exceeds the single-precision range of the ordinate type", i));
    }
  }
  if (!std::isfinite(r.abscissa_min) || !std::isfinite(r.abscissa_increment) ||
      !std::isfinite(r.z_axis_value)) {
    ctx.fail(fmt::format("abscissa_min {}, abscissa_increment {}, z_axis_value {}: must be finite",
                         r.abscissa_min, r.abscissa_increment, r.z_axis_value));
  }

  const std::size_t per_point = values_per_point(r.ordinate_type, r.even_spacing);
  const std::size_t value_size = single ? 4 : 8;
  out += "    -1\n";
  if (binary) {
    const int order = std::endian::native == std::endian::big ? 2 : 1;
    out += fmt::format("    58b{:6d}{:6d}{:12d}{:12d}{:6d}{:6d}{:12d}{:12d}\n", order, 2, kAsciiHeaderLines,
                       count * per_point * value_size, 0, 0, 0, 0);
  } else {
    out += "    58\n";
  }
  for (const auto* id : {&r.id1, &r.id2, &r.id3, &r.id4, &r.id5}) {
    out += text_field(ctx, *id, 80, "id line");
    out += '\n';
  }
  // Record 6: Format(2(I5,I10),2(1X,10A1,I10,I4)).
  out += int_field(ctx, r.function_type, 5, "function type");
  out += int_field(ctx, r.function_id, 10, "function identification number");
  out += int_field(ctx, r.version_number, 5, "version number");
  out += int_field(ctx, r.load_case, 10, "load case");
  out += fmt::format(" {:<10}", text_field(ctx, r.response_entity, 10, "response entity name"));
  out += int_field(ctx, r.response_node, 10, "response node");
  out += int_field(ctx, r.response_direction, 4, "response direction");
  out += fmt::format(" {:<10}", text_field(ctx, r.reference_entity, 10, "reference entity name"));
  out += int_field(ctx, r.reference_node, 10, "reference node");
  out += int_field(ctx, r.reference_direction, 4, "reference direction");
  out += '\n';
  // Record 7: Format(3I10,3E13.5).
  out += int_field(ctx, static_cast<int>(r.ordinate_type), 10, "ordinate data type");
  out += int_field(ctx, static_cast<long long>(count), 10, "number of points");
  out += fmt::format("{:10d}{:13.5E}{:13.5E}{:13.5E}\n", r.even_spacing ? 1 : 0,
                     r.even_spacing ? r.abscissa_min : 0.0, r.even_spacing ? r.abscissa_increment : 0.0,
                     r.z_axis_value);
  // Records 8-11: Format(I10,3I5,2(1X,20A1)).
  append_axis(ctx, out, r.abscissa_axis, "abscissa specific data type");
  append_axis(ctx, out, r.numerator_axis, "ordinate numerator specific data type");
  append_axis(ctx, out, r.denominator_axis, "ordinate denominator specific data type");
  append_axis(ctx, out, r.z_axis, "z-axis specific data type");

  // Record 12: the values in file order.
  std::vector<double> values;
  values.reserve(count * per_point);
  for (std::size_t i = 0; i < count; ++i) {
    if (!r.even_spacing) values.push_back(r.abscissa[i]);
    values.push_back(r.ordinate[i].real());
    if (complex) values.push_back(r.ordinate[i].imag());
  }
  if (binary) {
    for (const double v : values) append_binary(out, v, single);
  } else {
    const auto widths = data_line_widths(r.ordinate_type, r.even_spacing);
    for (std::size_t j = 0; j < values.size(); ++j) {
      const std::size_t k = j % widths.size();
      out += widths[k] == 13 ? fmt::format("{:13.5E}", values[j]) : fmt::format("{:20.12E}", values[j]);
      if (k + 1 == widths.size() || j + 1 == values.size()) out += '\n';
    }
  }
  out += "    -1\n";
}

}  // namespace

void write_uff58(const std::filesystem::path& path, const std::vector<Uff58Record>& records,
                 Uff58Encoding encoding) {
  const std::string file = path.string();
  std::string content;
  for (std::size_t i = 0; i < records.size(); ++i) append_record(file, content, i, records[i], encoding);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

}  // namespace railvib::identification
