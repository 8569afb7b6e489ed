// The soil stage's folders (soil_stage.hpp): what `railvib halfspace`, `railvib soil` and the soil
// stage of `railvib simulate` write.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <complex>

#include "railvib/common/csv.hpp"
#include "railvib/metrics/third_octave.hpp"
#include "railvib/pipeline/soil_stage.hpp"

namespace railvib::pipeline {

namespace {

/// frf.csv: u_z and the radial u_r under the vertical load, per frequency and receiver.
void write_frf_csv(std::ostream& o, const std::vector<Receiver>& receivers, const FrequencyResponse& frf) {
  o << "frequency_hz,receiver,r_m,uz_re_m_per_n,uz_im_m_per_n,ur_re_m_per_n,ur_im_m_per_n\n";
  for (std::size_t k = 0; k < frf.frequency_hz.size(); ++k) {
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      const Eigen::Vector2d& offset = frf.offsets_m[j];
      const double r = offset.norm();
      const auto& f = frf.flexibility_m_per_n[k][j];
      // Radial: the horizontal displacement along the offset, positive away from the load.
      const std::complex<double> ur =
          r > 0.0 ? (f(0, 2) * offset.x() + f(1, 2) * offset.y()) / r : std::complex<double>(0.0);
      o << fmt::format("{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", frf.frequency_hz[k],
                       receivers[j].name, r, f(2, 2).real(), f(2, 2).imag(), ur.real(), ur.imag());
    }
  }
}

/// frf_matrix.csv: the full 3×3 flexibility in the case's axes (x along, y across, z up): loads
/// and displacements along x, y, z; the soil's z-down entries change sign where one index is z.
void write_frf_matrix_csv(std::ostream& o, const std::vector<Receiver>& receivers,
                          const FrequencyResponse& frf) {
  o << "frequency_hz,receiver,r_m";
  const char* axis = "xyz";
  for (int load_axis = 0; load_axis < 3; ++load_axis) {
    for (int u = 0; u < 3; ++u)
      o << fmt::format(",u{0}_f{1}_re_m_per_n,u{0}_f{1}_im_m_per_n", axis[u], axis[load_axis]);
  }
  o << "\n";
  for (std::size_t k = 0; k < frf.frequency_hz.size(); ++k) {
    for (std::size_t j = 0; j < receivers.size(); ++j) {
      o << fmt::format("{:.10g},{},{:.10g}", frf.frequency_hz[k], receivers[j].name, frf.offsets_m[j].norm());
      for (int load_axis = 0; load_axis < 3; ++load_axis) {
        for (int u = 0; u < 3; ++u) {
          const double sign = ((u == 2) != (load_axis == 2)) ? -1.0 : 1.0;
          const std::complex<double> v = sign * frf.flexibility_m_per_n[k][j](u, load_axis);
          o << fmt::format(",{:.10g},{:.10g}", v.real() + 0.0, v.imag() + 0.0);  // no "-0"
        }
      }
      o << "\n";
    }
  }
}

/// A record of the receivers in receivers.csv's layout: time_s, then <name>_<symbol><c>_<unit>;
/// the times at i dt_s from the origin, or at `record_time_s` (the FE's sample times) when given.
void write_receiver_field(std::ostream& o, const SoilResponse& r,
                          const std::vector<std::array<std::vector<double>, 3>>& field, const char* symbol,
                          const char* unit, const std::vector<double>* record_time_s = nullptr) {
  std::vector<double> time(field.front()[0].size());
  for (std::size_t i = 0; i < time.size(); ++i) {
    time[i] = r.time_origin_s + (record_time_s ? (*record_time_s)[i] : static_cast<double>(i) * r.dt_s);
  }
  std::vector<std::string> header{"time_s"};
  std::vector<const std::vector<double>*> columns{&time};
  for (std::size_t j = 0; j < r.receivers.size(); ++j) {
    for (std::size_t c = 0; c < 3; ++c) {
      header.push_back(fmt::format("{}_{}{}_{}", r.receivers[j].name, symbol, "xyz"[c], unit));
      columns.push_back(&field[j][c]);
    }
  }
  write_csv(o, header, columns);
}

/// Removes the snapshot files of an earlier run in `dir` that this run did not write: surface
/// and volume VTU files numbered from `surface_count` (`volume_count`) on, and a collection
/// file without snapshots.
void remove_stale_snapshots(const std::filesystem::path& dir, std::size_t surface_count,
                            std::size_t volume_count) {
  for (const auto& [prefix, count] :
       {std::pair<std::string, std::size_t>{"surface", surface_count}, {"volume", volume_count}}) {
    if (count == 0) std::filesystem::remove(dir / (prefix + ".pvd"));
    for (std::size_t i = count;; ++i) {
      if (!std::filesystem::remove(dir / fmt::format("{}_{:05d}.vtu", prefix, i))) break;
    }
  }
}

}  // namespace

void write_receivers_csv(std::ostream& o, const SoilResponse& response) {
  write_receiver_field(o, response, response.velocity_m_per_s, "v", "m_per_s");
}

nlohmann::json convergence_json(const ConvergedSuperposition& c, const std::vector<Receiver>& receivers,
                                const BandConvergenceOptions& o) {
  nlohmann::json sequence = nlohmann::json::array();
  for (const auto& step : c.sequence) {
    nlohmann::json ppv = nlohmann::json::object();
    for (std::size_t j = 0; j < receivers.size(); ++j) ppv[receivers[j].name] = step.ppv_m_per_s[j];
    sequence.push_back({{"band_limit_hz", step.band_limit_hz},
                        {"ppv_m_per_s", ppv},
                        {"largest_ppv_change", step.largest_ppv_change},
                        {"largest_ppv_change_receiver", step.largest_ppv_change_receiver},
                        {"largest_level_change_db", step.largest_level_change_db},
                        {"largest_level_change_at", step.largest_level_change_at},
                        {"wall_time_s", step.wall_time_s}});
  }
  return {{"band_limit_hz", c.band_limit_hz},
          {"converged", c.converged},
          {"unconverged_receivers", c.unconverged_receivers},
          {"ceiling_hz", c.ceiling_hz},
          {"rule",
           {{"ppv_tolerance", o.ppv_tolerance},
            {"level_tolerance_db", o.level_tolerance_db},
            {"raise_factor", o.raise_factor},
            {"bands_hz",
             {metrics::third_octave_band(o.first_band_number).nominal_label,
              metrics::third_octave_band(o.last_band_number).nominal_label}},
            {"band_method", metrics::to_string(o.band_method)},
            {"judged_energy_share", o.judged_energy_share}}},
          {"sequence", sequence}};
}

void write_halfspace_folder(const Case& c, const SoilResponse& r, const std::filesystem::path& dir) {
  StagedOutput out(dir);
  if (r.frf) {
    out.add("frf.csv", [&](std::ostream& o) { write_frf_csv(o, c.receivers, *r.frf); });
    if (r.frf->components) {
      out.add("frf_matrix.csv", [&](std::ostream& o) { write_frf_matrix_csv(o, c.receivers, *r.frf); });
    }
  }
  if (!r.velocity_m_per_s.empty())
    out.add("receivers.csv", [&](std::ostream& o) { write_receivers_csv(o, r); });
  if (r.converged) {
    out.add("convergence.json", [&](std::ostream& o) {
      o << convergence_json(*r.converged, c.receivers, r.convergence_rules).dump(2) << '\n';
    });
  }
  out.commit();
  std::vector<std::string> written;
  if (r.frf) written.emplace_back("frf.csv");
  if (r.frf && r.frf->components) written.emplace_back("frf_matrix.csv");
  if (!r.velocity_m_per_s.empty()) written.emplace_back("receivers.csv");
  if (r.converged) written.emplace_back("convergence.json");
  spdlog::info("wrote {} in {}", fmt::join(written, ", "), dir.string());
}

void write_fe_folder(const SoilResponse& r, std::size_t volume_snapshots, StagedOutput& out,
                     const std::filesystem::path& dir) {
  const soil::FeRunResult& result = *r.fe;
  out.add("receivers.csv", [&](std::ostream& o) { write_receivers_csv(o, r); });
  out.add("receivers_displacement.csv", [&](std::ostream& o) {
    write_receiver_field(o, r, result.displacement_m, "u", "m", &result.time_s);
  });
  out.add("receivers_acceleration.csv", [&](std::ostream& o) {
    write_receiver_field(o, r, result.acceleration_m_per_s2, "a", "m_per_s2", &result.time_s);
  });
  out.add("summary.json", [&](std::ostream& o) { o << r.fe_summary.dump(2) << "\n"; });
  if (!result.snapshots.empty()) {
    std::vector<double> times;
    std::vector<std::string> files;
    for (std::size_t i = 0; i < result.snapshots.size(); ++i) {
      files.push_back(fmt::format("surface_{:05d}.vtu", i));
      times.push_back(result.snapshots[i].time_s);
      out.add(files.back(),
              [&, i](std::ostream& o) { soil::write_surface_vtu(o, result.mesh_used, result.snapshots[i]); });
    }
    out.add("surface.pvd", [&](std::ostream& o) { soil::write_pvd(o, times, files); });
  }
  out.commit();
  remove_stale_snapshots(dir, result.snapshots.size(), volume_snapshots);
  spdlog::info(
      "FE soil: {} elements, {} nodes, dt {:.3g} s, {} steps in {:.1f} s; wrote receivers.csv, "
      "summary.json in {}",
      result.mesh.elements, result.mesh.nodes, result.time_step_s, result.steps, result.wall_s, dir.string());
}

}  // namespace railvib::pipeline
