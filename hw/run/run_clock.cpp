// The run clocks and the lockstep checks; see run_clock.hpp.
#include "hw/run/run_clock.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "hw/camera/camera_set_device.hpp"
#include "hw/lockstep_clock.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/sim/sim_frame_source.hpp"
#include "hw/zoom_focus_loop_device.hpp"

namespace saccade::hw {

std::string_view to_string(RunClock clock) { return clock == RunClock::kLockstep ? "lockstep" : "wall"; }

RunClock parse_run_clock(std::string_view text) {
  if (text == "wall") return RunClock::kWall;
  if (text == "lockstep") return RunClock::kLockstep;
  throw std::invalid_argument(fmt::format("--clock must be wall or lockstep, got '{}'", text));
}

std::unique_ptr<Clock> make_run_clock(RunClock clock, double spin_margin) {
  if (clock == RunClock::kLockstep) return std::make_unique<LockstepClock>();
  return std::make_unique<SteadyClock>(from_seconds(spin_margin));
}

void require_simulated_pan_tilt(RunClock clock, const model::config::ConfigNode& node, const std::string& key,
                                const std::string& uri) {
  if (clock != RunClock::kLockstep || uri.rfind("devsim+", 0) == 0) return;
  node.fail(key, fmt::format("names the real device '{}': --clock lockstep runs simulated devices only "
                             "(devsim+dynamixel:, devsim+ptu:, devsim+visca:, devsim+visca-ip:)",
                             uri));
}

DriverDefaults driver_defaults(RunClock clock) {
  if (clock != RunClock::kLockstep) return {};
  return {std::chrono::duration_cast<std::chrono::milliseconds>(LockstepClock::kSettleTimeout)};
}

void require_simulated_cameras(RunClock clock, const model::config::ConfigNode& root, const std::vector<std::string>& names,
                               const std::vector<std::string>& uris) {
  if (clock != RunClock::kLockstep) return;
  for (size_t i = 0; i < uris.size(); ++i) {
    if (uris[i].rfind("sim:", 0) == 0) continue;
    root.fail("cameras", fmt::format("camera '{}' names the real device '{}': --clock lockstep runs simulated "
                                     "cameras only (sim:NAME)",
                                     names[i], uris[i]));
  }
}

void join_lockstep(Clock& clock, const std::vector<PanTiltLoopDevice*>& units, camera::CameraSetDevice* cameras,
                   const std::vector<ZoomFocusLoopDevice*>& lenses) {
  auto* lockstep = dynamic_cast<LockstepClock*>(&clock);
  if (!lockstep) return;
  std::vector<LockstepSimulator*> joined;
  auto join = [&](auto& device, const std::string& name, const char* what) {
    auto* simulated = dynamic_cast<LockstepSimulated*>(&device);
    LockstepSimulator* sim = simulated ? simulated->lockstep_simulator() : nullptr;
    if (!sim) throw std::logic_error(fmt::format("lockstep: {} '{}' is not simulated", what, name));
    if (std::find(joined.begin(), joined.end(), sim) != joined.end()) return;
    sim->lockstep_start(lockstep->now());
    lockstep->add_participant(*sim);
    joined.push_back(sim);
  };
  for (PanTiltLoopDevice* u : units) join(u->unit(), u->name(), "pan-tilt unit");
  for (ZoomFocusLoopDevice* l : lenses) join(l->unit(), l->name(), "zoom-focus unit");
  if (!cameras) return;
  for (int i = 0; i < cameras->size(); ++i) {
    auto* sim = dynamic_cast<sim::SimFrameSource*>(&cameras->source(i));
    if (!sim) throw std::logic_error(fmt::format("lockstep: camera '{}' is not simulated", cameras->source(i).name()));
    lockstep->add_participant(*sim);
  }
}

}  // namespace saccade::hw
