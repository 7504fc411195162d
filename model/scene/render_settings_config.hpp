// The `render:` section every config that renders shares (configs/zhao2011/*.yaml,
// configs/oike2007/*.yaml, and through them the `sim:` cameras of `saccade run`):
//
//   render:
//     quality: fast            # reference | fast (renderer.hpp RenderQuality; docs/renderer.md)
//     max_subsamples: 8        # reference mode: most sub-exposure instants per exposure
//     subsample_pixels: 1.0    # reference mode: largest image motion between them [px]
//     defocus: true
//     motion_blur: true
//     threads: 1               # one frame's rows split over this many threads (same image)
#pragma once

#include "model/config/yaml_config.hpp"
#include "model/scene/renderer.hpp"

namespace saccade::model::scene {

/// Reads the keys above from `render` into `settings`; a missing key keeps the value it has.
/// @throws config::ConfigError naming the file and key (e.g. `render.quality: unknown render
/// quality 'draft' (expected reference or fast)`).
void read_render_settings(const config::ConfigNode& render, RenderSettings& settings);

}  // namespace saccade::model::scene
