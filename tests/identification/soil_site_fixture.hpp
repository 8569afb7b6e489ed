// The soil of the falling-weight tests: the paper's layered site (2.5 m of E 120 MPa, ρ 1600
// over E 704 MPa, ρ 3500, ν 0.3) with β = 0.02 (the halfspace reference needs damping > 0).
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "railvib/common/shared_blocks.hpp"
#include "railvib/identification/falling_weight_model.hpp"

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

/// A layer of ν = 0.3 (thickness INFINITY: the halfspace).
inline SoilLayer layer(double thickness_m, double youngs_modulus_pa, double density_kg_per_m3,
                       double damping_ratio) {
  SoilLayer s;
  s.thickness_m = thickness_m;
  s.youngs_modulus_pa = youngs_modulus_pa;
  s.poisson_ratio = 0.3;
  s.density_kg_per_m3 = density_kg_per_m3;
  s.damping_ratio = damping_ratio;
  return s;
}

/// The broadband tests' sites (soil_broadband_test.cpp): A, the paper's site with β = 0.03; B, the
/// same moduli and thickness over a lighter halfspace, β = 0.05 in the layer and 0.01 below.
inline std::vector<SoilLayer> broadband_site_a() {
  return {layer(2.5, 120e6, 1600.0, 0.03), layer(INFINITY, 704e6, 3500.0, 0.03)};
}
inline std::vector<SoilLayer> broadband_site_b() {
  return {layer(2.5, 120e6, 1600.0, 0.05), layer(INFINITY, 704e6, 2100.0, 0.01)};
}

/// The broadband tests' drop: 50 kg from 1 m, a 15 ms half-sine (k_c = m (π/0.015)²).
inline FallingWeightLoad broadband_drop() {
  FallingWeightLoad load;
  load.contact_stiffness_n_per_m = load.drop_mass_kg * std::pow(std::numbers::pi / 0.015, 2);
  return load;
}

/// The broadband tests' 8 distances between 2 and 30 m [m].
inline const std::vector<double> kBroadbandDistances_m = {2.0, 3.0, 4.5, 6.5, 9.5, 14.0, 20.0, 30.0};

}  // namespace railvib::identification::test
