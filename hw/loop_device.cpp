// Interface bookkeeping of LoopDevice; see loop_device.hpp.
#include "hw/loop_device.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace saccade::hw {

namespace {
int find(const std::vector<model::PortSpec>& specs, const std::string& name, const std::string& device,
         const char* what) {
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const auto& s : specs) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument(
      fmt::format("device '{}' has no {} '{}' (has: {})", device, what, name, known.empty() ? "none" : known));
}

void validate(const model::PortSpec& spec, const std::vector<model::PortSpec>& existing, const std::string& device,
              const char* what) {
  if (spec.kind != model::PortKind::kVector || spec.size < 1 || spec.unit.empty() || spec.name.empty()) {
    throw std::invalid_argument(
        fmt::format("device '{}': {} '{}' must be a named vector of size >= 1 with a unit", device, what, spec.name));
  }
  for (const auto& s : existing) {
    if (s.name == spec.name) throw std::invalid_argument(fmt::format("device '{}': {} '{}' declared twice", device, what, spec.name));
  }
}

bool named(const std::vector<model::PortSpec>& specs, const std::string& name) {
  for (const auto& s : specs) {
    if (s.name == name) return true;
  }
  return false;
}
}  // namespace

int LoopDevice::state_index(const std::string& n) const {
  if (!named(state_specs_, n) && !frame_specs_.empty()) {
    // The error lists both kinds of state, since bindings name either.
    std::vector<model::PortSpec> all = state_specs_;
    all.insert(all.end(), frame_specs_.begin(), frame_specs_.end());
    (void)find(all, n, name(), "state");
  }
  return find(state_specs_, n, name(), "state");
}
int LoopDevice::command_index(const std::string& n) const { return find(command_specs_, n, name(), "command"); }

int LoopDevice::find_frame_state(const std::string& n) const {
  for (size_t i = 0; i < frame_specs_.size(); ++i) {
    if (frame_specs_[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

bool LoopDevice::has_state(const std::string& n) const { return named(state_specs_, n); }

int LoopDevice::declare_state(model::PortSpec spec) {
  validate(spec, state_specs_, name(), "state");
  if (named(frame_specs_, spec.name)) {
    throw std::invalid_argument(fmt::format("device '{}': state '{}' is already a frame state", name(), spec.name));
  }
  states_.push_back(Eigen::VectorXd::Zero(spec.size));
  state_specs_.push_back(std::move(spec));
  return static_cast<int>(state_specs_.size()) - 1;
}

int LoopDevice::declare_command(model::PortSpec spec) {
  validate(spec, command_specs_, name(), "command");
  commands_.push_back(Eigen::VectorXd::Zero(spec.size));
  command_specs_.push_back(std::move(spec));
  return static_cast<int>(command_specs_.size()) - 1;
}

int LoopDevice::declare_frame_state(model::PortSpec spec) {
  const model::FrameFormat& f = spec.frame;
  if (spec.kind != model::PortKind::kFrame || spec.name.empty() || f.rows < 0 || f.cols < 0 || (f.rows == 0) != (f.cols == 0)) {
    throw std::invalid_argument(fmt::format(
        "device '{}': frame state '{}' must be a named frame port (rows, cols both > 0, or both 0 until configure)",
        name(), spec.name));
  }
  if (named(frame_specs_, spec.name) || named(state_specs_, spec.name)) {
    throw std::invalid_argument(fmt::format("device '{}': state '{}' declared twice", name(), spec.name));
  }
  frames_.emplace_back();
  frame_specs_.push_back(std::move(spec));
  return static_cast<int>(frame_specs_.size()) - 1;
}

}  // namespace saccade::hw
