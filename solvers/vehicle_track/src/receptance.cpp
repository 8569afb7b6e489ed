#include "railvib/vehicle_track/receptance.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cmath>
#include <numbers>

#include "railvib/common/errors.hpp"
#include "railvib/vehicle_track/track_structure.hpp"

namespace railvib::vehicle_track {

double receptance_point_x_m(const TrackModel& track, ReceptancePosition position) {
  switch (position) {
    case ReceptancePosition::sleeper:
      return 0.0;
    case ReceptancePosition::midspan:
      return 0.5 * track.sleeper_spacing_m;
  }
  throw NotImplemented("receptance_point_x_m");
}

std::vector<ReceptanceSample> track_receptance(const TrackModel& model, ReceptancePosition position,
                                               double fmin_hz, double fmax_hz, double df_hz) {
  using Complex = std::complex<double>;
  using ComplexSparse = Eigen::SparseMatrix<Complex>;
  const TrackStructure track(model);
  const RailPoint point = track.locate(receptance_point_x_m(model, position));
  const int n = track.dof_count();
  Eigen::VectorXcd load = Eigen::VectorXcd::Zero(n);
  for (int a = 0; a < 4; ++a) load[point.dofs[a]] = point.shape[a];

  const ComplexSparse k = track.stiffness().cast<Complex>();
  const ComplexSparse m = track.mass().cast<Complex>();
  const ComplexSparse c = track.damping().cast<Complex>();
  Eigen::SparseLU<ComplexSparse> lu;
  std::vector<ReceptanceSample> result;
  const auto count = static_cast<long>(std::floor((fmax_hz - fmin_hz) / df_hz + 1e-9)) + 1;
  for (long i = 0; i < count; ++i) {
    const double f = fmin_hz + static_cast<double>(i) * df_hz;
    const double w = 2.0 * std::numbers::pi * f;
    ComplexSparse dynamic = k - (w * w) * m + Complex(0.0, w) * c;
    if (i == 0) lu.analyzePattern(dynamic);
    lu.factorize(dynamic);
    if (lu.info() != Eigen::Success) {
      throw NumericalError("track receptance: the dynamic stiffness is singular at this frequency");
    }
    const Eigen::VectorXcd u = lu.solve(load);
    Complex response = 0.0;
    for (int a = 0; a < 4; ++a) response += point.shape[a] * u[point.dofs[a]];
    result.push_back({f, response});
  }
  return result;
}

double static_track_stiffness_n_per_m(const TrackModel& model, ReceptancePosition position) {
  const TrackStructure track(model);
  const RailPoint point = track.locate(receptance_point_x_m(model, position));
  Eigen::VectorXd load = Eigen::VectorXd::Zero(track.dof_count());
  for (int a = 0; a < 4; ++a) load[point.dofs[a]] = point.shape[a];
  Eigen::SimplicialLDLT<SparseMatrix> solver(track.stiffness());
  if (solver.info() != Eigen::Success) throw NumericalError("the track stiffness matrix is singular");
  const Eigen::VectorXd u = solver.solve(load);
  double w = 0.0;
  for (int a = 0; a < 4; ++a) w += point.shape[a] * u[point.dofs[a]];
  return 1.0 / w;
}

}  // namespace railvib::vehicle_track
