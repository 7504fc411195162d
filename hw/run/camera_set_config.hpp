// The `cameras:` and `camera_set:` keys that every camera-driven `saccade run` kind reads:
//
//   cameras:                              exactly the names the system needs, each once
//     - {name: cam1, uri: "aravis:..."}   any hw/camera/camera_uri.hpp URI (or sim:NAME)
//   camera_set:                           optional (hw/camera/camera_set_device.hpp)
//     policy: reuse_last | fail           a camera with no new frame this cycle
//     max_stale_cycles: 0                 reuse_last: consecutive reuses allowed (0: any)
//     first_frame_timeout_s: 2.0          activation waits this long for one complete set
//     align_s: 0.015                      wall clock: the loop reads this long after the
//                                         cameras' frames are stamped, in [0, loop period)
//                                         (hw/run/frame_alignment.hpp; absent: the loop
//                                         starts when it is ready, on no frame's phase)
//
// Everything is checked when the config is read, before any device is opened.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "hw/camera/camera_set_device.hpp"
#include "model/config/yaml_config.hpp"

namespace saccade::hw {

struct CameraSetConfig {
  std::vector<camera::CameraSpec> cameras;  ///< in the config's order
  camera::CameraSetOptions options;
  /// camera_set.align_s [s]: the loop's reads this long after the frames' stamps (wall clock).
  std::optional<double> align_s;

  /// Whether any camera is a `sim:` camera (needs a simulated world).
  [[nodiscard]] bool any_simulated() const;
};

/// Reads `cameras:` (which must name each of `names` exactly once and nothing else; `why`
/// ends the error, e.g. "Zhao et al.'s four heads") and the optional `camera_set:` of `root`,
/// whose align_s must lie in [0, loop_period) (s).
/// @throws model::config::ConfigError naming file and key (a malformed URI names the camera).
CameraSetConfig read_camera_set_config(const model::config::ConfigNode& root, const std::vector<std::string>& names,
                                       const std::string& why, double loop_period);

/// summary.json's `cameras`: name -> URI.
[[nodiscard]] nlohmann::json camera_uri_figures(const CameraSetConfig& config);
/// summary.json's `camera_set`: reads, reads with a stale frame, the worst skew [s], and the
/// frame alignment: `align_s` (the config's, or null) and `aligned` (whether the loop started
/// on the frames: align_s set and the wall clock).
[[nodiscard]] nlohmann::json camera_set_figures(const camera::FrameSet& set, std::optional<double> align_s, bool aligned);
/// summary.json's `rendering`, for a set of `sim:` cameras (null if any camera is real): frames
/// rendered, the render threads' CPU time [s], CPU seconds per frame, the frames the cameras are
/// due per second, and `cores_for_every_frame` = CPU per frame x frames due per second, the cores
/// the rendering alone needs so that no frame is late (issue 12 item 5).
[[nodiscard]] nlohmann::json sim_render_figures(const camera::CameraSetDevice& cameras);

}  // namespace saccade::hw
