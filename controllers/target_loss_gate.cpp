// The lost-target rule's one step (target_loss_gate.hpp has the equations). output() and
// update() both call step(): the same computation, so the command sent at t_k is the one the
// state remembers as u_k.
#include "controllers/target_loss_gate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "controllers/braking.hpp"

namespace saccade::controllers {

std::string_view to_string(ReacquirePolicy p) {
  switch (p) {
    case ReacquirePolicy::kHold: return "hold";
    case ReacquirePolicy::kReturnHome: return "return_home";
    case ReacquirePolicy::kSearch: return "search";
  }
  return "?";
}

ReacquirePolicy reacquire_policy_from_string(std::string_view text) {
  if (text == "hold") return ReacquirePolicy::kHold;
  if (text == "return_home") return ReacquirePolicy::kReturnHome;
  if (text == "search") return ReacquirePolicy::kSearch;
  throw std::invalid_argument(fmt::format("must be hold, return_home or search, got '{}'", text));
}

void TargetLossParams::validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument("lost_target: " + m); };
  if (!(period > 0.0) || !std::isfinite(period)) fail("period must be > 0");
  if (!(offset >= 0.0) || !std::isfinite(offset)) fail("offset must be >= 0");
  if (status_size < 0 || reliability_size < 0 || valid_size < 0) fail("input sizes must be >= 0");
  if (status_size + reliability_size + valid_size == 0) fail("needs at least one of status, reliability, valid");
  if (lost_cycles < 1) fail("lost_cycles must be >= 1");
  if (found_cycles < 1) fail("found_cycles must be >= 1");
  if (!(min_reliability >= 0.0) || !std::isfinite(min_reliability)) fail("min_reliability must be >= 0");
  if (!(search_period > 0.0) || !std::isfinite(search_period)) fail("search.period_s must be > 0");
  const char* axis[2] = {"pan", "tilt"};
  for (int i = 0; i < 2; ++i) {
    const LossAxisLimits& l = limits[static_cast<size_t>(i)];
    if (!std::isfinite(l.position_min) || !std::isfinite(l.position_max) || !(l.position_min < l.position_max)) {
      fail(fmt::format("{}: position_min must be < position_max (finite)", axis[i]));
    }
    if (!(l.velocity_max > 0.0) || !std::isfinite(l.velocity_max)) fail(fmt::format("{}: velocity_max must be > 0", axis[i]));
    if (!(l.acceleration_max > 0.0) || !std::isfinite(l.acceleration_max)) {
      fail(fmt::format("{}: acceleration_max must be > 0", axis[i]));
    }
    if (!std::isfinite(home[static_cast<size_t>(i)])) fail("home_rad must be finite");
    if (!(search_amplitude[static_cast<size_t>(i)] >= 0.0) || !std::isfinite(search_amplitude[static_cast<size_t>(i)])) {
      fail("search.amplitude_rad must be >= 0");
    }
  }
}

TargetLossParams TargetLossParams::from_yaml(const model::config::ConfigNode& node, TargetLossParams p) {
  p.enabled = node.get_or<bool>("enabled", p.enabled);
  p.lost_cycles = node.get_or<int>("lost_cycles", p.lost_cycles);
  if (p.lost_cycles < 1) node.fail("lost_cycles", "must be >= 1");
  p.found_cycles = node.get_or<int>("found_cycles", p.found_cycles);
  if (p.found_cycles < 1) node.fail("found_cycles", "must be >= 1");
  p.min_reliability = node.get_or<double>("min_reliability", p.min_reliability);
  if (!(p.min_reliability >= 0.0) || !std::isfinite(p.min_reliability)) node.fail("min_reliability", "must be >= 0");
  if (const auto policy = node.get_optional<std::string>("policy")) {
    try {
      p.policy = reacquire_policy_from_string(*policy);
    } catch (const std::invalid_argument& e) {
      node.fail("policy", e.what());
    }
  }
  if (node.has("home_rad")) {
    const auto h = node.get_numbers("home_rad", 2);
    p.home = {h[0], h[1]};
    if (!std::isfinite(h[0]) || !std::isfinite(h[1])) node.fail("home_rad", "must be finite");
  }
  if (const auto s = node.optional_child("search")) {
    if (s->has("amplitude_rad")) {
      const auto a = s->get_numbers("amplitude_rad", 2);
      if (!(a[0] >= 0.0 && a[1] >= 0.0 && std::isfinite(a[0]) && std::isfinite(a[1]))) s->fail("amplitude_rad", "must be >= 0");
      p.search_amplitude = {a[0], a[1]};
    }
    p.search_period = s->get_or<double>("period_s", p.search_period);
    if (!(p.search_period > 0.0) || !std::isfinite(p.search_period)) s->fail("period_s", "must be > 0");
  }
  if (const auto lim = node.optional_child("limits")) {
    const char* axis[2] = {"pan", "tilt"};
    for (size_t i = 0; i < 2; ++i) {
      const auto found = lim->optional_child(axis[i]);
      if (!found) continue;
      const model::config::ConfigNode& a = *found;
      LossAxisLimits& l = p.limits[i];
      l.position_min = a.get_or<double>("min_rad", l.position_min);
      l.position_max = a.get_or<double>("max_rad", l.position_max);
      l.velocity_max = a.get_or<double>("max_velocity_rad_s", l.velocity_max);
      l.acceleration_max = a.get_or<double>("max_acceleration_rad_s2", l.acceleration_max);
      if (!std::isfinite(l.position_min) || !std::isfinite(l.position_max) || !(l.position_min < l.position_max)) {
        a.fail("min_rad", "must be < max_rad (finite)");
      }
      if (!(l.velocity_max > 0.0) || !std::isfinite(l.velocity_max)) a.fail("max_velocity_rad_s", "must be > 0");
      if (!(l.acceleration_max > 0.0) || !std::isfinite(l.acceleration_max)) a.fail("max_acceleration_rad_s2", "must be > 0");
    }
  }
  return p;
}

TargetLossGate::TargetLossGate(TargetLossParams params) : p_(std::move(params)) {
  p_.validate();
  const std::string unit = p_.command == TargetLossParams::Command::kVelocity ? "rad/s" : "rad";
  in_command_ = declare_input(model::PortSpec::vector("command", 2, unit));
  in_angles_ = declare_input(model::PortSpec::vector("angles", 2, "rad"));
  if (p_.status_size > 0) in_status_ = declare_input(model::PortSpec::vector("status", p_.status_size, "1"));
  if (p_.reliability_size > 0) in_reliability_ = declare_input(model::PortSpec::vector("reliability", p_.reliability_size, "1"));
  if (p_.valid_size > 0) in_valid_ = declare_input(model::PortSpec::vector("valid", p_.valid_size, "1"));
  declare_output(model::PortSpec::vector("command", 2, unit));
  declare_output(model::PortSpec::vector("state", 1, "1"));
  declare_discrete_state(kStateSize);
}

bool TargetLossGate::bad(const model::InputPorts& u) const {
  if (in_status_ >= 0 && (u[in_status_].array() != 0.0).any()) return true;
  if (in_reliability_ >= 0 && p_.min_reliability > 0.0 && (u[in_reliability_].array() < p_.min_reliability).any()) return true;
  if (in_valid_ >= 0 && (u[in_valid_].array() <= 0.5).any()) return true;
  return false;
}

void TargetLossGate::step(double t, const Eigen::VectorXd& x, const model::InputPorts& u,
                          Eigen::Ref<Eigen::VectorXd> n) const {
  const bool velocity = p_.command == TargetLossParams::Command::kVelocity;
  const bool was_lost = x[kLost] != 0.0, history = x[kHistory] != 0.0;
  // The time since the previous sample in whole periods (exactly T in simulation; k T after a
  // loop skipped k - 1 periods), see the header.
  const double elapsed_periods = history ? std::max(1.0, std::round((t - x[kLastTime]) / p_.period)) : 1.0;
  const double T = p_.period * elapsed_periods;
  const bool is_bad = p_.enabled && bad(u);
  n = x;
  n[kBadRun] = is_bad ? x[kBadRun] + 1.0 : 0.0;
  n[kGoodRun] = is_bad ? 0.0 : x[kGoodRun] + 1.0;
  const bool lost = was_lost ? n[kGoodRun] < p_.found_cycles : n[kBadRun] >= p_.lost_cycles;
  n[kLost] = lost ? 1.0 : 0.0;
  const Eigen::VectorXd& command = u[in_command_];
  const Eigen::VectorXd& angles = u[in_angles_];
  if (lost && !was_lost) {
    n[kLostTime] = t;
    for (int i = 0; i < 2; ++i) n[kAnchorPan + i] = velocity || !history ? angles[i] : x[kOutPan + i];
  }
  for (int i = 0; i < 2; ++i) {
    const LossAxisLimits& l = p_.limits[static_cast<size_t>(i)];
    const double out_prev = history ? x[kOutPan + i] : (velocity ? 0.0 : angles[i]);
    const double rate_prev = history ? x[kRatePan + i] : 0.0;
    if (!lost) {
      n[kOutPan + i] = command[i];
      n[kRatePan + i] = velocity ? command[i] : (history ? (command[i] - out_prev) / T : 0.0);
      continue;
    }
    double desired = 0.0;
    if (p_.policy != ReacquirePolicy::kHold) {
      double goal = p_.home[static_cast<size_t>(i)];
      if (p_.policy == ReacquirePolicy::kSearch) {
        const double tau = t - n[kLostTime];
        goal = n[kAnchorPan + i] + p_.search_amplitude[static_cast<size_t>(i)] * std::sin(2.0 * std::numbers::pi * tau / p_.search_period);
      }
      goal = std::clamp(goal, l.position_min, l.position_max);
      const double e = goal - (velocity ? angles[i] : out_prev);
      desired = std::copysign(std::min(l.velocity_max, braking_velocity(std::abs(e), l.acceleration_max, p_.period)), e);
    }
    const double from = std::clamp(rate_prev, -l.velocity_max, l.velocity_max);
    const double step = l.acceleration_max * T;
    const double rate = std::clamp(desired, from - step, from + step);
    n[kRatePan + i] = rate;
    n[kOutPan + i] = velocity ? rate : out_prev + rate * T;
  }
  n[kHistory] = 1.0;
  n[kLastTime] = t;
}

void TargetLossGate::update(double t, const model::BlockState& x, const model::InputPorts& u,
                            Eigen::Ref<Eigen::VectorXd> xd_next) const {
  step(t, x.xd, u, xd_next);
}

void TargetLossGate::output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const {
  Eigen::Matrix<double, kStateSize, 1> next;
  step(t, x.xd, u, next);
  y[0][0] = next[kOutPan];
  y[0][1] = next[kOutTilt];
  y[1][0] = next[kLost];
}

void TargetLossGate::output_and_update(double t, const model::BlockState& x, const model::InputPorts& u,
                                       model::OutputPorts& y, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  step(t, x.xd, u, xd_next);
  y[0][0] = xd_next[kOutPan];
  y[0][1] = xd_next[kOutTilt];
  y[1][0] = xd_next[kLost];
}

}  // namespace saccade::controllers
