// Shared helpers of the run-kind tests (run_test_support.hpp).
#include "run_test_support.hpp"

#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace saccade::systems::testing {

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("saccade_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shipped_hw_config(const std::string& name) {
  const std::string configs = std::string(SACCADE_SOURCE_DIR) + "/configs/";
  std::string text = read_text(configs + "hw/" + name);
  text = std::regex_replace(text, std::regex("\\.\\./(zhao2011|oike2007)/"), configs + "$1/");
  return std::regex_replace(text, std::regex("status_line: true"), "status_line: false");
}

}  // namespace saccade::systems::testing
