// `railvib check [CASE] [--template]`: reads and checks every block of a case and prints what
// follows from it (the vehicle's modes and loads, the track's stiffness, the soil's wave speeds).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/vehicle_track/contact.hpp"
#include "railvib/vehicle_track/receptance.hpp"
#include "railvib/vehicle_track/vehicle.hpp"

namespace railvib::app {

namespace vt = railvib::vehicle_track;

namespace {

void print_derived(const vt::TrackCase& c, const std::vector<SoilLayer>& layers,
                   const std::vector<Receiver>& receivers) {
  const auto loads = vt::static_wheel_loads_n(c.vehicle);
  const auto modes = vt::vehicle_modes_hz(c.vehicle);
  const double ei = c.track.rail_youngs_modulus_pa * c.track.rail_second_moment_m4;
  const double d = c.track.sleeper_spacing_m;
  const double pinned_pinned_hz = c.track.pinned_pinned_rad_per_s() / (2 * std::numbers::pi);
  const double kp = c.track.railpad_stiffness_n_per_m, kb = c.track.ballast_stiffness_n_per_m;
  const double foundation = kp * kb / (kp + kb) / d;  // Winkler modulus [N/m²]
  const double beta = std::pow(foundation / (4.0 * ei), 0.25);
  std::array<double, 2> k_h{};
  for (int w = 0; w < 2; ++w) k_h[w] = vt::WheelRailContact(c.contact, loads[w]).linear_stiffness_n_per_m();
  const auto contact_modes = vt::vehicle_modes_on_contact_springs_hz(c.vehicle, k_h);
  std::printf("case: %s\n", c.title.c_str());
  std::printf("vehicle (one rail of the symmetric model)\n");
  std::printf("  static wheel load            front %.1f N, rear %.1f N\n", loads[0], loads[1]);
  std::printf("  linearised contact k_H       front %.4g N/m, rear %.4g N/m\n", k_h[0], k_h[1]);
  std::printf("  modes, wheels held           %s Hz (bounce, bogie bounce, pitch)\n",
              fmt::format("{:.3f}", fmt::join(modes, ", ")).c_str());
  std::printf("  modes, wheels on k_H         %s Hz\n",
              fmt::format("{:.2f}", fmt::join(contact_modes, ", ")).c_str());
  if (c.vehicle.speed_m_per_s > 0.0 && c.defect.kind != vt::DefectKind::none) {
    const double t1 = (c.defect.x_m - c.vehicle.front_axle_start_x_m) / c.vehicle.speed_m_per_s;
    std::printf("  wheels on the defect         front %.4f s, rear %.4f s\n", t1,
                t1 + c.vehicle.wheelbase_m / c.vehicle.speed_m_per_s);
  }
  std::printf("track\n");
  std::printf("  rail                         x = %.3f m to %.3f m, %d elements, %d DOFs\n",
              c.track.sleeper_x_m(0), c.track.sleeper_x_m(c.track.sleeper_count - 1),
              (c.track.sleeper_count - 1) * c.track.elements_per_span,
              2 * ((c.track.sleeper_count - 1) * c.track.elements_per_span + 1) + c.track.sleeper_count);
  std::printf("  static stiffness             %.4g N/m above a sleeper, %.4g N/m at mid-span\n",
              vt::static_track_stiffness_n_per_m(c.track, vt::ReceptancePosition::sleeper),
              vt::static_track_stiffness_n_per_m(c.track, vt::ReceptancePosition::midspan));
  std::printf("  pinned-pinned frequency      %.1f Hz\n", pinned_pinned_hz);
  std::printf("  Winkler beta, 1/beta         %.4f 1/m, %.3f m\n", beta, 1.0 / beta);
  if (c.vehicle.speed_m_per_s > 0.0) {
    std::printf("  sleeper-passing frequency    %.2f Hz\n", c.vehicle.speed_m_per_s / d);
  }
  for (std::size_t i = 0; i < layers.size(); ++i) {
    std::printf("soil layer %zu                   %s: c_P %.1f m/s, c_S %.1f m/s\n", i,
                std::isfinite(layers[i].thickness_m) ? fmt::format("{} m", layers[i].thickness_m).c_str()
                                                     : "halfspace",
                layers[i].compression_wave_speed_m_per_s(), layers[i].shear_wave_speed_m_per_s());
  }
  for (const auto& r : receivers) {
    std::printf("receiver %-8s              (%.2f, %.2f, %.2f) m\n", r.name.c_str(), r.x_m, r.y_m, r.z_m);
  }
}

}  // namespace

int run_check(const CheckArgs& args) {
  if (args.print_template) {
    if (!args.case_file.empty()) {
      throw InvalidInput(fmt::format("check --template takes no CASE (got \"{}\")", args.case_file));
    }
    std::fputs(pipeline::default_case_text(), stdout);
    return 0;
  }
  const pipeline::Case c = pipeline::read_case(args.case_file, case_blocks_of("check"));
  print_derived(c.track, c.layers, c.receivers);
  std::printf("%s: valid\n", c.source.c_str());
  return 0;
}

VerbAction define_check(CLI::App& command) {
  auto args = std::make_shared<CheckArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  command.add_flag("--template", args->print_template, "Print a commented template of a case file and exit");
  return [args] { return run_check(*args); };
}

}  // namespace railvib::app
