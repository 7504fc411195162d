// Reads a background: mapping; see background_config.hpp.
#include "model/scene/background_config.hpp"

namespace saccade::model::scene {

BackgroundSettings background_settings_from_yaml(const config::ConfigNode& node, BackgroundSettings b) {
  b.distance = node.get_or("distance", b.distance);
  b.width = node.get_or("width", b.width);
  b.height = node.get_or("height", b.height);
  b.texel = node.get_or("texel", b.texel);
  b.min_patch = node.get_or("min_patch", b.min_patch);
  b.max_patch = node.get_or("max_patch", b.max_patch);
  b.patches = node.get_or("patches", b.patches);
  b.excluded_hue_deg = node.get_or("excluded_hue_deg", b.excluded_hue_deg);
  b.excluded_half_width_deg = node.get_or("excluded_half_width_deg", b.excluded_half_width_deg);
  b.seed = node.get_or<std::uint64_t>("seed", b.seed);
  return b;
}

}  // namespace saccade::model::scene
