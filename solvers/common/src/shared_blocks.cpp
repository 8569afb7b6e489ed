#include "railvib/common/shared_blocks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace railvib {

double SoilLayer::shear_modulus_pa() const { return youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio)); }

double SoilLayer::shear_wave_speed_m_per_s() const {
  return std::sqrt(shear_modulus_pa() / density_kg_per_m3);
}

double SoilLayer::compression_wave_speed_m_per_s() const {
  const double nu = poisson_ratio;
  return std::sqrt(youngs_modulus_pa * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * density_kg_per_m3));
}

std::vector<SoilLayer> read_soil_layers(CaseTable& root) {
  std::vector<SoilLayer> layers;
  auto soil = root.table("soil");
  if (!soil) return layers;
  auto entries = soil->tables("layers");
  if (entries.empty()) soil->error("layers", "is missing: [soil] needs at least one [[soil.layers]]");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    auto& t = entries[i];
    SoilLayer layer;
    const bool is_halfspace = i + 1 == entries.size();
    if (is_halfspace) {
      if (t.has("thickness_m")) {
        t.error("thickness_m",
                "is given for the last layer: the last layer is the halfspace and "
                "has no thickness");
      }
      t.skip("thickness_m");
    } else {
      layer.thickness_m = t.required_number("thickness_m", Bounds::positive());
    }
    layer.youngs_modulus_pa = t.required_number("youngs_modulus_pa", Bounds::positive());
    layer.poisson_ratio = t.required_number("poisson_ratio", {0.0, 0.5, true, false});
    layer.density_kg_per_m3 = t.required_number("density_kg_per_m3", Bounds::positive());
    layer.damping_ratio = t.number("damping_ratio", 0.0, {0.0, 0.5, true, false});
    t.reject_unknown_keys();
    layers.push_back(layer);
  }
  soil->reject_unknown_keys();
  return layers;
}

std::vector<Receiver> read_receivers(CaseTable& root) {
  std::vector<Receiver> receivers;
  for (auto& t : root.tables("receivers")) {
    Receiver r;
    r.name = t.required_string("name");
    const bool valid_name = !r.name.empty() && std::all_of(r.name.begin(), r.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!r.name.empty() && !valid_name) {
      t.error("name", fmt::format("= \"{}\": must contain only letters, digits and '_'", r.name));
    }
    for (const auto& other : receivers) {
      if (!r.name.empty() && other.name == r.name) {
        t.error("name", fmt::format("= \"{}\": must be unique among [[receivers]]", r.name));
      }
    }
    r.x_m = t.required_number("x_m", {});
    r.y_m = t.required_number("y_m", {});
    r.z_m = t.number("z_m", 0.0, {-std::numeric_limits<double>::infinity(), 0.0, true, true});
    t.reject_unknown_keys();
    receivers.push_back(r);
  }
  return receivers;
}

std::optional<HalfspaceBlock> read_halfspace_block(CaseTable& root) {
  auto t = root.table("halfspace");
  if (!t) return std::nullopt;
  HalfspaceBlock h;
  h.fmin_hz = t->required_number("fmin_hz", Bounds::non_negative());
  const auto fmax = t->required_number_or_word("fmax_hz", "auto", Bounds::positive());
  h.fmax_auto = !fmax.has_value();
  h.fmax_hz = fmax.value_or(0.0);
  h.fmax_ceiling_hz = t->number("fmax_ceiling_hz", h.fmax_ceiling_hz, Bounds::positive());
  if (!h.fmax_auto) t->reject_unused("fmax_ceiling_hz", "fmax_hz is a number");
  h.df_hz = t->required_number("df_hz", Bounds::positive());
  // Cross-checked only with valid values: a rejected fmax_hz or df_hz is replaced by 0.
  const bool fmax_valid = h.fmax_hz > 0.0;
  if (h.fmax_auto && h.fmax_ceiling_hz <= h.fmin_hz) {
    t->error("fmax_ceiling_hz", fmt::format("= {}: must be > fmin_hz = {}", h.fmax_ceiling_hz, h.fmin_hz));
  } else if (fmax_valid && h.fmax_hz <= h.fmin_hz) {
    t->error("fmax_hz", fmt::format("= {}: must be > fmin_hz = {}", h.fmax_hz, h.fmin_hz));
  } else if (fmax_valid && h.df_hz > 0.0 && (h.fmax_hz - h.fmin_hz) / h.df_hz > 1e6) {
    t->error("df_hz", fmt::format("= {}: gives more than 10^6 frequencies", h.df_hz));
  }
  h.load = t->required_choice("load", {"point", "circle", "rectangle"});
  if (h.load == "circle") {
    h.load_radius_m = t->required_number("load_radius_m", Bounds::positive());
  } else {
    t->reject_unused("load_radius_m", fmt::format("load = \"{}\"", h.load));
  }
  if (h.load == "rectangle") {
    h.load_length_m = t->required_number("load_length_m", Bounds::positive());
    h.load_width_m = t->required_number("load_width_m", Bounds::positive());
    h.load_angle_deg = t->number("load_angle_deg", 0.0, Bounds::closed(-360.0, 360.0));
  } else {
    for (const char* key : {"load_length_m", "load_width_m", "load_angle_deg"}) {
      t->reject_unused(key, fmt::format("load = \"{}\"", h.load));
    }
  }
  h.force_history = t->optional_string("force_history");
  h.sleeper_length_m = t->number("sleeper_length_m", h.sleeper_length_m, Bounds::positive());
  h.sleeper_width_m = t->number("sleeper_width_m", h.sleeper_width_m, Bounds::positive());
  t->reject_unknown_keys();
  return h;
}

}  // namespace railvib
