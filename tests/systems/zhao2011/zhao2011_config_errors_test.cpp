// A value that a plant, a controller or a block refuses in its constructor reaches the user in
// the one error shape, FILE: dotted.key: message (issue 11 item 7): the system's config reader
// builds each from the node it read, so the message names the file and the key to fix. Each case
// edits one value of the shipped configs/zhao2011/rotation.yaml.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "model/config/yaml_config.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::zhao2011 {
namespace {

// The message parse_zhao2011_config throws for rotation.yaml with `from` replaced by `to` (or
// `to` appended when `from` is empty); the file is written as bad.yaml next to camera_head.yaml.
std::string error_for(const std::string& from, const std::string& to, std::string& file) {
  const auto dir = saccade::test_support::scratch_root() / "zhao2011_config_errors";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/camera_head.yaml", dir / "camera_head.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/rotation.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (from.empty()) {
    text += to;
  } else {
    const auto at = text.find(from);
    if (at == std::string::npos) return "'" + from + "' is not in rotation.yaml";
    text.replace(at, from.size(), to);
  }
  file = (dir / "bad.yaml").string();
  std::ofstream(file) << text;
  try {
    auto doc = model::config::ConfigDocument::load_file(file);
    (void)parse_zhao2011_config(doc.root());
  } catch (const model::config::ConfigError& e) {
    return e.what();
  }
  return "no ConfigError";
}

TEST(Zhao2011ConfigErrors, PlantRefusalNamesFileAndKey) {
  std::string file;
  const std::string e = error_for("", "platform:\n  head: {mass: -1}\n", file);
  EXPECT_EQ(e, file + ": platform.head.mass: must be finite and > 0 (got -1)");
}

TEST(Zhao2011ConfigErrors, ControllerRefusalNamesFileAndKey) {
  std::string file;
  const std::string e = error_for("velocity_gain: 0.0", "velocity_gain: -2.0", file);
  EXPECT_EQ(e, file + ": servo.pan.velocity_gain: must be finite and >= 0 (got -2)");
}

TEST(Zhao2011ConfigErrors, BlockRefusalNamesFileAndKey) {
  std::string file;  // set by error_for, so each message is taken before it is compared
  std::string e = error_for("gate_sigma: 8.0", "gate_sigma: -1.0", file);
  EXPECT_EQ(e, file + ": predictor: TargetFilterParams.gate_sigma must be finite and >= 0 (got -1)");
  e = error_for("min_mass: 1", "min_mass: 0", file);
  EXPECT_EQ(e, file + ": vision.min_mass: ZhaoVisionParams.min_mass must be >= 1 (got 0)");
  e = error_for("bandwidth_hz: 40", "bandwidth_hz: -40", file);
  EXPECT_EQ(e, file + ": velocity_observer.bandwidth_hz: velocity observer bandwidth_hz must be finite and > 0 (got -40)");
}

// The keys the config convention renamed (docs/configs.md) are refused naming the new key.
TEST(Zhao2011ConfigErrors, RenamedKeysNameTheirNewKey) {
  std::string file;
  std::string e = error_for("  frame_rate: 500", "  frame_rate_hz: 500", file);
  EXPECT_EQ(e, file + ": camera.frame_rate_hz: renamed to 'frame_rate' (docs/configs.md)");
  e = error_for("  exposure: 0.001", "  exposure_s: 0.001", file);
  EXPECT_EQ(e, file + ": camera.exposure_s: renamed to 'exposure' (docs/configs.md)");
  e = error_for("scene:\n", "scene:\n  background_distance_m: 1.5\n", file);
  EXPECT_EQ(e, file + ": scene.background_distance_m: renamed to 'background.distance' (docs/configs.md)");
}

}  // namespace
}  // namespace saccade::systems::zhao2011

namespace saccade::systems::zhao2011 {
namespace {

TEST(Zhao2011ConfigErrors, MotionModelAndItsJerkNameFileAndKey) {
  std::string file;
  std::string e = error_for("gate_sigma: 8.0", "gate_sigma: 8.0\n  motion_model: singer", file);
  EXPECT_EQ(e, file + ": predictor.motion_model: must be constant_velocity or constant_acceleration (got 'singer')");
  e = error_for("sigma_a_mps2: 50.0", "motion_model: constant_acceleration\n  sigma_j_mps3: -5", file);
  EXPECT_EQ(e, file + ": predictor: TargetFilterParams.sigma_j[0] must be finite and > 0 (got -5)");
  e = error_for("gate_sigma: 8.0", "gate_sigma: 8.0\n  motion_model: constant_acceleration", file);  // rotation.yaml has sigma_a_mps2
  EXPECT_EQ(e, file + ": predictor.sigma_a_mps2: is the constant-velocity model's process noise; the constant-acceleration "
                      "model takes sigma_j_mps3 (docs/zhao2011.md, section 4)");
}

}  // namespace
}  // namespace saccade::systems::zhao2011
