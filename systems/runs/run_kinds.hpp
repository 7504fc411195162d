// Factories of the hardware-run kinds that runs/loop_run_registry.cpp dispatches to.
#pragma once

#include <memory>

#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"

namespace saccade::systems {

std::unique_ptr<LoopRun> make_servo_step_run(const model::config::ConfigNode& root, hw::RunClock clock);
std::unique_ptr<LoopRun> make_pan_tilt_velocity_run(const model::config::ConfigNode& root, hw::RunClock clock);
std::unique_ptr<LoopRun> make_zhao2011_run(const model::config::ConfigNode& root, hw::RunClock clock);
std::unique_ptr<LoopRun> make_oike2007_run(const model::config::ConfigNode& root, hw::RunClock clock);

}  // namespace saccade::systems
