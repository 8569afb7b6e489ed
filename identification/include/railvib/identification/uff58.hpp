// Universal File Format dataset 58, "function at nodal DOF": the time histories, spectra and
// frequency response functions that modal analysers (Simcenter Testlab, B&K PULSE, m+p) export.
// Layout (the SDRC definition of dataset 58 and the UC-SDRL one of 58b,
// https://www.ceas3.uc.edu/sdrluff/; summarised in the project's metrics-and-formats reference
// §2.1), records 1-12 with their Fortran formats:
//   record 1-5   A80 each                         id lines 1-5
//   record 6     2(I5,I10),2(1X,A10,I10,I4)       function type, id, version, load case,
//                                                 response and reference entity/node/direction
//   record 7     3I10,3E13.5                      ordinate type, points, spacing, x_min, dx, z
//   record 8-11  I10,3I5,2(1X,A20)                abscissa, ordinate numerator, ordinate
//                                                 denominator, z axis: data type, unit
//                                                 exponents, axis label, units label
//   record 12    data: real single 6E13.5 (x,y pairs when uneven); complex single 6E13.5
//                (re,im or x,re,im); real double even 4E20.12, uneven 2(E13.5,E20.12);
//                complex double even 4E20.12 (re,im), uneven E13.5,2E20.12 (x,re,im).
// Dataset 58b has the same records 1-11 (its dataset line also gives the byte order, the
// floating-point format and the byte count) followed by the record-12 values in binary.
//
// Reading: every block between two lines "    -1" is read; blocks of other datasets (151, 164,
// 1858, 2411, ...) are skipped. Fields are taken by column position, as Fortran reads them, so
// fields that touch each other are read; numbers may use the exponent forms 1.0E+01, 1.0D+01,
// 1.0d+01 and 1.0+101. A blank integer or real header field reads as 0 (the Fortran rule),
// except the function type and the ordinate type, point count and spacing of record 7.
// Errors throw railvib::InvalidInput naming the file, the line (and columns), the value and the
// rule: a block that ends early, a wrong point count, a non-numeric field, an unknown ordinate
// type or spacing.
//
// Writing: ASCII 58 in the formats above (or 58b, IEEE 754 in the byte order of this machine),
// through a temporary file renamed into place (railvib::write_file_atomically). Values are
// printed C-style, %20.12E (13 significant digits) and %13.5E (6 significant digits).
//
// Known limits: the abscissa of uneven data is written in E13.5 (6 significant digits), as
// the format prescribes, and x_min and dx of even data in E13.5 as well; the unit system of a
// dataset 164 block is not read (the labels of records 8-11 are all that is kept); 58b in the DEC
// VMS or IBM 370 floating-point formats is rejected.
#pragma once

#include <complex>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace railvib::identification {

/// Codes of dataset 58 that railvib names (the SDRC dataset-58 definition lists all).
namespace uff58 {
/// Function types, record 6 field 1.
inline constexpr int kFunctionGeneral = 0;
inline constexpr int kFunctionTimeResponse = 1;
inline constexpr int kFunctionAutoSpectrum = 2;
inline constexpr int kFunctionCrossSpectrum = 3;
inline constexpr int kFunctionFrequencyResponse = 4;
inline constexpr int kFunctionTransmissibility = 5;
inline constexpr int kFunctionCoherence = 6;
inline constexpr int kFunctionPowerSpectralDensity = 9;
/// Specific data types, field 1 of records 8-11.
inline constexpr int kDataUnknown = 0;
inline constexpr int kDataGeneral = 1;
inline constexpr int kDataDisplacement = 8;
inline constexpr int kDataVelocity = 11;
inline constexpr int kDataAcceleration = 12;
inline constexpr int kDataExcitationForce = 13;
inline constexpr int kDataPressure = 15;
inline constexpr int kDataTime = 17;
inline constexpr int kDataFrequency = 18;
}  // namespace uff58

/// Ordinate data type, record 7 field 1 (the value is the code in the file).
enum class Uff58OrdinateType {
  real_single = 2,
  real_double = 4,
  complex_single = 5,
  complex_double = 6,
};

/// How the record-12 values are stored: ASCII (dataset 58) or binary (dataset 58b).
enum class Uff58Encoding {
  ascii,
  binary,
};

/// One of records 8-11: the data characteristics of an axis.
struct Uff58Axis {
  int specific_data_type = uff58::kDataUnknown;  ///< field 1, e.g. 18 frequency, 12 acceleration
  int length_unit_exponent = 0;                  ///< field 2 (relevant for data type 1 only)
  int force_unit_exponent = 0;                   ///< field 3
  int temperature_unit_exponent = 0;             ///< field 4
  std::string label = "NONE";                    ///< field 5, axis label, at most 20 characters
  std::string units_label = "NONE";              ///< field 6, units label, at most 20 characters
};

/// One dataset-58 block. Text fields are read without their surrounding blanks.
struct Uff58Record {
  /// Records 1-5: id line 1 (the function description), 2, 3 (date and time), 4, 5; each at
  /// most 80 characters, "NONE" when unused.
  std::string id1 = "NONE", id2 = "NONE", id3 = "NONE", id4 = "NONE", id5 = "NONE";

  // Record 6: DOF identification.
  int function_type = uff58::kFunctionGeneral;  ///< field 1, e.g. 1 time, 4 FRF, 9 PSD
  int function_id = 0;                          ///< field 2
  int version_number = 0;                       ///< field 3, version or sequence number
  int load_case = 0;                            ///< field 4, 0 single-point excitation
  std::string response_entity = "NONE";         ///< field 5, at most 10 characters
  int response_node = 0;                        ///< field 6
  int response_direction = 0;                   ///< field 7: 0 scalar, ±1..±3 ±X..±Z, ±4..±6 rotations
  std::string reference_entity = "NONE";        ///< field 8, at most 10 characters
  int reference_node = 0;                       ///< field 9
  int reference_direction = 0;                  ///< field 10, as field 7

  // Record 7: data form (the point count is ordinate.size()).
  Uff58OrdinateType ordinate_type = Uff58OrdinateType::complex_double;  ///< field 1
  bool even_spacing = true;         ///< field 3: true even (x = x_min + i·dx), false uneven
  double abscissa_min = 0.0;        ///< field 4, x_min in abscissa units (0 if uneven)
  double abscissa_increment = 0.0;  ///< field 5, dx in abscissa units (0 if uneven)
  double z_axis_value = 0.0;        ///< field 6

  Uff58Axis abscissa_axis;     ///< record 8 (frequency: type 18, "Hz")
  Uff58Axis numerator_axis;    ///< record 9, the ordinate or its numerator
  Uff58Axis denominator_axis;  ///< record 10, the ordinate denominator (13 force for an FRF)
  Uff58Axis z_axis;            ///< record 11

  /// Record 12: the abscissa of every point (x_min + i·dx for even spacing) and the ordinate
  /// (imaginary part 0 for real ordinate types); equally long.
  std::vector<double> abscissa;
  std::vector<std::complex<double>> ordinate;

  /// File line of the block's opening "    -1" (1-based; 0 for a record not read from a file).
  std::size_t line = 0;
};

/// Reads every dataset-58 and 58b block of a universal file, in file order; other datasets are
/// skipped. Throws InvalidInput naming the file, the line and columns, the value and the rule.
[[nodiscard]] std::vector<Uff58Record> read_uff58(const std::filesystem::path& path);

/// Writes `records` as dataset 58 (ASCII, the default) or 58b blocks, atomically. Each record is
/// written with its own ordinate type and spacing. Throws InvalidInput naming the record (its
/// index and id1), the field and the rule when a record cannot be written: text longer than its
/// field or holding a line break, an integer too wide for its field, abscissa and ordinate of
/// different lengths, an abscissa that is not x_min + i·dx for even spacing, a non-finite value,
/// or an imaginary part for a real ordinate type.
void write_uff58(const std::filesystem::path& path, const std::vector<Uff58Record>& records,
                 Uff58Encoding encoding = Uff58Encoding::ascii);

}  // namespace railvib::identification
