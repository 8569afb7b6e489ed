// Points inside a hex8 soil mesh: buried receivers and volume probes. The element containing a
// point x is found among the candidates of a uniform bucket grid over the element bounding boxes,
// and its local coordinates ξ = (ξ, η, ζ) by Newton's method on the isoparametric map
//   x(ξ) = Σ_a N_a(ξ) x_a,   N_a = ⅛(1 + ξ_a ξ)(1 + η_a η)(1 + ζ_a ζ),
// from the element centre ξ = 0; the point is in the element if max |ξ_i| ≤ 1 + 10⁻⁹. The trilinear
// weights N_a(ξ) then interpolate nodal fields (Σ N_a = 1; linear fields exactly).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <vector>

#include "railvib/soil/mesh.hpp"
#include "railvib/soil/surface.hpp"

namespace railvib::soil {

/// A point of the mesh as an element and its local coordinates in [−1, 1]³.
struct VolumePoint {
  std::int32_t element = 0;
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
};

class VolumeLocator {
 public:
  /// The mesh must outlive the locator.
  explicit VolumeLocator(const Mesh& mesh);

  /// The element containing x [m] and the local coordinates there; nullopt outside the mesh. A
  /// point on a face shared by elements gets one of them.
  [[nodiscard]] std::optional<VolumePoint> find(const Eigen::Vector3d& x_m) const;

  /// The 8 nodes of the element containing x [m] and their trilinear weights N_a (Σ = 1);
  /// nullopt outside the mesh.
  [[nodiscard]] std::optional<NodalWeights> locate(const Eigen::Vector3d& x_m) const;

 private:
  /// ξ of x in element e by Newton, or nullopt if x is outside it (or Newton does not converge).
  [[nodiscard]] std::optional<Eigen::Vector3d> local_coordinates(std::int32_t e,
                                                                 const Eigen::Vector3d& x) const;
  [[nodiscard]] Eigen::Vector3i cell_of(const Eigen::Vector3d& x) const;
  [[nodiscard]] std::size_t cell_index(const Eigen::Vector3i& c) const;

  const Mesh& mesh_;
  std::vector<Eigen::Vector3d> low_, high_;  ///< element bounding boxes, widened by a tolerance
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent_ = Eigen::Vector3d::Zero();
  double cell_m_ = 1.0;
  Eigen::Vector3i cells_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> bucket_start_;  ///< CSR: elements of cell c at [start_c, start_{c+1})
  std::vector<std::int32_t> bucket_elements_;
};

}  // namespace railvib::soil
