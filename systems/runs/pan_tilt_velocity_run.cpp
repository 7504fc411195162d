// A velocity-commanded gaze pattern on a real (or pseudo-terminal simulated) pan-tilt unit,
// through the safety supervisor, on the fixed-rate loop: the commissioning run of a head
// before a tracker drives it.
//
//   run: pan_tilt_velocity
//   duration_s: 10.0
//   device: "ptu:/dev/ttyUSB0?baud=38400"     any hw/pan_tilt_uri.hpp URI, velocity mode
//   status_line: true                         live line on stdout when it is a terminal
//   loop: {...}                               hw/loop_config.hpp
//   pattern: {...}                            hw/safety/velocity_pattern.hpp
//   safety:                                   hw/safety/safety_supervisor.hpp
//     limit_action: clamp | trip
//     stale_timeout_s: 0.5
//     reaction_time_s: 0.0                    0: one loop period
//     pan:  {min_rad, max_rad, max_velocity_rad_s, max_acceleration_rad_s2}
//     tilt: {...}
//
// Wiring: pattern.rate_command -> pan_tilt.rate_command, guarded by the loop's CommandGuard
// (finite commands and positions) and then the SafetySupervisor. The supervisor's limits are
// programmed into units that take them (Dynamixel) and intersected with the ones a unit
// reports (PTU). A HaltGuard halts the unit on any exception; SIGINT/SIGTERM stop the loop,
// which halts the unit. Writes run.log (crash-safe), log.csv, loop_stats.json, summary.md/json.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "hw/clock.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/pan_tilt_uri.hpp"
#include "hw/safety/halt_guard.hpp"
#include "hw/safety/safety_supervisor.hpp"
#include "hw/safety/velocity_pattern.hpp"
#include "model/diagram_builder.hpp"
#include "systems/runs/loop_run.hpp"
#include "hw/run/live_loop_progress.hpp"
#include "systems/runs/run_kinds.hpp"
#include "hw/run/run_status_line.hpp"
#include "hw/run/link_figures.hpp"
#include "hw/run/supervised_loop.hpp"
#include "systems/summary.hpp"

namespace saccade::systems {

namespace {

using model::config::ConfigNode;
namespace safety = hw::safety;

constexpr const char* kDevice = "pan_tilt";

/// Preallocated per-cycle record plus the few atomics a status line reads from another thread.
class GazeLog final : public hw::CycleObserver {
 public:
  struct Row {
    double t, request_pan, request_tilt, command_pan, command_tilt, angle_pan, angle_tilt, wake_latency, execution;
    int supervisor;
  };
  GazeLog(size_t capacity, model::PortLocator request, int angle_state, int command, const safety::SafetySupervisor& supervisor,
          hw::Nanoseconds period)
      : request_(request), angle_state_(angle_state), command_(command), supervisor_(supervisor), progress_(period) {
    rows_.reserve(capacity);
  }
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx,
                const std::vector<hw::LoopDevice*>& devices) noexcept override {
    const hw::LoopDevice& d = *devices[0];
    progress_.record(r);
    if (rows_.size() == rows_.capacity()) return;
    const Eigen::VectorXd& request = ctx.output(request_).vector;
    const Eigen::VectorXd& command = d.command_value(command_);
    const Eigen::VectorXd& angle = d.state_value(angle_state_);
    rows_.push_back({r.t, request[0], request[1], command[0], command[1], angle[0], angle[1],
                     1e-9 * static_cast<double>((r.wake - r.deadline).count()),
                     1e-9 * static_cast<double>((r.end - r.wake).count()), static_cast<int>(supervisor_.state())});
  }
  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }
  hw::LiveLoopProgress& progress() { return progress_; }
  /// Largest period error since the last call, s.

 private:
  model::PortLocator request_;
  int angle_state_, command_;
  const safety::SafetySupervisor& supervisor_;
  hw::LiveLoopProgress progress_;
  std::vector<Row> rows_;
};

class PanTiltVelocityRun final : public LoopRun {
 public:
  PanTiltVelocityRun(const ConfigNode& root, hw::RunClock clock)
      : clock_(clock),
        duration_(root.get<double>("duration_s")),
        uri_(root.get<std::string>("device")),
        status_line_(root.get_or<bool>("status_line", true)),
        loop_(hw::LoopConfig::from_yaml(root.child("loop"))),
        pattern_(safety::VelocityPatternParams::from_yaml(root.child("pattern"))) {
    loop_.check_duration(root, "duration_s", duration_);
    const ConfigNode s = root.child("safety");
    safety_ = safety::SafetyConfig::for_pan_tilt(kDevice, safety::CommandKind::kVelocity,
                                                 safety::AxisLimits::from_yaml(s.child("pan")),
                                                 safety::AxisLimits::from_yaml(s.child("tilt")));
    safety_.read_policy(s);
    for (auto& rule : safety::SafetySupervisor::guard_rules(safety_)) loop_.guard.push_back(std::move(rule));
    // The URI is checked now (scheme, keys, velocity mode) so a typo fails before anything opens.
    try {
      auto probe = hw::make_pan_tilt(uri_, kDevice);
      if (probe->mode() != hw::PanTiltMode::kVelocity) root.fail("device", "pan_tilt_velocity needs a velocity-mode unit (mode=velocity)");
    } catch (const std::invalid_argument& e) {
      root.fail("device", e.what());
    }
    hw::require_simulated_pan_tilt(clock_, root, "device", uri_);
  }

  std::shared_ptr<const model::Diagram> diagram() const override {
    model::DiagramBuilder b;
    b.add<safety::VelocityPattern>("pattern", pattern_, loop_.period);
    b.export_output("rate_command", "pattern.rate_command");
    return b.build();
  }

  void run(const std::filesystem::path& out, std::optional<double> duration) const override {
    const double seconds = duration.value_or(duration_);
    const auto diagram = this->diagram();
    auto device = hw::PanTiltLoopDevice::from_uri(uri_, kDevice, hw::host_limits(safety_), hw::driver_defaults(clock_));
    safety::HaltGuard halt_guard({device.get()});
    const auto clock = hw::make_run_clock(clock_, loop_.spin_margin);
    hw::join_lockstep(*clock, {device.get()}, nullptr);
    hw::SupervisedLoop supervised(diagram, {device.get()}, *clock, loop_, safety_);
    const safety::SafetySupervisor& supervisor = supervised.supervisor();
    GazeLog log(loop_.cycles_for(seconds), diagram->output_locator("pattern.rate_command"),
                device->state_index("angle"), device->command_index("rate_command"), supervisor, supervised.loop().period());
    supervised.start(fmt::format("pan_tilt_velocity: cannot start {}", uri_), out);
    for (int i = 0; i < 2; ++i) {
      const auto& l = supervisor.effective_limits(i);
      fmt::print("{} limits in use: [{:.4f}, {:.4f}] rad, {:.3f} rad/s, {:.3f} rad/s^2\n", safety_.axes[static_cast<size_t>(i)].name,
                 l.position_min, l.position_max, l.velocity_max, l.acceleration_max);
    }
    hw::RunStatusLine status(status_line_, [&log, &supervisor, seconds] {
      return log.progress().status_text(seconds) + fmt::format(" | supervisor {:<16}", safety::to_string(supervisor.state()));
    });
    const hw::LoopResult result = supervised.run_for(seconds, log);
    status.stop();

    // Results are written whatever stopped the loop.
    std::string csv = "t,request_pan,request_tilt,command_pan,command_tilt,angle_pan,angle_tilt,wake_latency_s,execution_s,supervisor\n";
    for (const auto& r : log.rows()) {
      csv += fmt::format("{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.3e},{:.3e},{}\n", r.t, r.request_pan, r.request_tilt,
                         r.command_pan, r.command_tilt, r.angle_pan, r.angle_tilt, r.wake_latency, r.execution,
                         safety::to_string(static_cast<safety::SupervisorState>(r.supervisor)));
    }
    write_file_atomically(out / "log.csv", csv);
    supervised.write_loop_stats(out);
    const safety::SafetyCounters& c = supervisor.counters();
    fmt::print("supervisor: {} velocity clamps, {} acceleration clamps, {} braking-limited, {} stale cycles, {} trips\n",
               c.velocity_clamps, c.acceleration_clamps, c.braking_limited, c.stale_cycles, c.trips);

    Summary summary;
    summary.title = "Velocity-commanded gaze pattern on a pan-tilt unit through the safety supervisor";
    summary.figures["device"] = uri_;
    summary.figures["stop_reason"] = std::string(hw::to_string(result.reason));
    summary.figures["stop_message"] = result.message;
    summary.figures["cycles"] = static_cast<long long>(log.rows().size());
    summary.figures["run_log_records"] = supervised.run_log_records();
    summary.figures["supervisor"] = supervised.supervisor_figures();
    summary.figures["links"] = hw::link_figures({device.get()});
    summary.notes.push_back("log.csv: the pattern's request, the supervised command and the measured angles per cycle; "
                            "run.log: every cycle's exported outputs and timing (crash-safe); "
                            "loop timing in loop_stats.json; the supervisor's rules in docs/safety.md.");
    write_summary(summary, out);
    supervised.finish(result);
  }

 private:
  hw::RunClock clock_;
  double duration_;
  std::string uri_;
  bool status_line_;
  hw::LoopConfig loop_;
  safety::VelocityPatternParams pattern_;
  safety::SafetyConfig safety_;
};

}  // namespace

std::unique_ptr<LoopRun> make_pan_tilt_velocity_run(const ConfigNode& root, hw::RunClock clock) {
  return std::make_unique<PanTiltVelocityRun>(root, clock);
}

}  // namespace saccade::systems
