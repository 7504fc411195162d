// The figures of one Zhao et al. run, computed from its log against the ground truth the
// simulation knows (the target trajectory): camera-selection correctness, 3-D position error,
// centroid error of the selected camera, tracking losses and view losses.
//
// Timing convention: the row recorded at t_k holds the vision result of the frame exposed over
// [t_k - T - e, t_k - T] (one frame of latency). Its centroids are the exposure's mean, so the
// truth it is compared with is the target at mid-exposure, t_k - T - e/2, expressed in the head
// frame at the latched frame angles.
#pragma once

#include <vector>

#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {

/// Time after a change of the selected camera excluded from centroid_error_rms_px_steady [s].
inline constexpr double kSwitchSettle_s = 0.04;

struct Zhao2011Metrics {
  int frames = 0;                        ///< frames after acquisition
  int tracked_frames = 0;                ///< frames with a triangulated position
  double well_focused_correct_fraction = 0.0;  ///< selected camera == eq. (7) on the true depth (halted frames count as wrong)
  double position_error_rms_m = 0.0;     ///< |p_stereo - p_true| over tracked frames
  double position_error_max_m = 0.0;
  double centroid_error_rms_px = 0.0;    ///< selected camera's centroid from the image centre
  double centroid_error_max_px = 0.0;
  /// The same outside the kSwitchSettle_s after each change of the selected camera (when the
  /// weights of eq. (16) hand the aim from one camera to the next; NaN if no frame is left).
  double centroid_error_rms_px_steady = 0.0;
  int tracking_losses = 0;               ///< tracking -> halted transitions (eq. (13))
  int selected_view_lost_frames = 0;     ///< selected camera has M0 = 0 (object out of its view)
  int selected_border_frames = 0;        ///< selected camera has n_b > 0 (object touches its border)
  std::vector<double> true_depth;        ///< per row [m] (NaN before the first frame)
  std::vector<int> true_camera;          ///< per row, eq. (7) on the true depth
  std::vector<int> selected_camera;      ///< per row: stereo.camera, else the last one selected
  std::vector<Eigen::Vector3d> true_head;  ///< per row, truth in H at the frame angles [m]
};

/// Centroid errors are measured from image_centre() of the selected camera.
[[nodiscard]] Zhao2011Metrics compute_metrics(const Zhao2011Config& config, const Zhao2011Run& run);

/// The controller's image target of camera `number` (principal point or the configured pixel).
[[nodiscard]] Eigen::Vector2d image_centre(const Zhao2011Config& config, int number);

}  // namespace saccade::systems::zhao2011
