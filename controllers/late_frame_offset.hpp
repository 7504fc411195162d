// The target's angular offset s of Oike et al.'s eq. (16) for a frame that arrives late: the
// controller's compensation of a known camera latency L (the frame grabber's; config
// `controller.frame_latency`, docs/oike2007.md "A frame of camera latency").
//
// TargetAngleOffset turns the tracker's pixel into the offset s_img of the target from the optical
// axis of the camera *as it was at the exposure*. Eq. (16) feeds s back as the offset now; with a
// late frame the unit has turned since, by its own motion over L, which is the loop's own state
// and known from the unit's readout. So the target's direction is rebuilt from s_img and the
// unit's angles at the exposure q_e (ExposureAngleHistory), and expressed about the unit's
// current reference angles q_r (the angles eq. (14)'s v_cam is the mean rate of):
//   d_W = R(q_e) R_HC R(s_img) e_z,   s = aim_at(0, R_HC^T R(q_r)^T d_W)
// (R(a) = R_y(a_pan) R_x(a_tilt), model/optics/pan_tilt_kinematics.hpp; R_HC the camera's
// rotation in its unit, the controller's model). Then v_Robj + v_cam of eq. (14)-(15) is the
// target's own mean rate between the exposures, whatever the unit does, and the loop through
// the image closes through the readout, not through the frame's latency.
//
// Optional predictor (horizon H > 0, H = L): the target's direction theta = aim_at(0, d_W) is
// extrapolated by its mean rate over the last frame, s += (theta_k - theta_{k-1}) H / Delta t,
// so that s is the offset of where the target is now rather than where it was L ago. Measured on
// the head walk it loses the head (docs/oike2007.md, "A frame of camera latency"): off by default.
#pragma once

#include <Eigen/Core>

#include <optional>

#include "model/block.hpp"

namespace saccade::controllers {

struct LateFrameOffsetParams {
  Eigen::Matrix3d R_HC = Eigen::Matrix3d::Identity();  ///< the camera's rotation in its unit (model)
  double period = 1.0 / 30.0;                          ///< Delta t, the frame period [s], > 0
  double offset = 0.0;                                 ///< first frame instant [s], >= 0
  double predictor_horizon = 0.0;                      ///< H [s], >= 0; 0: no predictor

  /// @throws std::invalid_argument naming the field.
  void validate() const;
};

/// The offset about q_r of the target seen at offset s_img from the camera at q_e (above).
[[nodiscard]] Eigen::Vector2d late_frame_offset(const Eigen::Vector2d& s_img, const Eigen::Vector2d& exposure_angles,
                                                const Eigen::Vector2d& reference_angles,
                                                const Eigen::Matrix3d& R_HC) noexcept;
/// The target's direction (pan, tilt about the unit's base) seen at offset s_img from q_e.
[[nodiscard]] Eigen::Vector2d target_direction(const Eigen::Vector2d& s_img, const Eigen::Vector2d& exposure_angles,
                                               const Eigen::Matrix3d& R_HC) noexcept;

/// Sampled at the frame period. State x_d = [primed, theta_pan, theta_tilt] (the last frame's
/// target direction, for the predictor). A non-finite s_img gives a NaN s and leaves the state.
///
/// | port      | dir | size | unit |                                                |
/// |-----------|-----|------|------|------------------------------------------------|
/// | s_image   | in  | 2    | rad  | TargetAngleOffset's s, about the axis at exposure |
/// | exposure  | in  | 2    | rad  | the unit's (pan, tilt) at the frame's exposure  |
/// | reference | in  | 2    | rad  | the unit's (pan, tilt) v_cam refers to          |
/// | s         | out | 2    | rad  | s for eq. (14)-(18)                              |
class LateFrameOffset final : public model::Block {
 public:
  /// @throws std::invalid_argument naming the field.
  explicit LateFrameOffset(const LateFrameOffsetParams& params);
  [[nodiscard]] std::optional<model::Period> period() const override {
    return model::Period{params_.period, params_.offset};
  }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;

 private:
  LateFrameOffsetParams params_;
};

}  // namespace saccade::controllers
