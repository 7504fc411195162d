// The read / update / write cycle; the algorithm is written out in fixed_rate_loop.hpp.
#include "hw/fixed_rate_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saccade::hw {

namespace {
LoopConfig validated(LoopConfig c) {
  c.validate();
  return c;
}

// Whether x is a whole multiple of T, to the SampleSchedule's instant tolerance.
bool whole_multiple(double x, double T) {
  const double n = std::round(x / T);
  return model::SampleSchedule::same_instant(n * T, x);
}
}  // namespace

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kCompleted: return "completed";
    case StopReason::kStopRequested: return "stop requested";
    case StopReason::kGuard: return "guard";
    case StopReason::kDeviceFault: return "device fault";
    case StopReason::kDeviceErrors: return "device errors";
    case StopReason::kWatchdog: return "watchdog";
  }
  return "?";
}

bool LoopResult::safe_stop() const {
  switch (reason) {
    case StopReason::kGuard:
    case StopReason::kDeviceFault:
    case StopReason::kDeviceErrors:
    case StopReason::kWatchdog: return true;
    case StopReason::kNone:
    case StopReason::kCompleted:
    case StopReason::kStopRequested: return false;
  }
  return false;
}

FixedRateLoop::FixedRateLoop(std::shared_ptr<const model::Diagram> diagram, std::vector<LoopDevice*> devices,
                             Clock& clock, LoopConfig config)
    : diagram_(std::move(diagram)),
      devices_(std::move(devices)),
      clock_(clock),
      config_(validated(std::move(config))),
      period_ns_(from_seconds(config_.period)),
      stats_(from_seconds(config_.stats_resolution), from_seconds(config_.stats_range)) {
  if (!diagram_) throw std::invalid_argument("FixedRateLoop: no diagram");
  for (size_t i = 0; i < devices_.size(); ++i) {
    if (!devices_[i]) throw std::invalid_argument("FixedRateLoop: null device");
    for (size_t j = 0; j < i; ++j) {
      if (devices_[j]->name() == devices_[i]->name()) {
        throw std::invalid_argument(fmt::format("FixedRateLoop: two devices named '{}'", devices_[i]->name()));
      }
    }
  }
  if (period_ns_.count() <= 0) throw std::invalid_argument("FixedRateLoop: period below 1 ns");
  stats_.nominal_period = period_ns_;
  stats_.clock = clock_.kind();
  filters_.push_back(std::make_unique<CommandGuard>(config_.guard));
  watchdog_ = std::make_unique<Watchdog>(clock_, from_seconds(config_.watchdog_timeout), [this] {
    for (LoopDevice* d : devices_) {
      if (d->is_actuator()) d->emergency_stop();
    }
  });
}

FixedRateLoop::~FixedRateLoop() {
  // Halt on every exit path: a loop destroyed with devices still active (an exception between
  // activate() and run(), or no run at all) stops its actuators.
  watchdog_->stop();
  for (LoopDevice* dev : devices_) {
    if (dev->state() != DeviceState::kActive) continue;
    if (dev->is_actuator()) dev->emergency_stop();
    dev->deactivate();
  }
}

void FixedRateLoop::add_filter(std::unique_ptr<CommandFilter> filter) {
  if (configured_) throw std::logic_error("FixedRateLoop::add_filter after configure()");
  if (!filter) throw std::invalid_argument("FixedRateLoop::add_filter: null filter");
  filters_.push_back(std::move(filter));
}

model::DiagramContext& FixedRateLoop::context() {
  if (!ctx_) throw std::logic_error("FixedRateLoop::context before configure()");
  return *ctx_;
}

void FixedRateLoop::check_rates() const {
  const model::Diagram& d = *diagram_;
  if (d.num_continuous_states() > 0) {
    std::string names;
    for (int b : d.continuous_blocks()) names += (names.empty() ? "" : ", ") + d.block_name(b);
    throw std::invalid_argument(fmt::format(
        "FixedRateLoop runs the discrete part of a diagram; blocks with continuous state ({}) belong in a "
        "device (e.g. SimulatedMotorDevice)",
        names));
  }
  for (int b : d.sampled_blocks()) {
    const model::Period p = *d.block(b).period();
    if (!whole_multiple(p.T, config_.period) || !whole_multiple(p.offset, config_.period)) {
      throw std::invalid_argument(
          fmt::format("block '{}': period {} s and offset {} s must be whole multiples of the loop period {} s",
                      d.block_name(b), p.T, p.offset, config_.period));
    }
  }
}

void FixedRateLoop::bind_devices() {
  const model::Diagram& d = *diagram_;
  state_copies_.clear();
  frame_copies_.clear();
  command_copies_.clear();
  std::vector<std::string> fed_by(static_cast<size_t>(d.num_exported_inputs()));
  for (const DeviceBinding& b : config_.bindings) {
    bool found = false;
    for (LoopDevice* dev : devices_) found = found || dev->name() == b.device;
    if (!found) throw std::invalid_argument(fmt::format("loop bindings: no device named '{}'", b.device));
  }
  auto bind_state = [&](LoopDevice* dev, const std::string& state, const std::string& input) {
    const int f = dev->find_frame_state(state);
    const int s = f >= 0 ? -1 : dev->state_index(state);
    const int i = d.exported_input_index(input);
    const model::PortSpec& ss =
        f >= 0 ? dev->frame_state_specs()[static_cast<size_t>(f)] : dev->state_specs()[static_cast<size_t>(s)];
    const model::PortSpec& is = d.exported_input(i);
    // A frame state's format may only be known once the device is configured: the kinds are
    // checked here, the formats in check_frame_formats().
    const bool mismatch = f >= 0 ? is.kind != model::PortKind::kFrame
                                 : (is.kind != model::PortKind::kVector || ss.size != is.size || ss.unit != is.unit);
    if (mismatch) {
      throw std::invalid_argument(fmt::format("device '{}' state '{}' ({}) does not match diagram input '{}' ({})",
                                              dev->name(), state, model::describe(ss), input, model::describe(is)));
    }
    auto& who = fed_by[static_cast<size_t>(i)];
    if (!who.empty()) {
      throw std::invalid_argument(
          fmt::format("diagram input '{}' is fed twice: by {} and by {}.{}", input, who, dev->name(), state));
    }
    who = dev->name() + "." + state;
    if (f >= 0) {
      frame_copies_.push_back({dev, f, i});
    } else {
      state_copies_.push_back({dev, s, i});
    }
  };
  auto bind_command = [&](LoopDevice* dev, const std::string& command, const std::string& output) {
    const int c = dev->command_index(command);
    const int o = d.exported_output_index(output);
    const model::PortLocator where = d.exported_output(o);
    const model::PortSpec& cs = dev->command_specs()[static_cast<size_t>(c)];
    const model::PortSpec& os = d.block(where.block).output_ports()[static_cast<size_t>(where.port)];
    if (os.kind != model::PortKind::kVector || cs.size != os.size || cs.unit != os.unit) {
      throw std::invalid_argument(fmt::format("device '{}' command '{}' ({}) does not match diagram output '{}' ({})",
                                              dev->name(), command, model::describe(cs), output, model::describe(os)));
    }
    for (const CommandCopy& other : command_copies_) {
      if (other.device == dev && other.command == c) {
        throw std::invalid_argument(fmt::format("device '{}' command '{}' is bound twice", dev->name(), command));
      }
    }
    command_copies_.push_back({dev, c, where});
  };

  for (LoopDevice* dev : devices_) {
    const DeviceBinding* explicit_binding = nullptr;
    for (const DeviceBinding& b : config_.bindings) {
      if (b.device == dev->name()) explicit_binding = &b;
    }
    if (explicit_binding) {
      for (const auto& [state, input] : explicit_binding->states) bind_state(dev, state, input);
      for (const auto& [command, output] : explicit_binding->commands) bind_command(dev, command, output);
    } else {
      for (const auto* specs : {&dev->state_specs(), &dev->frame_state_specs()}) {
        for (const auto& spec : *specs) {
          for (int i = 0; i < d.num_exported_inputs(); ++i) {
            if (d.exported_input(i).name == spec.name) bind_state(dev, spec.name, spec.name);
          }
        }
      }
      for (const auto& spec : dev->command_specs()) {
        for (int o = 0; o < d.num_exported_outputs(); ++o) {
          if (d.exported_output_name(o) == spec.name) bind_command(dev, spec.name, spec.name);
        }
      }
    }
    for (int c = 0; c < static_cast<int>(dev->command_specs().size()); ++c) {
      bool bound = false;
      for (const CommandCopy& cc : command_copies_) bound = bound || (cc.device == dev && cc.command == c);
      if (!bound) {
        throw std::invalid_argument(fmt::format("device '{}' command '{}' is not bound to any diagram output",
                                                dev->name(), dev->command_specs()[static_cast<size_t>(c)].name));
      }
    }
  }
  for (int i = 0; i < d.num_exported_inputs(); ++i) {
    if (fed_by[static_cast<size_t>(i)].empty()) {
      throw std::invalid_argument(fmt::format("diagram input '{}' is fed by no device state", d.exported_input(i).name));
    }
  }
}

void FixedRateLoop::check_frame_formats() const {
  const model::Diagram& d = *diagram_;
  for (const FrameCopy& c : frame_copies_) {
    const model::PortSpec& fs = c.device->frame_state_specs()[static_cast<size_t>(c.frame_state)];
    const model::PortSpec& is = d.exported_input(c.exported_input);
    if (fs.frame != is.frame) {
      throw std::invalid_argument(fmt::format("device '{}' frame state '{}' ({}) does not match diagram input '{}' ({})",
                                              c.device->name(), fs.name, model::describe(fs), is.name,
                                              model::describe(is)));
    }
  }
}

void FixedRateLoop::configure() {
  check_rates();
  bind_devices();
  // Names, kinds, sizes and units are bound before any device is opened; frame formats only
  // after (a camera reports its format when opened). A format mismatch cleans up the devices
  // this call configured, so nothing is left open.
  std::vector<LoopDevice*> configured_here;
  for (LoopDevice* dev : devices_) {
    if (dev->state() != DeviceState::kUnconfigured) continue;
    const Status s = dev->configure();
    if (!s.ok()) {
      for (LoopDevice* c : configured_here) c->cleanup();
      throw std::runtime_error(fmt::format("device '{}': configure failed: {}", dev->name(), s.message));
    }
    configured_here.push_back(dev);
  }
  try {
    check_frame_formats();
  } catch (...) {
    for (LoopDevice* c : configured_here) c->cleanup();
    throw;
  }
  const model::Diagram& d = *diagram_;
  ctx_ = std::make_unique<model::DiagramContext>(d.create_context());
  stepper_ = model::DiscreteStepper(d);
  export_mask_.assign(static_cast<size_t>(d.num_blocks()), 0);
  for (int o = 0; o < d.num_exported_outputs(); ++o) export_mask_[static_cast<size_t>(d.exported_output(o).block)] = 1;
  consecutive_errors_.assign(devices_.size(), 0);
  error_this_cycle_.assign(devices_.size(), 0);
  for (auto& f : filters_) f->bind(devices_);
  configured_ = true;
}

void FixedRateLoop::activate() {
  if (!configured_) throw std::logic_error("FixedRateLoop::activate before configure()");
  for (size_t i = 0; i < devices_.size(); ++i) {
    LoopDevice* dev = devices_[i];
    if (dev->state() != DeviceState::kInactive) continue;
    const Status s = dev->activate();
    if (!s.ok()) {
      for (size_t j = 0; j < i; ++j) {
        if (devices_[j]->state() == DeviceState::kActive) devices_[j]->deactivate();
      }
      throw std::runtime_error(fmt::format("device '{}': activate failed: {}", dev->name(), s.message));
    }
  }
}

bool FixedRateLoop::handle_status(Status s, size_t i, Fault& fault) noexcept {
  if (s.code == StatusCode::kOk) return true;
  if (s.code == StatusCode::kError) {
    ++stats_.device_errors;
    error_this_cycle_[i] = 1;
    if (++consecutive_errors_[i] < config_.max_consecutive_errors) return true;
    fault = {StopReason::kDeviceErrors, s.message, devices_[i]};
    return false;
  }
  fault = {StopReason::kDeviceFault, s.message, devices_[i]};
  return false;
}

void FixedRateLoop::step_diagram(double t, bool first) noexcept {
  // The first cycle of a run evaluates every output once (the initial held values); after
  // skipped periods or a pause the stepper drops their instants and resumes at this slot.
  if (first) {
    stepper_.start(t, *ctx_);
  } else {
    stepper_.resume_at(t);
  }
  stepper_.step(t, *ctx_, export_mask_);
}

void FixedRateLoop::safe_stop(const Fault& fault) noexcept {
  for (LoopDevice* dev : devices_) {
    if (dev->is_actuator()) dev->emergency_stop();
  }
  for (LoopDevice* dev : devices_) {
    if (dev->state() == DeviceState::kActive) dev->deactivate();
  }
  for (LoopDevice* dev : devices_) {
    if (dev->is_actuator() || dev == fault.device) dev->latch_fault();
  }
}

void FixedRateLoop::normal_stop() noexcept {
  for (LoopDevice* dev : devices_) {
    if (dev->state() == DeviceState::kActive) dev->deactivate();
  }
}

LoopResult FixedRateLoop::run_for(double seconds) { return run(slots_for(seconds)); }

long long FixedRateLoop::slots_for(double seconds) const { return std::llround(seconds / config_.period); }

LoopResult FixedRateLoop::run(long long max_slots) { return run_slots(max_slots, false); }

LoopResult FixedRateLoop::resume(long long max_slots) {
  if (last_slot_ < 0) throw std::logic_error("FixedRateLoop::resume before a run that executed a cycle");
  return run_slots(max_slots, true);
}

LoopResult FixedRateLoop::run_slots(long long max_slots, bool resuming) {
  if (!configured_) throw std::logic_error("FixedRateLoop::run before configure()");
  for (LoopDevice* dev : devices_) {
    if (dev->state() != DeviceState::kActive) {
      throw std::logic_error(fmt::format("FixedRateLoop::run: device '{}' is {}, not active (call activate())",
                                         dev->name(), hw::to_string(dev->state())));
    }
  }
  for (auto& f : filters_) f->reset();
  stop_requested_.store(false);
  std::fill(consecutive_errors_.begin(), consecutive_errors_.end(), 0);
  std::fill(error_this_cycle_.begin(), error_this_cycle_.end(), 0);
  const model::Period slots{config_.period, 0.0};
  // The watchdog thread starts (unarmed) before the loop thread takes its real-time settings,
  // so it inherits neither the CPU pinning nor the priority; under SCHED_FIFO it then gets one
  // level above the loop, so a loop spinning in a stall cannot starve it. t0 and the arming
  // come after the settings: mlockall can take longer than a watchdog timeout.
  watchdog_->disarm();
  if (config_.watchdog_thread) watchdog_->start(from_seconds(config_.watchdog_poll));
  realtime_report_ = apply_realtime(config_.realtime);
  if (config_.watchdog_thread && config_.realtime.fifo_priority > 0) {
    realtime_report_.outcomes.push_back(watchdog_->set_thread_priority(std::min(config_.realtime.fifo_priority + 1, 99)));
  }
  // A resumed run keeps the first run's time base: its first slot is the first after the last
  // executed one whose deadline has not passed, so t_k stays k T of the same clock.
  const Nanoseconds now = clock_.now();
  if (!resuming) {
    t0_ = now;
    if (requested_t0_) {
      // A requested base that has passed moves on by whole periods: its phase is the point.
      t0_ = *requested_t0_;
      if (t0_ < now) t0_ += ((now - t0_).count() + period_ns_.count() - 1) / period_ns_.count() * period_ns_;
      requested_t0_.reset();
    }
  }
  const Nanoseconds t0 = t0_;
  long long k = 0;
  if (resuming) k = std::max<long long>(last_slot_ + 1, (now - t0).count() / period_ns_.count() + 1);
  // Armed from the first deadline: waiting for a base set ahead is no stall.
  watchdog_->arm(resuming ? now : t0);

  // ---- real-time path: no allocation, no exceptions below this line until the loop ends ----
  Fault fault;
  long long previous_slot = -1;
  double previous_t = 0.0;
  Nanoseconds previous_wake{0};
  while (max_slots <= 0 || k < max_slots) {
    const Nanoseconds deadline = t0 + k * period_ns_;
    clock_.sleep_until(deadline);
    const Nanoseconds wake = clock_.now();
    if ((stop_flag_ && stop_flag_->load()) || stop_requested_.load()) {
      fault = {StopReason::kStopRequested, "stop requested", nullptr};
      break;
    }
    if (watchdog_->tripped()) {
      fault = {StopReason::kWatchdog, "watchdog: the loop stalled past its timeout", nullptr};
      break;
    }
    stats_.wake_latency.add(wake - deadline);
    if (previous_slot >= 0) stats_.period_error.add(period_error(k, wake, previous_slot, previous_wake, period_ns_));
    const double t = slots.instant(k);
    const double period = config_.period;

    bool ok = true;
    for (size_t i = 0; ok && i < devices_.size(); ++i) ok = handle_status(devices_[i]->read(t, period), i, fault);
    if (!ok) break;
    for (const StateCopy& c : state_copies_) ctx_->exported_input(c.exported_input).vector = c.device->state_value(c.state);
    // A header assignment: a reference-count increment, no pixel copy, no allocation.
    for (const FrameCopy& c : frame_copies_) ctx_->exported_input(c.exported_input).frame = c.device->frame_state_value(c.frame_state);

    step_diagram(t, !resuming && previous_slot < 0);

    for (const CommandCopy& c : command_copies_) c.device->command_value(c.command) = ctx_->output(c.output).vector;
    const double dt = previous_slot >= 0 ? t - previous_t : 0.0;
    const bool skipped = previous_slot >= 0 && k - previous_slot > 1;
    for (auto& f : filters_) {
      if (skipped) f->on_skipped_periods();
      const GuardTrip trip = f->check(t, dt);
      if (trip.tripped) {
        fault = {StopReason::kGuard, trip.message, nullptr, trip.element, trip.value};
        ok = false;
        break;
      }
    }
    if (!ok) break;
    // A trip during this cycle's read or update (the watchdog thread) must not be followed by
    // a write.
    if (watchdog_->tripped()) {
      fault = {StopReason::kWatchdog, "watchdog: the loop stalled past its timeout", nullptr};
      break;
    }
    for (size_t i = 0; ok && i < devices_.size(); ++i) ok = handle_status(devices_[i]->write(t, period), i, fault);
    if (!ok) break;

    // A device's error run ends only with a cycle in which none of its calls failed.
    for (size_t i = 0; i < devices_.size(); ++i) {
      if (!error_this_cycle_[i]) consecutive_errors_[i] = 0;
      error_this_cycle_[i] = 0;
    }
    const Nanoseconds end = clock_.now();
    watchdog_->heartbeat(end);
    stats_.execution_time.add(end - wake);
    ++stats_.cycles;
    const Nanoseconds next_deadline = deadline + period_ns_;
    const bool overrun = end > next_deadline;
    if (observer_) observer_->on_cycle({k, t, deadline, wake, end, overrun}, *ctx_, devices_);
    last_slot_ = k;
    previous_slot = k;
    previous_t = t;
    previous_wake = wake;
    if (!overrun) {
      ++k;
      continue;
    }
    ++stats_.overruns;
    if (config_.overrun == OverrunPolicy::kCatchUp) {
      ++k;
    } else {
      const long long next = (end - t0).count() / period_ns_.count() + 1;  // first slot with D_j > end
      stats_.skipped_periods += next - (k + 1);
      k = next;
    }
  }
  // ---- end of the real-time path ----

  watchdog_->disarm();
  watchdog_->stop();
  LoopResult result;
  // Out of the loop without a fault: the requested slots elapsed.
  result.reason = fault.reason == StopReason::kNone ? StopReason::kCompleted : fault.reason;
  result.slot = k;
  result.t = slots.instant(k);
  if (!result.safe_stop()) {
    normal_stop();
  } else {
    safe_stop(fault);
  }
  result.message = std::string(fault.message);
  result.device = fault.device ? fault.device->name() : "";
  result.element = fault.element;
  result.value = fault.value;
  return result;
}

}  // namespace saccade::hw
