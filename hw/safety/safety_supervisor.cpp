// Per-cycle command shaping and trips of the safety supervisor; the rules are in
// safety_supervisor.hpp. Every message is formatted in bind(); a trip copies its message into
// a fixed buffer so the latched fault outlives the string it came from without allocating.
#include "hw/safety/safety_supervisor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hw/safety/braking.hpp"
#include "hw/safety/joint_limit_source.hpp"

namespace saccade::hw::safety {

namespace {
// Nominal instants k T are exact, but their differences are not (0.15 - 0.10 < 0.05): a stale
// age within this of the timeout counts as reached.
constexpr double kTimeEpsilon = 1e-9;

struct Signal {
  LoopDevice* device = nullptr;
  int index = -1;
  bool is_state = false;
};

Signal find_signal(const std::vector<LoopDevice*>& devices, const std::string& signal, const std::string& axis,
                   bool want_state) {
  const auto dot = signal.find('.');
  if (dot == std::string::npos) {
    throw std::invalid_argument(fmt::format("safety axis '{}': signal '{}' is not of the form device.name", axis, signal));
  }
  const std::string device = signal.substr(0, dot), name = signal.substr(dot + 1);
  for (LoopDevice* d : devices) {
    if (d->name() != device) continue;
    const auto& specs = want_state ? d->state_specs() : d->command_specs();
    for (size_t i = 0; i < specs.size(); ++i) {
      if (specs[i].name == name) return {d, static_cast<int>(i), want_state};
    }
    throw std::invalid_argument(fmt::format("safety axis '{}': device '{}' has no {} '{}'", axis, device,
                                            want_state ? "state" : "command", name));
  }
  throw std::invalid_argument(fmt::format("safety axis '{}': signal '{}': no device '{}' in the loop", axis, signal, device));
}
}  // namespace

std::string_view to_string(LimitAction a) { return a == LimitAction::kClamp ? "clamp" : "trip"; }

LimitAction limit_action_from_string(const std::string& text) {
  if (text == "clamp") return LimitAction::kClamp;
  if (text == "trip") return LimitAction::kTrip;
  throw std::invalid_argument("limit action must be 'clamp' or 'trip', got '" + text + "'");
}

std::string_view to_string(SupervisorState s) {
  switch (s) {
    case SupervisorState::kOk: return "ok";
    case SupervisorState::kLimiting: return "limiting";
    case SupervisorState::kStale: return "stale ramp-down";
    case SupervisorState::kFault: return "FAULT (latched)";
  }
  return "?";
}

void AxisLimits::validate(std::string_view axis) const {
  if (!std::isfinite(position_min) || !std::isfinite(position_max) || !(position_min < position_max)) {
    throw std::invalid_argument(fmt::format("safety axis '{}': position_min {} must be < position_max {} (finite)", axis,
                                            position_min, position_max));
  }
  if (!(velocity_max > 0.0) || !std::isfinite(velocity_max)) {
    throw std::invalid_argument(fmt::format("safety axis '{}': velocity_max must be > 0, got {}", axis, velocity_max));
  }
  if (!(acceleration_max > 0.0) || !std::isfinite(acceleration_max)) {
    throw std::invalid_argument(fmt::format("safety axis '{}': acceleration_max must be > 0, got {}", axis, acceleration_max));
  }
}

AxisLimits AxisLimits::from_yaml(const model::config::ConfigNode& node) {
  // Each bound is checked against its own key (finiteness is the reader's), so the message
  // names the limit that is wrong.
  AxisLimits l;
  l.position_min = node.get<double>("min_rad");
  l.position_max = node.get<double>("max_rad");
  if (!(l.position_min < l.position_max)) {
    node.fail("max_rad", fmt::format("({}) must be greater than min_rad ({})", l.position_max, l.position_min));
  }
  l.velocity_max = node.get_positive<double>("max_velocity_rad_s");
  l.acceleration_max = node.get_positive<double>("max_acceleration_rad_s2");
  node.build([&] { l.validate(node.path()); });
  return l;
}

void SafetyConfig::validate() const {
  if (axes.empty()) throw std::invalid_argument("safety: no supervised axes");
  for (const SupervisedAxis& a : axes) {
    if (a.name.empty()) throw std::invalid_argument("safety: an axis has no name");
    if (a.element < 0) throw std::invalid_argument(fmt::format("safety axis '{}': element must be >= 0", a.name));
    a.limits.validate(a.name);
  }
  if (!(stale_timeout >= 0.0)) throw std::invalid_argument("safety: stale_timeout must be >= 0");
  if (!(reaction_time >= 0.0)) throw std::invalid_argument("safety: reaction_time must be >= 0");
  if (!(stall.time >= 0.0) || !std::isfinite(stall.time)) throw std::invalid_argument("safety: stall time must be >= 0");
  if (!(stall.min_rate > 0.0) || !std::isfinite(stall.min_rate)) {
    throw std::invalid_argument("safety: stall minimum rate must be > 0");
  }
}

void SafetyConfig::read_policy(const model::config::ConfigNode& node) {
  if (const auto a = node.get_optional<std::string>("limit_action")) {
    try {
      limit_action = limit_action_from_string(*a);
    } catch (const std::invalid_argument& e) {
      node.fail("limit_action", e.what());
    }
  }
  stale_timeout = node.get_or<double>("stale_timeout_s", stale_timeout);
  if (!(stale_timeout >= 0.0)) node.fail("stale_timeout_s", "must be >= 0 (0: off)");
  reaction_time = node.get_or<double>("reaction_time_s", reaction_time);
  if (!(reaction_time >= 0.0)) node.fail("reaction_time_s", "must be >= 0 (0: one loop period)");
  stall.time = node.get_or<double>("stall_time_s", kDefaultStallTime);
  if (!(stall.time >= 0.0) || !std::isfinite(stall.time)) node.fail("stall_time_s", "must be >= 0 (0: off)");
  stall.min_rate = node.get_or<double>("stall_min_rate_rad_s", stall.min_rate);
  if (!(stall.min_rate > 0.0) || !std::isfinite(stall.min_rate)) node.fail("stall_min_rate_rad_s", "must be > 0");
  if (const auto r = node.optional_child("recovery")) recovery = RecoveryPolicy::from_yaml(*r);
}

SafetyConfig SafetyConfig::for_pan_tilt(const std::string& device, CommandKind kind, const AxisLimits& pan,
                                        const AxisLimits& tilt) {
  SafetyConfig c;
  c.command_kind = kind;
  const std::string command = device + (kind == CommandKind::kVelocity ? ".rate_command" : ".angle_command");
  c.axes.push_back({"pan", device + ".angle", command, 0, pan});
  c.axes.push_back({"tilt", device + ".angle", command, 1, tilt});
  return c;
}

SafetySupervisor::SafetySupervisor(SafetyConfig config) : config_(std::move(config)) {
  config_.validate();
  for (const SupervisedAxis& a : config_.axes) {
    Bound b;
    b.limits = a.limits;
    b.element = a.element;
    bound_.push_back(std::move(b));
  }
}

std::vector<GuardRule> SafetySupervisor::guard_rules(const SafetyConfig& config) {
  std::vector<GuardRule> rules;
  for (const SupervisedAxis& a : config.axes) {
    bool seen = false;
    for (const GuardRule& r : rules) seen = seen || r.signal == a.position_signal;
    if (!seen) rules.push_back(GuardRule{a.position_signal, {}, {}, {}, {}});
  }
  return rules;
}

void SafetySupervisor::bind(const std::vector<LoopDevice*>& devices) {
  const bool velocity = config_.command_kind == CommandKind::kVelocity;
  for (size_t i = 0; i < config_.axes.size(); ++i) {
    const SupervisedAxis& a = config_.axes[i];
    Bound& b = bound_[i];
    const Signal p = find_signal(devices, a.position_signal, a.name, true);
    const Signal c = find_signal(devices, a.command_signal, a.name, false);
    if (p.device != c.device) {
      throw std::invalid_argument(fmt::format("safety axis '{}': position '{}' and command '{}' belong to different devices",
                                              a.name, a.position_signal, a.command_signal));
    }
    const model::PortSpec& ps = p.device->state_specs()[static_cast<size_t>(p.index)];
    const model::PortSpec& cs = c.device->command_specs()[static_cast<size_t>(c.index)];
    if (a.element >= ps.size || a.element >= cs.size) {
      throw std::invalid_argument(fmt::format("safety axis '{}': element {} out of range ('{}' has {}, '{}' has {})", a.name,
                                              a.element, a.position_signal, ps.size, a.command_signal, cs.size));
    }
    const char* want = velocity ? "rad/s" : "rad";
    if (ps.unit != "rad" || cs.unit != want) {
      throw std::invalid_argument(fmt::format("safety axis '{}': '{}' must be in rad (is {}) and '{}' in {} (is {})", a.name,
                                              a.position_signal, ps.unit, a.command_signal, want, cs.unit));
    }
    b.position = &p.device->state_value(p.index);
    b.command = &c.device->command_value(c.index);
    b.limits = a.limits;
    if (const auto* source = dynamic_cast<const JointLimitSource*>(p.device)) {
      if (const auto range = source->joint_range(ps.name, a.element)) {
        b.limits.position_min = std::max(b.limits.position_min, range->position_min);
        b.limits.position_max = std::min(b.limits.position_max, range->position_max);
        if (range->velocity_max > 0.0) b.limits.velocity_max = std::min(b.limits.velocity_max, range->velocity_max);
      }
    }
    if (!(b.limits.position_min < b.limits.position_max)) {
      throw std::invalid_argument(fmt::format(
          "safety axis '{}': configured [{}, {}] rad and the device's range do not overlap", a.name, a.limits.position_min,
          a.limits.position_max));
    }
    const AxisLimits& l = b.limits;
    b.non_finite = fmt::format("supervisor: axis '{}' position '{}' is not finite", a.name, a.position_signal);
    b.velocity = fmt::format("supervisor: axis '{}' velocity command above {} rad/s", a.name, l.velocity_max);
    b.acceleration = fmt::format("supervisor: axis '{}' command acceleration above {} rad/s^2", a.name, l.acceleration_max);
    b.position_range = fmt::format("supervisor: axis '{}' position command outside [{}, {}] rad", a.name, l.position_min,
                                   l.position_max);
    b.speed = fmt::format("supervisor: axis '{}' position command moves faster than {} rad/s", a.name, l.velocity_max);
    b.stalled = fmt::format("supervisor: axis '{}' stalled: commanded to move for {} s but moved less than {} rad "
                            "(unpowered, blocked or ignoring its goals)",
                            a.name, config_.stall.time, config_.stall.tolerance());
  }
  reset();
}

void SafetySupervisor::reset() noexcept {
  for (Bound& b : bound_) {
    b.history = false;
    b.last_request = b.last_output = b.request_since = 0.0;
    b.stall.reset();
  }
  state_.store(static_cast<int>(faulted_.load() ? SupervisorState::kFault : SupervisorState::kOk));
}

std::string_view SafetySupervisor::fault_message() const {
  return faulted_.load() ? std::string_view(fault_text_.data(), fault_size_) : std::string_view{};
}

void SafetySupervisor::reset_fault() noexcept {
  faulted_.store(false);
  fault_size_ = latched_size_ = 0;
  state_.store(static_cast<int>(SupervisorState::kOk));
}

void SafetySupervisor::latch(std::string_view message) noexcept {
  if (faulted_.load()) return;
  (void)trip(message, -1, 0.0);
}

bool SafetySupervisor::stalled(Bound& b, double t) noexcept {
  if (!config_.stall.enabled()) return false;
  const double p = (*b.position)[b.element];
  // The direction the axis is commanded to move in (stall_rule.hpp), 0 where it is not.
  const double move = config_.command_kind == CommandKind::kVelocity ? b.last_output : b.last_output - p;
  const double least = config_.command_kind == CommandKind::kVelocity ? config_.stall.min_rate : config_.stall.tolerance();
  const int direction = !b.history || !(std::abs(move) >= least) ? 0 : (move > 0.0 ? 1 : -1);
  return b.stall.update(config_.stall, t, p, direction);
}

void SafetySupervisor::on_skipped_periods() noexcept {
  for (Bound& b : bound_) b.stall.reset();
}

GuardTrip SafetySupervisor::trip(std::string_view message, int element, double value) noexcept {
  fault_size_ = std::min(message.size(), kMessageSize);
  std::memcpy(fault_text_.data(), message.data(), fault_size_);
  static constexpr std::string_view kPrefix = "supervisor: latched fault (reset_fault() required) after: ";
  latched_size_ = std::min(kPrefix.size() + fault_size_, latched_text_.size());
  std::memcpy(latched_text_.data(), kPrefix.data(), kPrefix.size());
  std::memcpy(latched_text_.data() + kPrefix.size(), fault_text_.data(), latched_size_ - kPrefix.size());
  ++counters_.trips;
  faulted_.store(true);
  state_.store(static_cast<int>(SupervisorState::kFault));
  return {true, std::string_view(fault_text_.data(), fault_size_), element, value};
}

bool SafetySupervisor::check_velocity(Bound& b, double t, double dt) noexcept {
  const AxisLimits& l = b.limits;
  const double p = (*b.position)[b.element];
  double& command = (*b.command)[b.element];
  const double r = command;
  if (config_.limit_action == LimitAction::kTrip) {
    if (std::abs(r) > l.velocity_max) {
      pending_trip_ = &b.velocity;
      pending_value_ = r;
      return false;
    }
    if (b.history && dt > 0.0 && std::abs(r - b.last_request) / dt > l.acceleration_max) {
      pending_trip_ = &b.acceleration;
      pending_value_ = (r - b.last_request) / dt;
      return false;
    }
  }
  // Stale: the request has been bit-identical since request_since.
  if (!b.history || r != b.last_request) b.request_since = t;
  b.last_request = r;
  const bool stale = config_.stale_timeout > 0.0 && t - b.request_since + kTimeEpsilon >= config_.stale_timeout;
  double target = stale ? 0.0 : r;
  if (stale) {
    ++counters_.stale_cycles;
    stale_ = true;
  }
  if (std::abs(target) > l.velocity_max) {
    target = std::copysign(l.velocity_max, target);
    ++counters_.velocity_clamps;
    limited_ = true;
  }
  const double previous = b.history ? b.last_output : 0.0;
  const double step = l.acceleration_max * dt;
  const double ramped = std::clamp(target, previous - step, previous + step);
  if (ramped != target && !stale) {
    ++counters_.acceleration_clamps;
    limited_ = true;
  }
  target = ramped;
  const double tau = config_.reaction_time > 0.0 ? config_.reaction_time : dt;
  if (target != 0.0) {
    const double d = target > 0.0 ? l.position_max - p : p - l.position_min;
    const double v_brake = braking_velocity(d, l.acceleration_max, tau);
    if (std::abs(target) > v_brake) {
      target = std::copysign(v_brake, target);
      ++counters_.braking_limited;
      limited_ = true;
    }
  }
  command = target;
  b.last_output = target;
  b.history = true;
  return true;
}

bool SafetySupervisor::check_position(Bound& b, double dt) noexcept {
  const AxisLimits& l = b.limits;
  double& command = (*b.command)[b.element];
  const double r = command;
  const double previous = b.history ? b.last_output : (*b.position)[b.element];
  if (config_.limit_action == LimitAction::kTrip) {
    if (r < l.position_min || r > l.position_max) {
      pending_trip_ = &b.position_range;
      pending_value_ = r;
      return false;
    }
    if (b.history && dt > 0.0 && std::abs(r - previous) / dt > l.velocity_max) {
      pending_trip_ = &b.speed;
      pending_value_ = (r - previous) / dt;
      return false;
    }
  }
  double target = std::clamp(r, l.position_min, l.position_max);
  if (target != r) {
    ++counters_.position_clamps;
    limited_ = true;
  }
  const double step = l.velocity_max * dt;
  const double moved = std::clamp(target, previous - step, previous + step);
  if (moved != target && b.history) {
    ++counters_.velocity_clamps;
    limited_ = true;
  }
  command = moved;
  b.last_output = moved;
  b.history = true;
  return true;
}

GuardTrip SafetySupervisor::check(double t, double dt) noexcept {
  if (faulted_.load()) return {true, std::string_view(latched_text_.data(), latched_size_), -1, 0.0};
  limited_ = stale_ = false;
  for (Bound& b : bound_) {
    if (!std::isfinite((*b.position)[b.element])) return trip(b.non_finite, b.element, (*b.position)[b.element]);
    if (stalled(b, t)) {
      ++counters_.stalls;
      return trip(b.stalled, b.element, b.stall.moved((*b.position)[b.element]));
    }
    const bool ok = config_.command_kind == CommandKind::kVelocity ? check_velocity(b, t, dt) : check_position(b, dt);
    if (!ok) return trip(*pending_trip_, b.element, pending_value_);
  }
  const SupervisorState s = stale_ ? SupervisorState::kStale : limited_ ? SupervisorState::kLimiting : SupervisorState::kOk;
  state_.store(static_cast<int>(s));
  return {};
}

}  // namespace saccade::hw::safety
