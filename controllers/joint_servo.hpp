// Joint servo: turns joint angle references (rad) and measured angles (rad), optionally with
// measured velocities (rad/s), into amplifier voltages (V) for one or more axes (one for a
// DcMotorAxis, two [pan, tilt] for the PanTiltPlatform). docs/motor-model.md justifies the
// structure and reports the step response of the defaults.
//
// Per axis j, at t_k (period T), with the PID of pid.hpp (position form, derivative on the
// measurement, voltage limits as output limits):
//
//   V_j,k = clamp( PID(theta_ref,j,k, theta_j,k) - K_v omega_j,k + K_ff thetadot_ref,j,k ,  -V_lim, V_lim )
//
// The velocity feedback -K_v omega enters as the PID's additive term w_k, inside the limit, so
// the anti-windup sees the total command. With K_v = 0 there is no velocity port and the
// damping comes from the PID's filtered derivative of the measured angle.
//
// Reference-rate feed-forward K_ff thetadot_ref (not in either paper; an addition for tracking a
// moving reference, docs/zhao2011.md): the voltage that holds the shaft at the reference's rate
// without a position error. For the DC motor of docs/motor-model.md turning at a steady omega
// (di/dt = 0, domega/dt = 0, Coulomb friction aside), V = K N omega + R b omega / (N K); the PD's
// derivative on the measurement adds -K_d omega, so the error-free voltage needs
//   K_ff = K N + R b / (N K) + K_d                 (feed_forward_gain_for)
// and a ramp reference is then followed with zero steady-state error (tested). With every
// K_ff = 0 there is no reference_rate port: the servo is the plain PD of the pan step.
#pragma once

#include <vector>

#include "controllers/pid.hpp"
#include "model/block.hpp"
#include "model/config/yaml_config.hpp"
#include "model/plants/dc_motor.hpp"

namespace saccade::controllers {

/// One axis of the servo.
struct JointServoAxis {
  PidParams pid = default_pid();  ///< input_unit "rad", output_unit "V" (enforced)
  double velocity_gain = 0.0;     ///< K_v, V s/rad (>= 0)
  double feed_forward_gain = 0.0; ///< K_ff, V s/rad (>= 0): reference-rate feed-forward

  /// The tuned defaults for the default pan axis at 500 Hz (docs/motor-model.md).
  static PidParams default_pid();
  /// @throws std::invalid_argument naming the bad field ("JointServoAxis.pid: PidParams.kp ...").
  void validate() const;
  /// Reads `pid` (PidParams keys), `velocity_gain` and `feed_forward_gain` (a number, or
  /// `motor` for feed_forward_gain_for the plant the caller passes). @throws config::ConfigError.
  static JointServoAxis from_yaml(const model::config::ConfigNode& node, const model::plants::DcMotorParams* motor = nullptr);
};

/// K_ff = K N + R b / (N K) + K_d (file comment): the reference-rate gain that makes `axis`'s
/// servo follow a ramp on `motor` without steady-state error.
[[nodiscard]] double feed_forward_gain_for(const model::plants::DcMotorParams& motor, const JointServoAxis& axis);

/// The servo as a sampled block for n = axes.size() axes (all with the same period).
///
/// | port      | dir | size | unit  |
/// |-----------|-----|------|-------|
/// | reference | in  | n    | rad   | theta_ref
/// | angle     | in  | n    | rad   | theta (measured)
/// | velocity  | in  | n    | rad/s | omega (measured); only if some axis has K_v > 0
/// | reference_rate | in | n | rad/s | thetadot_ref; only if some axis has K_ff > 0 (after velocity)
/// | voltage   | out | n    | V     | amplifier command (held between samples)
///
/// Discrete state: n PidStates (6 each). Direct feedthrough from every input to the voltage.
class JointServo final : public model::Block {
 public:
  static constexpr int kReference = 0;
  static constexpr int kAngle = 1;
  static constexpr int kVelocity = 2;
  static constexpr int kVoltage = 0;

  /// @throws std::invalid_argument for no axes, a bad field (naming the axis), different periods
  /// or a negative offset.
  explicit JointServo(std::vector<JointServoAxis> axes, double offset = 0.0);
  [[nodiscard]] int num_axes() const { return static_cast<int>(axes_.size()); }
  [[nodiscard]] bool has_velocity_input() const { return has_velocity_; }
  [[nodiscard]] bool has_reference_rate_input() const { return rate_port_ >= 0; }
  [[nodiscard]] const std::vector<JointServoAxis>& axes() const { return axes_; }

  [[nodiscard]] std::optional<model::Period> period() const override;
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  /// One PID step per axis for the output and the next state.
  void output_and_update(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  [[nodiscard]] bool direct_feedthrough(int input_port, int output_port) const override;

 private:
  [[nodiscard]] PidStep step_axis(int j, const model::BlockState& x, const model::InputPorts& u) const;
  std::vector<JointServoAxis> axes_;
  double offset_;
  bool has_velocity_ = false;
  int rate_port_ = -1;  ///< index of reference_rate, -1 without feed-forward
};

}  // namespace saccade::controllers
