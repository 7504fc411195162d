// The one reader of a colour-patterned background's keys (model/scene/background.hpp), shared by
// every system config (docs/configs.md): a `background:` mapping with
//
//   distance, width, height, texel, min_patch, max_patch [m], patches, seed,
//   excluded_hue_deg, excluded_half_width_deg [deg]
//
// each optional (the caller's defaults). Zhao et al.'s flat scene.background_* keys of earlier
// configs are refused with the new key's name.
#pragma once

#include "model/config/yaml_config.hpp"
#include "model/scene/background.hpp"

namespace saccade::model::scene {

/// Reads the keys above from `node` over `defaults`. The settings' own checks run when the
/// Background is built (the caller names the node then).
/// @throws model::config::ConfigError naming file and key for a mistyped value.
[[nodiscard]] BackgroundSettings background_settings_from_yaml(const config::ConfigNode& node,
                                                               BackgroundSettings defaults = {});

}  // namespace saccade::model::scene
