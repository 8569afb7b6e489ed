// FE loads on a disc at the origin, and the halfspace reference (railvib::halfspace::receiver_velocities) of
// a vertical load from rest on a disc at the origin, band-limited like the FE's loads: the independent
// solution the FE soil tests compare against.
#pragma once

#include <vector>

#include "railvib/halfspace/site_response.hpp"
#include "railvib/soil/fe_simulation.hpp"

namespace railvib::soil::test {

/// FE loads of `force_n` (sampled at dt_s, from rest) on one disc of radius_m at the origin.
inline FeLoads disc_loads(const std::vector<double>& force_n, double dt_s, double radius_m) {
  FeLoads loads;
  loads.from_rest = true;
  loads.dt_s = dt_s;
  Footprint disc;
  disc.shape = Footprint::Shape::disc;
  disc.radius_m = radius_m;
  loads.footprints = {disc};
  loads.forces_n = {force_n};
  return loads;
}

/// The halfspace's velocities at `receivers` under `force_n` (sampled at dt_s from rest) on a
/// disc of radius_m at the origin, band-limited at the FE's load band of `options`.
inline halfspace::ReceiverVelocities disc_reference(const std::vector<SoilLayer>& profile,
                                                    const FeSoilOptions& options,
                                                    const std::vector<double>& force_n, double dt_s,
                                                    double radius_m, const std::vector<Receiver>& receivers) {
  halfspace::VerticalLoads loads;
  loads.start = halfspace::VerticalLoads::Start::from_rest;
  loads.dt_s = dt_s;
  loads.centres_m = {Eigen::Vector2d::Zero()};
  loads.forces_n = {force_n};
  loads.footprint.shape = halfspace::SurfaceLoad::Shape::disc;
  loads.footprint.radius_m = radius_m;
  return halfspace::receiver_velocities(profile, loads, receivers, load_band_limit_hz(options));
}

}  // namespace railvib::soil::test
