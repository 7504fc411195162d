// Forwarding between the loop's buffers and a PanTiltDevice; see pan_tilt_loop_device.hpp.
// The unit's lock is taken on every real-time call: uncontended it costs a few atomic
// operations and no allocation, and it is what lets the watchdog thread halt the unit without
// interleaving its halt with a command the loop thread is sending.
#include "hw/pan_tilt_loop_device.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "hw/unit_reset.hpp"

#include "hw/pan_tilt_uri.hpp"

namespace saccade::hw {

PanTiltLoopDevice::PanTiltLoopDevice(std::string name, std::unique_ptr<PanTiltDevice> unit, std::string description)
    : LoopDevice(std::move(name)), unit_(std::move(unit)), description_(std::move(description)) {
  if (!unit_) throw std::invalid_argument("pan-tilt device '" + this->name() + "': unit is null");
  if (description_.empty()) description_ = unit_->name();
  mode_ = unit_->mode();
  angle_ = declare_state(model::PortSpec::vector("angle", 2, "rad"));
  rate_ = declare_state(model::PortSpec::vector("rate", 2, "rad/s"));
  limit_events_ = declare_state(model::PortSpec::vector("limit_events", 2, "1"));
  command_ = mode_ == PanTiltMode::kVelocity ? declare_command(model::PortSpec::vector("rate_command", 2, "rad/s"))
                                             : declare_command(model::PortSpec::vector("angle_command", 2, "rad"));
}

PanTiltLoopDevice::~PanTiltLoopDevice() {
  // The unit's own destructor halts it too; this covers a unit still active here.
  if (unit_->state() == DeviceState::kActive) {
    std::lock_guard lock(mutex_);
    (void)unit_->halt();
    (void)unit_->deactivate();
  }
}

std::unique_ptr<PanTiltLoopDevice> PanTiltLoopDevice::from_uri(std::string_view uri, std::string name,
                                                                const std::optional<PanTiltLimits>& host_limits,
                                                                const DriverDefaults& defaults) {
  auto unit = make_pan_tilt(uri, name, host_limits, defaults);
  return std::make_unique<PanTiltLoopDevice>(std::move(name), std::move(unit), std::string(uri));
}

Status PanTiltLoopDevice::named(Status s, std::string_view what) {
  if (s.ok()) return s;
  message_ = fmt::format("pan-tilt unit '{}' ({}): {} failed: {}", name(), description_, what, s.message);
  return Status{s.code, message_};
}

Status PanTiltLoopDevice::on_configure() {
  std::lock_guard lock(mutex_);
  if (unit_->state() == DeviceState::kFault) (void)unit_->reset();
  return named(unit_->configure(), "configure");
}

Status PanTiltLoopDevice::on_activate() {
  std::lock_guard lock(mutex_);
  const Status s = named(unit_->activate(), "activate");
  if (s.ok()) {
    stop_requested_.store(false);
    have_previous_ = false;
  }
  return s;
}

Status PanTiltLoopDevice::on_deactivate() {
  std::lock_guard lock(mutex_);
  if (unit_->state() != DeviceState::kActive) return Status::success();
  return named(unit_->deactivate(), "deactivate (halt)");
}

Status PanTiltLoopDevice::on_cleanup() {
  std::lock_guard lock(mutex_);
  if (unit_->state() != DeviceState::kInactive) return Status::success();
  return named(unit_->cleanup(), "cleanup");
}

Status PanTiltLoopDevice::on_reset() {
  std::lock_guard lock(mutex_);
  return named(internal::reset_unit(*unit_, [](auto& u) { return u.halt(); }), "reset");
}

Status PanTiltLoopDevice::read(double t, double) noexcept {
  // Reads go on after an emergency stop (a halted unit may be read); only writes are refused.
  Status s;
  {
    std::lock_guard lock(mutex_);
    s = unit_->read(measured_);
  }
  if (!s.ok()) return s;
  Eigen::VectorXd& angle = mutable_state_value(angle_);
  Eigen::VectorXd& rate = mutable_state_value(rate_);
  Eigen::VectorXd& events = mutable_state_value(limit_events_);
  angle[0] = measured_.pan;
  angle[1] = measured_.tilt;
  if (measured_.has_rate) {
    rate[0] = measured_.pan_rate;
    rate[1] = measured_.tilt_rate;
  } else if (have_previous_ && t > previous_t_) {
    // Over the interval between the two readings, not the nominal period: after a skipped
    // period the readings are 2 T (or more) apart.
    const double dt = t - previous_t_;
    rate[0] = (measured_.pan - previous_pan_) / dt;
    rate[1] = (measured_.tilt - previous_tilt_) / dt;
  } else {
    rate.setZero();
  }
  previous_pan_ = measured_.pan;
  previous_tilt_ = measured_.tilt;
  previous_t_ = t;
  have_previous_ = true;
  events[0] = static_cast<double>(measured_.pan_limit_events);
  events[1] = static_cast<double>(measured_.tilt_limit_events);
  return s;
}

Status PanTiltLoopDevice::write(double, double) noexcept {
  if (stop_requested_.load()) return Status::deactivate("pan-tilt: emergency-stopped");
  const Eigen::VectorXd& c = command_value(command_);
  std::lock_guard lock(mutex_);
  return mode_ == PanTiltMode::kVelocity ? unit_->write_velocity(c[0], c[1]) : unit_->write_position(c[0], c[1]);
}

void PanTiltLoopDevice::emergency_stop() noexcept {
  stop_requested_.store(true);
  std::lock_guard lock(mutex_);
  (void)unit_->halt();
  emergency_halts_.fetch_add(1);
}

std::optional<safety::JointRange> PanTiltLoopDevice::joint_range(std::string_view state, int element) const {
  if (state != "angle" || element < 0 || element > 1) return std::nullopt;
  const DeviceState s = unit_->state();
  if (s != DeviceState::kInactive && s != DeviceState::kActive) return std::nullopt;
  const PanTiltLimits l = unit_->limits();
  if (element == 0) return safety::JointRange{l.pan_min, l.pan_max, l.pan_rate_max};
  return safety::JointRange{l.tilt_min, l.tilt_max, l.tilt_rate_max};
}

}  // namespace saccade::hw
