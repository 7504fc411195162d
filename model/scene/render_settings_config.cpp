// Reading of the shared `render:` section; see render_settings_config.hpp.
#include "model/scene/render_settings_config.hpp"

#include <stdexcept>
#include <string>

namespace saccade::model::scene {

void read_render_settings(const config::ConfigNode& render, RenderSettings& settings) {
  if (const auto quality = render.get_optional<std::string>("quality")) {
    try {
      settings.quality = render_quality_from_string(*quality);
    } catch (const std::invalid_argument& e) {
      render.fail("quality", e.what());
    }
  }
  settings.max_subsamples = render.get_or("max_subsamples", settings.max_subsamples);
  if (settings.max_subsamples < 1) render.fail("max_subsamples", "must be >= 1");
  settings.subsample_pixels = render.get_or("subsample_pixels", settings.subsample_pixels);
  if (!(settings.subsample_pixels > 0.0)) render.fail("subsample_pixels", "must be > 0");
  settings.defocus = render.get_or("defocus", settings.defocus);
  settings.motion_blur = render.get_or("motion_blur", settings.motion_blur);
  settings.threads = render.get_or("threads", settings.threads);
  if (settings.threads < 1 || settings.threads > 64) render.fail("threads", "must be in 1..64");
}

}  // namespace saccade::model::scene
