// UFF dataset 58/58b reading and writing (railvib/identification/uff58.hpp): hand-written golden
// files of every layout the measured FRFs come in (complex double even and uneven, real double
// uneven, real and complex single even, 58b in both byte orders), blocks of other datasets that
// must be skipped, the Fortran number forms, write→read round trips of all 8 ordinate-type ×
// spacing cases in ASCII and binary, and every error message (file, line, columns, value, rule).
#include "railvib/identification/uff58.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib_test.hpp"

namespace railvib::identification {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// The golden files of these tests.
fs::path data_dir() { return test::source_dir() / "tests" / "identification" / "data"; }

/// A path in the test's temporary folder.
fs::path temp_path(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("railvib_uff58_" + name);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// `value` as the file prints it, %.{digits}E, read back: what a reader must return bit-exactly
/// (E20.12 keeps 13 significant digits, E13.5 keeps 6).
double printed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*E", digits, value);
  return std::strtod(text, nullptr);
}
double printed13(double value) { return printed(value, 12); }
double printed6(double value) { return printed(value, 5); }

/// E20.12 keeps 13 significant digits: a printed value is within half a unit of its 13th digit,
/// 5e-13 relative, of the exact one. E13.5 keeps 6 digits: 5e-6.
constexpr double kPrinted13Tolerance = 5e-13;
constexpr double kPrinted6Tolerance = 5e-6;
/// The golden files were computed with Python's complex division, these tests use libstdc++'s;
/// both are accurate to a few ulps of |z|, so they may differ by ~1e-15·|z| before printing.
constexpr double kComplexArithmeticTolerance = 1e-14;

/// `actual` equals `expected` printed with a relative precision `printed` per component, up to
/// the arithmetic difference above.
void expect_printed(std::complex<double> actual, std::complex<double> expected, double printed,
                    std::size_t point) {
  const double floor = kComplexArithmeticTolerance * std::abs(expected);
  EXPECT_TRUE(test::is_close(actual.real(), expected.real(), printed, floor))
      << "point " << point << ", real";
  EXPECT_TRUE(test::is_close(actual.imag(), expected.imag(), printed, floor))
      << "point " << point << ", imag";
}

/// The InvalidInput message of `action`; a failed test when it does not throw one.
std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput thrown";
  return {};
}

/// The message of reading `text` as a universal file named `name`.
std::string read_error(const std::string& name, const std::string& text) {
  const fs::path path = temp_path(name);
  write_text(path, text);
  return error_of([&] { (void)read_uff58(path); });
}

/// SDOF receptance α = 1/(k − mω² + icω) [m/N] (e^{+iωt}); m = 100 kg, k = 1e8 N/m,
/// c = 2e4 N·s/m, as in the golden files.
std::complex<double> sdof_receptance(double frequency_hz) {
  const double omega = 2.0 * std::numbers::pi * frequency_hz;
  return 1.0 / std::complex<double>(1.0e8 - 100.0 * omega * omega, 2.0e4 * omega);
}

/// The lines of the accelerance golden file, to derive broken files from.
std::vector<std::string> golden_lines(const std::string& name) {
  std::istringstream in(read_text(data_dir() / name));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

// --- Golden files ----------------------------------------------------------------------------

TEST(ReadUff58, AccelerationFrfComplexDoubleEven) {
  const auto records = read_uff58(data_dir() / "accelerance_even_complex_double.uff");
  ASSERT_EQ(records.size(), 1u);
  const Uff58Record& r = records[0];
  EXPECT_EQ(r.id1, "H 1:+Z/1:+Z accelerance, rail head over sleeper");
  EXPECT_EQ(r.id2, "Hammer test, bay 12");
  EXPECT_EQ(r.id3, "17-Dec-25 10:15:00");
  EXPECT_EQ(r.id4, "NONE");
  EXPECT_EQ(r.id5, "NONE");
  EXPECT_EQ(r.function_type, uff58::kFunctionFrequencyResponse);
  EXPECT_EQ(r.function_id, 1);
  EXPECT_EQ(r.version_number, 1);
  EXPECT_EQ(r.load_case, 0);
  EXPECT_EQ(r.response_entity, "RAIL");
  EXPECT_EQ(r.response_node, 1);
  EXPECT_EQ(r.response_direction, 3);
  EXPECT_EQ(r.reference_entity, "RAIL");
  EXPECT_EQ(r.reference_node, 1);
  EXPECT_EQ(r.reference_direction, 3);
  EXPECT_EQ(r.ordinate_type, Uff58OrdinateType::complex_double);
  EXPECT_TRUE(r.even_spacing);
  EXPECT_EQ(r.abscissa_min, 10.0);
  EXPECT_EQ(r.abscissa_increment, 10.0);
  EXPECT_EQ(r.z_axis_value, 0.0);
  EXPECT_EQ(r.abscissa_axis.specific_data_type, uff58::kDataFrequency);
  EXPECT_EQ(r.abscissa_axis.label, "Frequency");
  EXPECT_EQ(r.abscissa_axis.units_label, "Hz");
  EXPECT_EQ(r.numerator_axis.specific_data_type, uff58::kDataAcceleration);
  EXPECT_EQ(r.numerator_axis.label, "Acceleration");
  EXPECT_EQ(r.numerator_axis.units_label, "m/s2");
  EXPECT_EQ(r.denominator_axis.specific_data_type, uff58::kDataExcitationForce);
  EXPECT_EQ(r.denominator_axis.units_label, "N");
  EXPECT_EQ(r.z_axis.specific_data_type, uff58::kDataUnknown);
  EXPECT_EQ(r.z_axis.label, "NONE");
  EXPECT_EQ(r.line, 1u);
  ASSERT_EQ(r.abscissa.size(), 8u);
  ASSERT_EQ(r.ordinate.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const double f = 10.0 + 10.0 * static_cast<double>(i);
    const double omega = 2.0 * std::numbers::pi * f;
    ASSERT_EQ(r.abscissa[i], f) << "point " << i;
    expect_printed(r.ordinate[i], -omega * omega * sdof_receptance(f), kPrinted13Tolerance, i);
  }
}

TEST(ReadUff58, MobilityFrfComplexDoubleUneven) {
  const auto records = read_uff58(data_dir() / "mobility_uneven_complex_double.uff");
  ASSERT_EQ(records.size(), 1u);
  const Uff58Record& r = records[0];
  EXPECT_EQ(r.function_id, 2);
  EXPECT_EQ(r.response_entity, "SLEEPER");
  EXPECT_EQ(r.response_node, 2);
  EXPECT_FALSE(r.even_spacing);
  EXPECT_EQ(r.numerator_axis.specific_data_type, uff58::kDataVelocity);
  EXPECT_EQ(r.numerator_axis.units_label, "m/s");
  const std::vector<double> frequencies = {12.5, 20.0, 31.5, 50.0, 80.0, 125.0};
  ASSERT_EQ(r.abscissa.size(), frequencies.size());
  for (std::size_t i = 0; i < frequencies.size(); ++i) {
    const double omega = 2.0 * std::numbers::pi * frequencies[i];
    ASSERT_EQ(r.abscissa[i], frequencies[i]) << "point " << i;
    expect_printed(r.ordinate[i], std::complex<double>(0.0, omega) * sdof_receptance(frequencies[i]),
                   kPrinted13Tolerance, i);
  }
}

TEST(ReadUff58, ReceptanceRealDoubleUneven) {
  const auto records = read_uff58(data_dir() / "receptance_real_uneven.uff");
  ASSERT_EQ(records.size(), 1u);
  const Uff58Record& r = records[0];
  EXPECT_EQ(r.ordinate_type, Uff58OrdinateType::real_double);
  EXPECT_FALSE(r.even_spacing);
  EXPECT_EQ(r.response_entity, "NONE");
  const std::vector<double> frequencies = {10.0, 20.0, 40.0, 80.0, 100.0};
  ASSERT_EQ(r.ordinate.size(), frequencies.size());
  for (std::size_t i = 0; i < frequencies.size(); ++i) {
    const double omega = 2.0 * std::numbers::pi * frequencies[i];
    ASSERT_EQ(r.abscissa[i], frequencies[i]) << "point " << i;
    // Real arithmetic in the same order as the generator's: bit-exact to the printed value.
    ASSERT_EQ(r.ordinate[i].real(), printed13(1.0 / (1.0e8 - 100.0 * omega * omega))) << "point " << i;
    ASSERT_EQ(r.ordinate[i].imag(), 0.0) << "point " << i;
  }
}

TEST(ReadUff58, SkipsDatasets151And164And1858AroundTwo58Blocks) {
  const auto records = read_uff58(data_dir() / "other_datasets_around_58.uff");
  ASSERT_EQ(records.size(), 2u);
  // A hammer force history: real single precision, even, 9 values on 1.5 lines of 6E13.5.
  const Uff58Record& time = records[0];
  EXPECT_EQ(time.line, 17u);
  EXPECT_EQ(time.id1, "Hammer force");
  EXPECT_EQ(time.function_type, uff58::kFunctionTimeResponse);
  EXPECT_EQ(time.function_id, 10);
  EXPECT_EQ(time.response_entity, "HAMMER");
  EXPECT_EQ(time.response_direction, -3);
  EXPECT_EQ(time.reference_node, 0);
  EXPECT_EQ(time.ordinate_type, Uff58OrdinateType::real_single);
  EXPECT_EQ(time.abscissa_axis.specific_data_type, uff58::kDataTime);
  const std::vector<double> values = {0.0, 1.5, -2.25, 3.125e-3, -4.0e2, 5.5, 6.0e-7, -7.75, 8.0};
  ASSERT_EQ(time.ordinate.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(time.abscissa[i], 0.0 + static_cast<double>(i) * 1.0e-4) << "point " << i;
    ASSERT_EQ(time.ordinate[i], std::complex<double>(values[i], 0.0)) << "point " << i;
  }
  // A receptance FRF: complex single precision, even, 6 points on 2 lines of 6E13.5.
  const Uff58Record& frf = records[1];
  EXPECT_EQ(frf.line, 33u);
  EXPECT_EQ(frf.ordinate_type, Uff58OrdinateType::complex_single);
  ASSERT_EQ(frf.ordinate.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const double f = 50.0 + 25.0 * static_cast<double>(i);
    ASSERT_EQ(frf.abscissa[i], f);
    expect_printed(frf.ordinate[i], sdof_receptance(f), kPrinted6Tolerance, i);
  }
}

TEST(ReadUff58, FortranNumberFormsTouchingFieldsAndCrLf) {
  // D and d exponents, a leading '+', exponents of 3 digits with and without the letter,
  // fields that fill their 20 columns and touch, x_min and dx with D exponents, CRLF lines.
  const auto records = read_uff58(data_dir() / "fortran_forms.uff");
  ASSERT_EQ(records.size(), 1u);
  const Uff58Record& r = records[0];
  EXPECT_EQ(r.id1, "Fortran number forms");
  EXPECT_EQ(r.response_node, 5);
  EXPECT_EQ(r.abscissa_increment, 1.0e-3);
  EXPECT_EQ(r.numerator_axis.specific_data_type, uff58::kDataGeneral);
  const std::vector<double> values = {10.0, -2.5e-101, 3.0, 4.0, 5.0e-101, 6.0e100};
  ASSERT_EQ(r.ordinate.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(r.ordinate[i].real(), values[i]) << "point " << i;
    ASSERT_EQ(r.abscissa[i], static_cast<double>(i) * 1.0e-3) << "point " << i;
  }
}

TEST(ReadUff58, Binary58bBothByteOrdersAndWriterQuirks) {
  const auto records = read_uff58(data_dir() / "binary_58b.uff");
  ASSERT_EQ(records.size(), 4u);
  // (a) little endian, complex double, even; the closing -1 right after the data.
  const Uff58Record& a = records[0];
  EXPECT_EQ(a.id1, "58b LE complex double");
  EXPECT_EQ(a.numerator_axis.specific_data_type, uff58::kDataAcceleration);
  ASSERT_EQ(a.ordinate.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const double f = 100.0 + 50.0 * static_cast<double>(i);
    const double omega = 2.0 * std::numbers::pi * f;
    ASSERT_EQ(a.abscissa[i], f);
    expect_printed(a.ordinate[i], -omega * omega * sdof_receptance(f), 0.0, i);  // binary: no printing
  }
  // (b) big endian, real single, even; a line break between the data and -1 (Testlab).
  const Uff58Record& b = records[1];
  EXPECT_EQ(b.ordinate_type, Uff58OrdinateType::real_single);
  const std::vector<double> single = {0.5, -1.25, 10.0, 3.0, 1.0 / 1024.0, 10.0, 2560.0};
  ASSERT_EQ(b.ordinate.size(), single.size());
  for (std::size_t i = 0; i < single.size(); ++i) ASSERT_EQ(b.ordinate[i].real(), single[i]) << "point " << i;
  EXPECT_EQ(b.abscissa[6], 6.0 * 2.5e-4);
  // (c) real double, uneven, abscissa in single precision (the byte count says so).
  const Uff58Record& c = records[2];
  const std::vector<double> x = {1.0, 2.5, 10.0, 100.0}, y = {1.0e-9, -2.0e-9, 3.0e-10, 4.0e-11};
  ASSERT_EQ(c.ordinate.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_EQ(c.abscissa[i], x[i]) << "point " << i;
    ASSERT_EQ(c.ordinate[i].real(), y[i]) << "point " << i;
  }
  // (d) complex double, uneven, with pyuff's byte count (points × 8, half the data): the data
  // size follows from record 7 when the closing -1 is where record 7 puts it.
  const Uff58Record& d = records[3];
  ASSERT_EQ(d.ordinate.size(), 3u);
  EXPECT_EQ(d.abscissa[2], 20.0);
  EXPECT_EQ(d.ordinate[0], std::complex<double>(1.0, -2.0));
  EXPECT_EQ(d.ordinate[2], std::complex<double>(-1.0e3, 1.0e-3));
}

TEST(ReadUff58, EmptyFileHasNoRecords) {
  const fs::path path = temp_path("empty.uff");
  write_text(path, "\n\n");
  EXPECT_TRUE(read_uff58(path).empty());
}

// --- Round trips -----------------------------------------------------------------------------

/// A record of every field set to something other than its default.
Uff58Record sample_record(Uff58OrdinateType type, bool even, std::size_t points, unsigned seed) {
  Uff58Record r;
  r.id1 = "Round trip " + std::to_string(static_cast<int>(type)) + (even ? " even" : " uneven");
  r.id2 = "id line 2";
  r.id3 = "17-Dec-25 11:00:00";
  r.id4 = "id line 4";
  r.id5 = "id line 5";
  r.function_type = uff58::kFunctionFrequencyResponse;
  r.function_id = 7;
  r.version_number = 3;
  r.load_case = 0;
  r.response_entity = "RAIL_L";
  r.response_node = 1234567890;
  r.response_direction = -3;
  r.reference_entity = "HAMMER";
  r.reference_node = 42;
  r.reference_direction = 3;
  r.ordinate_type = type;
  r.even_spacing = even;
  r.abscissa_min = even ? 2.5 : 0.0;
  r.abscissa_increment = even ? 0.25 : 0.0;
  r.z_axis_value = 1.5;
  r.abscissa_axis = {uff58::kDataFrequency, 0, 0, 0, "Frequency", "Hz"};
  r.numerator_axis = {uff58::kDataAcceleration, 1, 0, 0, "Acceleration", "m/s2"};
  r.denominator_axis = {uff58::kDataExcitationForce, 0, 1, 0, "Force", "N"};
  r.z_axis = {uff58::kDataGeneral, 0, 0, 1, "NONE", "NONE"};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const bool complex = type == Uff58OrdinateType::complex_single || type == Uff58OrdinateType::complex_double;
  double x = 1.0;
  for (std::size_t i = 0; i < points; ++i) {
    x = even ? r.abscissa_min + static_cast<double>(i) * r.abscissa_increment : x * 1.2589254117941673;
    r.abscissa.push_back(x);
    const double re = mantissa(rng) * std::pow(10.0, exponent(rng));
    const double im = complex ? mantissa(rng) * std::pow(10.0, exponent(rng)) : 0.0;
    r.ordinate.emplace_back(re, im);
  }
  return r;
}

void expect_same_header(const Uff58Record& a, const Uff58Record& b) {
  EXPECT_EQ(a.id1, b.id1);
  EXPECT_EQ(a.id2, b.id2);
  EXPECT_EQ(a.id3, b.id3);
  EXPECT_EQ(a.id4, b.id4);
  EXPECT_EQ(a.id5, b.id5);
  EXPECT_EQ(a.function_type, b.function_type);
  EXPECT_EQ(a.function_id, b.function_id);
  EXPECT_EQ(a.version_number, b.version_number);
  EXPECT_EQ(a.load_case, b.load_case);
  EXPECT_EQ(a.response_entity, b.response_entity);
  EXPECT_EQ(a.response_node, b.response_node);
  EXPECT_EQ(a.response_direction, b.response_direction);
  EXPECT_EQ(a.reference_entity, b.reference_entity);
  EXPECT_EQ(a.reference_node, b.reference_node);
  EXPECT_EQ(a.reference_direction, b.reference_direction);
  EXPECT_EQ(a.ordinate_type, b.ordinate_type);
  EXPECT_EQ(a.even_spacing, b.even_spacing);
  EXPECT_EQ(a.abscissa_min, b.abscissa_min);
  EXPECT_EQ(a.abscissa_increment, b.abscissa_increment);
  EXPECT_EQ(a.z_axis_value, b.z_axis_value);
  for (const auto& [p, q] : {std::pair{&a.abscissa_axis, &b.abscissa_axis},
                             {&a.numerator_axis, &b.numerator_axis},
                             {&a.denominator_axis, &b.denominator_axis},
                             {&a.z_axis, &b.z_axis}}) {
    EXPECT_EQ(p->specific_data_type, q->specific_data_type);
    EXPECT_EQ(p->length_unit_exponent, q->length_unit_exponent);
    EXPECT_EQ(p->force_unit_exponent, q->force_unit_exponent);
    EXPECT_EQ(p->temperature_unit_exponent, q->temperature_unit_exponent);
    EXPECT_EQ(p->label, q->label);
    EXPECT_EQ(p->units_label, q->units_label);
  }
}

using RoundTripCase = std::tuple<Uff58OrdinateType, bool, Uff58Encoding>;

class Uff58RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(Uff58RoundTrip, ReadsBackWhatWasWrittenToThePrintedPrecision) {
  const auto [type, even, encoding] = GetParam();
  const bool single = type == Uff58OrdinateType::real_single || type == Uff58OrdinateType::complex_single;
  const bool binary = encoding == Uff58Encoding::binary;
  // 13 points: full lines and a partial last line in every ASCII layout.
  std::vector<Uff58Record> written = {sample_record(type, even, 13, 1), sample_record(type, even, 1, 2),
                                      sample_record(type, even, 0, 3)};
  written[1].id1 = "one point";
  written[2].id1 = "no points";
  const fs::path path =
      temp_path(fmt::format("round_trip_{}_{}_{}.uff", static_cast<int>(type), even, binary));
  write_uff58(path, written, encoding);
  const auto read = read_uff58(path);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    SCOPED_TRACE("record " + std::to_string(k));
    expect_same_header(read[k], written[k]);
    ASSERT_EQ(read[k].ordinate.size(), written[k].ordinate.size());
    for (std::size_t i = 0; i < written[k].ordinate.size(); ++i) {
      const double x = written[k].abscissa[i];
      const std::complex<double> y = written[k].ordinate[i];
      // The expected value: exact in binary double, rounded to float in binary single, the
      // printed E20.12 (13 digits) or E13.5 (6 digits) value in ASCII; an uneven abscissa is
      // E13.5 in ASCII and in the ordinate's precision in binary.
      const auto expected = [&](double v, bool is_abscissa) {
        if (binary) return single ? static_cast<double>(static_cast<float>(v)) : v;
        return (single || is_abscissa) ? printed6(v) : printed13(v);
      };
      ASSERT_EQ(read[k].abscissa[i], even ? x : expected(x, true)) << "point " << i;
      ASSERT_EQ(read[k].ordinate[i].real(), expected(y.real(), false)) << "point " << i;
      ASSERT_EQ(read[k].ordinate[i].imag(), expected(y.imag(), false)) << "point " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, Uff58RoundTrip,
    ::testing::Combine(::testing::Values(Uff58OrdinateType::real_single, Uff58OrdinateType::real_double,
                                         Uff58OrdinateType::complex_single,
                                         Uff58OrdinateType::complex_double),
                       ::testing::Bool(), ::testing::Values(Uff58Encoding::ascii, Uff58Encoding::binary)),
    [](const ::testing::TestParamInfo<RoundTripCase>& param_info) {
      return fmt::format("type{}_{}_{}", static_cast<int>(std::get<0>(param_info.param)),
                         std::get<1>(param_info.param) ? "even" : "uneven",
                         std::get<2>(param_info.param) == Uff58Encoding::ascii ? "ascii" : "binary");
    });

TEST(WriteUff58, ReproducesTheGoldenFilesByteForByte) {
  // The golden files are laid out exactly as the reference formats prescribe (right-justified
  // numbers, left-justified text), so reading and writing one reproduces it.
  for (const char* name : {"accelerance_even_complex_double.uff", "mobility_uneven_complex_double.uff",
                           "receptance_real_uneven.uff"}) {
    SCOPED_TRACE(name);
    const fs::path out = temp_path(std::string("rewritten_") + name);
    write_uff58(out, read_uff58(data_dir() / name));
    EXPECT_EQ(read_text(out), read_text(data_dir() / name));
  }
}

TEST(WriteUff58, ReplacesAnEarlierFileAndLeavesNoTemporary) {
  const fs::path dir = test::temporary_folder("uff58_atomic");
  const fs::path path = dir / "frf.uff";
  write_text(path, "earlier content\n");
  write_uff58(path, {sample_record(Uff58OrdinateType::complex_double, true, 3, 4)});
  EXPECT_EQ(read_uff58(path).size(), 1u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  // A record that cannot be written leaves the earlier file as it was.
  Uff58Record bad = sample_record(Uff58OrdinateType::real_double, true, 3, 5);
  bad.ordinate[1] = {1.0, 2.0};
  EXPECT_THROW(write_uff58(path, {bad}), InvalidInput);
  EXPECT_EQ(read_uff58(path).size(), 1u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(WriteUff58, EmptyTextIsWrittenAsNone) {
  Uff58Record r = sample_record(Uff58OrdinateType::real_double, true, 2, 6);
  r.id2 = "";
  r.reference_entity = "";
  r.z_axis.label = "";
  const fs::path path = temp_path("none.uff");
  write_uff58(path, {r});
  const auto read = read_uff58(path);
  EXPECT_EQ(read[0].id2, "NONE");
  EXPECT_EQ(read[0].reference_entity, "NONE");
  EXPECT_EQ(read[0].z_axis.label, "NONE");
}

// --- Reading errors --------------------------------------------------------------------------

TEST(ReadUff58Errors, TruncatedFileNamesTheLastLineAndTheValuesRead) {
  const fs::path path = data_dir() / "truncated.uff";
  const std::string message = error_of([&] { (void)read_uff58(path); });
  EXPECT_THAT(message, HasSubstr(path.string() + ":15: dataset 58 (block at line 1): ends early"));
  EXPECT_THAT(message, HasSubstr("after 8 of the 16 data values of 8 points"));
  EXPECT_THAT(message, HasSubstr("no closing '    -1'"));
}

TEST(ReadUff58Errors, NonNumericFieldNamesLineAndColumns) {
  const fs::path path = data_dir() / "non_numeric.uff";
  const std::string message = error_of([&] { (void)read_uff58(path); });
  EXPECT_THAT(message,
              HasSubstr(path.string() + ":15: dataset 58 (block at line 1): record 12 (data values, "
                                        "4E20.12), columns 21-40: \"  1.437783181938X-05\" is not a number"));
}

TEST(ReadUff58Errors, TooFewValuesIsAWrongPointCount) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  lines[8] = "         6         9         1  1.00000E+01  1.00000E+01  0.00000E+00";
  const std::string message = read_error("too_few.uff", join_lines(lines));
  EXPECT_THAT(message,
              HasSubstr(temp_path("too_few.uff").string() + ":18: dataset 58 (block at line 1): the data "
                                                            "ends after 16 values but record 7 declares 9 "
                                                            "points (18 values"));
  EXPECT_THAT(message, HasSubstr("wrong point count"));
}

TEST(ReadUff58Errors, TooManyValuesIsAWrongPointCount) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  lines[8] = "         6         7         1  1.00000E+01  1.00000E+01  0.00000E+00";
  const std::string message = read_error("too_many.uff", join_lines(lines));
  EXPECT_THAT(message,
              HasSubstr(temp_path("too_many.uff").string() + ":17: dataset 58 (block at line 1): more "
                                                             "data values than the 7 points (14 values)"));
  EXPECT_THAT(message, HasSubstr("wrong point count"));
}

TEST(ReadUff58Errors, UnknownOrdinateTypeNamesTheFieldAndTheRule) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  lines[8] = "         3         8         1  1.00000E+01  1.00000E+01  0.00000E+00";
  EXPECT_THAT(
      read_error("ordinate_type.uff", join_lines(lines)),
      HasSubstr(temp_path("ordinate_type.uff").string() +
                ":9: dataset 58 (block at line 1): record 7, columns 1-10 (ordinate data type) = 3: unknown "
                "ordinate type; must be 2 (real single), 4 (real double), 5 (complex single) or 6 (complex "
                "double)"));
}

TEST(ReadUff58Errors, BadSpacingAndPointCount) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  lines[8] = "         6         8         2  1.00000E+01  1.00000E+01  0.00000E+00";
  EXPECT_THAT(
      read_error("spacing.uff", join_lines(lines)),
      HasSubstr(":9: dataset 58 (block at line 1): record 7, columns 21-30 (abscissa spacing) = 2: must be "
                "0 (uneven) or 1 (even)"));
  lines[8] = "         6        -8         1  1.00000E+01  1.00000E+01  0.00000E+00";
  EXPECT_THAT(
      read_error("count.uff", join_lines(lines)),
      HasSubstr(":9: dataset 58 (block at line 1): record 7, columns 11-20 (number of points) = -8: must be "
                ">= 0"));
  lines[8] = "         6                   1  1.00000E+01  1.00000E+01  0.00000E+00";
  EXPECT_THAT(
      read_error("blank_count.uff", join_lines(lines)),
      HasSubstr(":9: dataset 58 (block at line 1): record 7, columns 11-20 (number of points) is blank: it "
                "must be given"));
}

TEST(ReadUff58Errors, NonNumericHeaderFieldsNameRecordAndColumns) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  auto bad = lines;
  bad[7][4] = 'x';  // function type "   4" -> "   x"
  EXPECT_THAT(
      read_error("function_type.uff", join_lines(bad)),
      HasSubstr(
          ":8: dataset 58 (block at line 1): record 6, columns 1-5 (function type): \"    x\" is not an "
          "integer"));
  bad = lines;
  bad[8] = "         6         8         1  1.0000OE+01  1.00000E+01  0.00000E+00";
  EXPECT_THAT(read_error("x_min.uff", join_lines(bad)),
              HasSubstr(":9: dataset 58 (block at line 1): record 7, columns 31-43 (abscissa minimum): \"  "
                        "1.0000OE+01\" is not a number"));
  bad = lines;
  bad[10] = "      12.5    0    0    0 Acceleration         m/s2";
  EXPECT_THAT(
      read_error("data_type.uff", join_lines(bad)),
      HasSubstr(":11: dataset 58 (block at line 1): record 9, columns 1-10 (specific data type): \"      "
                "12.5\" is not an integer"));
}

TEST(ReadUff58Errors, HeaderThatEndsEarlyNamesTheMissingRecord) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  std::vector<std::string> cut(lines.begin(), lines.begin() + 10);  // up to record 8
  cut.push_back("    -1");
  EXPECT_THAT(
      read_error("header_cut.uff", join_lines(cut)),
      HasSubstr(":11: dataset 58 (block at line 1): ends early: closing '    -1' where record 9 (ordinate "
                "numerator data characteristics) was expected"));
  cut.pop_back();
  EXPECT_THAT(read_error("header_eof.uff", join_lines(cut)),
              HasSubstr(":10: dataset 58 (block at line 1): ends early: end of file where record 9"));
}

TEST(ReadUff58Errors, DataLineLongerThanItsFormat) {
  auto lines = golden_lines("accelerance_even_complex_double.uff");
  lines[13] += "  1.0E+00";
  EXPECT_THAT(
      read_error("long_line.uff", join_lines(lines)),
      HasSubstr(":14: dataset 58 (block at line 1): record 12 (data values, 4E20.12): text after column 80: "
                "\"1.0E+00\"; a line of this format holds at most 4 values"));
}

TEST(ReadUff58Errors, TextOutsideABlockAndUnterminatedOtherDataset) {
  EXPECT_THAT(read_error("outside.uff", "hello\n"),
              HasSubstr(temp_path("outside.uff").string() + ":1: \"hello\" outside a block"));
  EXPECT_THAT(read_error("other.uff", "    -1\n   151\nmodel\n"),
              HasSubstr(temp_path("other.uff").string() +
                        ":3: dataset 151 (block at line 1) ends early: end of file"));
  EXPECT_THAT(read_error("number.uff", "    -1\n  58x\n"),
              HasSubstr(":2: columns 1-6 (dataset number) = \"  58x\": must be an integer"));
  EXPECT_THAT(read_error("lone.uff", "\n    -1\n"),
              HasSubstr(":2: the block ends early: end of file where the dataset number was expected"));
}

TEST(ReadUff58Errors, MissingFile) {
  const fs::path path = temp_path("absent.uff");
  fs::remove(path);
  EXPECT_THAT(error_of([&] { (void)read_uff58(path); }),
              HasSubstr(path.string() + ": cannot open the universal file"));
}

TEST(ReadUff58Errors, Binary58bTruncatedOrMiscounted) {
  const std::string golden = read_text(data_dir() / "binary_58b.uff");
  // The first block: 13 header lines, then 5 points × 16 bytes.
  const std::size_t header_end = [&] {
    std::size_t pos = 0;
    for (int i = 0; i < 13; ++i) pos = golden.find('\n', pos) + 1;
    return pos;
  }();
  EXPECT_THAT(
      read_error("binary_cut.uff", golden.substr(0, header_end + 40)),
      HasSubstr("dataset 58b (block at line 1): ends early: end of file after 40 of the 80 bytes of binary "
                "data of 5 points (starting at line 14)"));
  std::string miscounted = golden;
  const std::size_t record7 = miscounted.find("         6         5         1");
  ASSERT_NE(record7, std::string::npos);
  miscounted.replace(record7, 30, "         6         4         1");
  EXPECT_THAT(
      read_error("binary_count.uff", miscounted),
      HasSubstr(
          "dataset 58b (block at line 1): no closing '    -1' after the 64 bytes of binary data that "
          "record 7 declares (4 points, complex double precision) (the dataset line declares 80 bytes): "
          "wrong point count or byte count"));
  std::string vms = golden;
  vms.replace(vms.find("    58b     1     2"), 19, "    58b     1     1");
  EXPECT_THAT(
      read_error("binary_vms.uff", vms),
      HasSubstr(":2: dataset 58b (block at line 1): dataset line, columns 14-19 (floating-point format) = 1: "
                "only 2 (IEEE 754) is supported"));
  std::string order = golden;
  order.replace(order.find("    58b     1"), 13, "    58b     3");
  EXPECT_THAT(
      read_error("binary_order.uff", order),
      HasSubstr(
          ":2: dataset 58b (block at line 1): dataset line, columns 8-13 (byte ordering) = 3: must be 1 "
          "(little endian) or 2 (big endian)"));
}

// --- Writing errors --------------------------------------------------------------------------

std::string write_error(const Uff58Record& r) {
  const fs::path path = temp_path("write_error.uff");
  return error_of([&] { write_uff58(path, {sample_record(Uff58OrdinateType::real_double, true, 2, 7), r}); });
}

TEST(WriteUff58Errors, NameTheRecordTheFieldAndTheRule) {
  const std::string where =
      temp_path("write_error.uff").string() + ": cannot write dataset-58 record #1 (id1 '";
  Uff58Record r = sample_record(Uff58OrdinateType::real_double, true, 3, 8);
  r.id1 = "bad";
  {
    Uff58Record bad = r;
    bad.id2 = std::string(81, 'a');
    EXPECT_THAT(write_error(bad), HasSubstr(where + "bad'): id line \"" + std::string(81, 'a') +
                                            "\" has 81 characters: at most 80 fit its field"));
  }
  {
    Uff58Record bad = r;
    bad.id3 = "two\nlines";
    EXPECT_THAT(write_error(bad), HasSubstr(where + "bad'): id line \"two\nlines\" holds a line break"));
  }
  {
    Uff58Record bad = r;
    bad.response_entity = "ELEVENCHARS";
    EXPECT_THAT(write_error(bad),
                HasSubstr("response entity name \"ELEVENCHARS\" has 11 characters: at most 10"));
  }
  {
    Uff58Record bad = r;
    bad.numerator_axis.units_label = "metres per second squared";
    EXPECT_THAT(write_error(bad),
                HasSubstr("axis units label \"metres per second squared\" has 25 characters"));
  }
  {
    Uff58Record bad = r;
    bad.function_type = 123456;
    EXPECT_THAT(write_error(bad),
                HasSubstr(where + "bad'): function type = 123456: does not fit its I5 field"));
  }
  {
    Uff58Record bad = r;
    bad.abscissa.pop_back();
    EXPECT_THAT(
        write_error(bad),
        HasSubstr(where + "bad'): 2 abscissa values for 3 ordinate values: they must be equally long"));
  }
  {
    Uff58Record bad = r;
    bad.ordinate[2] = {1.0, 0.5};
    EXPECT_THAT(write_error(bad),
                HasSubstr(where + "bad'): point 2: ordinate (1, 0.5) has an imaginary part but "
                                  "the ordinate type is real double precision"));
  }
  {
    Uff58Record bad = r;
    bad.ordinate[1] = {std::nan(""), 0.0};
    EXPECT_THAT(write_error(bad),
                HasSubstr(where + "bad'): point 1: abscissa 2.75, ordinate (nan, 0): every value "
                                  "must be finite"));
  }
  {
    Uff58Record bad = r;
    bad.abscissa[2] = 3.5;
    EXPECT_THAT(write_error(bad), HasSubstr(where + "bad'): point 2: abscissa 3.5 is not abscissa_min + "
                                                    "2·abscissa_increment = 3 (even spacing)"));
  }
}

}  // namespace
}  // namespace railvib::identification
