// Height profile h(x) of the rail head (up positive) made by a local defect, optionally
// filtered by the wheel: the wheel's lowest point follows
//   h_f(x) = max_{|s| ≤ R} [ h(x + s) − (R − √(R² − s²)) ],
// the envelope of a circle of radius R rolling on h (docs/theory.md §4).
#pragma once

#include <vector>

#include "railvib/vehicle_track/model.hpp"

namespace railvib::vehicle_track {

class RailProfile {
 public:
  RailProfile(const DefectModel& defect, double wheel_radius_m);

  /// Height of the rail head at x as seen by the wheel [m].
  [[nodiscard]] double height_m(double x_m) const;
  /// Shortest length over which the profile changes (ramp, bump, dip, profile spacing) [m];
  /// infinity without defect. Sets the largest allowed integration step.
  [[nodiscard]] double shortest_feature_m() const { return shortest_feature_m_; }
  /// The stretch [start, end] of rail over which the profile varies [m] (empty without defect).
  [[nodiscard]] double start_x_m() const { return start_x_m_; }
  [[nodiscard]] double end_x_m() const { return end_x_m_; }

 private:
  [[nodiscard]] double raw_height_m(double x_m) const;
  [[nodiscard]] static double interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                          double at);

  DefectModel defect_;
  double shortest_feature_m_;
  double start_x_m_;
  double end_x_m_;
  std::vector<double> filtered_x_m_, filtered_height_m_;  // used when filtering
};

}  // namespace railvib::vehicle_track
