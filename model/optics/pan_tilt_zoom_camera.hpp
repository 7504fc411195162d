// One camera of a pan-tilt unit with a zoom lens, as a consumer of its images sees it: camera
// `camera_number` of `unit` (the camera model and pan-tilt kinematics of this folder, nominal or
// calibrated), whose intrinsics hold at `reference_focal_length`; a zoom rescales them
// (CameraIntrinsics::try_scaled_focal_length) and the angles move it (CameraHead::X_WC). The
// Oike tracker, its ground truth and its linearised measurement take each FV-PTZ camera's view
// at a frame's focal length and angles from here.
#pragma once

#include <memory>
#include <optional>

#include "model/optics/camera_head.hpp"
#include "model/optics/epipolar_geometry.hpp"

namespace saccade::model::optics {

struct PanTiltZoomCamera {
  std::shared_ptr<const CameraHead> unit;
  int camera_number = 1;
  double reference_focal_length = 0.0;  ///< [m], > 0
  [[nodiscard]] const CameraIntrinsics& intrinsics() const { return unit->camera(camera_number).intrinsics; }
  /// The view at focal length f [m] and pan/tilt angles [rad]: intrinsics scaled by
  /// f / reference_focal_length, pose unit->X_WC(camera_number, pan, tilt). Empty if f does not
  /// give valid intrinsics (not finite, <= 0). No exceptions.
  [[nodiscard]] std::optional<CameraView> view(double focal_length, double pan, double tilt) const noexcept;
};

}  // namespace saccade::model::optics
