// The joint-servo step on the fixed-rate loop: the system of systems/step/servo_step_system.hpp
// (its controller and hardware boundary), run by hw::FixedRateLoop against a motor device.
// With `device: simulated` the device is hw::SimulatedMotorDevice playing the same DcMotorAxis
// block, integrated with the `simulator:` settings (those of `saccade simulate`, default CVODE
// BDF), so the loop runs end to end without hardware: in real time on the wall clock, or on the
// nominal instants with --clock lockstep, where log.csv then matches `saccade simulate`'s
// sample by sample (tests/systems/step/servo_step_equivalence_test.cpp).
//
//   run: servo_step
//   duration_s: 1.0
//   loop: {...}                      hw/loop_config.hpp (period = the servo period)
//   device: simulated
//   simulator: {method, rtol, atol, ...}   optional, model/simulator_config.hpp (the device's integrator)
//   axis, servo, reference           systems/step/servo_step_system.hpp
//
// log.csv: t, then servo_step_log_columns() (the same names and formats as simulate's), then
// the loop timing per cycle.
#include <fmt/format.h>

#include <cmath>

#include "hw/clock.hpp"
#include "hw/simulated_motor_device.hpp"
#include "model/plants/dc_motor.hpp"
#include "model/simulator_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "systems/runs/run_kinds.hpp"
#include "hw/run/supervised_loop.hpp"
#include "systems/step/servo_step_system.hpp"
#include "systems/summary.hpp"
#include "verification/step_info.hpp"

namespace saccade::systems {

namespace {

using model::config::ConfigNode;

/// Preallocated per-cycle record of the step run (no allocation on the loop thread): the
/// reference and the command from the diagram, the motor device's angle, velocity, current.
class StepLog final : public hw::CycleObserver {
 public:
  StepLog(size_t capacity, const model::Diagram& d, const hw::LoopDevice& motor)
      : reference_(d.output_locator("reference.y")),
        voltage_(d.output_locator("servo.voltage")),
        angle_(motor.state_index("angle")),
        velocity_(motor.state_index("velocity")),
        current_(motor.state_index("current")) {
    rows_.reserve(capacity);
  }
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx, const std::vector<hw::LoopDevice*>& devices) noexcept override {
    if (rows_.size() == rows_.capacity()) return;
    const hw::LoopDevice& motor = *devices[0];
    rows_.push_back({r.t, ctx.output(reference_).vector[0], motor.state_value(angle_)[0], motor.state_value(velocity_)[0],
                     motor.state_value(current_)[0], ctx.output(voltage_).vector[0],
                     1e-9 * static_cast<double>((r.wake - r.deadline).count()), 1e-9 * static_cast<double>((r.end - r.wake).count())});
  }
  struct Row {
    double t, reference, angle, velocity, current, voltage, wake_latency, execution;
  };
  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }

 private:
  model::PortLocator reference_, voltage_;
  int angle_, velocity_, current_;
  std::vector<Row> rows_;
};

class ServoStepRun final : public LoopRun {
 public:
  ServoStepRun(const ConfigNode& root, hw::RunClock clock)
      : clock_(clock),
        duration_(root.get<double>("duration_s")),
        loop_(hw::LoopConfig::from_yaml(root.child("loop"))),
        simulator_(root.optional_child("simulator") ? model::SimulatorConfig::from_yaml(root.child("simulator"))
                                                    : model::SimulatorConfig{}),
        system_(step::ServoStepConfig::from_yaml(root)) {
    loop_.check_duration(root, "duration_s", duration_);
    const std::string device = root.get<std::string>("device");
    if (device != "simulated") {
      root.fail("device", "must be 'simulated' for servo_step (hardware motor drivers come with configs/hw/)");
    }
    if (std::abs(system_.servo.pid.period - loop_.period) > 1e-12) {
      root.child("servo").fail("pid", fmt::format("period {} s must equal loop.period {} s", system_.servo.pid.period, loop_.period));
    }
  }

  std::shared_ptr<const model::Diagram> diagram() const override { return step::servo_step_hardware_diagram(system_); }

  void run(const std::filesystem::path& out, std::optional<double> duration) const override {
    const double seconds = duration.value_or(duration_);
    const auto diagram = this->diagram();

    const auto clock = hw::make_run_clock(clock_, loop_.spin_margin);
    hw::SimulatedMotorDevice::Settings settings;
    settings.integrator = simulator_.integrator;
    // Lockstep: the plant moves on the loop's nominal instants, the Simulator's time base.
    settings.time_source =
        clock_ == hw::RunClock::kLockstep ? hw::SimulatedMotorDevice::TimeSource::kNominal : hw::SimulatedMotorDevice::TimeSource::kClock;
    hw::SimulatedMotorDevice motor("motor", std::make_shared<model::plants::DcMotorAxis>(system_.motor), *clock, settings);
    hw::SupervisedLoop looped(diagram, {&motor}, *clock, loop_, std::nullopt);
    StepLog log(loop_.cycles_for(seconds), *diagram, motor);
    looped.start("servo_step: cannot start", out);
    const hw::LoopResult result = looped.run_for(seconds, log);

    // Results are written whatever stopped the loop; columns and number formats are the
    // simulation recorder's (model/recorder.cpp), then the timing.
    std::string csv = "t";
    for (const std::string& c : step::servo_step_log_columns()) csv += "," + c;
    csv += ",wake_latency_s,execution_s\n";
    for (const auto& r : log.rows()) {
      csv += fmt::format("{:.9g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.3e},{:.3e}\n", r.t, r.reference, r.angle, r.velocity,
                         r.current, r.voltage, r.wake_latency, r.execution);
    }
    write_file_atomically(out / "log.csv", csv);
    looped.write_loop_stats(out);

    Summary summary;
    summary.title = "Joint-servo step on the fixed-rate loop (simulated motor device)";
    summary.figures["clock"] = std::string(to_string(clock_));
    summary.figures["stop_reason"] = std::string(hw::to_string(result.reason));
    summary.figures["stop_message"] = result.message;
    summary.figures["cycles"] = static_cast<long long>(log.rows().size());
    summary.figures["run_log_records"] = looped.run_log_records();
    std::vector<double> ts, ys;
    for (const auto& r : log.rows()) {
      if (r.t + 1e-12 < system_.step_time_s) continue;
      ts.push_back(r.t - system_.step_time_s);
      ys.push_back(r.angle);
    }
    if (ts.size() >= 2) {
      verification::StepInfoOptions options;
      options.y_init = system_.initial_rad;
      options.reference = system_.final_rad;
      const auto info = verification::step_info(Eigen::Map<const Eigen::VectorXd>(ts.data(), static_cast<Eigen::Index>(ts.size())),
                                                Eigen::Map<const Eigen::VectorXd>(ys.data(), static_cast<Eigen::Index>(ys.size())),
                                                ys.back(), options);
      summary.figures["rise_time_s"] = info.rise_time;
      summary.figures["settling_time_s"] = info.settling_time;
      summary.figures["overshoot_pct"] = info.overshoot_pct;
      summary.figures["steady_state_error_rad"] = info.steady_state_error;
    }
    summary.notes.push_back("Step metrics from the angle the loop read at each cycle (MATLAB / python-control "
                            "step_info definitions); loop timing in loop_stats.json.");
    write_summary(summary, out);
    looped.finish(result);
  }

 private:
  hw::RunClock clock_;
  double duration_;
  hw::LoopConfig loop_;
  model::SimulatorConfig simulator_;
  step::ServoStepConfig system_;
};

}  // namespace

std::unique_ptr<LoopRun> make_servo_step_run(const ConfigNode& root, hw::RunClock clock) { return std::make_unique<ServoStepRun>(root, clock); }

}  // namespace saccade::systems
