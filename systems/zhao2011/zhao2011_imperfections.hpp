// world.imperfections for Zhao et al.'s head (model/imperfections/world_imperfections.hpp, the
// keys every system shares): the calibration error. The world (the four render blocks and the
// ground truth of the metrics) uses the TRUE head, the config's head with the error drawn from
// world.imperfections.calibration; the controller (vision, triangulation eq. (14), the
// weighted-centroid controller eq. (15)-(16)) uses
//   model: nominal      the config's head (the datasheet head of camera_head.yaml, or the file
//                       its `calibration:` names), or
//   model: chessboards  the head `saccade identify cameras`' pipeline finds on chessboard views
//                       rendered through the true head (identification/calibration/
//                       head_chessboard_calibration.hpp), applied to the config's head as a
//                       calibration file is: what a lab's controller would hold, or
//   model: report       the calibration of an `identify cameras` report (its `report:` file),
//                       the world a rig drawn from the report's parameter covariance
//                       (identification/calibration/calibration_covariance.hpp).
// The illumination (window, gradient) and the optics (lens PSF, OLPF) are read here with the
// other keys and applied where the cameras are built (scene_renderer, camera_render_settings).
// The command link, the partner link, auto exposure and white balance have no counterpart on
// this head (position-mode servos, one computer, fixed-exposure cameras): a Zhao config that
// turns one on is an error naming the key.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "model/config/yaml_config.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {

/// Reads world.imperfections into c.imperfections (after the camera: the readout's and the
/// latency's grids are the frame's) and sets c.world_head (the true head) and,
/// for model: chessboards, c.head (the calibrated one) and c.chessboard_calibration (for model:
/// report, c.head the report's and c.calibration_report). With the
/// section absent or all off, c.world_head is c.head's head and nothing else changes.
/// @throws model::config::ConfigError naming file and key (a value out of range, an
///         imperfection not modelled for this system, a calibration that fails).
void read_zhao2011_imperfections(const model::config::ConfigNode& root, Zhao2011Config& c);

}  // namespace saccade::systems::zhao2011

namespace saccade::systems::zhao2011 {

/// summary.json's `calibration` figures: per camera the controller's head against the true one
/// (focal length, principal point, k1, mount rotation and optical centre in H; for cameras
/// 2..I also the rotation and centre relative to camera 1, camera 1's frame), and for
/// model: chessboards the calibration's RMS and its reported sd of fx, cx, cy. Null when the
/// controller's head is the world's.
[[nodiscard]] nlohmann::json calibration_figures(const Zhao2011Config& c);

/// For model: chessboards, writes what `saccade identify cameras --out calibration.yaml --json
/// calibration_report.json` would write into `out` (both or neither); nothing otherwise.
void write_chessboard_calibration(const Zhao2011Config& c, const std::filesystem::path& out);

}  // namespace saccade::systems::zhao2011
