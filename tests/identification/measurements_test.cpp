// Readers of measured data (railvib/identification/measurements.hpp): receptance from CSV and
// from UFF FRFs (receptance, mobility and accelerance converted back to the SDOF receptance
// they were made from), PPV and force-history CSV files, and every bad-data case with a message
// that names the file, the line or record and point, the value and the rule.
#include "railvib/identification/measurements.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "railvib/common/errors.hpp"
#include "railvib/identification/uff58.hpp"
#include "railvib_test.hpp"

namespace railvib::identification {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

/// Converting an FRF to receptance divides by iω or −ω² (a few roundings, ~1e-16 each) and the
/// UFF values are printed with 13 significant digits (5e-13 relative): 1e-10 relative leaves a
/// wide margin and still catches any wrong factor, sign or phase.
constexpr double kConversionTolerance = 1e-10;
/// E13.5 (complex single precision) keeps 6 significant digits: 5e-6 relative per component.
constexpr double kSinglePrecisionTolerance = 5e-6;

fs::path data_dir() { return test::source_dir() / "tests" / "identification" / "data"; }

fs::path temp_path(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("railvib_measurements_" + name);
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path path = temp_path(name);
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput thrown";
  return {};
}

/// SDOF receptance α = 1/(k − mω² + icω) [m/N], e^{+iωt}: m = 100 kg, k = 1e8 N/m,
/// c = 2e4 N·s/m (the golden files' system).
std::complex<double> sdof_receptance(double frequency_hz) {
  const double omega = 2.0 * std::numbers::pi * frequency_hz;
  return 1.0 / std::complex<double>(1.0e8 - 100.0 * omega * omega, 2.0e4 * omega);
}

/// |actual − expected| <= rel·|expected| for a complex value.
::testing::AssertionResult complex_close(std::complex<double> actual, std::complex<double> expected,
                                         double rel) {
  const double difference = std::abs(actual - expected);
  if (difference <= rel * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << fmt::format(
             "actual ({:.17g}, {:.17g}), expected ({:.17g}, {:.17g}), "
             "|difference| {:.3g} > {:.3g}·|expected|",
             actual.real(), actual.imag(), expected.real(), expected.imag(), difference, rel);
}

// --- Receptance CSV --------------------------------------------------------------------------

constexpr const char* kReceptanceHeader = "frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n\n";

TEST(ReadReceptanceCsv, ReadsAValidFile) {
  const fs::path path =
      write_file("receptance.csv", std::string("# hammer test, bay 12\n") + kReceptanceHeader +
                                       "10,1.0e-8,-1e-10\n"
                                       "20,1.1e-8,-2e-10\n"
                                       "# a comment between rows\n"
                                       "40,1.3e-8,-4e-10\n"
                                       "80,2.0e-8,-9e-10\n"
                                       "160,5.0e-8,-3e-8\n");
  const MeasuredReceptance m = read_receptance_csv(path);
  EXPECT_EQ(m.source, path.string());
  EXPECT_THAT(m.frequency_hz, ElementsAre(10.0, 20.0, 40.0, 80.0, 160.0));
  ASSERT_EQ(m.receptance_m_per_n.size(), 5u);
  EXPECT_EQ(m.receptance_m_per_n[0], std::complex<double>(1.0e-8, -1e-10));
  EXPECT_EQ(m.receptance_m_per_n[4], std::complex<double>(5.0e-8, -3e-8));
}

TEST(ReadReceptanceCsv, ExtraColumnsAreIgnored) {
  const fs::path path = write_file("receptance_extra.csv",
                                   "frequency_hz,receptance_re_m_per_n,receptance_im_m_per_n,coherence\n"
                                   "1,1,0,0.9\n2,1,0,0.9\n3,1,0,0.9\n4,1,0,0.9\n5,1,0,0.9\n");
  EXPECT_EQ(read_receptance_csv(path).frequency_hz.size(), 5u);
}

/// The message of reading `rows` under the receptance header, and the file's name.
std::string receptance_csv_error(const std::string& name, const std::string& rows) {
  const fs::path path = write_file(name, std::string(kReceptanceHeader) + rows);
  return error_of([&] { (void)read_receptance_csv(path); });
}

TEST(ReadReceptanceCsvErrors, NotANumberNamesLineAndColumn) {
  EXPECT_THAT(
      receptance_csv_error("nan.csv", "10,1,0\n20,nan,0\n30,1,0\n40,1,0\n50,1,0\n"),
      HasSubstr(temp_path("nan.csv").string() + ":3: column 'receptance_re_m_per_n' = nan: must be finite"));
  EXPECT_THAT(receptance_csv_error("text.csv", "10,1,0\n20,1,0\n30,1,abc\n40,1,0\n50,1,0\n"),
              HasSubstr(temp_path("text.csv").string() +
                        ":4: column 'receptance_im_m_per_n' = \"abc\": must be a number"));
}

TEST(ReadReceptanceCsvErrors, NegativeOrZeroFrequency) {
  EXPECT_THAT(receptance_csv_error("negative.csv", "-10,1,0\n20,1,0\n30,1,0\n40,1,0\n50,1,0\n"),
              HasSubstr(temp_path("negative.csv").string() + ":2: frequency_hz = -10 Hz: must be > 0 Hz"));
  EXPECT_THAT(receptance_csv_error("zero.csv", "0,1,0\n20,1,0\n30,1,0\n40,1,0\n50,1,0\n"),
              HasSubstr(temp_path("zero.csv").string() + ":2: frequency_hz = 0 Hz: must be > 0 Hz"));
}

TEST(ReadReceptanceCsvErrors, UnsortedOrRepeatedFrequency) {
  EXPECT_THAT(
      receptance_csv_error("unsorted.csv", "10,1,0\n30,1,0\n# c\n20,1,0\n40,1,0\n50,1,0\n"),
      HasSubstr(temp_path("unsorted.csv").string() +
                ":5: frequency_hz = 20 Hz after 30 Hz (line 3): frequencies must be strictly increasing"));
  EXPECT_THAT(
      receptance_csv_error("repeated.csv", "10,1,0\n20,1,0\n20,1,0\n40,1,0\n50,1,0\n"),
      HasSubstr(temp_path("repeated.csv").string() +
                ":4: frequency_hz = 20 Hz after 20 Hz (line 3): frequencies must be strictly increasing"));
}

TEST(ReadReceptanceCsvErrors, TooFewPoints) {
  EXPECT_THAT(
      receptance_csv_error("few.csv", "10,1,0\n20,1,0\n30,1,0\n40,1,0\n"),
      HasSubstr(temp_path("few.csv").string() + ": 4 points: a measured receptance needs at least 5"));
}

TEST(ReadReceptanceCsvErrors, WrongColumn) {
  const fs::path path =
      write_file("columns.csv", "frequency_hz,receptance_re_m_per_n,receptance_im\n1,1,0\n");
  EXPECT_THAT(error_of([&] { (void)read_receptance_csv(path); }),
              HasSubstr(path.string() + ": no column 'receptance_im_m_per_n' (the header has: frequency_hz, "
                                        "receptance_re_m_per_n, receptance_im)"));
  EXPECT_THAT(receptance_csv_error("fields.csv", "10,1,0\n20,1\n"),
              HasSubstr(temp_path("fields.csv").string() + ":3: 2 fields, the header has 3 columns"));
}

// --- Receptance from UFF golden files --------------------------------------------------------

TEST(ReadReceptanceUff, AccelerationFrfIsConvertedToTheSdofReceptance) {
  const fs::path path = data_dir() / "accelerance_even_complex_double.uff";
  const MeasuredReceptance m = read_receptance_uff(path);
  EXPECT_THAT(m.source, HasSubstr(path.string()));
  EXPECT_THAT(m.source, HasSubstr("record #0"));
  ASSERT_EQ(m.frequency_hz.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    ASSERT_EQ(m.frequency_hz[i], 10.0 * static_cast<double>(i + 1));
    ASSERT_TRUE(
        complex_close(m.receptance_m_per_n[i], sdof_receptance(m.frequency_hz[i]), kConversionTolerance))
        << "point " << i;
  }
  // The phase of e^{+iωt}: below resonance (159 Hz) the receptance is ≈ 1/k, real part > 0 and
  // imaginary part < 0 (displacement lags the force).
  EXPECT_GT(m.receptance_m_per_n[0].real(), 0.0);
  EXPECT_LT(m.receptance_m_per_n[0].imag(), 0.0);
}

TEST(ReadReceptanceUff, MobilityFrfIsConvertedToTheSdofReceptance) {
  const MeasuredReceptance m = read_receptance_uff(data_dir() / "mobility_uneven_complex_double.uff", 0);
  ASSERT_EQ(m.frequency_hz.size(), 6u);
  for (std::size_t i = 0; i < m.frequency_hz.size(); ++i) {
    ASSERT_TRUE(
        complex_close(m.receptance_m_per_n[i], sdof_receptance(m.frequency_hz[i]), kConversionTolerance))
        << "point " << i;
  }
}

TEST(ReadReceptanceUff, RealReceptanceIsReadAsIs) {
  const MeasuredReceptance m = read_receptance_uff(data_dir() / "receptance_real_uneven.uff");
  ASSERT_EQ(m.frequency_hz.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const double omega = 2.0 * std::numbers::pi * m.frequency_hz[i];
    ASSERT_TRUE(
        complex_close(m.receptance_m_per_n[i], 1.0 / (1.0e8 - 100.0 * omega * omega), kConversionTolerance))
        << "point " << i;
    ASSERT_EQ(m.receptance_m_per_n[i].imag(), 0.0);
  }
}

TEST(ReadReceptanceUff, TheOnlyFrfOfAFileWithOtherDatasetsAndRecords) {
  // Record #0 is a time history, #1 the FRF (complex single precision).
  const MeasuredReceptance m = read_receptance_uff(data_dir() / "other_datasets_around_58.uff");
  EXPECT_THAT(m.source, HasSubstr("record #1"));
  ASSERT_EQ(m.frequency_hz.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    ASSERT_TRUE(complex_close(m.receptance_m_per_n[i], sdof_receptance(m.frequency_hz[i]),
                              2.0 * kSinglePrecisionTolerance))
        << "point " << i;
  }
}

// --- Receptance from UFF files written here --------------------------------------------------

/// An FRF record of the SDOF system at `frequencies` with the numerator `numerator_type`.
Uff58Record sdof_frf(int numerator_type, const std::vector<double>& frequencies,
                     const std::string& id1 = "FRF") {
  Uff58Record r;
  r.id1 = id1;
  r.function_type = uff58::kFunctionFrequencyResponse;
  r.ordinate_type = Uff58OrdinateType::complex_double;
  r.even_spacing = false;
  r.abscissa_axis = {uff58::kDataFrequency, 0, 0, 0, "Frequency", "Hz"};
  r.numerator_axis.specific_data_type = numerator_type;
  r.denominator_axis = {uff58::kDataExcitationForce, 0, 0, 0, "Force", "N"};
  for (const double f : frequencies) {
    const double omega = 2.0 * std::numbers::pi * f;
    const std::complex<double> alpha = sdof_receptance(f);
    r.abscissa.push_back(f);
    switch (numerator_type) {
      case uff58::kDataVelocity:
        r.ordinate.push_back(std::complex<double>(0.0, omega) * alpha);
        break;
      case uff58::kDataAcceleration:
        r.ordinate.push_back(-omega * omega * alpha);
        break;
      default:
        r.ordinate.push_back(alpha);
    }
  }
  return r;
}

/// Third-octave centre frequencies 10-1000 Hz (exact in E13.5).
std::vector<double> third_octaves() {
  return {10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315, 400, 500, 630, 800, 1000};
}

class ReceptanceConversion : public ::testing::TestWithParam<int> {};

TEST_P(ReceptanceConversion, WrittenFrfReadsBackAsTheSdofReceptance) {
  const int numerator = GetParam();
  const fs::path path = temp_path(fmt::format("conversion_{}.uff", numerator));
  write_uff58(path, {sdof_frf(numerator, third_octaves())});
  const MeasuredReceptance m = read_receptance_uff(path);
  ASSERT_EQ(m.frequency_hz, third_octaves());
  for (std::size_t i = 0; i < m.frequency_hz.size(); ++i) {
    ASSERT_TRUE(
        complex_close(m.receptance_m_per_n[i], sdof_receptance(m.frequency_hz[i]), kConversionTolerance))
        << "point " << i << " at " << m.frequency_hz[i] << " Hz";
  }
}

INSTANTIATE_TEST_SUITE_P(NumeratorTypes, ReceptanceConversion,
                         ::testing::Values(uff58::kDataDisplacement, uff58::kDataVelocity,
                                           uff58::kDataAcceleration),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return param_info.param == uff58::kDataDisplacement ? std::string("receptance")
                                  : param_info.param == uff58::kDataVelocity   ? std::string("mobility")
                                                                               : std::string("accelerance");
                         });

TEST(ReadReceptanceUff, SiUnitLabelsInTheirUsualSpellingsAreAccepted) {
  const std::vector<std::pair<int, std::string>> labels = {
      {uff58::kDataAcceleration, "m/s^2"}, {uff58::kDataAcceleration, "(m/s2)/N"},
      {uff58::kDataAcceleration, "M/S2"},  {uff58::kDataVelocity, "m/s/N"},
      {uff58::kDataDisplacement, "m/N"},   {uff58::kDataDisplacement, "NONE"},
      {uff58::kDataDisplacement, ""}};
  for (const auto& [type, label] : labels) {
    Uff58Record r = sdof_frf(type, third_octaves());
    r.numerator_axis.units_label = label;
    r.abscissa_axis.units_label = "HZ";
    const fs::path path = temp_path("labels.uff");
    write_uff58(path, {r});
    EXPECT_NO_THROW((void)read_receptance_uff(path)) << "label '" << label << "'";
  }
}

/// The message of reading the receptance of `records` written to a file `name`.
std::string uff_error(const std::string& name, const std::vector<Uff58Record>& records, int record = -1) {
  const fs::path path = temp_path(name);
  write_uff58(path, records);
  return error_of([&] { (void)read_receptance_uff(path, record); });
}

TEST(ReadReceptanceUffErrors, RecordOfAnotherFunctionType) {
  const fs::path path = data_dir() / "other_datasets_around_58.uff";
  EXPECT_THAT(
      error_of([&] { (void)read_receptance_uff(path, 0); }),
      HasSubstr(path.string() + ": dataset-58 record #0 (line 17, id1 'Hammer force'): function type 1 (time "
                                "response): a receptance is read from a frequency response function "
                                "(function type 4)"));
}

TEST(ReadReceptanceUffErrors, SeveralOrNoFrfsOrABadIndex) {
  const auto frf = sdof_frf(uff58::kDataAcceleration, third_octaves(), "first");
  const auto other = sdof_frf(uff58::kDataAcceleration, third_octaves(), "second");
  Uff58Record time = frf;
  time.id1 = "time";
  time.function_type = uff58::kFunctionTimeResponse;
  EXPECT_THAT(
      uff_error("two.uff", {frf, time, other}),
      HasSubstr(
          temp_path("two.uff").string() +
          ": 2 frequency response functions (function type 4) among its 3 dataset-58 records: #0 (id1 "
          "'first'), #2 (id1 'second'): the receptance is read from exactly one; give the record index"));
  EXPECT_THAT(uff_error("none.uff", {time}),
              HasSubstr(temp_path("none.uff").string() +
                        ": 0 frequency response functions (function type 4) among its 1 dataset-58 records"));
  EXPECT_THAT(
      uff_error("index.uff", {frf, other}, 5),
      HasSubstr(temp_path("index.uff").string() + ": record index 5: the file has 2 dataset-58 records; the "
                                                  "index must be -1 (the only FRF) or in [0, 2)"));
  EXPECT_THAT(uff_error("negative_index.uff", {frf}, -2), HasSubstr("record index -2"));
  // With an index, one of several FRFs is read.
  const fs::path path = temp_path("two.uff");
  EXPECT_NO_THROW((void)read_receptance_uff(path, 2));
}

TEST(ReadReceptanceUffErrors, WrongAxisTypes) {
  Uff58Record r = sdof_frf(uff58::kDataAcceleration, third_octaves(), "H1");
  const std::string where = ": dataset-58 record #0 (line 1, id1 'H1'): ";
  {
    Uff58Record bad = r;
    bad.denominator_axis.specific_data_type = uff58::kDataAcceleration;
    EXPECT_THAT(
        uff_error("denominator.uff", {bad}),
        HasSubstr(temp_path("denominator.uff").string() + where +
                  "ordinate denominator specific data type 12 (acceleration): must be 13 (excitation force, "
                  "N)"));
  }
  {
    Uff58Record bad = r;
    bad.abscissa_axis.specific_data_type = uff58::kDataTime;
    EXPECT_THAT(uff_error("abscissa.uff", {bad}),
                HasSubstr(where + "abscissa specific data type 17 (time): must be 18 (frequency, Hz)"));
  }
  {
    Uff58Record bad = r;
    bad.numerator_axis.specific_data_type = uff58::kDataPressure;
    EXPECT_THAT(
        uff_error("numerator.uff", {bad}),
        HasSubstr(where + "ordinate numerator specific data type 15 (pressure): must be 8 (displacement: "
                          "receptance), 11 (velocity: mobility) or 12 (acceleration: accelerance)"));
  }
}

TEST(ReadReceptanceUffErrors, NonSiUnitsAreRejectedNotConverted) {
  Uff58Record r = sdof_frf(uff58::kDataAcceleration, third_octaves(), "H1");
  const std::string where = ": dataset-58 record #0 (line 1, id1 'H1'): ";
  {
    Uff58Record bad = r;
    bad.numerator_axis.units_label = "g";
    const std::string message = uff_error("g.uff", {bad});
    EXPECT_THAT(message, HasSubstr(temp_path("g.uff").string() + where +
                                   "ordinate numerator units label 'g': not an SI acceleration unit"));
    EXPECT_THAT(message, HasSubstr("does not convert them"));
  }
  {
    Uff58Record bad = sdof_frf(uff58::kDataDisplacement, third_octaves(), "H1");
    bad.numerator_axis.units_label = "mm";
    EXPECT_THAT(uff_error("mm.uff", {bad}),
                HasSubstr(where + "ordinate numerator units label 'mm': not an SI displacement unit"));
  }
  {
    Uff58Record bad = sdof_frf(uff58::kDataVelocity, third_octaves(), "H1");
    bad.numerator_axis.units_label = "in/s";
    EXPECT_THAT(uff_error("in.uff", {bad}),
                HasSubstr(where + "ordinate numerator units label 'in/s': not an SI velocity unit"));
  }
  {
    Uff58Record bad = r;
    bad.denominator_axis.units_label = "lbf";
    EXPECT_THAT(uff_error("lbf.uff", {bad}),
                HasSubstr(where + "ordinate denominator units label 'lbf': not an SI force unit"));
  }
  {
    Uff58Record bad = r;
    bad.abscissa_axis.units_label = "rad/s";
    EXPECT_THAT(uff_error("rad.uff", {bad}),
                HasSubstr(where + "abscissa units label 'rad/s': not an SI frequency unit"));
  }
}

TEST(ReadReceptanceUffErrors, BadPointsNameTheRecordAndThePoint) {
  const std::string where = ": dataset-58 record #0 (line 1, id1 'H1'), point ";
  {
    // An analyser's DC line: 0 Hz.
    Uff58Record bad = sdof_frf(uff58::kDataAcceleration, {0.0, 10.0, 20.0, 30.0, 40.0}, "H1");
    EXPECT_THAT(uff_error("dc.uff", {bad}),
                HasSubstr(temp_path("dc.uff").string() + where + "0: frequency = 0 Hz: must be > 0 Hz"));
  }
  {
    Uff58Record bad = sdof_frf(uff58::kDataAcceleration, {10.0, 20.0, 15.0, 30.0, 40.0}, "H1");
    EXPECT_THAT(uff_error("unsorted.uff", {bad}),
                HasSubstr(where + "2: frequency = 15 Hz after 20 Hz (point 1): frequencies must be strictly "
                                  "increasing"));
  }
  {
    Uff58Record bad = sdof_frf(uff58::kDataAcceleration, {10.0, 20.0, 30.0, 40.0}, "H1");
    EXPECT_THAT(
        uff_error("few.uff", {bad}),
        HasSubstr(": dataset-58 record #0 (line 1, id1 'H1'): 4 points: a measured receptance needs at "
                  "least 5"));
  }
  {
    // A NaN cannot be written, so patch the text.
    const fs::path path = temp_path("nan.uff");
    write_uff58(path, {sdof_frf(uff58::kDataAcceleration, {10.0, 20.0, 30.0, 40.0, 50.0}, "H1")});
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const std::size_t line16 = [&] {
      std::size_t pos = 0;
      for (int i = 0; i < 15; ++i) pos = text.find('\n', pos) + 1;
      return pos;
    }();
    text.replace(line16 + 13, 20, fmt::format("{:>20}", "NaN"));
    std::ofstream(path, std::ios::binary) << text;
    EXPECT_THAT(error_of([&] { (void)read_receptance_uff(path); }),
                HasSubstr(path.string() + where + "2: ordinate = (nan, "));
  }
}

// --- PPV -------------------------------------------------------------------------------------

TEST(ReadPpvCsv, ReadsComponentsAndIgnoresOtherColumns) {
  const fs::path path = write_file("ppv.csv",
                                   "# drop 3, 50 kg from 1 m\n"
                                   "distance_m,component,ppv_m_per_s,f_dom_hz,shot_id\n"
                                   "2,z,4.0e-3,35,A1\n"
                                   "4,Z,1.5e-3,30,A1\n"
                                   "\n"
                                   "2,x,1.0e-3,40,A1\n"
                                   "8,z,5.0e-4,25,A1\n"
                                   "4, y ,3.0e-4,28,A1\n");
  const PpvMeasurement m = read_ppv_csv(path);
  EXPECT_EQ(m.source, path.string());
  EXPECT_THAT(m.distance_m, ElementsAre(2.0, 4.0, 2.0, 8.0, 4.0));
  EXPECT_THAT(m.ppv_m_per_s, ElementsAre(4.0e-3, 1.5e-3, 1.0e-3, 5.0e-4, 3.0e-4));
  EXPECT_THAT(m.component, ElementsAre('z', 'z', 'x', 'z', 'y'));
  EXPECT_THAT(m.lines, ElementsAre(3u, 4u, 6u, 7u, 8u));
}

TEST(ReadPpvCsv, WithoutAComponentColumnEveryRowIsVertical) {
  const PpvMeasurement m =
      read_ppv_csv(write_file("ppv_z.csv", "ppv_m_per_s,distance_m\n1e-3,2\n5e-4,4\n2e-4,8\n"));
  EXPECT_THAT(m.distance_m, ElementsAre(2.0, 4.0, 8.0));
  EXPECT_THAT(m.component, ElementsAre('z', 'z', 'z'));
}

std::string ppv_error(const std::string& name, const std::string& text) {
  const fs::path path = write_file(name, text);
  return error_of([&] { (void)read_ppv_csv(path); });
}

TEST(ReadPpvCsvErrors, EveryRuleNamesFileLineValueAndRule) {
  const std::string header = "distance_m,ppv_m_per_s,component\n";
  EXPECT_THAT(
      ppv_error("unsorted.csv", header + "2,1e-3,z\n8,5e-4,z\n4,1e-3,x\n4,2e-4,z\n"),
      HasSubstr(
          temp_path("unsorted.csv").string() +
          ":5: distance_m = 4 m after 8 m (line 3) for component z: the distances of one component must "
          "be strictly increasing"));
  EXPECT_THAT(ppv_error("repeated.csv", header + "2,1e-3,z\n2,9e-4,z\n4,2e-4,z\n"),
              HasSubstr(":3: distance_m = 2 m after 2 m (line 2) for component z"));
  EXPECT_THAT(ppv_error("distance.csv", header + "0,1e-3,z\n2,5e-4,z\n4,2e-4,z\n"),
              HasSubstr(temp_path("distance.csv").string() + ":2: distance_m = 0 m: must be > 0 m"));
  EXPECT_THAT(ppv_error("ppv.csv", header + "1,1e-3,z\n2,-5e-4,z\n4,2e-4,z\n"),
              HasSubstr(temp_path("ppv.csv").string() + ":3: ppv_m_per_s = -0.0005 m/s: must be > 0 m/s"));
  EXPECT_THAT(ppv_error("nan.csv", header + "1,1e-3,z\n2,nan,z\n4,2e-4,z\n"),
              HasSubstr(temp_path("nan.csv").string() + ":3: column 'ppv_m_per_s' = nan: must be finite"));
  EXPECT_THAT(
      ppv_error("text.csv", header + "1,1e-3,z\n2 m,5e-4,z\n4,2e-4,z\n"),
      HasSubstr(temp_path("text.csv").string() + ":3: column 'distance_m' = \"2 m\": must be a number"));
  EXPECT_THAT(
      ppv_error("component.csv", header + "1,1e-3,z\n2,5e-4,w\n4,2e-4,z\n"),
      HasSubstr(temp_path("component.csv").string() + ":3: column 'component' = \"w\": must be x, y or z"));
  EXPECT_THAT(ppv_error("few.csv", header + "1,1e-3,z\n2,5e-4,z\n"),
              HasSubstr(temp_path("few.csv").string() + ": 2 rows: a PPV measurement needs at least 3"));
  EXPECT_THAT(ppv_error("fields.csv", header + "1,1e-3\n"),
              HasSubstr(temp_path("fields.csv").string() + ":2: 2 fields, the header has 3 columns"));
  EXPECT_THAT(ppv_error("column.csv", "# c\ndistance_m,ppv_mm_per_s\n1,1\n"),
              HasSubstr(temp_path("column.csv").string() +
                        ":2: no column 'ppv_m_per_s' (the header has: distance_m, ppv_mm_per_s)"));
  EXPECT_THAT(ppv_error("empty.csv", "# nothing\n"),
              HasSubstr(temp_path("empty.csv").string() + ": empty file"));
}

// --- Force history ---------------------------------------------------------------------------

TEST(ReadForceHistoryCsv, ReadsAUniformHistory) {
  const fs::path path = write_file("force.csv",
                                   "# drop weight load cell\n"
                                   "time_s,force_n\n"
                                   "0.010,0\n0.011,1500\n0.012,42000.5\n0.013,800\n0.014,-3\n");
  const ForceHistory h = read_force_history_csv(path);
  EXPECT_EQ(h.source, path.string());
  // The mean step of the printed times: (0.014 − 0.010)/4 with the rounding of 0.014 and 0.010.
  EXPECT_TRUE(test::is_close(h.dt_s, 1e-3, 1e-12, 0.0));
  EXPECT_THAT(h.force_n, ElementsAre(0.0, 1500.0, 42000.5, 800.0, -3.0));
}

std::string force_error(const std::string& name, const std::string& rows) {
  const fs::path path = write_file(name, "time_s,force_n\n" + rows);
  return error_of([&] { (void)read_force_history_csv(path); });
}

TEST(ReadForceHistoryCsvErrors, EveryRuleNamesFileLineValueAndRule) {
  EXPECT_THAT(
      force_error("uneven.csv", "0,0\n0.001,1\n0.002,2\n0.0031,3\n0.004,4\n"),
      HasSubstr(temp_path("uneven.csv").string() +
                ":5: time_s = 0.0031 s after 0.002 s (line 4): step 0.0011 s deviates from the mean step "
                "0.001 s by 0.1 of it; the samples must be uniform (deviation < 0.0001)"));
  EXPECT_THAT(force_error("decreasing.csv", "0,0\n0.002,1\n0.001,2\n"),
              HasSubstr(temp_path("decreasing.csv").string() +
                        ":4: time_s = 0.001 s after 0.002 s (line 3): times must be strictly increasing"));
  EXPECT_THAT(force_error("one.csv", "0,0\n"),
              HasSubstr(temp_path("one.csv").string() + ": 1 samples: a force history needs at least 2"));
  EXPECT_THAT(force_error("nan.csv", "0,0\n0.001,nan\n"),
              HasSubstr(temp_path("nan.csv").string() + ":3: column 'force_n' = nan: must be finite"));
  const fs::path path = write_file("columns.csv", "t_s,force_n\n0,0\n1,1\n");
  EXPECT_THAT(error_of([&] { (void)read_force_history_csv(path); }),
              HasSubstr(path.string() + ": no column 'time_s' (the header has: t_s, force_n)"));
}

}  // namespace
}  // namespace railvib::identification
