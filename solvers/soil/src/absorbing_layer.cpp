#include "railvib/soil/absorbing_layer.hpp"

#include <algorithm>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

Eigen::VectorXd absorbing_layer_mass_damping(const Mesh& mesh, const ElasticOperator& k,
                                             const AbsorbingLayer& layer,
                                             const std::function<double(const Eigen::Vector3d&)>& depth_m) {
  RAILVIB_VERIFY(layer.thickness_m >= 0.0 && layer.damping_per_s >= 0.0,
                 "an absorbing layer of L, a_max >= 0");
  Eigen::VectorXd c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.dofs()));
  if (layer.thickness_m == 0.0 || layer.damping_per_s == 0.0) return c;
  const Eigen::VectorXd& m = k.lumped_mass();
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    const double d = std::max(depth_m(mesh.nodes[node]), 0.0);
    if (d >= layer.thickness_m) continue;
    const double s = 1.0 - d / layer.thickness_m;
    for (Eigen::Index dof = 3 * static_cast<Eigen::Index>(node);
         dof < 3 * static_cast<Eigen::Index>(node) + 3; ++dof)
      c[dof] = layer.damping_per_s * s * s * m[dof];
  }
  return c;
}

}  // namespace railvib::soil
