// Oike et al.'s binocular K-means tracking with the relaxed epipolar constraint (Sec. 3-4, Fig. 6)
// as one sampled block: both cameras' trackers step on the same frame pair, the relative
// reliability (eq. 13) picks the constrained camera and the weight, the epipolar line of the
// reference camera's target centre shifts the constrained camera's centre (eq. 11-12) within the
// same frame, and the two visual lines are triangulated for the stereo distance that drives zoom
// and focus (Sec. 5). See docs/kmeans-tracker.md ("State as a block's discrete state").
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "estimation/kmeans/kmeans_state.hpp"
#include "estimation/kmeans/kmeans_tracker.hpp"
#include "estimation/kmeans/relative_reliability.hpp"
#include "estimation/kmeans/relaxed_epipolar_constraint.hpp"
#include "model/block.hpp"
#include "model/config/yaml_config.hpp"
#include "model/optics/camera_head.hpp"
#include "model/optics/epipolar_geometry.hpp"
#include "model/optics/pan_tilt_zoom_camera.hpp"

namespace saccade::estimation::kmeans {

/// How one camera's tracker is initialised on the first frame.
struct TrackerInitialisation {
  enum class Mode { kPoints, kBox };
  Mode mode = Mode::kBox;
  std::vector<Eigen::Vector2d> target_points;  ///< kPoints: pixels on the target's colours
  Eigen::Vector2d background_point = Eigen::Vector2d::Zero();  ///< kPoints: one background pixel
  cv::Rect box;                                ///< kBox: bounding box in the first frame
  int box_target_centres = 3;                  ///< kBox: n
};

/// One FV-PTZ camera of the pair: the general pan-tilt-zoom camera of model/optics, the same
/// camera model and kinematics the renderer and the ground truth use (the tracker's name for it).
using StereoCameraGeometry = model::optics::PanTiltZoomCamera;

struct StereoTrackerParams {
  KMeansTrackerParams tracker;  ///< both cameras
  CouplingMethod method = CouplingMethod::kRelativeReliability;
  double max_line_angle = kDefaultMaxEpipolarLineAngle;  ///< rad
  std::array<StereoCameraGeometry, 2> cameras;           ///< [left, right]; base frame = W
  std::array<TrackerInitialisation, 2> initialisation;   ///< [left, right]
  double period = 1.0 / 30.0;                            ///< frame period [s]
  double offset = 0.0;                                   ///< first frame instant [s]
  /// The two computers of Oike et al. (Sec. 2; world.imperfections.partner_link): each camera's
  /// tracker uses the partner's observation (target centre, reliability, angles, focal length)
  /// of `partner_delay_frames` frames ago. 0: both trackers share the same frame's data (one
  /// block, one instant).
  int partner_delay_frames = 0;
};

/// What one camera's computer sends its partner after a frame: its (final) target centre, its
/// reliability and the unit's pose and zoom at the exposure.
struct PartnerObservation {
  bool valid = false;  ///< false before the first frame has arrived
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d angles = Eigen::Vector2d::Zero();
  double focal_length = 0.0;
  double reliability = 0.0;
  static constexpr int kPackedSize = 7;
};

/// Reads a KMeansTrackerParams mapping (non_target_centres, mass_percent, colour_weights [3],
/// position_scale, min_target_pixels, min_semi_axis_px, box_kmeans_iterations,
/// contour_sample_spacing_px, max_non_target_centres, interior_sectors, interior_min_pixels,
/// interior_min_reliability; all optional, defaults those of KMeansTrackerParams).
/// @throws model::config::ConfigError naming file and key.
[[nodiscard]] KMeansTrackerParams kmeans_tracker_params_from_yaml(const model::config::ConfigNode& node);

/// Equivalent diameter of the search ellipse's target, 4 det(Sigma)^(1/4) [px]: the diameter of
/// a uniform disc with the same pixel covariance (a disc of radius r has Sigma = r^2/4 I).
[[nodiscard]] double target_image_size(const KMeansTrackerState& state) noexcept;

/// Result of one stereo frame.
struct StereoFrameResult {
  std::array<KMeansTrackerState, 2> states;   ///< after the step and the shift
  std::array<TrackStatus, 2> status{TrackStatus::kOk, TrackStatus::kOk};
  CouplingDecision decision;
  EpipolarShift shift;                         ///< eq. (11)-(12), in the constrained camera's ideal pixels
  Eigen::Vector2d applied_shift = Eigen::Vector2d::Zero();  ///< the constrained centre's move [px]
  std::optional<Eigen::Vector3d> target_B;     ///< triangulated target centre
  std::array<Eigen::Vector3d, 2> centres_B{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< optical centres
  std::array<PartnerObservation, 2> observed;  ///< what each camera's computer sends after this frame
};

/// Stereo K-means tracking (both cameras) as a sampled block (period = frame period).
///
/// At each frame instant t_k, with frames I_l, I_r, angles (pan, tilt) and focal lengths:
///  1. first frame only: initialise each tracker (TrackerInitialisation) on its frame;
///  2. step both trackers (Sec. 3.1, eq. 3-10);
///  3. decide_coupling(method, R_l, R_r): constrained camera and w (eq. 13, Methods 1-3);
///  4. if w > 0: epipolar line of the reference camera's centre c in the constrained camera
///     (both cameras' current poses X_WC(pan, tilt) from their StereoCameraGeometry), y_d
///     (eq. 11), shift the constrained camera's centre by (0, w y_d) (eq. 12). With lens
///     distortion the line and the shift are in the camera's ideal pixels
///     (model/optics/epipolar_geometry.hpp) and the shifted centre is mapped back to pixels;
///  5. triangulate the two visual lines through the (shifted) centres (triangulate_midpoint).
/// With partner_delay_frames D > 0 (two computers), steps 3-4 run per camera c on c's own
/// computer: decide_coupling(method, R_c now, R_partner D frames ago) and, if c is the one
/// constrained, the epipolar line of the partner's centre of D frames ago through the partner's
/// view of then, in c's view now. Both, one or neither camera may then be constrained (stale
/// reliabilities need not agree); `constrained` and `weight` report the camera with the larger
/// applied weight. No constraint until the first partner observation has arrived. The
/// triangulation (zoom and focus) keeps the same frame's centres.
/// State x_d = [initialised, packed left state, packed right state] (1 + 2 * kPackedSize), then
/// for D > 0 the last D frames' observations of both cameras (newest first, PartnerObservation).
/// Outputs are this frame's results (direct feedthrough from the frames and angles: the image
/// is processed within the frame, as in the paper's loop); a frame that is not CV_8UC3 leaves
/// the state unchanged (status kBadFrame).
///
/// | port                | dir | size  | unit |                                         |
/// |---------------------|-----|-------|------|-----------------------------------------|
/// | frame_left          | in  | HxW   | BGR  | CV_8UC3                                 |
/// | frame_right         | in  | HxW   | BGR  | CV_8UC3                                 |
/// | angles_left         | in  | 2     | rad  | pan, tilt at the exposure               |
/// | angles_right        | in  | 2     | rad  |                                         |
/// | focal_length_left   | in  | 1     | m    | current zoom                            |
/// | focal_length_right  | in  | 1     | m    |                                         |
/// | centre_left         | out | 2     | px   | target centre c (after the shift)       |
/// | centre_right        | out | 2     | px   |                                         |
/// | reliability         | out | 2     | 1    | R_l, R_r (eq. 10)                       |
/// | weight              | out | 1     | 1    | w applied (eq. 12-13)                   |
/// | constrained         | out | 1     | 1    | 0 left, 1 right                         |
/// | shift               | out | 2     | px   | applied shift ((0, w y_d) if undistorted) |
/// | size                | out | 2     | px   | target_image_size per camera            |
/// | target              | out | 3     | m    | triangulated centre, base frame (NaN if none) |
/// | distance            | out | 2     | m    | |target - o_l|, |target - o_r| (NaN if none)  |
/// | status              | out | 2     | 1    | TrackStatus per camera (0 ok, 1 lost, 2 bad)  |
class StereoTrackerBlock final : public model::Block {
 public:
  /// @throws std::invalid_argument naming the field (tracker parameters, a missing unit or
  ///         camera, image sizes, reference focal length, period, initialisation).
  explicit StereoTrackerBlock(const StereoTrackerParams& params);

  [[nodiscard]] std::optional<model::Period> period() const override {
    return model::Period{params_.period, params_.offset};
  }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  /// The frame's step computed once for the outputs and the next state.
  void output_and_update(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const override;

  /// One frame on explicit states (what update() and output() do). `initialised` false runs the
  /// initialisation first. @throws std::invalid_argument only from the initialisation.
  /// `partner` (used only with partner_delay_frames > 0): each camera's observation of D frames
  /// ago, [left, right].
  [[nodiscard]] StereoFrameResult process(bool initialised, const std::array<KMeansTrackerState, 2>& states,
                                          const std::array<cv::Mat, 2>& frames,
                                          const std::array<Eigen::Vector2d, 2>& angles,
                                          const std::array<double, 2>& focal_lengths,
                                          const std::array<PartnerObservation, 2>& partner = {}) const;

  [[nodiscard]] const StereoTrackerParams& params() const { return params_; }
  [[nodiscard]] const KMeansTracker& tracker() const { return tracker_; }
  static constexpr int kStateSize = 1 + 2 * KMeansTrackerState::kPackedSize;

 private:
  StereoFrameResult compute(const model::BlockState& x, const model::InputPorts& u) const;
  static void write_outputs(const StereoFrameResult& r, model::OutputPorts& y);
  void write_state(const StereoFrameResult& r, const model::BlockState& x, Eigen::Ref<Eigen::VectorXd> xd_next) const;
  /// The epipolar shift of camera c's centre in r (eq. 11-12) by the line of the reference
  /// observation (its centre in its view) with weight w.
  void constrain(StereoFrameResult& r, size_t c, const model::optics::CameraView& view_c,
                 const model::optics::CameraView& view_ref, const Eigen::Vector2d& centre_ref, double w) const;
  StereoTrackerParams params_;
  KMeansTracker tracker_;
};

}  // namespace saccade::estimation::kmeans
