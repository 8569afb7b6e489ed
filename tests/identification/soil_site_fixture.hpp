// The soil of the falling-weight tests: the paper's layered site (2.5 m of E 120 MPa, ρ 1600
// over E 704 MPa, ρ 3500, ν 0.3) with β = 0.02 (the halfspace reference needs damping > 0).
#pragma once

#include <vector>

#include "railvib/common/shared_blocks.hpp"

namespace railvib::identification::test {

inline std::vector<SoilLayer> paper_site() {
  SoilLayer top;
  top.thickness_m = 2.5;
  top.youngs_modulus_pa = 120e6;
  top.poisson_ratio = 0.3;
  top.density_kg_per_m3 = 1600.0;
  top.damping_ratio = 0.02;
  SoilLayer halfspace;
  halfspace.youngs_modulus_pa = 704e6;
  halfspace.poisson_ratio = 0.3;
  halfspace.density_kg_per_m3 = 3500.0;
  halfspace.damping_ratio = 0.02;
  return {top, halfspace};
}

}  // namespace railvib::identification::test
