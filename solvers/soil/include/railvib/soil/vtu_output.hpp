// Field snapshots for ParaView: VTK XML unstructured grids (.vtu, ASCII) of the ground-surface
// faces or of the whole hexahedral mesh, with the nodal velocity and displacement, and a .pvd
// collection that lists them with their times.
#pragma once

#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

/// The element faces on the ground surface z = 0 (tops of elements), counter-clockwise from above.
[[nodiscard]] std::vector<std::array<std::int32_t, 4>> surface_faces(const Mesh& mesh);

/// The surface of the mesh at one instant: its nodes (mesh indices) and faces, and per node the
/// velocity and displacement (z up) [m/s, m].
struct SurfaceSnapshot {
  double time_s = 0.0;
  std::vector<std::int32_t> nodes;
  std::vector<std::array<std::int32_t, 4>> faces;  ///< indices into `nodes`
  std::vector<std::array<double, 3>> velocity_m_per_s, displacement_m;
};

/// Writes one snapshot as a VTU file (points in the mesh's coordinates).
void write_surface_vtu(std::ostream& out, const Mesh& mesh, const SurfaceSnapshot& snapshot);

/// Writes the whole mesh at one instant as a VTU file: hexahedra (VTK_HEXAHEDRON), the nodal
/// velocity [m/s] and displacement [m] (node-major (u_x, u_y, u_z), size 3 × nodes), the cell's
/// layer, and the time [s] as the field TimeValue.
void write_volume_vtu(std::ostream& out, const Mesh& mesh, const Eigen::VectorXd& displacement,
                      const Eigen::VectorXd& velocity, double time_s);

/// Writes the PVD collection of `files` (relative names) at `times_s`.
void write_pvd(std::ostream& out, const std::vector<double>& times_s, const std::vector<std::string>& files);

}  // namespace railvib::soil
