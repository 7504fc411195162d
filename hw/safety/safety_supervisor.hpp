// The safety supervisor: a CommandFilter that runs every cycle between the blocks and the
// devices and shapes (or refuses) the commands of supervised axes so the unit stays inside its
// limits. It runs after the loop's CommandGuard, which already turns a non-finite command or a
// non-finite supervised position (guard_rules() adds those) into a safe stop.
//
// Per axis i with measured position p (a device state element), requested command r (a device
// command element, overwritten with the supervised command u), limits [p_min, p_max],
// v_max, a_max, reaction time tau (configured, or the nominal dt of the cycle) and the
// nominal time dt since the previous cycle (0 on the first):
//
// Velocity commands (rad/s):
//   1. trip mode only:   |r| > v_max, or |r - r_prev| / dt > a_max  -> trip (latched fault)
//   2. stale command:    r bit-identical since t_c and t - t_c >= stale_timeout -> target 0
//   3. velocity limit:   target = clamp(target, -v_max, v_max)       (counted)
//   4. acceleration:     target = clamp(target, u_prev - a_max dt, u_prev + a_max dt)
//                        (counted unless it is the stale ramp; u_prev = 0 before the first
//                        cycle, as the unit is halted at activation, so the first output is 0)
//   5. braking distance: d = p_max - p (target > 0) or p - p_min (target < 0);
//                        |target| <= braking_velocity(d, a_max, tau)  (hw/safety/braking.hpp)
//                        (counted; it may decelerate harder than a_max when the axis is found
//                        above the braking curve: the limit wins over smoothness)
//   u = target
// So a stale command ramps to 0 at a_max (u_k = u_{k-1} - a_max dt toward 0), and a command
// that would carry the axis across a limit stops it short of it.
//
// Position commands (rad): trip mode: r outside [p_min, p_max] or |r - u_prev| / dt > v_max
// trips; otherwise u = clamp(clamp(r, p_min, p_max), u_prev - v_max dt, u_prev + v_max dt)
// with u_prev = p on the first cycle (hold where the axis is). No stale ramp (a held position
// is safe) and no acceleration limit (the device's profile applies).
//
// Limits used are the tighter of the configured ones and the device's (JointLimitSource),
// resolved at bind(); effective_limits() reports them.
//
// Stalled axis (both kinds; hw/safety/stall_rule.hpp, off with stall.time = 0): an axis
// commanded to move for stall.time that moved less than stall.tolerance() trips ("axis 'pan'
// stalled ..."): a unit that answers but does not move. A loop overrun (skipped periods)
// restarts the window: the command of the cycle before it may have reached the unit only just
// now, so a loaded machine is not taken for a stalled axis; the rule then needs stall.time of
// cycles on time.
//
// A fault found outside the supervisor (a device's kDeactivate, e.g. a tripped servo bus
// watchdog) is latched here too by latch() (SupervisedLoop does it after a safe stop), so
// every fault needs the same explicit reset_fault().
//
// A trip latches the supervisor's fault: every later check() trips again ("latched fault")
// until reset_fault() is called, whatever the loop does (a restarted loop calls reset(), which
// forgets history but not the fault). Trip messages are copied into fixed buffers, so check()
// neither allocates nor throws.
#pragma once

#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hw/command_guard.hpp"
#include "hw/loop_device.hpp"
#include "hw/safety/recovery_policy.hpp"
#include "hw/safety/stall_rule.hpp"
#include "model/config/yaml_config.hpp"

namespace saccade::hw::safety {

/// What a velocity / acceleration (position-mode: position / speed) violation does.
enum class LimitAction {
  kClamp,  ///< clamp and count
  kTrip,   ///< safe stop and latch the fault
};
/// "clamp" / "trip".
std::string_view to_string(LimitAction a);
/// @throws std::invalid_argument for any other text.
LimitAction limit_action_from_string(const std::string& text);

/// What the supervised command elements are.
enum class CommandKind { kVelocity, kPosition };

/// Limits of one axis (SI).
struct AxisLimits {
  double position_min = 0.0;      ///< rad
  double position_max = 0.0;      ///< rad
  double velocity_max = 0.0;      ///< rad/s, > 0
  double acceleration_max = 0.0;  ///< rad/s^2, > 0 (velocity commands)

  /// @throws std::invalid_argument naming `axis` and the field.
  void validate(std::string_view axis) const;
  /// Reads {min_rad, max_rad, max_velocity_rad_s, max_acceleration_rad_s2}.
  /// @throws model::config::ConfigError naming file and key.
  static AxisLimits from_yaml(const model::config::ConfigNode& node);
};

/// One supervised axis: which signals it uses and its limits.
struct SupervisedAxis {
  std::string name;             ///< for messages ("pan")
  std::string position_signal;  ///< "device.state" holding the measured position [rad]
  std::string command_signal;   ///< "device.command" of the same device [rad/s or rad]
  int element = 0;              ///< element of both signals
  AxisLimits limits;
};

struct SafetyConfig {
  /// stall_time_s when a config does not give it [s].
  static constexpr double kDefaultStallTime = 0.5;

  std::vector<SupervisedAxis> axes;
  CommandKind command_kind = CommandKind::kVelocity;
  LimitAction limit_action = LimitAction::kClamp;
  double stale_timeout = 0.0;  ///< s; 0: no stale-command ramp-down
  double reaction_time = 0.0;  ///< s, tau of the braking rule; 0: the cycle's nominal dt
  StallParams stall;           ///< stalled-axis rule; off (time 0) unless configured
  RecoveryPolicy recovery;     ///< restarts after a lost link (the run harness's; off by default)

  /// @throws std::invalid_argument naming the axis and field.
  void validate() const;
  /// Reads the policy keys {limit_action, stale_timeout_s, reaction_time_s, stall_time_s,
  /// stall_min_rate_rad_s, recovery (recovery_policy.hpp)} (all optional; stall_time_s defaults to kDefaultStallTime here,
  /// 0 switches the rule off).
  /// @throws model::config::ConfigError naming file and key.
  void read_policy(const model::config::ConfigNode& node);
  /// The two axes of a pan-tilt LoopDevice (hw/pan_tilt_loop_device.hpp): position state
  /// "angle", command "rate_command" (velocity) or "angle_command" (position), elements 0, 1.
  static SafetyConfig for_pan_tilt(const std::string& device, CommandKind kind, const AxisLimits& pan,
                                   const AxisLimits& tilt);
};

/// Interventions so far (loop thread; read them after run()).
struct SafetyCounters {
  long long velocity_clamps = 0;      ///< commands clamped at v_max (position mode: speed clamps)
  long long acceleration_clamps = 0;  ///< commands clamped at a_max
  long long braking_limited = 0;      ///< commands reduced by the braking-distance rule
  long long position_clamps = 0;      ///< position commands clamped into the limits
  long long stale_cycles = 0;         ///< cycles an axis spent in the stale ramp-down
  long long trips = 0;
  long long stalls = 0;               ///< stalled-axis trips
};

/// Coarse state for a status line (readable from any thread).
enum class SupervisorState {
  kOk,        ///< commands passed unchanged in the last cycle
  kLimiting,  ///< some command was clamped or braked in the last cycle
  kStale,     ///< some axis is ramping down a stale command
  kFault,     ///< latched fault: reset_fault() needed
};
std::string_view to_string(SupervisorState s);

class SafetySupervisor final : public CommandFilter {
 public:
  /// @throws std::invalid_argument (SafetyConfig::validate).
  explicit SafetySupervisor(SafetyConfig config);

  /// Resolves the axes' signals; intersects the limits with the devices' (JointLimitSource).
  /// @throws std::invalid_argument naming the axis and signal (unknown device, not a state /
  /// command, element out of range, wrong unit, empty effective range).
  void bind(const std::vector<LoopDevice*>& devices) override;
  /// Forgets history (not the latched fault).
  void reset() noexcept override;
  GuardTrip check(double t, double dt) noexcept override;
  /// An overrun: every axis's stalled-axis window restarts (a late loop delivered its commands
  /// late, so the time since the window began is not time the unit was commanded).
  void on_skipped_periods() noexcept override;

  /// Rules the loop's CommandGuard needs so a non-finite supervised position is a safe stop
  /// (no limits: finiteness only). Append them to LoopConfig::guard.
  [[nodiscard]] static std::vector<GuardRule> guard_rules(const SafetyConfig& config);

  [[nodiscard]] bool faulted() const { return faulted_.load(); }
  /// The message of the trip that latched the fault (empty if none).
  [[nodiscard]] std::string_view fault_message() const;
  /// Latches a fault found elsewhere (a device's safe stop), copying `message` (truncated to
  /// a fixed buffer); a fault already latched is kept. No allocation.
  void latch(std::string_view message) noexcept;
  /// Explicit operator reset of the latched fault.
  void reset_fault() noexcept;

  [[nodiscard]] SupervisorState state() const { return static_cast<SupervisorState>(state_.load()); }
  [[nodiscard]] const SafetyCounters& counters() const { return counters_; }
  [[nodiscard]] const SafetyConfig& config() const { return config_; }
  /// Limits in use for axis i (after bind(); the configured ones before).
  [[nodiscard]] const AxisLimits& effective_limits(int axis) const { return bound_[static_cast<size_t>(axis)].limits; }

 private:
  static constexpr std::size_t kMessageSize = 256;
  struct Bound {
    const Eigen::VectorXd* position = nullptr;
    Eigen::VectorXd* command = nullptr;
    int element = 0;
    AxisLimits limits;
    bool history = false;
    double last_request = 0.0, request_since = 0.0, last_output = 0.0;
    StallRule stall;
    std::string non_finite, velocity, acceleration, position_range, speed, stalled;
  };
  GuardTrip trip(std::string_view message, int element, double value) noexcept;
  /// The stalled-axis rule for b at t (before its command is shaped); true if stalled.
  bool stalled(Bound& b, double t) noexcept;
  bool check_velocity(Bound& b, double t, double dt) noexcept;
  bool check_position(Bound& b, double dt) noexcept;

  SafetyConfig config_;
  std::vector<Bound> bound_;
  SafetyCounters counters_;
  std::atomic<bool> faulted_{false};
  std::atomic<int> state_{static_cast<int>(SupervisorState::kOk)};
  std::array<char, kMessageSize> fault_text_{};
  std::size_t fault_size_ = 0;
  std::array<char, kMessageSize + 64> latched_text_{};
  std::size_t latched_size_ = 0;
  // Set by check_velocity/check_position when a request violates a limit in trip mode.
  const std::string* pending_trip_ = nullptr;
  double pending_value_ = 0.0;
  bool limited_ = false, stale_ = false;
};

}  // namespace saccade::hw::safety
