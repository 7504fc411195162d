// What every `saccade run` kind does around its own blocks and devices, in one place so the
// kinds differ only where their systems do:
//   - the fixed-rate loop (hw/fixed_rate_loop.hpp) with the safety supervisor as its command
//     filter (none for servo_step, whose only device is a simulated motor) and SIGINT/SIGTERM
//     as its stop flag;
//   - a start-up (configure + activate) whose failure names what failed and says that nothing
//     moved, and the crash-safe run.log (hw/runlog/) opened only once every device is active,
//     so a missing run.log shows that no cycle, hence no command, ran;
//   - every executed cycle handed to the kind's own per-cycle log and to run.log;
//   - watchers besides those logs (RunWatcher: the live view of `--view`,
//     view/serve_loop_view.hpp), which see every cycle and the run's end;
//   - the common outputs: loop_stats.json, the supervisor's figures for summary.json, and the
//     verdict (a latched fault printed, a safe stop thrown) after the kind has written its own;
//   - with `safety.recovery` (hw/safety/recovery_policy.hpp), the restart after a safe stop
//     caused by a lost link: logged, the explicit resets, start-up again, the loop resumed on
//     its time base; each such stop is one event in summary.json's supervisor.recovery.
// The caller keeps a HaltGuard over its actuators for the whole run (declared before this),
// so every exit path, exceptions included, stops them.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hw/fixed_rate_loop.hpp"
#include "hw/pan_tilt_device.hpp"
#include "hw/runlog/loop_run_log.hpp"
#include "hw/safety/safety_supervisor.hpp"
#include "hw/signal_stop.hpp"

namespace saccade::hw {

/// The host-side limits a pan-tilt unit is opened with: the supervisor's first pan and tilt
/// axes (every kind gives all its units the same limits).
[[nodiscard]] PanTiltLimits host_limits(const safety::SafetyConfig& safety);

/// OpenCV on one thread for the lifetime of this object (restored afterwards). With sim:
/// cameras OpenCV's one shared worker pool would serve both the render threads and the loop's
/// vision blocks, and the loop then waits behind render jobs (measured at 500 Hz: single
/// cycles of 0.4-0.55 s); the render threads are the parallelism.
class SerialOpenCvScope {
 public:
  explicit SerialOpenCvScope(bool serial);
  ~SerialOpenCvScope();
  SerialOpenCvScope(const SerialOpenCvScope&) = delete;
  SerialOpenCvScope& operator=(const SerialOpenCvScope&) = delete;

 private:
  int saved_;
};

/// Watches a supervised run besides the kind's log and run.log (the live view): every executed
/// cycle (on the loop thread, under CycleObserver's rules), then the run's end.
class RunWatcher : public CycleObserver {
 public:
  /// After the run's last part (a recovery's restarts included), with its result.
  virtual void on_run_end(const LoopResult& result) = 0;
};

/// A run that started, safe-stopped and has written its outputs (SupervisedLoop::finish): unlike
/// a run that failed before its loop ran, its results describe what happened and are kept.
class LoopSafeStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SupervisedLoop {
 public:
  /// `devices` in loop order (not owned; they must outlive this). Without `safety` the loop
  /// runs with its guard rules only.
  SupervisedLoop(std::shared_ptr<const model::Diagram> diagram, std::vector<LoopDevice*> devices, Clock& clock,
                 const LoopConfig& config, std::optional<safety::SafetyConfig> safety);
  ~SupervisedLoop();
  SupervisedLoop(const SupervisedLoop&) = delete;
  SupervisedLoop& operator=(const SupervisedLoop&) = delete;

  /// Configures and activates every device, then opens `out_dir`/run.log.
  /// @throws std::runtime_error "<what>: <the device's error> (nothing was moved)".
  void start(const std::string& what, const std::filesystem::path& out_dir);

  /// Adds a watcher of the runs from here on (owned). Call before run_for().
  void watch(std::unique_ptr<RunWatcher> watcher);

  /// Runs for `seconds` (after start()); `observer` and run.log see every executed cycle. A
  /// safe stop by a device (not the supervisor's own trip) is latched in the supervisor too,
  /// unless the recovery policy restarts the run (class comment); the result is the last
  /// part's.
  LoopResult run_for(double seconds, CycleObserver& observer);

  [[nodiscard]] FixedRateLoop& loop() { return loop_; }
  [[nodiscard]] const FixedRateLoop& loop() const { return loop_; }
  /// @throws std::logic_error if the loop runs without a supervisor.
  [[nodiscard]] const safety::SafetySupervisor& supervisor() const;
  /// The supervisor, or nullptr when the loop runs without one.
  [[nodiscard]] const safety::SafetySupervisor* supervisor_if_any() const { return supervisor_; }
  [[nodiscard]] long long run_log_records() const { return run_log_ ? run_log_->records() : 0; }

  /// Writes `out_dir`/loop_stats.json and prints the loop statistics.
  void write_loop_stats(const std::filesystem::path& out_dir) const;
  /// The supervisor's state, latched fault and counters, and the recovery (safe stops after
  /// a lost link, restarts, one entry per stop) (summary.json's `supervisor`).
  [[nodiscard]] nlohmann::json supervisor_figures() const;
  /// supervisor_figures()'s `recovery`: {max_restarts, safe_stops, restarts, events}.
  [[nodiscard]] nlohmann::json recovery_figures() const;
  /// Called last, after the kind has written its outputs: prints a latched safety fault and
  /// @throws LoopSafeStopped if the loop safe-stopped (`saccade run` keeps the outputs and
  /// fails).
  void finish(const LoopResult& result) const;

 private:
  class AllObservers;
  /// A safe stop after a lost link, and what the recovery did about it.
  struct RecoveryEvent {
    double t = 0.0;  ///< nominal t_k of the stop [s]
    std::string device, message;
    int attempts = 0;        ///< start-up attempts
    bool restarted = false;  ///< false: gave up (max_wait_s), the safe stop stands
    double wait_s = 0.0;     ///< wall time from the stop to the restart (or giving up)
    std::string last_error;  ///< the last failed attempt's reason ("" if the first worked)
  };
  [[nodiscard]] bool recoverable(const LoopResult& result) const;
  /// The explicit resets, configure and activate, retried per the policy. True: restarted.
  bool restart(RecoveryEvent& event);
  bool try_start(std::string& why);

  SignalStop signals_;
  FixedRateLoop loop_;
  safety::SafetySupervisor* supervisor_ = nullptr;  // owned by loop_
  std::unique_ptr<runlog::LoopRunLog> run_log_;
  std::unique_ptr<AllObservers> observers_;
  std::vector<std::unique_ptr<RunWatcher>> watchers_;

  safety::RecoveryPolicy recovery_;
  std::vector<RecoveryEvent> events_;
  long restarts_ = 0;
};

}  // namespace saccade::hw
