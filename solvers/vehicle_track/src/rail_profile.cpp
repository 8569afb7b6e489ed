#include "railvib/vehicle_track/rail_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "railvib/common/errors.hpp"

namespace railvib::vehicle_track {

RailProfile::RailProfile(const DefectModel& defect, double wheel_radius_m) : defect_(defect) {
  shortest_feature_m_ = std::numeric_limits<double>::infinity();
  start_x_m_ = defect.x_m;
  end_x_m_ = defect.x_m;
  double end_x = defect.x_m + defect.length_m;
  double height_range = std::abs(defect.height_m);
  switch (defect.kind) {
    case DefectKind::none:
      return;
    case DefectKind::step:
    case DefectKind::bump:
      shortest_feature_m_ = defect.length_m;
      break;
    case DefectKind::dipped_joint:
      shortest_feature_m_ = 0.5 * defect.length_m;
      break;
    case DefectKind::measured: {
      const auto& x = defect.profile_x_m;
      for (std::size_t i = 1; i < x.size(); ++i)
        shortest_feature_m_ = std::min(shortest_feature_m_, x[i] - x[i - 1]);
      start_x_m_ = x.front();
      end_x = x.back();
      const auto [lo, hi] =
          std::minmax_element(defect.profile_height_m.begin(), defect.profile_height_m.end());
      height_range = *hi - *lo;
      break;
    }
    default:
      throw NotImplemented("RailProfile: defect kind");
  }
  end_x_m_ = end_x;
  if (!defect.wheel_radius_filter) return;

  // Sample the envelope on a grid fine enough for the shortest feature; the wheel touches the
  // profile within |s| ≤ √(2 R Δh) of its lowest point, so the window is that, with margin.
  const double r = wheel_radius_m;
  const double window = std::min(r, 1.5 * std::sqrt(2.0 * r * height_range) + shortest_feature_m_);
  const double dx = std::min(shortest_feature_m_ / 50.0, 1e-4);
  const double x0 = start_x_m_ - window;
  const double x1 = end_x + window;
  const auto count = static_cast<std::size_t>(std::ceil((x1 - x0) / dx)) + 1;
  const auto half = static_cast<long>(std::ceil(window / dx));
  std::vector<double> raw(count + 2 * static_cast<std::size_t>(half));
  for (std::size_t i = 0; i < raw.size(); ++i) {
    raw[i] = raw_height_m(x0 + (static_cast<double>(i) - static_cast<double>(half)) * dx);
  }
  std::vector<double> drop(static_cast<std::size_t>(2 * half + 1));  // R − √(R² − s²)
  for (long j = -half; j <= half; ++j) {
    const double s = std::min(std::abs(static_cast<double>(j) * dx), r);
    drop[static_cast<std::size_t>(j + half)] = r - std::sqrt(r * r - s * s);
  }
  filtered_x_m_.resize(count);
  filtered_height_m_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < drop.size(); ++j) best = std::max(best, raw[i + j] - drop[j]);
    filtered_x_m_[i] = x0 + static_cast<double>(i) * dx;
    filtered_height_m_[i] = best;
  }
  start_x_m_ = x0;
  end_x_m_ = x1;
}

double RailProfile::interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

double RailProfile::raw_height_m(double x) const {
  const double s = x - defect_.x_m;
  const double l = defect_.length_m;
  const double h = defect_.height_m;
  switch (defect_.kind) {
    case DefectKind::none:
      return 0.0;
    case DefectKind::step:
      return s <= 0.0 ? 0.0 : s >= l ? h : h * s / l;
    case DefectKind::bump:
      return (s <= 0.0 || s >= l) ? 0.0 : 0.5 * h * (1.0 - std::cos(2.0 * std::numbers::pi * s / l));
    case DefectKind::dipped_joint:
      return (s <= 0.0 || s >= l) ? 0.0 : -h * (1.0 - std::abs(2.0 * s / l - 1.0));
    case DefectKind::measured:
      return interpolate(defect_.profile_x_m, defect_.profile_height_m, x);
  }
  throw NotImplemented("RailProfile::raw_height_m");
}

double RailProfile::height_m(double x) const {
  if (filtered_x_m_.empty()) return raw_height_m(x);
  if (x < filtered_x_m_.front() || x > filtered_x_m_.back()) return raw_height_m(x);
  return interpolate(filtered_x_m_, filtered_height_m_, x);
}

}  // namespace railvib::vehicle_track
