// The command guard: the last check between the diagram's commands and the devices.
//
// Each cycle, after the loop has copied the diagram's exported outputs into the devices'
// command buffers and before any write(), the guard checks
//   * every element of every bound command is finite (NaN/inf -> trip), and
//   * each GuardRule on a named device signal s ("device.name": a state or a command):
//       value            min <= s_i <= max                        (position-type limits)
//       rate             |s_i[k] - s_i[k-1]| / dt <= max_rate      (velocity of a position,
//                                                                  acceleration of a velocity)
//       rate change      |r_i[k] - r_i[k-1]| / dt <= max_rate_change
//     with dt the nominal time between the two executed cycles (T, or a multiple after a
//     skipped period); the rate needs one previous cycle, the rate change two.
// So "position / velocity / acceleration limits" are rules on a position signal (min/max,
// max_rate, max_rate_change) or on a velocity signal (min/max = velocity, max_rate =
// acceleration). A trip is a safe stop: the loop stops every actuator and latches the fault.
// Messages are formatted at bind time, so check() neither allocates nor throws.
//
// CommandFilter is the extension point the safety supervisor (braking-distance velocity
// limiting, stale-command ramp-down) plugs into: a filter may modify commands in place or trip.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hw/loop_device.hpp"

namespace saccade::hw {

/// Outcome of a guard or filter check.
struct GuardTrip {
  bool tripped = false;
  std::string_view message;  ///< names the signal and the limit (storage owned by the filter)
  int element = -1;          ///< offending element of the signal
  double value = 0.0;        ///< offending value (the signal, its rate or its rate change)
};

/// A per-cycle check of the devices' commands (and states) between update and write.
class CommandFilter {
 public:
  virtual ~CommandFilter() = default;
  /// Resolves signal names against the loop's devices (configure time; may throw
  /// std::invalid_argument naming the signal).
  virtual void bind(const std::vector<LoopDevice*>& devices) = 0;
  /// Forgets history (called when the loop starts).
  virtual void reset() noexcept = 0;
  /// Checks (and may modify) the commands at nominal instant t, dt after the previous
  /// executed cycle (dt = 0 on the first). Real-time: no allocation, no exceptions.
  virtual GuardTrip check(double t, double dt) noexcept = 0;
  /// Told before check() when the loop skipped periods since the previous executed cycle (an
  /// overrun): that cycle's commands may have reached their devices late. Real-time.
  virtual void on_skipped_periods() noexcept {}
};

/// Limits on one device signal; unset limits are not checked.
struct GuardRule {
  std::string signal;  ///< "device.name" of a state or a command
  std::optional<double> min, max, max_rate, max_rate_change;
};

class CommandGuard final : public CommandFilter {
 public:
  /// @throws std::invalid_argument naming the signal if a limit is negative or min > max.
  explicit CommandGuard(std::vector<GuardRule> rules);

  /// @throws std::invalid_argument if a rule's signal is not "device.name" of a bound device
  /// (or is ambiguous: a state and a command of the same name).
  void bind(const std::vector<LoopDevice*>& devices) override;
  void reset() noexcept override;
  GuardTrip check(double t, double dt) noexcept override;

  [[nodiscard]] const std::vector<GuardRule>& rules() const { return rules_; }

 private:
  struct Bound {
    const Eigen::VectorXd* value = nullptr;
    Eigen::VectorXd previous, previous_rate;
    int history = 0;  // 0: none, 1: previous valid, 2: previous_rate valid too
    std::string non_finite, below_min, above_max, rate, rate_change;
  };
  struct CommandRef {
    const Eigen::VectorXd* value = nullptr;
    std::string message;
  };
  std::vector<GuardRule> rules_;
  std::vector<Bound> bound_;
  std::vector<CommandRef> commands_;
};

}  // namespace saccade::hw
