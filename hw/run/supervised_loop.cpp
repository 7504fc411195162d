// The shared set-up and outputs of the `saccade run` kinds (supervised_loop.hpp).
#include "hw/run/supervised_loop.hpp"

#include <fmt/format.h>
#include <malloc.h>
#include <opencv2/core/utility.hpp>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "hw/loop_stats.hpp"

namespace saccade::hw {

PanTiltLimits host_limits(const safety::SafetyConfig& config) {
  if (config.axes.size() < 2) throw std::logic_error("host_limits: the safety config has no pan and tilt axes");
  const auto& pan = config.axes[0].limits;
  const auto& tilt = config.axes[1].limits;
  return {pan.position_min, pan.position_max, tilt.position_min, tilt.position_max, pan.velocity_max, tilt.velocity_max};
}

SerialOpenCvScope::SerialOpenCvScope(bool serial) : saved_(cv::getNumThreads()) {
  if (serial) cv::setNumThreads(1);
}

SerialOpenCvScope::~SerialOpenCvScope() { cv::setNumThreads(saved_); }

/// Forwards each cycle to the kind's log, to run.log and to the watchers.
class SupervisedLoop::AllObservers final : public CycleObserver {
 public:
  AllObservers(CycleObserver& kind, CycleObserver& run_log, const std::vector<std::unique_ptr<RunWatcher>>& watchers)
      : kind_(kind), run_log_(run_log), watchers_(watchers) {}
  void on_cycle(const CycleRecord& r, const model::DiagramContext& ctx, const std::vector<LoopDevice*>& d) noexcept override {
    kind_.on_cycle(r, ctx, d);
    run_log_.on_cycle(r, ctx, d);
    for (const auto& w : watchers_) w->on_cycle(r, ctx, d);
  }

 private:
  CycleObserver& kind_;
  CycleObserver& run_log_;
  const std::vector<std::unique_ptr<RunWatcher>>& watchers_;
};

SupervisedLoop::SupervisedLoop(std::shared_ptr<const model::Diagram> diagram, std::vector<LoopDevice*> devices,
                               Clock& clock, const LoopConfig& config, std::optional<safety::SafetyConfig> safety)
    : loop_(std::move(diagram), std::move(devices), clock, config) {
  if (safety) {
    recovery_ = safety->recovery;
    auto owned = std::make_unique<safety::SafetySupervisor>(std::move(*safety));
    supervisor_ = owned.get();
    loop_.add_filter(std::move(owned));
  }
  loop_.set_stop_flag(&SignalStop::flag());
}

SupervisedLoop::~SupervisedLoop() = default;

void SupervisedLoop::start(const std::string& what, const std::filesystem::path& out_dir) {
  try {
    loop_.configure();
    loop_.activate();
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {} (nothing was moved)", what, e.what()));
  }
  run_log_ = std::make_unique<runlog::LoopRunLog>((out_dir / "run.log").string(), loop_.diagram());
}

void SupervisedLoop::watch(std::unique_ptr<RunWatcher> watcher) {
  if (!watcher) throw std::invalid_argument("SupervisedLoop::watch: null watcher");
  watchers_.push_back(std::move(watcher));
}

LoopResult SupervisedLoop::run_for(double seconds, CycleObserver& observer) {
  if (!run_log_) throw std::logic_error("SupervisedLoop::run_for before start()");
  observers_ = std::make_unique<AllObservers>(observer, *run_log_, watchers_);
  loop_.set_observer(observers_.get());
  const long long slots = loop_.slots_for(seconds);
  LoopResult result = loop_.run(slots);
  while (recoverable(result)) {
    RecoveryEvent event;
    event.t = result.t;
    event.device = result.device;
    event.message = result.message;
    fmt::print(stderr, "safe stop at t = {:.3f} s: {}: {}; recovering (restart {} of at most {})\n", result.t, result.device,
               result.message, restarts_ + 1, recovery_.max_restarts);
    const bool restarted = restart(event);
    events_.push_back(event);
    if (!restarted) {
      fmt::print(stderr, "recovery: no start-up within {} s ({} attempts; last: {}); the safe stop stands\n", recovery_.max_wait_s,
                 event.attempts, event.last_error);
      break;
    }
    ++restarts_;
    fmt::print(stderr, "recovery: restarted after {:.3f} s ({} attempt{})\n", event.wait_s, event.attempts,
               event.attempts == 1 ? "" : "s");
    result = loop_.resume(slots);
  }
  // A device's safe stop (a tripped servo bus watchdog, a lost link, ...) is latched in the
  // supervisor as well, so its state, summary and verdict show it and it needs the same
  // explicit reset as the supervisor's own trips.
  if (supervisor_ && result.safe_stop() && result.reason != StopReason::kGuard) {
    supervisor_->latch(fmt::format("{}{}{}", result.device, result.device.empty() ? "" : ": ", result.message));
  }
  for (const auto& w : watchers_) w->on_run_end(result);
  return result;
}

bool SupervisedLoop::recoverable(const LoopResult& result) const {
  const bool device_stop = result.reason == StopReason::kDeviceFault || result.reason == StopReason::kDeviceErrors;
  return supervisor_ && recovery_.enabled() && restarts_ < recovery_.max_restarts && device_stop &&
         safety::RecoveryPolicy::is_link_loss(result.message);
}

bool SupervisedLoop::restart(RecoveryEvent& event) {
  using WallClock = std::chrono::steady_clock;
  const auto stopped = WallClock::now();
  const auto give_up = stopped + std::chrono::duration<double>(recovery_.max_wait_s);
  const auto retry = std::chrono::duration<double>(recovery_.retry_period_s);
  for (;;) {
    ++event.attempts;
    std::string why;
    const bool started = try_start(why);
    event.wait_s = std::chrono::duration<double>(WallClock::now() - stopped).count();
    if (started) {
      event.restarted = true;
      // The start-up replaced buffers and threads (render threads, ports) the stop released;
      // their freed pages go back to the system, so resident memory stays what the run needs.
      (void)::malloc_trim(0);
      return true;
    }
    event.last_error = why;
    if (WallClock::now() + retry > give_up) return false;
    std::this_thread::sleep_for(retry);
  }
}

// The resets are the explicit ones a latched fault needs (docs/safety.md): the supervisor's
// and each faulted device's; then the lifecycle start-up, as at the run's start.
bool SupervisedLoop::try_start(std::string& why) {
  supervisor_->reset_fault();
  for (LoopDevice* dev : loop_.devices()) {
    if (dev->state() == DeviceState::kFault) (void)dev->reset();
  }
  for (LoopDevice* dev : loop_.devices()) {
    if (dev->state() != DeviceState::kUnconfigured) continue;
    const Status s = dev->configure();
    if (!s.ok()) {
      why = fmt::format("device '{}': configure failed: {}", dev->name(), s.message);
      return false;
    }
  }
  try {
    loop_.activate();
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  return true;
}

const safety::SafetySupervisor& SupervisedLoop::supervisor() const {
  if (!supervisor_) throw std::logic_error("SupervisedLoop: this loop runs without a safety supervisor");
  return *supervisor_;
}

void SupervisedLoop::write_loop_stats(const std::filesystem::path& out_dir) const {
  write_loop_stats_json(loop_.stats(), (out_dir / "loop_stats.json").string());
  fmt::print("{}\n", format_loop_stats(loop_.stats()));
}

nlohmann::json SupervisedLoop::supervisor_figures() const {
  const safety::SafetySupervisor& s = supervisor();
  const safety::SafetyCounters& c = s.counters();
  return {{"state", std::string(safety::to_string(s.state()))},
          {"fault", std::string(s.fault_message())},
          {"velocity_clamps", c.velocity_clamps},
          {"acceleration_clamps", c.acceleration_clamps},
          {"braking_limited", c.braking_limited},
          {"position_clamps", c.position_clamps},
          {"stale_cycles", c.stale_cycles},
          {"trips", c.trips},
          {"stalls", c.stalls},
          {"recovery", recovery_figures()}};
}

nlohmann::json SupervisedLoop::recovery_figures() const {
  nlohmann::json events = nlohmann::json::array();
  for (const RecoveryEvent& e : events_) {
    events.push_back({{"t", e.t},
                      {"device", e.device},
                      {"message", e.message},
                      {"attempts", e.attempts},
                      {"restarted", e.restarted},
                      {"wait_s", e.wait_s},
                      {"last_error", e.last_error}});
  }
  return {{"max_restarts", recovery_.max_restarts},
          {"safe_stops", static_cast<long long>(events_.size())},
          {"restarts", restarts_},
          {"events", std::move(events)}};
}

void SupervisedLoop::finish(const LoopResult& result) const {
  if (supervisor_ && supervisor_->faulted()) {
    fmt::print(stderr,
               "SAFETY FAULT (latched): {}\n  The units were halted. The supervisor stays in fault until reset "
               "(SafetySupervisor::reset_fault()); fix the cause before the next run.\n",
               supervisor_->fault_message());
  }
  if (result.safe_stop()) {
    throw LoopSafeStopped(fmt::format("loop safe-stopped ({}) at t = {:.4f} s: {} {}", to_string(result.reason), result.t,
                                         result.device, result.message));
  }
}

}  // namespace saccade::hw
