// What both identification writers (motor_report.hpp, ptu/ptu_report.hpp) share when they write
// their outputs: the parameters file read back with the loader that will read it, the covariance
// file read back with the loader of `saccade verify`'s Monte Carlo
// (verification::load_parameter_covariance), then every file written all or none, so that no
// file is written that its loader rejects.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/config/yaml_config.hpp"

namespace saccade::identification {

/// @throws std::runtime_error "not writing FILE: the covariance would not load: FILE: key: ..."
void check_covariance_file_loads(const std::string& text, const std::filesystem::path& file);

/// One identification's output files.
struct IdentificationOutputs {
  std::filesystem::path params_file;
  std::string params_text;
  /// Reads the parameters as their loader does (e.g. DcMotorParams::from_yaml); throws
  /// model::config::ConfigError for what it rejects.
  std::function<void(const model::config::ConfigNode&)> load_params;
  std::optional<std::pair<std::filesystem::path, std::string>> covariance;  ///< file and text
  std::vector<std::pair<std::filesystem::path, std::string>> more;         ///< e.g. a report
  std::optional<std::filesystem::path> folder;  ///< created (as mkdir -p) after the checks, for `more`
};

/// Checks the parameters and covariance texts with their loaders, creates `folder`, then writes
/// every file atomically, all or none (model/io/atomic_output.hpp).
/// @throws std::runtime_error "not writing FILE: the identified parameters would not load: ..."
///         or as check_covariance_file_loads, with nothing written; or naming the folder or a
///         file that could not be written.
void write_identification_outputs(const IdentificationOutputs& outputs);

}  // namespace saccade::identification
