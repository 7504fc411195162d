// The outputs of an identification, read back before they are written; see covariance_file.hpp.
#include "identification/covariance_file.hpp"

#include <fmt/format.h>

#include "model/io/atomic_output.hpp"
#include "verification/monte_carlo.hpp"

namespace saccade::identification {

void check_covariance_file_loads(const std::string& text, const std::filesystem::path& file) {
  try {
    (void)verification::parse_parameter_covariance(text, file.string());
  } catch (const model::config::ConfigError& e) {
    throw std::runtime_error(fmt::format("not writing {}: the covariance would not load: {}", file.string(), e.what()));
  }
}

void write_identification_outputs(const IdentificationOutputs& outputs) {
  try {
    const auto doc = model::config::ConfigDocument::load_string(outputs.params_text, outputs.params_file.string());
    outputs.load_params(doc.root());
    doc.check_all_used();
  } catch (const model::config::ConfigError& e) {
    throw std::runtime_error(
        fmt::format("not writing {}: the identified parameters would not load: {}", outputs.params_file.string(), e.what()));
  }
  std::vector<std::pair<std::filesystem::path, std::string>> files = {{outputs.params_file, outputs.params_text}};
  if (outputs.covariance) {
    check_covariance_file_loads(outputs.covariance->second, outputs.covariance->first);
    files.push_back(*outputs.covariance);
  }
  if (outputs.folder) {
    std::error_code ec;
    std::filesystem::create_directories(*outputs.folder, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot create report folder '{}': {}", outputs.folder->string(), ec.message()));
  }
  files.insert(files.end(), outputs.more.begin(), outputs.more.end());
  model::io::write_files_atomically(files);
}

}  // namespace saccade::identification
