// The system kinds `saccade verify CONFIG.yaml` builds from a system definition (issue 11: the
// loops verified are the blocks that run): joint_servo (systems/step/servo_step_verification.hpp),
// oike2007 (systems/oike2007/oike_verification.hpp) and zhao2011 (the head's gaze loop:
// systems/zhao2011/zhao_verification.hpp). verification::load_verify_config takes
// them because the definitions live above the verification library.
#pragma once

#include <map>
#include <string>

#include <Eigen/Core>

#include "model/config/yaml_config.hpp"
#include "model/diagram.hpp"
#include "model/simulator.hpp"
#include "verification/verify_config.hpp"

namespace saccade::systems {

/// The system config a verify config names (`system_config`, relative to the verify config),
/// loaded; its own errors name that file and its keys.
/// @throws model::config::ConfigError naming the verify config's `system_config` if the file
///         cannot be read.
[[nodiscard]] model::config::ConfigDocument load_system_config(const model::config::ConfigNode& root);

/// The context of `sim`'s diagram with the simulator's current states: the operating point a
/// verification linearises at, in a context of its own.
[[nodiscard]] model::DiagramContext copy_states(const model::Diagram& diagram, const model::Simulator& sim);

/// `output` ("block.port[i]", of a recorded port) at `samples` instants t0, t0 + T, ... of a
/// simulator advanced over them. @throws std::runtime_error if the recorder missed one.
[[nodiscard]] Eigen::VectorXd record_samples(model::Simulator& sim, double T, double t0, int samples,
                                             const std::string& port, const std::string& output);

/// The step parts of a VerifyOutcome for a target step: `lin` (the linear model's deviations for
/// a unit input scaled by `input_amplitude`) and `sim` (the nonlinear simulation's values), both
/// sampled at T from the step instant, compared on `output` whose operating value is y0 and whose
/// expected change is `amplitude`: linear_step, nonlinear_step, their step metrics (prefix
/// linear_ only when the loop is stable and the dc gain finite), step_comparison and
/// step_comparison_error_fraction.
void add_target_step(verification::VerifyOutcome& out, const verification::StateSpace& target_model,
                     double input_amplitude, const Eigen::VectorXd& simulated, double y0, double amplitude, double T,
                     const std::string& output);

/// Kind name -> factory, for verification::load_verify_config.
[[nodiscard]] const std::map<std::string, verification::VerifySystemFactory>& verify_system_factories();

/// verification::load_verify_config(path, verify_system_factories()).
[[nodiscard]] verification::VerifyConfig load_system_verify_config(const std::string& path);

}  // namespace saccade::systems
