// `railvib receptance [CASE] --out FILE`: the track's vertical receptance (rail displacement per
// unit force) over a frequency grid, above a sleeper or at mid-span.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "commands.hpp"
#include "commands/verb_table.hpp"
#include "railvib/common/csv.hpp"
#include "railvib/common/errors.hpp"
#include "railvib/pipeline/case.hpp"
#include "railvib/vehicle_track/receptance.hpp"

namespace railvib::app {

namespace vt = railvib::vehicle_track;

namespace {

void check_frequency_grid(double fmin, double fmax, double df) {
  if (!(fmin >= 0.0) || !std::isfinite(fmin))
    throw InvalidInput(fmt::format("--fmin = {}: must be >= 0 Hz", fmin));
  if (!(df > 0.0) || !std::isfinite(df)) throw InvalidInput(fmt::format("--df = {}: must be > 0 Hz", df));
  if (!(fmax > fmin) || !std::isfinite(fmax)) {
    throw InvalidInput(fmt::format("--fmax = {}: must be > fmin = {} Hz", fmax, fmin));
  }
  if ((fmax - fmin) / df > 1e6)
    throw InvalidInput(fmt::format("--df = {}: gives more than 10^6 frequencies", df));
}

}  // namespace

int run_receptance(const ReceptanceArgs& args) {
  const pipeline::Case case_data = pipeline::read_case(args.case_file, case_blocks_of("receptance"));
  const vt::TrackCase& c = case_data.track;
  vt::ReceptanceOptions r = c.receptance;
  if (args.position) {
    if (*args.position == "midspan") {
      r.position = vt::ReceptancePosition::midspan;
    } else if (*args.position == "sleeper") {
      r.position = vt::ReceptancePosition::sleeper;
    } else {
      throw InvalidInput(
          fmt::format("--position = \"{}\": must be \"midspan\" or \"sleeper\"", *args.position));
    }
  }
  r.fmin_hz = args.fmin_hz.value_or(r.fmin_hz);
  r.fmax_hz = args.fmax_hz.value_or(r.fmax_hz);
  r.df_hz = args.df_hz.value_or(r.df_hz);
  check_frequency_grid(r.fmin_hz, r.fmax_hz, r.df_hz);
  const auto samples = vt::track_receptance(c.track, r.position, r.fmin_hz, r.fmax_hz, r.df_hz);
  std::vector<double> f, re, im;
  for (const auto& s : samples) {
    f.push_back(s.frequency_hz);
    re.push_back(s.receptance_m_per_n.real());
    im.push_back(s.receptance_m_per_n.imag());
  }
  write_file_atomically(args.out_file, [&](std::ostream& o) {
    write_csv(o, {"frequency_hz", "receptance_re_m_per_n", "receptance_im_m_per_n"}, {&f, &re, &im});
  });
  spdlog::info("receptance at {} ({} frequencies, {} to {} Hz) written to {}", vt::to_string(r.position),
               samples.size(), r.fmin_hz, r.fmax_hz, args.out_file);
  return 0;
}

VerbAction define_receptance(CLI::App& command) {
  auto args = std::make_shared<ReceptanceArgs>();
  command.add_option("CASE", args->case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  command.add_option("--fmin", args->fmin_hz, "Lowest frequency [Hz] (default: case)");
  command.add_option("--fmax", args->fmax_hz, "Highest frequency [Hz] (default: case)");
  command.add_option("--df", args->df_hz, "Frequency step [Hz] (default: case)");
  command.add_option("--position", args->position, "midspan | sleeper (default: case)");
  command.add_option("--out", args->out_file, "Output CSV file")->required();
  return [args] { return run_receptance(*args); };
}

}  // namespace railvib::app
