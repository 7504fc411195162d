// The fixed-rate loop: ros2_control's read / update / write cycle over the discrete part of a
// Diagram, against LoopDevices, on absolute deadlines of an injected Clock.
//
// Cycle for slot k (deadline D_k = t0 + k T in integer ns, nominal instant t_k = k T in s; t0 is
// the instant run() starts, or the base set by start_next_run_at()):
//
//   sleep_until(D_k); w = now()
//   stop flag set?  -> stop (kStopRequested);   watchdog tripped? -> safe stop (kWatchdog)
//   read:   every device read(t_k, T); copy its bound states (vectors; frames as headers) into
//           the exported inputs
//   update: model::DiscreteStepper, the Simulator's and replay's stepper: the first cycle of a
//           run evaluates every output once (start), a cycle after skipped periods drops their
//           instants (resume_at); then the sampled blocks due at the NOMINAL t_k are
//           evaluated and updated, and the exported outputs evaluated (held outputs of
//           sampled blocks, fresh stateless ones)
//   guard:  copy exported outputs into the bound device commands; every CommandFilter
//           (CommandGuard first) checks them -> trip = safe stop (kGuard), nothing written
//   write:  every device write(t_k, T); e = now(); watchdog heartbeat; observer
//   overrun (e > D_{k+1}):  skip:     next slot j = the first with D_j > e; j - k - 1 periods
//                                     are skipped (counted) and their instants never run;
//                           catch_up: next slot k + 1 at once (its deadline has passed)
//
// Blocks always see t_k = k T and their own nominal periods; measured times only feed
// LoopStats. Every sampled block's period and offset must be whole multiples of T (checked
// at configure). The diagram may not have continuous state: plants live in devices
// (SimulatedMotorDevice). A device status kDeactivate, max_consecutive_errors kError in a
// row, a guard trip or a watchdog trip is a *safe stop*: emergency_stop() on every actuator,
// deactivate() on every active device, and the fault latched on the actuators and on the
// failing device. A normal end (slot limit, stop flag, request_stop) deactivates every device
// (which leaves actuators safe, by the LoopDevice contract) without latching.
//
// Binding (configure): a device listed in LoopConfig::bindings maps exactly the listed
// (device state -> diagram input) and (device command <- diagram output) pairs; a device not
// listed binds each state to the diagram input of the same name and each command to the
// diagram output of the same name, where one exists. Every exported input must be fed by
// exactly one device state and every device command by one exported output; sizes and units
// must match. Errors throw std::invalid_argument naming device, port and diagram port.
// Frame states (LoopDevice::frame_state_specs) bind the same way, by name or by bindings, to
// exported *frame* inputs; their formats (rows, cols, OpenCV type) are checked after the
// devices are configured (a camera knows its format once opened), with an error naming
// device, frame state and diagram input, after which the devices configured are cleaned up.
// Each cycle a frame state is handed to the diagram as a cv::Mat header assignment (a
// reference-count increment; no pixel copy, no allocation).
//
// Real-time path (run): no exceptions, no allocation (buffers, masks, histograms and guard
// messages are allocated in configure). Blocks' output()/update() must keep that promise too.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hw/clock.hpp"
#include "hw/command_guard.hpp"
#include "hw/loop_config.hpp"
#include "hw/loop_device.hpp"
#include "hw/loop_stats.hpp"
#include "hw/realtime.hpp"
#include "hw/watchdog.hpp"
#include "model/diagram.hpp"
#include "model/discrete_stepper.hpp"

namespace saccade::hw {

/// Why run() returned.
enum class StopReason {
  kNone,           ///< not stopped: a loop that has not run, or a cycle without a fault
  kCompleted,      ///< the requested number of slots elapsed
  kStopRequested,  ///< request_stop() or the stop flag (SIGINT/SIGTERM)
  kGuard,          ///< a CommandFilter tripped (safe stop)
  kDeviceFault,    ///< a device returned kDeactivate (safe stop)
  kDeviceErrors,   ///< too many consecutive kError from one device (safe stop)
  kWatchdog,       ///< the watchdog tripped (safe stop)
};
std::string_view to_string(StopReason r);

/// The outcome of run().
struct LoopResult {
  StopReason reason = StopReason::kNone;
  std::string message;  ///< the guard's, device's or watchdog's message (empty when completed)
  std::string device;   ///< the failing device, if any
  long long slot = -1;  ///< slot k of the stop
  double t = 0.0;       ///< nominal t_k of the stop, s
  int element = -1;     ///< guard: offending element
  double value = 0.0;   ///< guard: offending value
  [[nodiscard]] bool safe_stop() const;
};

/// Timing of one executed cycle (for run logs; all clock times in ns).
struct CycleRecord {
  long long slot = 0;
  double t = 0.0;  ///< nominal t_k, s
  Nanoseconds deadline{0}, wake{0}, end{0};
  bool overrun = false;
};

/// Called on the loop thread after each cycle's write (the hook the run log attaches to).
/// Must not allocate, block or throw.
class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  virtual void on_cycle(const CycleRecord& record, const model::DiagramContext& ctx,
                        const std::vector<LoopDevice*>& devices) noexcept = 0;
};

class FixedRateLoop {
 public:
  /// The loop does not own the devices or the clock; they must outlive it. Destroying the loop
  /// deactivates (and emergency-stops) any device still active.
  /// @throws std::invalid_argument on a bad config (see LoopConfig::validate).
  FixedRateLoop(std::shared_ptr<const model::Diagram> diagram, std::vector<LoopDevice*> devices, Clock& clock,
                LoopConfig config);
  ~FixedRateLoop();
  FixedRateLoop(const FixedRateLoop&) = delete;
  FixedRateLoop& operator=(const FixedRateLoop&) = delete;

  /// Adds a filter after the config's CommandGuard (before configure()).
  void add_filter(std::unique_ptr<CommandFilter> filter);
  /// A flag polled once per cycle (e.g. SignalStop::flag()); nullptr: none.
  void set_stop_flag(const std::atomic<bool>* flag) { stop_flag_ = flag; }
  /// Observer of every executed cycle (not owned); nullptr: none.
  void set_observer(CycleObserver* observer) { observer_ = observer; }

  /// Validates the diagram's rates, binds devices to exported ports, configures unconfigured
  /// devices, checks the bound frame formats, creates the context and binds the filters.
  /// @throws std::invalid_argument (binding, rates, frame formats) or std::runtime_error (a
  /// device refused, naming it and its message); on either, the devices this call configured
  /// are cleaned up again.
  void configure();
  /// Activates every inactive device. @throws std::runtime_error naming the device that
  /// refused (the devices already activated are deactivated again).
  void activate();
  /// Runs slots 0 .. max_slots - 1 (max_slots <= 0: until stopped), applying the realtime
  /// options on the calling thread first (and SCHED_FIFO one level higher to the watchdog
  /// thread; see realtime_report()). Requires activate(). Leaves every device
  /// deactivated (or in fault after a safe stop).
  LoopResult run(long long max_slots);
  /// run() for `seconds` of nominal time (slots_for(seconds) slots).
  LoopResult run_for(double seconds);
  /// llround(seconds / T).
  [[nodiscard]] long long slots_for(double seconds) const;
  /// Continues after a run that stopped (a safe stop whose devices were reset, configured and
  /// activated again): the same time base t0, from the first slot after the last executed one
  /// whose deadline is still ahead (the slots of the pause are never run, as after an overrun
  /// with `skip`), up to slot max_slots - 1 as run(max_slots). The filters are reset (their
  /// history is forgotten: the supervisor ramps in from 0 again, its latched fault stays until
  /// reset_fault()); the diagram's state is kept. @throws std::logic_error before a run that
  /// executed a cycle, or with a device not active.
  LoopResult resume(long long max_slots);
  /// Puts the next run()'s time base (slot 0's deadline) at `t0` instead of the instant run()
  /// starts; a `t0` that has passed by then moves on by whole periods to the first deadline
  /// ahead, so its phase is kept (hw/run/frame_alignment.hpp: reads just after the cameras'
  /// frames). Applies to one run(); resume() keeps that run's base.
  void start_next_run_at(Nanoseconds t0) { requested_t0_ = t0; }
  /// Asks run() to stop at its next cycle boundary. Any thread; async-signal-safe.
  void request_stop() noexcept { stop_requested_.store(true); }

  [[nodiscard]] const LoopStats& stats() const { return stats_; }
  [[nodiscard]] model::DiagramContext& context();
  [[nodiscard]] const model::Diagram& diagram() const { return *diagram_; }
  [[nodiscard]] const LoopConfig& config() const { return config_; }
  [[nodiscard]] const std::vector<LoopDevice*>& devices() const { return devices_; }
  /// The watchdog (its check() is callable with a fake time in tests).
  [[nodiscard]] Watchdog& watchdog() { return *watchdog_; }
  [[nodiscard]] const RealtimeReport& realtime_report() const { return realtime_report_; }
  /// Nominal period T in ns.
  [[nodiscard]] Nanoseconds period() const { return period_ns_; }

 private:
  struct StateCopy {
    LoopDevice* device;
    int state;
    int exported_input;
  };
  struct FrameCopy {
    LoopDevice* device;
    int frame_state;
    int exported_input;
  };
  struct CommandCopy {
    LoopDevice* device;
    int command;
    model::PortLocator output;
  };
  struct Fault {
    StopReason reason = StopReason::kNone;  // no fault (yet)
    std::string_view message;
    const LoopDevice* device = nullptr;
    int element = -1;
    double value = 0.0;
  };

  void bind_devices();
  void check_rates() const;
  void check_frame_formats() const;
  bool handle_status(Status s, size_t device_index, Fault& fault) noexcept;
  void step_diagram(double t, bool first) noexcept;
  LoopResult run_slots(long long max_slots, bool resuming);
  void safe_stop(const Fault& fault) noexcept;
  void normal_stop() noexcept;

  std::shared_ptr<const model::Diagram> diagram_;
  std::vector<LoopDevice*> devices_;
  Clock& clock_;
  LoopConfig config_;
  Nanoseconds period_ns_;
  std::vector<std::unique_ptr<CommandFilter>> filters_;
  std::unique_ptr<Watchdog> watchdog_;
  const std::atomic<bool>* stop_flag_ = nullptr;
  std::atomic<bool> stop_requested_{false};
  CycleObserver* observer_ = nullptr;

  bool configured_ = false;
  Nanoseconds t0_{0};        // the time base of run() (kept by resume())
  std::optional<Nanoseconds> requested_t0_;  // start_next_run_at(), for the next run()
  long long last_slot_ = -1;  // the last executed slot
  std::unique_ptr<model::DiagramContext> ctx_;
  model::DiscreteStepper stepper_;
  std::vector<char> export_mask_;
  std::vector<StateCopy> state_copies_;
  std::vector<FrameCopy> frame_copies_;
  std::vector<CommandCopy> command_copies_;
  std::vector<int> consecutive_errors_;
  std::vector<char> error_this_cycle_;
  LoopStats stats_;
  RealtimeReport realtime_report_;
};

}  // namespace saccade::hw
