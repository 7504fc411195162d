// The lab's calibration of a multi-camera head, done on rendered images: chessboard views
// rendered through the head's TRUE cameras (synthetic_chessboard.hpp), corners detected by the
// detector of `saccade identify cameras` (corner_detection.hpp) and calibrated by its bundle
// adjustment (calibrate_from_corners), then applied to the NOMINAL head by the rule a head
// config's `calibration:` file follows (model/optics/head_calibration.hpp). This is how
// world.imperfections.calibration.model: chessboards gives the controller the head a lab
// would have (docs/imperfections.md, "Zhao et al. with a calibrated head").
//
// What such a calibration can and cannot find: every camera's intrinsics and distortion, and
// every camera's pose relative to camera 1; not camera 1's pose on the platform (the board's
// pose absorbs it), which keeps its nominal mount, as it does for a hand-made calibration file.
#pragma once

#include <string>
#include <vector>

#include "identification/calibration/calibrate_cameras.hpp"
#include "identification/calibration/chessboard.hpp"
#include "identification/calibration/opencv_camera_model.hpp"
#include "model/optics/camera_head.hpp"

namespace saccade::identification::calibration {

/// The board and the board poses of a head calibration session.
struct HeadChessboardSession {
  ChessboardSpec board;
  std::vector<RigidTransform> first_from_board;  ///< X_C1B: the board in the TRUE camera 1's frame
};

/// The session used for Zhao et al.'s head (23 mm 2x2 array, f = 3.5-12 mm on 512 x 512 px):
/// a 9x6 board of 12 mm squares, 18 views at 0.38-0.58 m in front of the array's centre (the
/// 12 mm cameras see the whole board only there) and 16 views at 0.22-0.30 m spread over the
/// 3.5 and 6 mm cameras' fields (their corners reach the image borders, which pins down the
/// distortion), tilts up to 40 degrees, rolls of 0-200 degrees. Poses are given relative to the
/// array centre `centre_in_first` (camera 1's frame).
[[nodiscard]] HeadChessboardSession zhao2011_chessboard_session(const Eigen::Vector3d& centre_in_first);

/// Renders the session through the true head at pan = tilt = 0 (camera k's image of the board
/// at X_CkB = X_CkC1 X_C1B), detects the corners, calibrates (options as `saccade identify
/// cameras`). Cameras are named `names` (head order). Nothing is written.
/// @throws std::runtime_error as calibrate_from_corners (a camera with too few views, or one
///         sharing none with the others)
[[nodiscard]] CalibrationResult calibrate_head_on_chessboards(const model::optics::CameraHead& truth,
                                                             const std::vector<std::string>& names,
                                                             const HeadChessboardSession& session,
                                                             const CalibrationOptions& options = {});

/// `nominal` with the calibration `result` applied (model/optics/head_calibration.hpp): each
/// camera's intrinsics and distortion, and cameras 2..I placed by their calibrated poses
/// relative to camera 1, which keeps its nominal mount.
[[nodiscard]] model::optics::CameraHead calibrated_head(const model::optics::CameraHead& nominal,
                                                        const std::vector<std::string>& names,
                                                        const CalibrationResult& result);
/// The same with a rig (a report's calibration or a draw about it, calibration_covariance.hpp);
/// `source` names it in errors.
/// @throws std::runtime_error naming `source` and the camera (a head camera not in the rig, a
///         calibration at another image size)
[[nodiscard]] model::optics::CameraHead calibrated_head(const model::optics::CameraHead& nominal,
                                                        const std::vector<std::string>& names,
                                                        const RigCalibration& rig, const std::string& source);

}  // namespace saccade::identification::calibration
