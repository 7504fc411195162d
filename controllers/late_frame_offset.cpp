// The target's offset for a late frame, about the unit's current angles; see late_frame_offset.hpp.
#include "controllers/late_frame_offset.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/optics/pan_tilt_kinematics.hpp"

namespace saccade::controllers {

namespace {
Eigen::Matrix3d rotation(const Eigen::Vector2d& a) { return model::optics::pan_tilt_rotation(a[0], a[1]); }

Eigen::Vector3d direction_W(const Eigen::Vector2d& s_img, const Eigen::Vector2d& q_e, const Eigen::Matrix3d& R_HC) {
  // R(s) e_z is the camera-frame ray whose aim_at is s (pan_tilt_kinematics.hpp).
  return rotation(q_e) * R_HC * rotation(s_img) * Eigen::Vector3d::UnitZ();
}
}  // namespace

void LateFrameOffsetParams::validate() const {
  if (!(std::isfinite(period) && period > 0.0)) throw std::invalid_argument("LateFrameOffset: period must be > 0");
  if (!(std::isfinite(offset) && offset >= 0.0)) throw std::invalid_argument("LateFrameOffset: offset must be >= 0");
  if (!(std::isfinite(predictor_horizon) && predictor_horizon >= 0.0)) {
    throw std::invalid_argument("LateFrameOffset: predictor_horizon must be >= 0");
  }
  if (!R_HC.allFinite() || !(R_HC.transpose() * R_HC).isIdentity(1e-9)) {
    throw std::invalid_argument("LateFrameOffset: R_HC must be a rotation");
  }
}

Eigen::Vector2d target_direction(const Eigen::Vector2d& s_img, const Eigen::Vector2d& exposure_angles,
                                 const Eigen::Matrix3d& R_HC) noexcept {
  return model::optics::aim_at(Eigen::Vector3d::Zero(), direction_W(s_img, exposure_angles, R_HC));
}

Eigen::Vector2d late_frame_offset(const Eigen::Vector2d& s_img, const Eigen::Vector2d& exposure_angles,
                                  const Eigen::Vector2d& reference_angles, const Eigen::Matrix3d& R_HC) noexcept {
  const Eigen::Vector3d d_W = direction_W(s_img, exposure_angles, R_HC);
  return model::optics::aim_at(Eigen::Vector3d::Zero(), R_HC.transpose() * rotation(reference_angles).transpose() * d_W);
}

LateFrameOffset::LateFrameOffset(const LateFrameOffsetParams& params) : params_(params) {
  params_.validate();
  declare_input(model::PortSpec::vector("s_image", 2, "rad"));
  declare_input(model::PortSpec::vector("exposure", 2, "rad"));
  declare_input(model::PortSpec::vector("reference", 2, "rad"));
  declare_output(model::PortSpec::vector("s", 2, "rad"));
  declare_discrete_state(3);
}

void LateFrameOffset::update(double, const model::BlockState& x, const model::InputPorts& u,
                             Eigen::Ref<Eigen::VectorXd> xd_next) const {
  xd_next = x.xd;
  if (!u[0].allFinite() || !u[1].allFinite()) return;
  const Eigen::Vector2d theta = target_direction(u[0], u[1], params_.R_HC);
  xd_next << 1.0, theta[0], theta[1];
}

void LateFrameOffset::output(double, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const {
  if (!u[0].allFinite() || !u[1].allFinite() || !u[2].allFinite()) {
    y[0].setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  Eigen::Vector2d s = late_frame_offset(u[0], u[1], u[2], params_.R_HC);
  if (params_.predictor_horizon > 0.0 && x.xd[0] > 0.5) {
    // The target's mean rate over the last frame, carried over the latency (eq. (14)'s v_obj).
    const Eigen::Vector2d theta = target_direction(u[0], u[1], params_.R_HC);
    s += (theta - x.xd.segment<2>(1)) * (params_.predictor_horizon / params_.period);
  }
  y[0] = s;
}

}  // namespace saccade::controllers
