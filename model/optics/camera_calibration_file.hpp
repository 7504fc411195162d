// The camera calibration file: what `saccade identify cameras` and `saccade identify hand-eye`
// write and what the head configs (camera_head_config.hpp, the Oike system) load with
// `calibration: path/to/calib.yaml`. It lives in model/ so that both identification/ (writer)
// and the system configs (reader) use one definition. Layout (SI units, pixels for intrinsics;
// every key not listed is an error naming the key and the file):
//
//   cameras:
//     - name: left
//       image_size: [640, 480]                     # width, height (px)
//       K: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]   # px, no skew
//       distortion: [k1, k2, p1, p2, k3]           # OpenCV order
//   extrinsics:                                    # from the first camera to every other one
//     - from: left
//       to: right
//       R: [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]]
//       t: [tx, ty, tz]                            # m; p_to = R p_from + t
//       baseline_m: 0.12                           # |t|, checked
//   rms_px: 0.21                                   # optional, informational
//   board: {inner_corners: [9, 6], square_m: 0.025}   # optional, informational
//   hand_eye:                                      # optional (saccade identify hand-eye)
//     tilt_axis_offset_m: [0, 0, z]                # optional: estimated p_PT (camera_head.hpp)
//     cameras:
//       - name: left
//         R_TC: [[...], [...], [...]]              # camera orientation in the tilt frame T
//         t_TC_m: [x, y, z]                        # optical centre in T (m): p_T = R_TC p_C + t_TC
//         rms_px: 0.2                              # optional, informational
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/config/yaml_config.hpp"
#include "model/optics/camera_intrinsics.hpp"

namespace saccade::model::optics {

/// One calibrated camera; intrinsics.width()/height() are the calibrated image size.
struct CalibrationFileCamera {
  std::string name;
  CameraIntrinsics intrinsics;
};

/// Relative pose "from camera `from` to camera `to`": p_to = X_to_from * p_from (OpenCV
/// stereoCalibrate's R, T). |t| is the baseline.
struct CalibrationFileExtrinsic {
  std::string from;
  std::string to;
  Eigen::Isometry3d X_to_from = Eigen::Isometry3d::Identity();
};

/// The calibration target, for the record.
struct CalibrationFileBoard {
  int cols = 0;
  int rows = 0;
  double square_m = 0.0;
};

/// One camera's hand-eye result: its pose X_TC in the tilt frame T of its pan-tilt platform.
struct HandEyeFileCamera {
  std::string name;
  Eigen::Isometry3d X_TC = Eigen::Isometry3d::Identity();
  std::optional<double> rms_px;
};

/// The hand-eye section.
struct HandEyeFileSection {
  std::optional<Eigen::Vector3d> tilt_axis_offset;  ///< p_PT [m] when it was estimated
  std::vector<HandEyeFileCamera> cameras;
  /// The entry of camera `name`, or nullptr.
  [[nodiscard]] const HandEyeFileCamera* find(const std::string& name) const;
};

/// A whole calibration file.
struct CameraCalibrationFile {
  std::vector<CalibrationFileCamera> cameras;        ///< cameras[0] is the extrinsics' reference
  std::vector<CalibrationFileExtrinsic> extrinsics;  ///< from cameras[0] to the others
  std::optional<double> rms_px;
  std::optional<CalibrationFileBoard> board;
  std::optional<HandEyeFileSection> hand_eye;

  /// The camera named `name`, or nullptr.
  [[nodiscard]] const CalibrationFileCamera* find(const std::string& name) const;
  /// Pose of camera `to` relative to camera `from` (p_to = X p_from) from the extrinsics:
  /// identity when from == to, an extrinsic (from, to) as written, (to, from) inverted, or
  /// both through cameras[0]. Empty when the extrinsics do not link the two.
  [[nodiscard]] std::optional<Eigen::Isometry3d> relative_pose(const std::string& to,
                                                                const std::string& from) const;
};

/// The YAML text of `file` (numbers with 17 significant digits: exact round trip). The hand-eye
/// section is written when present.
/// @throws std::runtime_error if the emitter fails
[[nodiscard]] std::string camera_calibration_yaml(const CameraCalibrationFile& file);

/// Reads a calibration from the root of a document (strict: the caller's check_all_used()
/// reports unknown keys). Checks: names non-empty and unique; image_size two positive
/// integers; K with fx, fy > 0, no skew, last row (0, 0, 1); five distortion coefficients;
/// R a rotation (R^T R = I and det R = 1 within 1e-6); `from`/`to` and hand-eye names are
/// cameras of `cameras`; baseline_m = |t| within 1e-6 m.
/// @throws config::ConfigError "<file>: key '<key>' <problem>"
[[nodiscard]] CameraCalibrationFile parse_camera_calibration(const config::ConfigNode& root);

/// Loads a calibration file with the strict reader (unknown keys are errors).
/// @throws config::ConfigError naming the file (missing, malformed YAML) and the key
[[nodiscard]] CameraCalibrationFile load_camera_calibration_file(const std::string& path);

}  // namespace saccade::model::optics
