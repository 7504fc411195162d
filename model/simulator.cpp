// The sample-and-hold simulation loop; the algorithm is written out in simulator.hpp.
#include "model/simulator.hpp"

#include <algorithm>
#include <stdexcept>

namespace saccade::model {

Simulator::Simulator(std::shared_ptr<const Diagram> diagram, SimulatorConfig config)
    : diagram_(std::move(diagram)), config_(config), ctx_(diagram_->create_context()) {}

void Simulator::set_start_time(double t0) {
  if (initialized_) throw std::logic_error("Simulator::set_start_time after the simulation started");
  t_ = t0;
}

void Simulator::add_monitor(Period period, std::vector<PortLocator> outputs, MonitorCallback callback) {
  if (initialized_) throw std::logic_error("Simulator::add_monitor after the simulation started");
  if (!(period.T > 0.0) || period.offset < 0.0) throw std::invalid_argument("monitor period must be > 0");
  Monitor m;
  m.blocks.assign(static_cast<size_t>(diagram_->num_blocks()), 0);
  for (const PortLocator& where : outputs) m.blocks[static_cast<size_t>(where.block)] = 1;
  m.callback = std::move(callback);
  monitors_.push_back(std::move(m));
  monitor_periods_.push_back(period);
}

void Simulator::initialize() {
  const Diagram& d = *diagram_;
  stepper_ = DiscreteStepper(d, monitor_periods_);
  extra_.assign(static_cast<size_t>(d.num_blocks()), 0);
  xc_.resize(d.num_continuous_states());
  u_before_.resize(d.continuous_input_size());
  u_after_.resize(d.continuous_input_size());

  stepper_.start(t_, ctx_);
  if (d.num_continuous_states() > 0) {
    integrator_ = make_integrator(config_.integrator, d.num_continuous_states(),
                                  [this](double t, Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> xdot) {
                                    diagram_->scatter_continuous_state(x, ctx_);
                                    diagram_->derivatives(t, ctx_, xdot);
                                  });
    d.gather_continuous_state(ctx_, xc_);
    integrator_->reset(t_, xc_);
  }
  initialized_ = true;
}

void Simulator::handle_instant(double t) {
  const Diagram& d = *diagram_;
  const bool continuous = d.num_continuous_states() > 0;
  if (continuous) d.continuous_block_inputs(t, ctx_, u_before_);

  stepper_.begin(t);
  std::fill(extra_.begin(), extra_.end(), 0);
  for (size_t m = 0; m < monitors_.size(); ++m) {
    if (!stepper_.extra_due(static_cast<int>(m))) continue;
    for (size_t b = 0; b < extra_.size(); ++b) extra_[b] = static_cast<char>(extra_[b] | monitors_[m].blocks[b]);
  }
  stepper_.sample(t, ctx_, extra_);
  for (size_t m = 0; m < monitors_.size(); ++m) {
    if (stepper_.extra_due(static_cast<int>(m))) monitors_[m].callback(t, ctx_);
  }

  if (continuous) {
    d.continuous_block_inputs(t, ctx_, u_after_);
    if (u_after_ != u_before_) {
      d.gather_continuous_state(ctx_, xc_);
      integrator_->reset(t, xc_);
    }
  }
}

void Simulator::advance_to(double t_final) {
  if (!initialized_) initialize();
  if (t_final < t_) throw std::invalid_argument("Simulator::advance_to: t_final is before the current time");
  const Diagram& d = *diagram_;
  while (true) {
    const double t_event = stepper_.next_instant();
    const bool event_before_end = t_event < t_final && !SampleSchedule::same_instant(t_event, t_final);
    const double t_stop = event_before_end ? t_event : t_final;
    if (d.num_continuous_states() > 0 && t_stop > t_) {
      integrator_->integrate_to(t_stop, xc_);
      d.scatter_continuous_state(xc_, ctx_);
    }
    t_ = t_stop;
    if (!event_before_end) return;
    handle_instant(t_event);
  }
}

long long Simulator::update_count(int block) const {
  const auto& sampled = diagram_->sampled_blocks();
  for (size_t i = 0; i < sampled.size(); ++i) {
    if (sampled[i] == block) return initialized_ ? stepper_.update_count(static_cast<int>(i)) : 0;
  }
  return 0;
}

IntegratorStats Simulator::integrator_stats() const { return integrator_ ? integrator_->stats() : IntegratorStats{}; }

}  // namespace saccade::model
