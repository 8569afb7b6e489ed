// An absorbing layer inside the truncation, next to its Lysmer dashpots: mass-proportional
// damping graded from zero at the layer's inner face to a_max on the border,
//   a(d) = a_max (1 − d/L)²,   d ∈ [0, L] the depth inside the border, L the layer's thickness,
// added to each node's a M (the Caughey absorbing layer with its mass-proportional term:
// Semblat, Lenti & Gandomzadeh 2011, IJNME 85:1543; graded after Liu & Quek 2003, IJCM 2:109).
//
// Why: the dashpots are exact only for plane waves at normal incidence. Their reflection grows as
// the wavelength approaches the domain's size (the Rayleigh wave's echo refocuses on the axis), so
// on the paper's 20 m half-sphere the echoes of a tram's loads reach 2 m and 8 m with low
// frequencies the layered halfspace does not have. Mass-proportional damping ζ = a/(2ω) is largest
// exactly there. A wave of speed c that crosses the layer twice keeps about
//   exp(−∫ a/c dd) = exp(−a_max L / (3c))
// of its amplitude (for a ≪ ω the amplitude decays at a/(2c) per metre); the quadratic grading
// keeps the layer's own reflection small, as long as L is not much below a wavelength. The damping
// is stable in central differences at any a (it enters M/Δt ± ½ a M, explicit_dynamics.hpp);
// it is accurate for a Δt ≪ 2 (the shipped trial: 300 1/s × 2.9e-4 s = 0.09).
#pragma once

#include <Eigen/Dense>
#include <functional>

#include "railvib/soil/elastic_operator.hpp"
#include "railvib/soil/mesh.hpp"

namespace railvib::soil {

struct AbsorbingLayer {
  double thickness_m = 0.0;    ///< L; 0: no layer
  double damping_per_s = 0.0;  ///< a_max on the border [1/s]
};

/// The layer's a(d) M per DOF (to add to the material's a M), with `depth_m(x)` the depth of a
/// point inside the truncation (0 on it; the layer acts where depth < L).
[[nodiscard]] Eigen::VectorXd absorbing_layer_mass_damping(
    const Mesh& mesh, const ElasticOperator& k, const AbsorbingLayer& layer,
    const std::function<double(const Eigen::Vector3d&)>& depth_m);

}  // namespace railvib::soil
