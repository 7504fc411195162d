// The lost-target rule (controllers/target_loss_gate.hpp) stepped sample by sample by hand:
// detection after N bad samples and resumption after M good ones, the ramp to zero at a_max,
// return_home with the braking law, a search sweep inside the limits, and the position-command
// form that brings the reference to rest. Each expected number is worked out in the comment
// next to it.
#include "controllers/target_loss_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "controllers/braking.hpp"
#include "model/config/yaml_config.hpp"

namespace saccade::controllers {
namespace {

constexpr double T = 0.1;

TargetLossParams velocity_params() {
  TargetLossParams p;
  p.command = TargetLossParams::Command::kVelocity;
  p.status_size = 2;
  p.reliability_size = 2;
  p.lost_cycles = 2;
  p.found_cycles = 2;
  p.min_reliability = 0.2;
  p.period = T;
  for (auto& l : p.limits) l = {-1.0, 1.0, 1.0, 2.0};  // a_max T = 0.2 rad/s per sample
  return p;
}

/// Position commands, one `valid` input, LOST after one bad sample (the velocity case's limits).
TargetLossParams position_params() {
  TargetLossParams p = velocity_params();
  p.command = TargetLossParams::Command::kPosition;
  p.status_size = 0;
  p.reliability_size = 0;
  p.valid_size = 1;
  p.lost_cycles = 1;
  return p;
}

/// Steps the block by hand: output() then update() at t_k = k T with the given inputs.
class Stepper {
 public:
  explicit Stepper(const TargetLossGate& g) : g_(g), x_(g.initial_state()) {
    values_.resize(static_cast<size_t>(g.num_inputs()));
    for (int i = 0; i < g.num_inputs(); ++i) values_[static_cast<size_t>(i)].vector = Eigen::VectorXd::Zero(g.input_ports()[static_cast<size_t>(i)].size);
    out_.resize(2);
    out_[0].vector = Eigen::VectorXd::Zero(2);
    out_[1].vector = Eigen::VectorXd::Zero(1);
  }
  void set(const char* port, std::vector<double> v) {
    auto& e = values_[static_cast<size_t>(g_.input_index(port))].vector;
    for (size_t i = 0; i < v.size(); ++i) e[static_cast<Eigen::Index>(i)] = v[i];
  }
  /// Returns (pan, tilt, state) of sample k.
  std::array<double, 3> step() {
    const double t = k_ * T;
    std::vector<const model::PortValue*> in;
    for (auto& v : values_) in.push_back(&v);
    const model::InputPorts u(in);
    model::OutputPorts y(out_);
    g_.output(t, x_, u, y);
    Eigen::VectorXd next = x_.xd;
    g_.update(t, x_, u, next);
    x_.xd = next;
    ++k_;
    return {out_[0].vector[0], out_[0].vector[1], out_[1].vector[0]};
  }
  /// Leaves out the next n samples, as a fixed-rate loop does after an overrun.
  void skip(int n) { k_ += n; }

 private:
  const TargetLossGate& g_;
  model::BlockState x_;
  std::vector<model::PortValue> values_;
  std::vector<model::PortValue> out_;
  long long k_ = 0;
};

TEST(TargetLossGate, PassesTheCommandWhileTracking) {
  const TargetLossGate g(velocity_params());
  Stepper s(g);
  s.set("reliability", {0.9, 0.8});
  s.set("command", {0.7, -0.4});
  for (int k = 0; k < 5; ++k) {
    const auto y = s.step();
    EXPECT_EQ(y[0], 0.7);
    EXPECT_EQ(y[1], -0.4);
    EXPECT_EQ(y[2], 0.0);
  }
}

TEST(TargetLossGate, HoldRampsToZeroAtAMaxAfterNBadSamplesAndResumesAfterMGood) {
  const TargetLossGate g(velocity_params());
  Stepper s(g);
  s.set("reliability", {0.9, 0.9});
  s.set("command", {0.7, -0.3});
  s.step();  // k = 0 tracking: out 0.7, -0.3
  // k = 1: first bad sample (status left = 1): not yet LOST (N = 2): the command passes.
  s.set("status", {1.0, 0.0});
  auto y = s.step();
  EXPECT_EQ(y[2], 0.0);
  EXPECT_EQ(y[0], 0.7);
  // k = 2: second bad sample: LOST. Hold: desired 0, from 0.7 by at most a_max T = 0.2:
  // 0.5, 0.3, 0.1, 0.0; tilt from -0.3: -0.1, 0.0.
  const double pan[] = {0.5, 0.3, 0.1, 0.0, 0.0}, tilt[] = {-0.1, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    y = s.step();
    EXPECT_EQ(y[2], 1.0) << i;
    EXPECT_NEAR(y[0], pan[i], 1e-12) << i;
    EXPECT_NEAR(y[1], tilt[i], 1e-12) << i;
  }
  // Found again: one good sample keeps LOST (M = 2), the second resumes tracking.
  s.set("status", {0.0, 0.0});
  y = s.step();
  EXPECT_EQ(y[2], 1.0);
  EXPECT_EQ(y[0], 0.0);
  y = s.step();
  EXPECT_EQ(y[2], 0.0);
  EXPECT_EQ(y[0], 0.7);
  EXPECT_EQ(y[1], -0.3);
}

TEST(TargetLossGate, LowReliabilityCountsAsLostAndZeroThresholdIgnoresIt) {
  TargetLossParams p = velocity_params();
  {
    const TargetLossGate g(p);
    Stepper s(g);
    s.set("reliability", {0.9, 0.1});  // right below 0.2
    s.set("command", {0.1, 0.0});
    s.step();
    EXPECT_EQ(s.step()[2], 1.0);
  }
  p.min_reliability = 0.0;
  const TargetLossGate g(p);
  Stepper s(g);
  s.set("reliability", {0.0, 0.0});
  s.set("command", {0.1, 0.0});
  for (int k = 0; k < 4; ++k) EXPECT_EQ(s.step()[2], 0.0);
}

TEST(TargetLossGate, ReturnHomeApproachesByTheBrakingLawWithoutOvershoot) {
  TargetLossParams p = velocity_params();
  p.policy = ReacquirePolicy::kReturnHome;
  p.home = {0.5, 0.0};
  p.lost_cycles = 1;
  const TargetLossGate g(p);
  Stepper s(g);
  s.set("status", {1.0, 1.0});
  s.set("command", {0.0, 0.0});
  // Integrate the ideal unit (angle += rate T) and check every sample by the formulas:
  // e = 0.5 - q; r* = min(v_max, braking_velocity(e, 2, 0.1)); r = clamp(r*, r_prev +- 0.2).
  double q = 0.0, r_prev = 0.0;
  for (int k = 0; k < 60; ++k) {
    s.set("angles", {q, 0.0});
    const auto y = s.step();
    const double e = 0.5 - q;
    const double want = std::clamp(std::copysign(std::min(1.0, braking_velocity(std::abs(e), 2.0, T)), e), r_prev - 0.2, r_prev + 0.2);
    ASSERT_NEAR(y[0], want, 1e-12) << k;
    ASSERT_LE(std::abs(y[0] - r_prev), 0.2 + 1e-12) << "never faster than a_max T per sample";
    r_prev = y[0];
    q += y[0] * T;
    ASSERT_LE(q, 0.5 + 1e-12) << "no overshoot of home";
  }
  EXPECT_NEAR(q, 0.5, 1e-3);
  // First samples by hand: r = 0.2, 0.4 (ramp), then the braking law takes over near home.
}

TEST(TargetLossGate, SearchSweepsAboutWhereTheTargetWasLostInsideTheLimits) {
  TargetLossParams p = velocity_params();
  p.policy = ReacquirePolicy::kSearch;
  p.search_amplitude = {0.5, 0.0};
  p.search_period = 4.0;
  p.lost_cycles = 1;
  p.limits[0] = {-0.2, 1.0, 1.0, 2.0};  // the sweep's lower half is cut at -0.2
  const TargetLossGate g(p);
  Stepper s(g);
  s.set("status", {1.0, 0.0});
  double q = 0.1, lo = q, hi = q, r_prev = 0.0;
  for (int k = 0; k < 200; ++k) {
    s.set("angles", {q, 0.0});
    const auto y = s.step();
    ASSERT_LE(std::abs(y[0] - r_prev), 0.2 + 1e-12) << k;
    ASSERT_LE(std::abs(y[0]), 1.0 + 1e-12) << k;
    ASSERT_EQ(y[1], 0.0);  // no tilt amplitude: tilt holds
    r_prev = y[0];
    q += y[0] * T;
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  // The goal sweeps 0.1 + 0.5 sin(2 pi t / 4) clamped to [-0.2, 1.0]: the unit covers most of
  // [-0.2, 0.6] and never leaves the limits.
  EXPECT_GE(lo, -0.2 - 1e-9);
  EXPECT_LT(lo, -0.1);
  EXPECT_LE(hi, 0.6 + 1e-9);
  EXPECT_GT(hi, 0.5);
}

TEST(TargetLossGate, PositionCommandComesToRestFromItsRate) {
  const TargetLossGate g(position_params());
  Stepper s(g);
  s.set("valid", {1.0});
  // Tracking a reference moving at 0.5 rad/s: 0.00, 0.05, 0.10.
  for (int k = 0; k < 3; ++k) {
    s.set("command", {0.05 * k, 0.0});
    EXPECT_NEAR(s.step()[0], 0.05 * k, 1e-15);
  }
  // Lost (valid 0) at k = 3: the rate 0.5 ramps down by 0.2 per sample: 0.3, 0.1, 0.0, so the
  // reference goes 0.10 + 0.03 = 0.13, 0.14, 0.14, 0.14 whatever the controller says.
  s.set("valid", {0.0});
  s.set("command", {5.0, 5.0});
  const double want[] = {0.13, 0.14, 0.14, 0.14};
  for (double w : want) {
    const auto y = s.step();
    EXPECT_EQ(y[2], 1.0);
    EXPECT_NEAR(y[0], w, 1e-12);
    EXPECT_NEAR(y[1], 0.0, 1e-12);
  }
}

// After skipped periods the rate is the change over the time that passed, and the ramp and the
// reference's advance use that time too: nothing assumes the samples that never ran.
TEST(TargetLossGate, SkippedPeriodsCountInTheRateTheRampAndThePositionStep) {
  const TargetLossGate g(position_params());
  Stepper s(g);
  s.set("valid", {1.0});
  // A reference moving at 0.5 rad/s: 0.00, 0.05, 0.10 at k = 0, 1, 2; k = 3, 4 skipped; 0.25 at k = 5.
  for (int k = 0; k < 3; ++k) {
    s.set("command", {0.05 * k, 0.0});
    s.step();
  }
  s.skip(2);
  s.set("command", {0.25, 0.0});
  EXPECT_NEAR(s.step()[0], 0.25, 1e-15);
  // Lost at k = 6: the rate is (0.25 - 0.10) / 3T = 0.5 rad/s (dividing by T would give 1.5,
  // clamped to v_max = 1), ramped by a_max T = 0.2 to 0.3: the reference goes to 0.25 + 0.03.
  s.set("valid", {0.0});
  s.set("command", {5.0, 5.0});
  EXPECT_NEAR(s.step()[0], 0.28, 1e-12);
  // k = 7 skipped; at k = 8 two periods have passed: the ramp allows a_max 2T = 0.4, so the rate
  // reaches 0 and the reference stays at 0.28 (one period's ramp would leave 0.1 rad/s: 0.29).
  s.skip(1);
  EXPECT_NEAR(s.step()[0], 0.28, 1e-12);
  EXPECT_NEAR(s.step()[0], 0.28, 1e-12);
}

TEST(TargetLossGate, OutputAndUpdateComputeTheSameStep) {
  // output() at t_k returns the command update() stores as u_k (state kOutPan).
  const TargetLossGate g(velocity_params());
  model::BlockState x = g.initial_state();
  model::PortValue cmd{Eigen::Vector2d(0.3, 0.1), {}}, ang{Eigen::Vector2d(0.0, 0.0), {}}, st{Eigen::Vector2d(1.0, 1.0), {}},
      rel{Eigen::Vector2d(0.0, 0.0), {}};
  const model::PortValue* in[4] = {&cmd, &ang, &st, &rel};
  std::vector<model::PortValue> out(2);
  out[0].vector = Eigen::VectorXd::Zero(2);
  out[1].vector = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 6; ++k) {
    model::OutputPorts y(out);
    g.output(k * T, x, model::InputPorts(in), y);
    Eigen::VectorXd next = x.xd;
    g.update(k * T, x, model::InputPorts(in), next);
    EXPECT_EQ(next[TargetLossGate::kOutPan], out[0].vector[0]) << k;
    EXPECT_EQ(next[TargetLossGate::kLost], out[1].vector[0]) << k;
    x.xd = next;
  }
}

TEST(TargetLossGate, BadParametersAreNamed) {
  TargetLossParams p = velocity_params();
  p.lost_cycles = 0;
  EXPECT_THROW({ TargetLossGate g(p); }, std::invalid_argument);
  p = velocity_params();
  p.status_size = p.reliability_size = p.valid_size = 0;
  EXPECT_THROW({ TargetLossGate g(p); }, std::invalid_argument);
  EXPECT_THROW((void)reacquire_policy_from_string("wander"), std::invalid_argument);
}

TEST(TargetLossGate, ConfigKeysAreReadAndBadOnesNamed) {
  const auto doc = model::config::ConfigDocument::load_string(
      "lost_target: {lost_cycles: 4, found_cycles: 6, min_reliability: 0.3, policy: search, home_rad: [0.1, -0.1],\n"
      "  search: {amplitude_rad: [0.4, 0.1], period_s: 3.0},\n"
      "  limits: {pan: {min_rad: -1, max_rad: 1, max_velocity_rad_s: 2, max_acceleration_rad_s2: 8}, tilt: {max_rad: 0.5}}}\n",
      "test.yaml");
  const TargetLossParams p = TargetLossParams::from_yaml(doc.root().child("lost_target"), velocity_params());
  EXPECT_EQ(p.lost_cycles, 4);
  EXPECT_EQ(p.found_cycles, 6);
  EXPECT_EQ(p.min_reliability, 0.3);
  EXPECT_EQ(p.policy, ReacquirePolicy::kSearch);
  EXPECT_EQ(p.home[1], -0.1);
  EXPECT_EQ(p.search_amplitude[0], 0.4);
  EXPECT_EQ(p.search_period, 3.0);
  EXPECT_EQ(p.limits[0].acceleration_max, 8.0);
  EXPECT_EQ(p.limits[1].position_max, 0.5);
  EXPECT_EQ(p.limits[1].velocity_max, 1.0);  // the default kept
  const auto bad = model::config::ConfigDocument::load_string("lost_target: {policy: wander}\n", "bad.yaml");
  try {
    (void)TargetLossParams::from_yaml(bad.root().child("lost_target"), velocity_params());
    FAIL();
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lost_target.policy"), std::string::npos) << e.what();
  }
}

TEST(TargetLossGate, SwitchedOffItNeverGoesLostAndPassesEveryCommand) {
  // `enabled: false` (the papers' loops as written): status lost and reliability 0 for ten
  // samples, five times lost_cycles, and the command still passes bit for bit.
  const auto doc = model::config::ConfigDocument::load_string("lost_target: {enabled: false}\n", "off.yaml");
  const TargetLossParams p = TargetLossParams::from_yaml(doc.root().child("lost_target"), velocity_params());
  EXPECT_FALSE(p.enabled);
  const TargetLossGate g(p);
  Stepper s(g);
  s.set("status", {1.0, 1.0});
  s.set("reliability", {0.0, 0.0});
  for (int k = 0; k < 10; ++k) {
    s.set("command", {0.1 * k, -0.05 * k});
    const auto y = s.step();
    EXPECT_EQ(y[0], 0.1 * k) << k;
    EXPECT_EQ(y[1], -0.05 * k) << k;
    EXPECT_EQ(y[2], 0.0) << k;
  }
  EXPECT_TRUE(velocity_params().enabled) << "on by default";
}

}  // namespace
}  // namespace saccade::controllers
