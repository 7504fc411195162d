// A zoomed, panned and tilted camera's view; see pan_tilt_zoom_camera.hpp.
#include "model/optics/pan_tilt_zoom_camera.hpp"

namespace saccade::model::optics {

std::optional<CameraView> PanTiltZoomCamera::view(double focal_length, double pan, double tilt) const noexcept {
  const CameraIntrinsics& reference = intrinsics();
  auto zoomed = reference.try_scaled_focal_length(focal_length / reference_focal_length);
  if (!zoomed) return std::nullopt;
  return CameraView{*zoomed, unit->X_WC(camera_number, pan, tilt)};
}

}  // namespace saccade::model::optics
