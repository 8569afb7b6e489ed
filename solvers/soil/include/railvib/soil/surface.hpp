// The ground surface z = 0 of a soil mesh: locating points on its element faces, spreading
// surface loads consistently onto nodes, and interpolating the motion of surface receivers.
//
// A unit vertical load on a footprint (point, disc or rectangle) becomes nodal forces
//   F_a = ∫_footprint N_a(x) p dA,   p = 1 / area,
// evaluated with composite Gauss points (cells no larger than a quarter of the local face, 2 × 2
// points each; a disc in polar cells) and the bilinear face shape functions N_a of the face that
// contains each point. Points outside the mesh (the missing quarters of a quarter mesh) carry
// nothing, so a symmetric load on a quarter mesh gets its quarter automatically; a point load
// on a symmetry plane gets half (a quarter on the axis of a quarter mesh).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

/// Nodes and weights (Σ = the share of the unit load inside the mesh).
struct NodalWeights {
  std::vector<std::int32_t> nodes;
  std::vector<double> weights;
};

class SurfaceLocator {
 public:
  explicit SurfaceLocator(const Mesh& mesh);

  /// The bilinear weights of the four nodes of the surface face containing (x, y); nullopt
  /// outside the meshed surface.
  [[nodiscard]] std::optional<NodalWeights> locate(double x_m, double y_m) const;

  [[nodiscard]] const Mesh& mesh() const { return mesh_; }

  /// Smallest surface face edge [m] (sets the load sampling).
  [[nodiscard]] double smallest_face_m() const { return smallest_; }

 private:
  struct Face {
    std::array<std::int32_t, 4> nodes;  ///< counter-clockwise seen from above
    Eigen::Vector2d low, high;          ///< bounding box
  };
  [[nodiscard]] std::optional<Eigen::Vector2d> local_coordinates(const Face& f,
                                                                 const Eigen::Vector2d& p) const;
  const Mesh& mesh_;
  std::vector<Face> faces_;
  Eigen::Vector2d origin_;
  double cell_ = 1.0;
  int cells_x_ = 1, cells_y_ = 1;
  std::vector<std::vector<std::int32_t>> buckets_;
  double smallest_ = 0.0;
};

/// A vertical surface footprint of 1 N in total.
struct Footprint {
  enum class Shape { point, disc, rectangle };
  Shape shape = Shape::point;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;  ///< disc
  double length_m = 0.0;  ///< rectangle, along `angle_rad` from x
  double width_m = 0.0;
  double angle_rad = 0.0;
};

/// The consistent nodal weights of the footprint's unit load (file comment).
[[nodiscard]] NodalWeights footprint_weights(const SurfaceLocator& surface, const Footprint& footprint);

}  // namespace railvib::soil
