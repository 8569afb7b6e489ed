#include "railvib/pipeline/case.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>
#include <utility>

#include "default_case.hpp"
#include "railvib/common/case_reader.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/validation/domain_size_study.hpp"

namespace railvib::pipeline {

namespace {

/// The top-level blocks of the vehicle–track part of a case.
constexpr const char* kTrackBlocks[] = {"title",  "vehicle",    "track",     "contact",
                                        "defect", "simulation", "receptance"};

/// The top-level blocks of each group other than the vehicle–track's.
constexpr std::pair<CaseBlocks, const char*> kSoilBlocks[] = {{CaseBlocks::soil, "soil"},
                                                              {CaseBlocks::receivers, "receivers"},
                                                              {CaseBlocks::halfspace, "halfspace"},
                                                              {CaseBlocks::soil_fe, "soil_fe"},
                                                              {CaseBlocks::domain_size, "domain_size"},
                                                              {CaseBlocks::assessment, "assessment"}};

/// Reads the blocks of `wanted` from the document in the order of read_case's checks, skips the
/// rest and throws every problem found.
Case read_document(CaseDocument& document, std::string text, CaseBlocks wanted) {
  CaseTable root = document.root();
  Case c;
  c.source = document.source_name();
  c.text = std::move(text);
  c.base_directory = document.base_directory();
  c.blocks = wanted;
  if (has(wanted, CaseBlocks::vehicle_track)) {
    c.track = vehicle_track::read_track_case(document, root);
  } else {
    for (const char* b : kTrackBlocks) root.skip(b);
  }
  if (has(wanted, CaseBlocks::soil))
    c.layers = read_soil_layers(root);
  else
    root.skip("soil");
  if (has(wanted, CaseBlocks::receivers))
    c.receivers = read_receivers(root);
  else
    root.skip("receivers");
  if (has(wanted, CaseBlocks::halfspace))
    c.halfspace = read_halfspace_block(root);
  else
    root.skip("halfspace");
  if (has(wanted, CaseBlocks::soil_fe))
    c.soil_fe = soil::read_soil_fe_block(root, document.base_directory());
  else
    root.skip("soil_fe");
  if (has(wanted, CaseBlocks::domain_size)) {
    validation::DomainSizeStudySpec domain_size;
    validation::read_domain_size_block(root, false, domain_size);
  } else {
    root.skip("domain_size");
  }
  if (has(wanted, CaseBlocks::assessment))
    c.assessment = metrics::read_assessment_block(root);
  else
    root.skip("assessment");
  root.skip("calibration");  // the record of a railvib calibrate run
  root.reject_unknown_keys();
  document.throw_if_errors();
  return c;
}

}  // namespace

void skip_case_blocks(CaseTable& root, CaseBlocks read) {
  if (!has(read, CaseBlocks::vehicle_track)) {
    for (const char* b : kTrackBlocks) root.skip(b);
  }
  for (const auto& [group, name] : kSoilBlocks) {
    if (!has(read, group)) root.skip(name);
  }
  root.skip("calibration");
}

const char* default_case_text() { return kDefaultCase; }
const char* default_case_name() { return kDefaultCaseName; }

std::string case_text_or_default(const std::string& case_file) {
  return case_file.empty() ? std::string(kDefaultCase) : read_text_file(case_file);
}

Case read_case(const std::string& case_file, CaseBlocks blocks) {
  if (case_file.empty()) {
    spdlog::info("no case file given: using the embedded Brussels T2000 case");
    CaseDocument document = CaseDocument::parse_string(kDefaultCase, kDefaultCaseName);
    return read_document(document, kDefaultCase, blocks);
  }
  CaseDocument document = CaseDocument::parse_file(case_file);
  return read_document(document, read_text_file(case_file), blocks);
}

Case parse_case(const std::string& text, const std::string& source_name,
                const std::filesystem::path& base_directory, CaseBlocks blocks) {
  CaseDocument document = CaseDocument::parse_string(text, source_name, base_directory);
  return read_document(document, text, blocks);
}

void check_halfspace_inputs(const Case& c) {
  const std::string& source = c.source;
  if (c.layers.empty())
    throw InvalidInput(source + ": [[soil.layers]] is missing: `halfspace` needs the soil");
  if (c.receivers.empty())
    throw InvalidInput(source + ": [[receivers]] is missing: `halfspace` needs receivers");
  if (!c.halfspace)
    throw InvalidInput(source + ": [halfspace] is missing: `halfspace` needs its frequency grid and load");
  for (std::size_t i = 0; i < c.layers.size(); ++i) {
    if (!(c.layers[i].damping_ratio > 0.0)) {
      throw InvalidInput(fmt::format(
          "{}: soil.layers[{}].damping_ratio = 0: the frequency response of an undamped soil is singular on "
          "the real frequency axis (surface-wave poles); give damping_ratio >= 1e-4",
          source, i));
    }
  }
  for (std::size_t i = 0; i < c.layers.size(); ++i) {
    if (c.layers[i].damping_ratio < 1e-4) {
      spdlog::warn(
          "{}: soil.layers[{}].damping_ratio = {}: below 1e-4 the surface-wave poles lie so close to "
          "the real wavenumber axis that the integration needs many more panels (max_panels) and "
          "the far field is dominated by barely attenuated waves",
          source, i, c.layers[i].damping_ratio);
    }
  }
  for (const Receiver& r : c.receivers) {
    if (r.z_m != 0.0) {
      throw InvalidInput(
          fmt::format("{}: receiver '{}': z_m = {}: the halfspace method gives the surface motion "
                      "only (z_m = 0)",
                      source, r.name, r.z_m));
    }
  }
}

void check_fe_inputs(const Case& c, const std::string& who) {
  if (c.layers.empty())
    throw InvalidInput(fmt::format("{}: [[soil.layers]] is missing: {} needs the soil", c.source, who));
  if (c.receivers.empty())
    throw InvalidInput(fmt::format("{}: [[receivers]] is missing: {} needs receivers", c.source, who));
}

void check_soil_method_inputs(const Case& c, const std::string& method) {
  if (method == "halfspace")
    check_halfspace_inputs(c);
  else
    check_fe_inputs(c, "the FE soil");
}

}  // namespace railvib::pipeline
