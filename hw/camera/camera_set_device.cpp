// The lifecycle forwards to every source in order and undoes the ones already done when one
// fails, so a run with a missing camera leaves nothing open and nothing started.
#include "hw/camera/camera_set_device.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <thread>

#include "hw/camera/camera_uri.hpp"
#include "hw/sim/simulated_world.hpp"

namespace saccade::hw::camera {

CameraSetDevice::CameraSetDevice(std::string name, std::vector<NamedSource> sources, CameraSetOptions options)
    : LoopDevice(std::move(name)), sources_(std::move(sources)), options_(options) {
  if (sources_.empty()) throw std::invalid_argument(fmt::format("camera set '{}': no cameras", this->name()));
  std::vector<FrameSource*> raw;
  for (size_t i = 0; i < sources_.size(); ++i) {
    if (!sources_[i].source) throw std::invalid_argument(fmt::format("camera set '{}': camera {} is null", this->name(), i));
    raw.push_back(sources_[i].source.get());
  }
  set_ = std::make_unique<FrameSet>(std::move(raw), options_.policy, options_.max_stale_cycles);
  // LoopDevice rejects a repeated or colliding name (naming the device and the state).
  for (const NamedSource& s : sources_) {
    const std::string& cam = s.source->name();
    frame_states_.push_back(declare_frame_state(model::PortSpec::image(cam, 0, 0, 0)));
  }
  for (const NamedSource& s : sources_) {
    time_states_.push_back(declare_state(model::PortSpec::vector(s.source->name() + "_time", 1, "s")));
  }
  max_skew_ = declare_state(model::PortSpec::vector("max_skew", 1, "s"));
  stale_count_ = declare_state(model::PortSpec::vector("stale_count", 1, "1"));
}

CameraSetDevice::~CameraSetDevice() { close_all(); }

std::unique_ptr<CameraSetDevice> CameraSetDevice::from_uris(std::string name, const std::vector<CameraSpec>& cameras,
                                                            const TimeSource& clock, CameraSetOptions options,
                                                            std::shared_ptr<const sim::SimulatedWorld> world) {
  std::vector<NamedSource> sources;
  for (const CameraSpec& c : cameras) {
    try {
      sources.push_back({make_frame_source(c.uri, clock, c.name, world), c.uri});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("camera '{}': {}", c.name, e.what()));
    }
  }
  return std::make_unique<CameraSetDevice>(std::move(name), std::move(sources), options);
}

Status CameraSetDevice::fail(int camera, std::string_view what, const Status& s) {
  const NamedSource& n = sources_[static_cast<size_t>(camera)];
  message_ = fmt::format("camera '{}' ({}): {}{}", n.source->name(), n.uri, what, s.message);
  return Status::error(message_);
}

void CameraSetDevice::close_all() {
  for (NamedSource& n : sources_) {
    FrameSource& s = *n.source;
    if (s.state() == DeviceState::kActive) s.deactivate();
    if (s.state() == DeviceState::kInactive) s.cleanup();
    if (s.state() == DeviceState::kFault) s.reset();
  }
}

Status CameraSetDevice::on_configure() {
  for (size_t i = 0; i < sources_.size(); ++i) {
    FrameSource& s = *sources_[i].source;
    if (s.state() == DeviceState::kFault) s.reset();
    const Status st = s.state() == DeviceState::kUnconfigured ? s.configure() : Status::success();
    if (!st.ok()) {
      close_all();
      return fail(static_cast<int>(i), "", st);
    }
    set_frame_format(frame_states_[i], s.format());
  }
  return Status::success();
}

Status CameraSetDevice::on_activate() {
  // A fresh set: frames kept from a previous activation must not count as this one's.
  std::vector<FrameSource*> raw;
  for (NamedSource& n : sources_) raw.push_back(n.source.get());
  set_ = std::make_unique<FrameSet>(std::move(raw), options_.policy, options_.max_stale_cycles);
  for (size_t i = 0; i < sources_.size(); ++i) {
    const Status st = sources_[i].source->activate();
    if (!st.ok()) {
      for (size_t j = 0; j < i; ++j) sources_[j].source->deactivate();
      return fail(static_cast<int>(i), "activate: ", st);
    }
  }
  if (options_.first_frame_timeout.count() <= 0) return Status::success();
  // Start-up is not real-time: poll (wall time) until one complete set has been read.
  const auto give_up = std::chrono::steady_clock::now() + options_.first_frame_timeout;
  Status last = Status::success();
  while (true) {
    last = set_->read();
    if (last.ok()) return Status::success();
    if (last.code == StatusCode::kDeactivate || std::chrono::steady_clock::now() >= give_up) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  for (NamedSource& n : sources_) n.source->deactivate();
  message_ = fmt::format("camera set '{}': no complete set of frames within {} ms: {}", name(),
                         options_.first_frame_timeout.count(), last.message);
  return Status::error(message_);
}

Status CameraSetDevice::read(double, double) noexcept {
  const Status s = set_->read();
  if (!s.ok()) return s;
  for (size_t i = 0; i < sources_.size(); ++i) {
    const Frame& f = set_->frame(static_cast<int>(i));
    mutable_frame_state_value(frame_states_[i]) = f.image;  // header: a reference-count increment
    mutable_state_value(time_states_[i])[0] = to_seconds(f.time);
  }
  mutable_state_value(max_skew_)[0] = to_seconds(set_->max_skew());
  mutable_state_value(stale_count_)[0] = static_cast<double>(set_->stale_count());
  return Status::success();
}

Status CameraSetDevice::write(double, double) noexcept { return Status::success(); }

Status CameraSetDevice::on_deactivate() {
  for (NamedSource& n : sources_) {
    if (n.source->state() == DeviceState::kActive) n.source->deactivate();
  }
  return Status::success();
}

Status CameraSetDevice::on_cleanup() {
  for (NamedSource& n : sources_) {
    if (n.source->state() == DeviceState::kInactive) n.source->cleanup();
  }
  return Status::success();
}

Status CameraSetDevice::on_reset() {
  close_all();
  return Status::success();
}

}  // namespace saccade::hw::camera
