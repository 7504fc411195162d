// What the vision stage of Zhao et al. (III-B steps (1)-(3)) measures of an ideal point target,
// as a block with the vector ports of estimation::ZhaoVisionBlock: `saccade verify` stands it in
// for the four render blocks and the vision block (zhao_verification.hpp), because images cannot
// be differentiated and the hue threshold, the moments of a pixel grid and eq. (13)'s pair are
// not smooth functions of the target's position. Everything downstream (stereo, the predictor,
// the weighted-centroid controller of eq. (15)-(16), the lost-target rule) and the actuator
// (JointServo, PanTiltPlatform) are the system's own blocks.
//
// At each frame instant t_k, per camera i, with the platform's pose extrapolated over the
// exposure [t_k - e, t_k] as the renderer does (model/scene/camera_render_block.hpp),
//   q(s) = q(t_k) + qdot(t_k) (s - t_k),
// the centroid is the mean over the exposure of the target's projection (the blurred blob's
// centroid, eq. (11)), by the midpoint rule with kExposureSamples nodes:
//   c_i = mean_j project(X_WC(i, q(s_j))^-1 p_target)
// through the head's own camera model. M0 = 1 where the point projects inside the image, else 0
// (and c_i NaN); n_b = 0 (a point has no pixel on the border); the pair is eq. (13) on those
// (estimation::select_stereo_pair). As in ZhaoVisionBlock the features of frame k are the
// block's state and appear on its outputs at t_{k+1}: the one frame of processing latency.
//
// | port         | dir | size | unit  |                                       |
// |--------------|-----|------|-------|---------------------------------------|
// | angles       | in  | 2    | rad   | platform [pan, tilt] at t_k           |
// | rates        | in  | 2    | rad/s | for the exposure's extrapolation      |
// | target       | in  | 3    | m     | target centre in W                    |
// | centroids, mass, border, pair, status, frame_angles, frame_valid: as ZhaoVisionBlock  |
// Discrete state: centroids (8), mass (4), frame_angles (2), frame_valid (1).
#pragma once

#include "model/block.hpp"
#include "model/optics/camera_head.hpp"

namespace saccade::systems::zhao2011 {

class GeometricZhaoVision final : public model::Block {
 public:
  static constexpr int kExposureSamples = 16;
  static constexpr int kAngles = 0;
  static constexpr int kRates = 1;
  static constexpr int kTarget = 2;
  static constexpr int kStateSize = 15;

  /// @throws std::invalid_argument for a head without 4 cameras, period <= 0, offset < 0 or
  ///         exposure outside [0, period].
  GeometricZhaoVision(model::optics::CameraHead head, double period, double offset, double exposure);
  [[nodiscard]] std::optional<model::Period> period() const override { return model::Period{period_, offset_}; }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  [[nodiscard]] bool direct_feedthrough(int input_port, int output_port) const override;

 private:
  model::optics::CameraHead head_;
  double period_, offset_, exposure_;
};

}  // namespace saccade::systems::zhao2011
