// The system kinds `saccade verify CONFIG.yaml` builds from a system definition (issue 11: the
// loops verified are the blocks that run): joint_servo (systems/step/servo_step_verification.hpp),
// oike2007 (systems/oike2007/oike_verification.hpp) and zhao2011 (the head's gaze loop:
// systems/zhao2011/zhao_verification.hpp). verification::load_verify_config takes
// them because the definitions live above the verification library.
#pragma once

#include <map>
#include <string>

#include "model/config/yaml_config.hpp"
#include "verification/verify_config.hpp"

namespace saccade::systems {

/// The system config a verify config names (`system_config`, relative to the verify config),
/// loaded; its own errors name that file and its keys.
/// @throws model::config::ConfigError naming the verify config's `system_config` if the file
///         cannot be read.
[[nodiscard]] model::config::ConfigDocument load_system_config(const model::config::ConfigNode& root);

/// Kind name -> factory, for verification::load_verify_config.
[[nodiscard]] const std::map<std::string, verification::VerifySystemFactory>& verify_system_factories();

/// verification::load_verify_config(path, verify_system_factories()).
[[nodiscard]] verification::VerifyConfig load_system_verify_config(const std::string& path);

}  // namespace saccade::systems
