// Runs a Diagram in simulated time with sample-and-hold semantics on SUNDIALS CVODE (or the
// RK4 reference integrator).
//
// Algorithm of advance_to(t_final), from the current time t:
//
//   on the first call: evaluate every output once at t0 (initial held values)
//   loop (the instants and the due blocks: model::DiscreteStepper, shared with the hardware
//   FixedRateLoop and replay):
//     t_e = earliest pending sample instant (blocks' periods and monitors), offset + k T
//     if t_e >= t_final:  integrate x_c to t_final (stop time t_final); t = t_final; return
//     integrate x_c to t_e with CVodeSetStopTime(t_e)          -- never past an instant
//     u- = inputs of the continuous blocks at t_e
//     for the blocks due at t_e: evaluate their outputs with x_d[k] and u(t_e) and hold them;
//       then compute every due x_d[k+1] from x_d[k] (all updates see the same x_d[k])
//     call the monitors due at t_e (they see the held values of [t_e, t_e+1))
//     u+ = inputs of the continuous blocks at t_e
//     if u+ != u-: CVodeReInit(t_e, x_c)                       -- a known discontinuity
//
// Instants exactly at t_final are processed by the next advance_to call, so
// advance_to(1); advance_to(2) is the same as advance_to(2). The instant t = 0 is processed.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "model/diagram.hpp"
#include "model/discrete_stepper.hpp"
#include "model/simulator_config.hpp"

namespace saccade::model {

/// Called at a monitor's sample instants with the context after that instant's event.
using MonitorCallback = std::function<void(double t, const DiagramContext& ctx)>;

class Simulator {
 public:
  /// @throws std::invalid_argument on bad settings.
  explicit Simulator(std::shared_ptr<const Diagram> diagram, SimulatorConfig config = {});

  [[nodiscard]] const Diagram& diagram() const { return *diagram_; }
  /// The context; set initial states and exported inputs here before the first advance_to.
  [[nodiscard]] DiagramContext& context() { return ctx_; }
  [[nodiscard]] const DiagramContext& context() const { return ctx_; }
  [[nodiscard]] double time() const { return t_; }
  /// Sets the start time (before the first advance_to only).
  void set_start_time(double t0);

  /// Calls `callback` at t_k = period.offset + k period.T with `outputs` freshly evaluated.
  /// Must be added before the first advance_to.
  void add_monitor(Period period, std::vector<PortLocator> outputs, MonitorCallback callback);

  /// Advances to t_final (see the file comment). @throws std::runtime_error if integration fails.
  void advance_to(double t_final);

  /// Number of discrete updates block `block` has performed.
  [[nodiscard]] long long update_count(int block) const;
  [[nodiscard]] IntegratorStats integrator_stats() const;

 private:
  void initialize();
  void handle_instant(double t);

  struct Monitor {
    std::vector<char> blocks;  // mask of blocks the monitored outputs depend on
    MonitorCallback callback;
  };

  std::shared_ptr<const Diagram> diagram_;
  SimulatorConfig config_;
  DiagramContext ctx_;
  std::unique_ptr<Integrator> integrator_;
  std::vector<Monitor> monitors_;
  std::vector<Period> monitor_periods_;
  DiscreteStepper stepper_;  // sampled blocks first, then monitors
  std::vector<char> extra_;
  Eigen::VectorXd xc_, u_before_, u_after_;
  double t_ = 0.0;
  bool initialized_ = false;
};

}  // namespace saccade::model
