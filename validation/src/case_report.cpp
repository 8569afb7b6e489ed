#include "railvib/validation/case_report.hpp"
#include "railvib/common/json_number.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "railvib/common/csv.hpp"

namespace railvib::validation {

namespace {

Criterion make(std::string name, double value, double limit, std::string comparison, std::string unit,
               bool passed) {
  Criterion c;
  c.name = std::move(name);
  c.value = value;
  c.limit = limit;
  c.comparison = std::move(comparison);
  c.unit = std::move(unit);
  c.passed = passed;
  return c;
}

nlohmann::json figure_json(const FigureSpec& f) {
  nlohmann::json j = {{"id", f.id},         {"title", f.title},   {"csv", f.csv},       {"x", f.x},
                      {"y", f.y},           {"labels", f.labels}, {"xlabel", f.xlabel}, {"ylabel", f.ylabel},
                      {"xscale", f.xscale}, {"yscale", f.yscale}, {"kind", f.kind}};
  if (!f.markers_x.empty()) {
    j["markers_x"] = f.markers_x;
    j["markers_label"] = f.markers_label;
  }
  if (!f.hlines.empty()) {
    nlohmann::json lines = nlohmann::json::array();
    for (const auto& l : f.hlines) lines.push_back({{"y", l.y}, {"label", l.label}});
    j["hlines"] = lines;
  }
  return j;
}

}  // namespace

Criterion at_most(std::string name, double value, double limit, std::string unit) {
  return make(std::move(name), value, limit, "<=", std::move(unit), value <= limit);
}

Criterion at_least(std::string name, double value, double limit, std::string unit) {
  return make(std::move(name), value, limit, ">=", std::move(unit), value >= limit);
}

Criterion ratio_within(std::string name, double value, double tolerance) {
  return make(std::move(name), value, tolerance, "|value-1| <=", "", std::abs(value - 1.0) <= tolerance);
}

bool CaseReport::passed() const {
  if (criteria.empty()) return false;
  for (const Criterion& c : criteria) {
    if (!c.passed) return false;
  }
  return true;
}

void write_validation_json(const std::vector<CaseReport>& cases, const SuiteInfo& info,
                           const std::filesystem::path& dir) {
  nlohmann::json j;
  j["program"] = "railvib";
  j["version"] = info.version;
  j["git_revision"] = info.git_revision;
  j["quick"] = info.quick;
  j["wall_time_s"] = info.wall_time_s;
  bool all = !cases.empty();
  nlohmann::json list = nlohmann::json::array();
  for (const CaseReport& c : cases) {
    all = all && c.passed();
    nlohmann::json criteria = nlohmann::json::array();
    for (const Criterion& k : c.criteria) {
      criteria.push_back({{"name", k.name},
                          {"value", finite_or_null(k.value)},
                          {"limit", finite_or_null(k.limit)},
                          {"comparison", k.comparison},
                          {"unit", k.unit},
                          {"passed", k.passed}});
    }
    nlohmann::json figures = nlohmann::json::array();
    for (const FigureSpec& f : c.figures) figures.push_back(figure_json(f));
    list.push_back({{"name", c.name},
                    {"title", c.title},
                    {"paper_figure", c.paper_figure},
                    {"folder", c.folder},
                    {"passed", c.passed()},
                    {"wall_time_s", c.wall_time_s},
                    {"summary", c.summary},
                    {"criteria", criteria},
                    {"figures", figures}});
  }
  // Cases of an earlier run in the same folder that this run did not repeat are kept (in their
  // place; the cases run now replace their namesakes), so running one case loses nothing.
  std::ifstream earlier_file(dir / "validation.json");
  if (earlier_file) {
    nlohmann::json earlier = nlohmann::json::parse(earlier_file, nullptr, false);
    if (earlier.is_object() && earlier.contains("cases") && earlier["cases"].is_array()) {
      nlohmann::json merged = nlohmann::json::array();
      std::set<std::string> placed;
      for (const auto& old_case : earlier["cases"]) {
        const std::string name = old_case.value("name", "");
        auto now = std::find_if(list.begin(), list.end(),
                                [&](const nlohmann::json& c) { return c["name"] == name; });
        merged.push_back(now != list.end() ? *now : old_case);
        placed.insert(name);
      }
      for (const auto& c : list) {
        if (placed.count(c["name"].get<std::string>()) == 0) merged.push_back(c);
      }
      list = merged;
      all = !list.empty();
      for (const auto& c : list) all = all && c.value("passed", false);
    }
  }
  j["passed"] = all;
  j["cases"] = list;
  write_file_atomically(dir / "validation.json", [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

}  // namespace railvib::validation
