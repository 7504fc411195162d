// Tests of the joint servo: topology with and without the velocity input, the control law at
// hand-computed points, bad parameters, and the closed-loop 0 -> 10 degree step on the default
// pan axis at 500 Hz against the requirements of issue 2 (overshoot < 10 %, 2 % settling within
// 50 ms).
#include "controllers/joint_servo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "model/diagram_builder.hpp"
#include "model/plants/dc_motor.hpp"
#include "model/plants/pan_tilt_platform.hpp"
#include "model/recorder.hpp"
#include "model/simulator.hpp"
#include "tests/support/one_step_check.hpp"

namespace saccade::controllers {
namespace {

TEST(JointServo, PortsWithoutVelocityInput) {
  const JointServo s({JointServoAxis{}});
  ASSERT_EQ(s.num_inputs(), 2);
  ASSERT_EQ(s.num_outputs(), 1);
  EXPECT_EQ(s.input_ports()[0].name, "reference");
  EXPECT_EQ(s.input_ports()[0].unit, "rad");
  EXPECT_EQ(s.input_ports()[1].name, "angle");
  EXPECT_EQ(s.input_ports()[1].unit, "rad");
  EXPECT_EQ(s.output_ports()[0].name, "voltage");
  EXPECT_EQ(s.output_ports()[0].unit, "V");
  EXPECT_EQ(s.output_ports()[0].size, 1);
  EXPECT_EQ(s.num_discrete_states(), PidState::kSize);
  ASSERT_TRUE(s.period().has_value());
  EXPECT_EQ(s.period()->T, 0.002);
  EXPECT_TRUE(s.direct_feedthrough(0, 0));
  EXPECT_TRUE(s.direct_feedthrough(1, 0));
}

TEST(JointServo, PortsOfTwoAxesWithVelocityInput) {
  JointServoAxis a;
  a.velocity_gain = 0.5;
  const JointServo s({a, JointServoAxis{}});
  ASSERT_EQ(s.num_inputs(), 3);
  EXPECT_EQ(s.input_ports()[2].name, "velocity");
  EXPECT_EQ(s.input_ports()[2].unit, "rad/s");
  for (const auto& p : s.input_ports()) EXPECT_EQ(p.size, 2);
  EXPECT_EQ(s.output_ports()[0].size, 2);
  EXPECT_EQ(s.num_discrete_states(), 2 * PidState::kSize);
  EXPECT_TRUE(s.direct_feedthrough(2, 0));
}

// V = clamp(K_p e - K_v omega, -24, 24) with K_p = 200, no I or D:
//   e = 0.01, omega = 2, K_v = 0.5:  2 - 1 = 1 V;   e = 1: 200 V -> 24 V;   e = -1, K_v = 0: -24 V.
TEST(JointServo, ControlLawAtHandPoints) {
  JointServoAxis a;
  a.pid.kd = 0.0;
  a.velocity_gain = 0.5;
  JointServoAxis b;
  b.pid.kd = 0.0;
  const JointServo servo({a, b});
  model::BlockState x{Eigen::VectorXd(), Eigen::VectorXd::Zero(2 * PidState::kSize)};
  model::PortValue ref, angle, velocity;
  ref.vector = Eigen::Vector2d(0.01, -1.0);
  angle.vector = Eigen::Vector2d(0.0, 0.0);
  velocity.vector = Eigen::Vector2d(2.0, 5.0);
  const model::PortValue* ins[] = {&ref, &angle, &velocity};
  std::vector<model::PortValue> outs(1);
  outs[0].vector = Eigen::VectorXd::Zero(2);
  model::OutputPorts y(outs);
  servo.output(0.0, x, model::InputPorts(ins), y);
  EXPECT_NEAR(outs[0].vector[0], 1.0, 1e-12);
  EXPECT_EQ(outs[0].vector[1], -24.0);  // K_v = 0 on axis 1: the 5 rad/s does not enter
  ref.vector[0] = 1.0;
  servo.output(0.0, x, model::InputPorts(ins), y);
  EXPECT_EQ(outs[0].vector[0], 24.0);
}

std::string rejection(std::vector<JointServoAxis> axes) {
  try {
    JointServo s(std::move(axes));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(JointServo, BadParametersNameTheField) {
  JointServoAxis a;
  a.pid.kp = -1.0;
  EXPECT_NE(rejection({JointServoAxis{}, a}).find("axis 1"), std::string::npos);
  EXPECT_NE(rejection({a}).find("JointServoAxis.pid.kp"), std::string::npos);  // the PID's field, within the axis
  a = {};
  a.velocity_gain = -0.1;
  EXPECT_NE(rejection({a}).find("velocity_gain"), std::string::npos);
  a = {};
  a.pid.period = 0.001;
  EXPECT_NE(rejection({JointServoAxis{}, a}).find("pid.period"), std::string::npos);
  a = {};
  a.pid.input_unit = "deg";
  EXPECT_NE(rejection({a}).find("pid.input_unit and output_unit must be rad -> V (got deg -> V)"), std::string::npos);
  EXPECT_NE(rejection({}).find("at least one axis"), std::string::npos);
}

TEST(JointServoAxis, YamlReadsPidAndVelocityGain) {
  const auto doc = model::config::ConfigDocument::load_string("pid:\n  kp: 150\nvelocity_gain: 0.4\n", "servo.yaml");
  const JointServoAxis a = JointServoAxis::from_yaml(doc.root());
  doc.check_all_used();
  EXPECT_EQ(a.pid.kp, 150.0);
  EXPECT_EQ(a.pid.kd, JointServoAxis::default_pid().kd);  // untouched keys keep the servo defaults
  EXPECT_EQ(a.pid.output_unit, "V");
  EXPECT_EQ(a.velocity_gain, 0.4);
}

struct StepMetrics {
  double overshoot_percent = 0.0;
  double settling_time = 0.0;  // last time outside the 2 % band
  double final_error = 0.0;
  double peak_current = 0.0;
};

// Closed loop servo -> DcMotorAxis (defaults) stepping to `target`, recorded every 0.1 ms.
StepMetrics pan_step(const JointServoAxis& axis, double target, double duration) {
  model::DiagramBuilder b;
  b.add<JointServo>("servo", std::vector<JointServoAxis>{axis});
  b.add<model::plants::DcMotorAxis>("motor");
  b.export_input("reference", "servo.reference");
  b.export_input("load_torque", "motor.load_torque");
  b.connect("servo.voltage", "motor.voltage");
  b.connect("motor.angle", "servo.angle");
  if (axis.velocity_gain > 0.0) b.connect("motor.velocity", "servo.velocity");
  const auto diagram = b.build();
  model::Simulator sim(diagram);
  sim.context().exported_input(diagram->exported_input_index("reference")).vector << target;
  sim.context().exported_input(diagram->exported_input_index("load_torque")).vector << 0.0;
  model::Recorder rec(sim, model::Period{1e-4, 0.0}, {"motor.angle", "motor.current"});
  sim.advance_to(duration);
  StepMetrics m;
  const auto& theta = rec.column("motor.angle");
  const auto& current = rec.column("motor.current");
  double peak = 0.0;
  for (size_t k = 0; k < theta.size(); ++k) {
    peak = std::max(peak, theta[k]);
    if (std::abs(theta[k] - target) > 0.02 * target) m.settling_time = rec.times()[k];
    m.peak_current = std::max(m.peak_current, std::abs(current[k]));
  }
  m.overshoot_percent = 100.0 * (peak - target) / target;
  m.final_error = theta.back() - target;
  return m;
}

TEST(JointServo, DefaultPanStepMeetsTheRequirements) {
  const double target = 10.0 * std::numbers::pi / 180.0;
  const StepMetrics m = pan_step(JointServoAxis{}, target, 0.3);
  RecordProperty("overshoot_percent", std::to_string(m.overshoot_percent));
  RecordProperty("settling_time_ms", std::to_string(1e3 * m.settling_time));
  EXPECT_LT(m.overshoot_percent, 10.0);
  EXPECT_LT(m.settling_time, 0.05);
  // Coulomb friction leaves a dead band: the servo cannot push through less than
  // tau_c R / (N K) = 0.02 * 4 / 1 = 0.08 V, i.e. |error| <= 0.08 V / K_p = 4e-4 rad.
  EXPECT_LT(std::abs(m.final_error), 0.08 / 200.0);
  // The amplifier's limit shapes the step; 1e-6 is the integrator's tolerance (rtol 1e-8 plus
  // the limiter's exponential approach), the exact bound is tested in dc_motor_test.cpp.
  EXPECT_LE(m.peak_current, 1.0 + 1e-6);
}

TEST(JointServo, VelocityFeedbackVariantMeetsTheRequirements) {
  JointServoAxis a;
  a.pid.kd = 0.0;
  a.velocity_gain = 0.6;
  const double target = 10.0 * std::numbers::pi / 180.0;
  const StepMetrics m = pan_step(a, target, 0.3);
  EXPECT_LT(m.overshoot_percent, 10.0);
  EXPECT_LT(m.settling_time, 0.05);
  EXPECT_LT(std::abs(m.final_error), 0.08 / 200.0);
}

TEST(JointServo, DrivesBothPlatformAxes) {
  model::DiagramBuilder b;
  b.add<JointServo>("servo", std::vector<JointServoAxis>{JointServoAxis{}, JointServoAxis{}});
  b.add<model::plants::PanTiltPlatform>("platform");
  b.export_input("reference", "servo.reference");
  b.connect("servo.voltage", "platform.voltage");
  b.connect("platform.angles", "servo.angle");
  const auto diagram = b.build();
  model::Simulator sim(diagram);
  const Eigen::Vector2d target(0.1, -0.05);
  sim.context().exported_input(0).vector = target;
  sim.advance_to(0.2);
  const Eigen::VectorXd& x = sim.context().state(diagram->block_index("platform")).xc;
  EXPECT_NEAR(x[1], target[0], 0.02 * std::abs(target[0]));
  EXPECT_NEAR(x[4], target[1], 0.02 * std::abs(target[1]));
}

}  // namespace
}  // namespace saccade::controllers

namespace saccade::controllers {
namespace {

// theta_ref = w t and thetadot_ref = w, sampled every T (a test source for the feed-forward).
class RampSource final : public model::Block {
 public:
  RampSource(double rate, double period) : rate_(rate), period_(period) {
    declare_output(model::PortSpec::vector("angle", 1, "rad"));
    declare_output(model::PortSpec::vector("rate", 1, "rad/s"));
  }
  [[nodiscard]] std::optional<model::Period> period() const override { return model::Period{period_, 0.0}; }
  void output(double t, const model::BlockState&, const model::InputPorts&, model::OutputPorts& y) const override {
    y[0][0] = rate_ * t;
    y[1][0] = rate_;
  }

 private:
  double rate_, period_;
};

TEST(JointServo, FeedForwardAddsKffTimesTheReferenceRate) {
  JointServoAxis a;
  a.pid.kd = 0.0;
  a.feed_forward_gain = 1.5;
  const JointServo servo({a});
  ASSERT_TRUE(servo.has_reference_rate_input());
  ASSERT_EQ(servo.num_inputs(), 3);
  EXPECT_EQ(servo.input_ports()[2].name, "reference_rate");
  model::BlockState x{Eigen::VectorXd(), Eigen::VectorXd::Zero(PidState::kSize)};
  model::PortValue ref, angle, rate;
  ref.vector = Eigen::VectorXd::Constant(1, 0.01);
  angle.vector = Eigen::VectorXd::Zero(1);
  rate.vector = Eigen::VectorXd::Constant(1, 2.0);
  const model::PortValue* ins[] = {&ref, &angle, &rate};
  std::vector<model::PortValue> outs(1);
  outs[0].vector = Eigen::VectorXd::Zero(1);
  model::OutputPorts y(outs);
  servo.output(0.0, x, model::InputPorts(ins), y);
  EXPECT_NEAR(outs[0].vector[0], 200.0 * 0.01 + 1.5 * 2.0, 1e-12);  // K_p e + K_ff thetadot_ref = 2 + 3 V
  rate.vector[0] = std::numeric_limits<double>::quiet_NaN();
  servo.output(0.0, x, model::InputPorts(ins), y);
  EXPECT_NEAR(outs[0].vector[0], 2.0, 1e-12);  // a NaN rate is dropped, never reaches the motor
}

TEST(JointServo, FeedForwardGainForTheMotorIsKNPlusRbOverNKPlusKd) {
  const model::plants::DcMotorParams m;  // K 0.02, N 50, R 4, b 1e-3 (docs/motor-model.md)
  JointServoAxis a;                      // K_d 0.6
  EXPECT_NEAR(feed_forward_gain_for(m, a), 1.0 + 4.0 * 1e-3 / 1.0 + 0.6, 1e-12);
}

// Steady ramp w on the default axis: at the sample instants V = K_p e - K_d w + K_ff w must equal
// K N w + R b w / (N K) + R tau_c / (N K) (steady current, tanh(w / omega_s) = 1), so
//   e_ss = (K N + R b / (N K) + K_d - K_ff) w / K_p + R tau_c / (N K K_p).
double ramp_error(double feed_forward_gain, double w) {
  JointServoAxis axis;
  axis.feed_forward_gain = feed_forward_gain;
  model::DiagramBuilder b;
  b.add<RampSource>("ramp", w, axis.pid.period);
  const auto& servo = b.add<JointServo>("servo", std::vector<JointServoAxis>{axis});
  b.add<model::plants::DcMotorAxis>("motor");
  b.export_input("load_torque", "motor.load_torque");
  b.connect("ramp.angle", "servo.reference");
  if (servo.has_reference_rate_input()) b.connect("ramp.rate", "servo.reference_rate");
  b.connect("servo.voltage", "motor.voltage");
  b.connect("motor.angle", "servo.angle");
  const auto diagram = b.build();
  model::Simulator sim(diagram);
  sim.context().exported_input(diagram->exported_input_index("load_torque")).vector << 0.0;
  model::Recorder rec(sim, model::Period{axis.pid.period, 0.0}, {"ramp.angle", "motor.angle"});
  sim.advance_to(0.3);
  return rec.column("ramp.angle").back() - rec.column("motor.angle").back();
}

TEST(JointServo, FeedForwardFollowsARampWithOnlyTheFrictionDeadBand) {
  const model::plants::DcMotorParams m;
  const double w = 1.0, kp = 200.0, nk = m.gear_ratio * m.torque_constant;
  const double dead_band = m.resistance * m.coulomb_friction / (nk * kp);  // 4e-4 rad
  const double kff = feed_forward_gain_for(m, JointServoAxis{});
  EXPECT_NEAR(ramp_error(kff, w), dead_band, 2e-6);
  EXPECT_NEAR(ramp_error(0.0, w), kff * w / kp + dead_band, 2e-6);  // 8.42e-3 rad without it
}

// One step per axis gives what output() then update() give, the velocity input included.
TEST(JointServo, OneStepEqualsOutputThenUpdate) {
  JointServoAxis a;
  a.velocity_gain = 0.5;
  const JointServo servo({a, JointServoAxis{}});
  std::vector<std::vector<Eigen::VectorXd>> inputs;
  for (int k = 0; k < 8; ++k) {
    inputs.push_back({Eigen::Vector2d(0.01 * k, -0.02), Eigen::Vector2d(0.004 * k, 0.001 * k),
                      Eigen::Vector2d(0.3, -0.1 * k)});
  }
  test_support::expect_one_step_equals_output_then_update(servo, inputs, a.pid.period);
}

}  // namespace
}  // namespace saccade::controllers
