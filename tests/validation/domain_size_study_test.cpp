// The domain-size study (the paper's Fig. 4) in its quick form, its output files, and the
// control cases that must fail: a wrong dashpot coefficient and a wrong element Jacobian.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "railvib/common/csv.hpp"
#include "railvib/soil/axisymmetric.hpp"
#include "railvib/soil/elastic_operator.hpp"
#include "railvib/validation/domain_size_study.hpp"
#include "railvib_test.hpp"

namespace railvib::validation {
namespace {

/// The time domain of the study alone on a domain of one λ_R (20.2 m) with the paper's border
/// (dashpots): the reference and the correct model, shared by the control cases.
const DomainSizeStudy& one_wavelength_time_domain() {
  static const DomainSizeStudy study = [] {
    DomainSizeStudySpec spec;
    spec.frequencies_hz.clear();
    spec.domain_sizes_in_rayleigh_wavelengths = {1.0};
    spec.time_borders = {DomainBorder::dashpots};
    return run_domain_size_study(spec);
  }();
  return study;
}

soil::AxisymmetricModel dashpot_model(const DomainSizeStudy& study) {
  soil::AxisymmetricMeshSpec mesh;
  mesh.radius_m = mesh.depth_m = study.time.front().domain_size_m;
  mesh.element_size_m = study.spec.time_element_size_m;
  mesh.load_radius_m = study.spec.load_radius_m;
  mesh.load_element_size_m = study.spec.load_element_size_m;
  return soil::axisymmetric_model(mesh, study.spec.profile);
}

/// The study's time criteria (peak within 5 %, correlation >= 0.98) at 8 m, the last receiver.
bool passes(const TimeRun& run) { return time_run_passes(run, run.peak_ratio.size() - 1); }

void print(const char* what, const TimeRun& run) {
  const std::size_t last = run.peak_ratio.size() - 1;
  std::printf("%s: peak ratio %.4f, correlation %.4f, spectrum error %.3f at 8 m\n", what,
              run.peak_ratio[last], run.correlation[last], run.spectrum_error[last]);
}

TEST(DomainSizeStudy, TheTimeDomainOnOneRayleighWavelengthMatchesTheHalfspaceAt8m) {
  // A 40 ms Hann impact (energy centroid 0.4656/T_p = 11.64 Hz, λ_R 20.2 m) on a 0.5 m disc, a
  // square of 20.2 m with dashpots; the vertical velocity at 8 m over 0.2 s, echoes included.
  const DomainSizeStudy& study = one_wavelength_time_domain();
  ASSERT_EQ(study.time.size(), 1u);
  const TimeRun& run = study.time.front();
  print("T_d = 1 λ_R", run);
  EXPECT_NEAR(study.pulse_centroid_hz * study.spec.pulse_duration_s, 0.4656, 0.002);
  EXPECT_TRUE(run.receiver_inside.back());
  EXPECT_TRUE(passes(run));
}

TEST(DomainSizeStudy, AWrongDashpotCoefficientFails) {
  // Control: the same model with the dashpots' P and S impedances exchanged (ρ c_S normal to the
  // border, ρ c_P along it) reflects the Rayleigh wave back onto the 8 m receiver: measured peak
  // 1.001, correlation 0.943 (the right model: 0.998, 0.994).
  const DomainSizeStudy& study = one_wavelength_time_domain();
  soil::AxisymmetricModel model = dashpot_model(study);
  const SoilLayer& s = study.spec.profile.front();
  const double swap = s.shear_wave_speed_m_per_s() / s.compression_wave_speed_m_per_s();
  // Each border DOF's impedance times c_S/c_P where it acts normal to the border and c_P/c_S where
  // it acts along it (the corner node by its first edge).
  Eigen::VectorXd& c = model.damping_n_s_per_m_per_rad;
  std::vector<char> done(model.mesh.nodes.size(), 0);
  for (const auto& edge : model.mesh.absorbing_edges) {
    const bool radial_normal = std::abs(edge.outward_normal.x()) > 0.5;
    for (auto node : edge.nodes) {
      if (done[static_cast<std::size_t>(node)]++) continue;
      const Eigen::Index normal = 2 * node + (radial_normal ? 0 : 1),
                         tangent = 2 * node + (radial_normal ? 1 : 0);
      c[normal] *= swap;
      c[tangent] /= swap;
    }
  }
  const TimeRun wrong = evaluate_time_model(study, model, study.time.front().domain_size_m);
  print("dashpots with c_P and c_S exchanged", wrong);
  EXPECT_FALSE(passes(wrong));
}

TEST(DomainSizeStudy, AWrongElementJacobianFails) {
  // Control: the element stiffness integrated with a Jacobian whose ∂z/∂η is 10 % too large
  // (nodes stretched in depth for K only; mass, dashpots and load unchanged): measured peak 0.985,
  // correlation 0.960.
  const DomainSizeStudy& study = one_wavelength_time_domain();
  soil::AxisymmetricModel model = dashpot_model(study);
  const auto layers = soil::elasticities(study.spec.profile);
  const auto dofs = model.mass_kg_per_rad.size();
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t e = 0; e < model.mesh.elements.size(); ++e) {
    std::array<Eigen::Vector2d, 4> x;
    for (std::size_t a = 0; a < 4; ++a) {
      x[a] = model.mesh.nodes[static_cast<std::size_t>(model.mesh.elements[e][a])];
      x[a].y() *= 1.1;
    }
    const auto k = soil::axisymmetric_quad4_stiffness(x, layers[0]);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j)
            triplets.emplace_back(2 * model.mesh.elements[e][static_cast<std::size_t>(a)] + i,
                                  2 * model.mesh.elements[e][static_cast<std::size_t>(b)] + j,
                                  k(2 * a + i, 2 * b + j));
  }
  Eigen::SparseMatrix<double> wrong_k(dofs, dofs);
  wrong_k.setFromTriplets(triplets.begin(), triplets.end());
  model.stiffness_per_layer.front() = wrong_k;
  const TimeRun wrong = evaluate_time_model(study, model, study.time.front().domain_size_m);
  print("element Jacobian ∂z/∂η 10 % too large", wrong);
  EXPECT_FALSE(passes(wrong));
}

TEST(DomainSizeStudy, TheQuickStudyMeetsItsCriteriaAndWritesItsTables) {
  // 10, 35, 60, 85 Hz and T_d of 0.5, 1 and 3 λ_R, three borders, and the time domain with two.
  // Measured (the full study is in docs/theory.md): at 8 m the matched layer is within 0.8, 0.8
  // and 2.2 % at 0.5, 1 and 3 λ_R, the dashpots alone 18.8, 10.3 and 19.6 % off (the paper's
  // 3 λ_R rule refuted at its β = 0.0002), and the infinite elements' static stiffness kept
  // active next to the dashpots makes the border reflect more (1.8, 23.6, 70.8 %).
  // Time domain with dashpots: peak / correlation 1.002 / 0.968 at 0.5 λ_R (8 m is 2.1 m from
  // the border: fails the correlation), 0.998 / 0.994 at 1 λ_R, 0.998 / 0.9995 at 3 λ_R; with
  // the active infinite elements 1.291 / 0.936, 0.998 / 0.973, 0.998 / 0.9995.
  DomainSizeStudySpec spec = DomainSizeStudySpec::quick();
  const DomainSizeStudy study = run_domain_size_study(spec);
  const DomainSizeVerdict verdict = judge_domain_size_study(study);
  std::printf("%s\n", verdict.conclusion.c_str());
  const std::size_t last = spec.receivers_m.size() - 1;
  for (double n : spec.domain_sizes_in_rayleigh_wavelengths) {
    std::printf("T_d %.1f λ_R:", n);
    for (auto b : spec.frequency_borders)
      std::printf(" %s %.4f", border_name(b), worst_frequency_error(study, b, n, last));
    std::printf("\n");
  }
  for (const TimeRun& run : study.time) {
    char label[96];
    std::snprintf(label, sizeof label, "time domain, %s, T_d = %.1f λ_R", border_name(run.border),
                  run.domain_size_in_rayleigh_wavelengths);
    print(label, run);
  }
  // Frequency domain, T_d >= 3 λ_R, ≥ 10 elements per λ_R: the matched layer within 5 %.
  EXPECT_TRUE(verdict.frequency_large_domain_within_5_percent);
  EXPECT_EQ(verdict.best_border, DomainBorder::matched_layer);
  // The dashpot border is not, at 3 λ_R (the control of the border: more than twice the 5 %).
  EXPECT_GT(worst_frequency_error(study, DomainBorder::dashpots, 3.0, last), 0.1);
  EXPECT_FALSE(verdict.paper_frequency_claim_holds);
  // Active infinite-element stiffness reflects more than the dashpots alone at 3 λ_R.
  EXPECT_GT(worst_frequency_error(study, DomainBorder::infinite_elements, 3.0, last),
            worst_frequency_error(study, DomainBorder::dashpots, 3.0, last));
  // Time domain with the paper's border: within the criteria from 1 λ_R on.
  ASSERT_EQ(verdict.time_passes_from.size(), spec.time_borders.size());
  EXPECT_LE(verdict.time_passes_from[0], 1.0);
  for (const TimeRun& run : study.time) {
    if (run.border == DomainBorder::dashpots && run.domain_size_in_rayleigh_wavelengths >= 1.0) {
      EXPECT_TRUE(passes(run)) << run.domain_size_in_rayleigh_wavelengths;
      // Its spectrum where the reference has energy: within 5 % once the echoes are weak (3 λ_R).
      if (run.domain_size_in_rayleigh_wavelengths >= 3.0) {
        EXPECT_LT(run.spectrum_error[last], kSpectrumTolerance);
      }
    }
  }

  const auto dir = std::filesystem::path(::testing::TempDir()) / "railvib_domain_size";
  std::filesystem::remove_all(dir);
  write_domain_size_study(study, dir);
  const CsvTable table = read_csv(dir / "table_frequency.csv", {"domain_size_rayleigh_wavelengths"});
  EXPECT_EQ(table.row_count(), spec.domain_sizes_in_rayleigh_wavelengths.size());
  const CsvTable time = read_csv(dir / "table_time_dashpots.csv", {"peak_ratio_8m", "correlation_8m"});
  ASSERT_EQ(time.row_count(), spec.domain_sizes_in_rayleigh_wavelengths.size());
  EXPECT_NEAR(time.column("peak_ratio_8m")[0], study.time[0].peak_ratio.back(), 1e-9);
  for (auto b : spec.frequency_borders)
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string("frequency_") + border_name(b) + ".csv")));
  std::ifstream in(dir / "domain_size.json");
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["criteria"]["time_every_domain"]["pass"].get<bool>(), verdict.time_every_domain_passes);
  EXPECT_EQ(json["conclusion"].get<std::string>(), verdict.conclusion);
}

}  // namespace
}  // namespace railvib::validation
