// A synthetic hand-eye dataset with a known answer: one camera at a known pose X_TC in the tilt
// frame of a pan-tilt platform (with a known tilt-axis offset), a chessboard fixed in the base
// frame, and views rendered at known encoder angles. It makes the round trip of
// `saccade identify hand-eye` testable by anyone (the truth is in this file's example).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "identification/calibration/chessboard.hpp"
#include "identification/calibration/opencv_camera_model.hpp"
#include "identification/calibration/pan_tilt_angles.hpp"
#include "identification/calibration/synthetic_chessboard.hpp"

namespace saccade::identification::calibration {

/// The truth of a synthetic hand-eye dataset (frames of hand_eye.hpp, base_offset = 0).
struct SyntheticHandEye {
  std::string name;
  Intrinsics intrinsics;
  cv::Size image_size;
  RigidTransform X_TC;                ///< camera in the tilt frame
  Eigen::Vector3d tilt_axis_offset;   ///< o = p_PT [m]
  RigidTransform X_WB;                ///< board in the base frame
  std::vector<PanTiltAngles> angles;  ///< one view per entry
};

/// The example: camera "cam", 640 x 480, fx = 420 px, fy = 421 px, (cx, cy) = (322, 238),
/// k1 = -0.05, k2 = 0.01; X_TC = [R(1.5 deg about (0.3, 1, 0.2)), (0.025, -0.035, 0.040) m];
/// tilt-axis offset (0, 0, 0.015) m; the 9x6 board (25 mm) centred 0.5 m in front of the
/// camera at home, turned 15 degrees about (1, 1, 0); 25 views on the grid pan in
/// {-0.3, -0.15, 0, 0.15, 0.3} x tilt in {-0.25, -0.125, 0, 0.125, 0.25} rad (the board stays whole in view).
SyntheticHandEye example_hand_eye_setup();

/// X_CB at `angles`: X_TC^-1 X_PT(tilt)^-1 X_WP(pan)^-1 X_WB.
RigidTransform hand_eye_camera_from_board(const SyntheticHandEye& setup, PanTiltAngles angles);

/// Renders every view (render_chessboard through the setup's camera).
std::vector<cv::Mat> render_hand_eye_views(const ChessboardSpec& board, const SyntheticHandEye& setup,
                                           const ChessboardRenderOptions& options = {});

/// Writes a dataset: DIR/<name>/view_NN.png, DIR/angles.csv (file, pan_rad, tilt_rad; 17
/// significant digits) and DIR/calibration.yaml (the setup's intrinsics as the prior
/// calibration). @throws std::runtime_error naming a file that cannot be written
void write_hand_eye_dataset(const std::filesystem::path& dir, const ChessboardSpec& board,
                            const SyntheticHandEye& setup);

}  // namespace saccade::identification::calibration
