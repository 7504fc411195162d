// The verify system kinds built from system definitions; see verify_systems.hpp.
#include "systems/verify_systems.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "systems/oike2007/oike_verification.hpp"
#include "systems/step/servo_step_verification.hpp"
#include "systems/zhao2011/zhao_verification.hpp"

namespace saccade::systems {

model::config::ConfigDocument load_system_config(const model::config::ConfigNode& root) {
  const std::string file = root.resolve_path(root.get<std::string>("system_config"));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    root.fail("system_config", fmt::format("'{}' is not a readable file", file));
  return model::config::ConfigDocument::load_file(file);
}

const std::map<std::string, verification::VerifySystemFactory>& verify_system_factories() {
  static const std::map<std::string, verification::VerifySystemFactory> factories{
      {"joint_servo", &step::make_servo_step_verification},
      {"oike2007", &oike2007::make_oike_verification},
      {"zhao2011", &zhao2011::make_zhao_verification}};
  return factories;
}

verification::VerifyConfig load_system_verify_config(const std::string& path) {
  return verification::load_verify_config(path, verify_system_factories());
}

}  // namespace saccade::systems
