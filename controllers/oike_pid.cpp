// Oike et al.'s PID velocity law, eq. (14)-(18), and the pixel -> angle conversion; see
// oike_pid.hpp.
#include "controllers/oike_pid.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/field_error.hpp"
#include "model/optics/pan_tilt_kinematics.hpp"

namespace saccade::controllers {

void OikePidParams::validate() const {
  auto bad = [](const char* field, const char* what) {
    throw model::FieldError("OikePidParams", field, what);
  };
  if (!std::isfinite(kp)) bad("kp", "must be finite");
  if (!std::isfinite(ki)) bad("ki", "must be finite");
  if (!std::isfinite(kd)) bad("kd", "must be finite");
  if (!(std::isfinite(period) && period > 0.0)) bad("period", "must be > 0");
  if (!(std::isfinite(offset) && offset >= 0.0)) bad("offset", "must be >= 0");
  if (axis != 0 && axis != 1) bad("axis", "must be 0 (pan) or 1 (tilt)");
}

OikePidParams OikePidParams::from_yaml(const model::config::ConfigNode& node, double period, double offset) {
  OikePidParams p;
  p.kp = node.get_or("kp", p.kp);
  p.ki = node.get_or("ki", p.ki);
  p.kd = node.get_or("kd", p.kd);
  p.period = period;
  p.offset = offset;
  node.build([&] { p.validate(); });  // its own checks, reported against this node
  return p;
}

OikePidTerms oike_pid_terms(const OikePidParams& params, const OikePidMemory& memory, double s_t,
                            double v_camt) noexcept {
  const double dt = params.period;
  OikePidTerms k;
  const double s_prev = memory.primed ? memory.s_prev : s_t;
  k.v_Robjt = (s_t - s_prev) / dt;                                    // Oike et al., eq. (15)
  k.v_camt = v_camt;
  k.v_objt = k.v_Robjt + k.v_camt;                                    // eq. (14)
  k.v_dxt = s_t / dt;                                                 // eq. (16)
  const double v_obj_prev = memory.primed ? memory.v_obj_prev : k.v_objt;
  k.a_t = (k.v_objt - v_obj_prev) / dt;                               // eq. (17)
  k.v_ut = params.kp * k.v_objt + params.ki * k.v_dxt + params.kd * k.a_t * dt;  // eq. (18)
  return k;
}

OikePidMemory oike_pid_next(double s_t, const OikePidTerms& terms) noexcept {
  return OikePidMemory{true, s_t, terms.v_objt};
}

namespace {
OikePidMemory memory_of(const Eigen::VectorXd& xd) { return OikePidMemory{xd[0] > 0.5, xd[1], xd[2]}; }
}  // namespace

OikePidAxis::OikePidAxis(const OikePidParams& params) : params_(params) {
  params_.validate();
  declare_input(model::PortSpec::vector("s", 2, "rad"));
  declare_input(model::PortSpec::vector("v_cam", 2, "rad/s"));
  declare_output(model::PortSpec::vector("v_u", 1, "rad/s"));
  declare_output(model::PortSpec::vector("v_obj", 1, "rad/s"));
  declare_output(model::PortSpec::vector("v_robj", 1, "rad/s"));
  declare_output(model::PortSpec::vector("v_dx", 1, "rad/s"));
  declare_output(model::PortSpec::vector("a", 1, "rad/s^2"));
  declare_discrete_state(3);
}

void OikePidAxis::update(double, const model::BlockState& x, const model::InputPorts& u,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const double s_t = u[0][params_.axis];
  const auto terms = oike_pid_terms(params_, memory_of(x.xd), s_t, u[1][params_.axis]);
  const auto next = oike_pid_next(s_t, terms);
  xd_next[0] = next.primed ? 1.0 : 0.0;
  xd_next[1] = next.s_prev;
  xd_next[2] = next.v_obj_prev;
}

void OikePidAxis::output(double, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const {
  const auto k = oike_pid_terms(params_, memory_of(x.xd), u[0][params_.axis], u[1][params_.axis]);
  y[0][0] = k.v_ut;
  y[1][0] = k.v_objt;
  y[2][0] = k.v_Robjt;
  y[3][0] = k.v_dxt;
  y[4][0] = k.a_t;
}

Eigen::Vector2d target_angle_offset(const Eigen::Vector2d& pixel, const model::optics::CameraIntrinsics& camera) noexcept {
  const Eigen::Vector2d xy = camera.undistort(pixel);
  return model::optics::aim_at(Eigen::Vector3d::Zero(), Eigen::Vector3d(xy.x(), xy.y(), 1.0));
}

TargetAngleOffset::TargetAngleOffset(const model::optics::CameraIntrinsics& camera, double reference_focal_length)
    : camera_(camera), reference_focal_length_(reference_focal_length) {
  if (!(std::isfinite(reference_focal_length) && reference_focal_length > 0.0)) {
    throw std::invalid_argument("TargetAngleOffset: reference_focal_length must be > 0");
  }
  declare_input(model::PortSpec::vector("centre", 2, "px"));
  declare_input(model::PortSpec::vector("focal_length", 1, "m"));
  declare_output(model::PortSpec::vector("s", 2, "rad"));
}

void TargetAngleOffset::output(double, const model::BlockState&, const model::InputPorts& u, model::OutputPorts& y) const {
  const auto zoomed = camera_.try_scaled_focal_length(u[1][0] / reference_focal_length_);
  if (!zoomed) {
    y[0].setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  y[0] = target_angle_offset(u[0], *zoomed);
}

}  // namespace saccade::controllers
