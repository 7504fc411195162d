// YAML configuration of a multi-camera head: sensor, lenses, camera positions,
// optional calibrated intrinsics and distortion, the pan-tilt mount's pan-axis position and offsets, the object width of
// eq. (5) and which switching points are in force. configs/zhao2011/camera_head.yaml is the
// Zhao et al. head. Schema (SI units; every key not listed is an error):
//
//   sensor: {width_px: 512, height_px: 512, pixel_pitch: 10.0e-6}   # pitch in m
//   pinhole_distance: focal_length        # or image_distance (fx = distance / pitch)
//   object_width_m: 0.007                 # L of eq. (5)
//   switching_points: computed            # or a list [z12, z23, ...] in m
//   array_pitch_m: 0.023                  # optional; default positions of a 2x2 head
//   mount: {base_offset_m: [x, y, z],     # optional, default 0: pan-axis origin in W
//           tilt_axis_offset_m: [x, y, z], head_offset_m: [x, y, z]}   # optional, default 0
//   calibration: calib.yaml               # optional: a calibration file (camera_calibration_file.hpp),
//                                         # relative to this file; replaces every camera's
//                                         # intrinsics, distortion and pose (head_calibration.hpp)
//   cameras:                              # numbered 1..I in order
//     - number: 1
//       name: "1"                         # optional, default the number: the name in the calibration
//       focal_length_m: 0.0035
//       f_number: 6
//       focus_distance_m: 0.165
//       position_m: [x, y, z]             # optional for 4 cameras (from array_pitch_m)
//       intrinsics: {fx: .., fy: .., cx: .., cy: ..}   # optional, calibrated, in px
//       distortion: [k1, k2, p1, p2, k3]  # optional, OpenCV order
// `intrinsics`/`distortion` and `calibration` exclude each other. With a calibration, camera 1
// keeps its nominal position (or its hand-eye pose) and cameras 2..I are placed by the
// calibrated relative poses; a hand-eye tilt-axis offset replaces mount.tilt_axis_offset_m.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/config/yaml_config.hpp"
#include "model/optics/camera_head.hpp"
#include "model/optics/measurement_error_model.hpp"
#include "model/optics/switching_points.hpp"

namespace saccade::model::optics {

/// A loaded head configuration.
struct CameraHeadConfig {
  CameraHead head;
  double pixel_pitch;      ///< delta [m]
  int pixels_across;       ///< N = sensor width [px]
  double object_width;     ///< L [m]
  SwitchingPointChoice switching_points;
  std::vector<std::string> camera_names;  ///< element k: camera k+1's name
  std::optional<std::string> calibration_file;  ///< resolved path, when one was applied

  /// The eq. (3)-(6) model of this head.
  [[nodiscard]] MeasurementErrorModel error_model() const;
};

/// Parses a head configuration node (a whole file or a `camera_head:` mapping inside a
/// system config). Unknown keys are reported by the owning document's check_all_used().
/// @throws config::ConfigError "<file>: key '<path>' <problem>" for a missing, mistyped or
///         out-of-range key; for a bad calibration file "<file>: key 'calibration' <calibration
///         file>: ..." naming the camera (not in the file, other image size) or the bad key
[[nodiscard]] CameraHeadConfig parse_camera_head_config(const config::ConfigNode& root);

/// Loads and parses a head configuration file.
/// @throws std::runtime_error naming the file if it cannot be read or parsed, and as
///         parse_camera_head_config
[[nodiscard]] CameraHeadConfig load_camera_head_config(const std::string& path);

}  // namespace saccade::model::optics
