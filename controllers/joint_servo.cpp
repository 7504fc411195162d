// Joint servo block: per-axis PID with velocity feedback; see joint_servo.hpp.
#include "controllers/joint_servo.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "model/field_error.hpp"

namespace saccade::controllers {

PidParams JointServoAxis::default_pid() {
  PidParams p;
  p.period = 0.002;  // 500 Hz, the control rate of Zhao et al. III-C
  // PD on the angle with the derivative taken from the measured angle and filtered at T/4
  // (encoder quantisation); no integral: it winds up while the amplifier's current limit, which
  // the PID cannot see, saturates the acceleration (docs/motor-model.md, step-response table).
  p.kp = 200.0;                     // V/rad
  p.ki = 0.0;                       // V/(rad s)
  p.kd = 0.6;                       // V s/rad
  p.derivative_filter_time = 5e-4;  // s
  p.output_min = -24.0;
  p.output_max = 24.0;
  p.anti_windup = AntiWindup::kClamping;
  p.derivative_input = DerivativeInput::kMeasurement;
  // Swapping in whole strings sidesteps a GCC 12 -Wrestrict false positive on
  // std::string::operator=(const char*).
  std::string input_unit("rad"), output_unit("V");
  p.input_unit.swap(input_unit);
  p.output_unit.swap(output_unit);
  return p;
}

void JointServoAxis::validate() const {
  try {
    pid.validate();
  } catch (const model::FieldError& e) {
    throw e.within("JointServoAxis", "pid");
  }
  if (pid.input_unit != "rad" || pid.output_unit != "V") {
    throw model::FieldError("JointServoAxis", "pid.input_unit",
                            fmt::format("and output_unit must be rad -> V (got {} -> {})", pid.input_unit, pid.output_unit));
  }
  if (!(std::isfinite(velocity_gain) && velocity_gain >= 0.0)) {
    throw model::FieldError("JointServoAxis", "velocity_gain", fmt::format("must be finite and >= 0 (got {})", velocity_gain));
  }
  if (!(std::isfinite(feed_forward_gain) && feed_forward_gain >= 0.0)) {
    throw model::FieldError("JointServoAxis", "feed_forward_gain",
                            fmt::format("must be finite and >= 0 (got {})", feed_forward_gain));
  }
}

double feed_forward_gain_for(const model::plants::DcMotorParams& m, const JointServoAxis& axis) {
  const double kn = m.torque_constant * m.gear_ratio;
  return kn + m.resistance * m.viscous_friction / kn + axis.pid.kd;
}

JointServoAxis JointServoAxis::from_yaml(const model::config::ConfigNode& node, const model::plants::DcMotorParams* motor) {
  JointServoAxis a;
  if (const auto pid = node.optional_child("pid")) a.pid = PidParams::from_yaml(*pid, default_pid());
  a.velocity_gain = node.get_or("velocity_gain", a.velocity_gain);
  if (node.has("feed_forward_gain") && !node.is_list("feed_forward_gain") &&
      node.get_or<std::string>("feed_forward_gain", "") == "motor") {
    if (!motor) node.fail("feed_forward_gain", "'motor' needs the plant (only a system with a motor model knows it)");
    a.feed_forward_gain = feed_forward_gain_for(*motor, a);
  } else {
    a.feed_forward_gain = node.get_or("feed_forward_gain", a.feed_forward_gain);
  }
  node.build([&] { a.validate(); });  // its own checks, reported against this node
  return a;
}

JointServo::JointServo(std::vector<JointServoAxis> axes, double offset) : axes_(std::move(axes)), offset_(offset) {
  if (axes_.empty()) throw std::invalid_argument("JointServo needs at least one axis");
  for (size_t j = 0; j < axes_.size(); ++j) {
    try {
      axes_[j].validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("JointServo axis {}: {}", j, e.what()));
    }
    if (axes_[j].pid.period != axes_[0].pid.period) {
      throw std::invalid_argument(fmt::format("JointServo axis {}: pid.period {} differs from axis 0's {}", j,
                                              axes_[j].pid.period, axes_[0].pid.period));
    }
    has_velocity_ = has_velocity_ || axes_[j].velocity_gain > 0.0;
  }
  if (!(std::isfinite(offset_) && offset_ >= 0.0)) {
    throw std::invalid_argument(fmt::format("JointServo offset must be finite and >= 0 (got {})", offset_));
  }
  const int n = num_axes();
  declare_input(model::PortSpec::vector("reference", n, "rad"));
  declare_input(model::PortSpec::vector("angle", n, "rad"));
  if (has_velocity_) declare_input(model::PortSpec::vector("velocity", n, "rad/s"));
  bool feed_forward = false;
  for (const JointServoAxis& a : axes_) feed_forward = feed_forward || a.feed_forward_gain > 0.0;
  if (feed_forward) {
    rate_port_ = has_velocity_ ? 3 : 2;
    declare_input(model::PortSpec::vector("reference_rate", n, "rad/s"));
  }
  declare_output(model::PortSpec::vector("voltage", n, "V"));
  declare_discrete_state(n * PidState::kSize);
}

std::optional<model::Period> JointServo::period() const { return model::Period{axes_[0].pid.period, offset_}; }

PidStep JointServo::step_axis(int j, const model::BlockState& x, const model::InputPorts& u) const {
  const JointServoAxis& a = axes_[static_cast<size_t>(j)];
  double additive = has_velocity_ ? -a.velocity_gain * u[kVelocity][j] : 0.0;
  if (rate_port_ >= 0) {
    const double rate = u[rate_port_][j];
    if (std::isfinite(rate)) additive += a.feed_forward_gain * rate;  // NaN never reaches the motor
  }
  const PidState s = PidState::read(x.xd.segment(j * PidState::kSize, PidState::kSize));
  return pid_step(a.pid, s, u[kReference][j], u[kAngle][j], additive);
}

void JointServo::update(double, const model::BlockState& x, const model::InputPorts& u,
                        Eigen::Ref<Eigen::VectorXd> xd_next) const {
  for (int j = 0; j < num_axes(); ++j) step_axis(j, x, u).next.write(xd_next.segment(j * PidState::kSize, PidState::kSize));
}

void JointServo::output(double, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const {
  for (int j = 0; j < num_axes(); ++j) y[kVoltage][j] = step_axis(j, x, u).output;
}

void JointServo::output_and_update(double, const model::BlockState& x, const model::InputPorts& u,
                                   model::OutputPorts& y, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  for (int j = 0; j < num_axes(); ++j) {
    const PidStep step = step_axis(j, x, u);
    y[kVoltage][j] = step.output;
    step.next.write(xd_next.segment(j * PidState::kSize, PidState::kSize));
  }
}

bool JointServo::direct_feedthrough(int, int) const { return true; }

}  // namespace saccade::controllers
