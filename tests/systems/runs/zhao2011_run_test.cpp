// `saccade run` kind zhao2011: the shipped configs load; a short wall-clock run of the
// simulated-hardware config (four sim: cameras, devsim+dynamixel servos through the real
// driver) completes, writes its results and keeps the unit inside its limits (loose
// properties only); a missing camera is named with its URI and nothing moves; config errors
// name the key before anything opens.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

const std::string kHw = std::string(SACCADE_SOURCE_DIR) + "/configs/hw/";

std::filesystem::path scratch(const std::string& name) { return testing::scratch_dir("zhao_run_" + name); }

// The shipped sim config with the camera list replaced and the paths made absolute.
std::string sim_config_with(const std::string& cameras) {
  std::string text = testing::shipped_hw_config("zhao2011_sim.yaml");
  if (!cameras.empty()) {
    text = std::regex_replace(text, std::regex("cameras:\\n(  - \\{name: cam\\d, uri: \"sim:cam\\d\"\\}\\n){4}"), cameras);
  }
  return text;
}

TEST(Zhao2011Run, ShippedConfigsLoad) {
  for (const char* name : {"zhao2011_sim.yaml", "zhao2011_sim_fast_servo.yaml", "zhao2011.yaml"}) {
    EXPECT_NO_THROW(load_loop_run(kHw + name)) << name;
  }
}

TEST(Zhao2011Run, SimulatedHardwareRunCompletesInsideTheLimits) {
  const auto dir = scratch("sim");
  // A 5 s loop watchdog instead of the config's 0.5 s: under a sanitizer or a parallel ctest a
  // single cycle can stall past 0.5 s, and this test is about the run, not the machine.
  // Likewise the servos' bus watchdog at its maximum (2.54 s instead of 100 ms) and a 0.5 s
  // status timeout: a descheduled loop must not trip the simulated servos here (the trip itself
  // is tested in ServoFaults).
  std::string text = std::regex_replace(sim_config_with(""), std::regex("timeout: 0\\.5 "), "timeout: 5.0 ");
  ASSERT_NE(text.find("timeout: 5.0"), std::string::npos);
  text = std::regex_replace(text, std::regex("watchdog_ms=100"), "watchdog_ms=2540&timeout_ms=500");
  ASSERT_NE(text.find("watchdog_ms=2540"), std::string::npos);
  std::ofstream(dir / "run.yaml") << text;
  const auto run = load_loop_run((dir / "run.yaml").string());
  ASSERT_NO_THROW(run->run(dir, 0.5));
  ASSERT_TRUE(std::filesystem::exists(dir / "log.csv"));
  ASSERT_TRUE(std::filesystem::exists(dir / "loop_stats.json"));
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  EXPECT_EQ(summary["stop_reason"], "completed") << summary.dump();
  EXPECT_GT(summary["cycles"].get<long long>(), 0);
  EXPECT_GT(summary["camera_set"]["reads"].get<long long>(), 0);
  // run.log (crash-safe) holds every executed cycle.
  EXPECT_TRUE(std::filesystem::exists(dir / "run.log"));
  EXPECT_EQ(summary["run_log_records"].get<long long>(), summary["cycles"].get<long long>());
  // Every measured angle is inside the configured limits (pan +-1.2, tilt +-0.6 rad).
  std::istringstream csv(testing::read_text(dir / "log.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    std::istringstream f(line);
    std::string t, pan, tilt;
    std::getline(f, t, ',');
    std::getline(f, pan, ',');
    std::getline(f, tilt, ',');
    EXPECT_LE(std::abs(std::stod(pan)), 1.2) << line;
    EXPECT_LE(std::abs(std::stod(tilt)), 0.6) << line;
    ++rows;
  }
  EXPECT_GT(rows, 0);
  std::filesystem::remove_all(dir);
}

TEST(Zhao2011Run, MissingCameraIsNamedAndNothingMoves) {
  const auto dir = scratch("missing");
  const std::string cams =
      "cameras:\n  - {name: cam1, uri: \"sim:cam1\"}\n  - {name: cam2, uri: \"sim:cam2\"}\n"
      "  - {name: cam3, uri: \"file:/nonexistent/saccade_clip.avi\"}\n  - {name: cam4, uri: \"sim:cam4\"}\n";
  std::ofstream(dir / "missing.yaml") << sim_config_with(cams);
  const auto run = load_loop_run((dir / "missing.yaml").string());
  try {
    run->run(dir, 0.2);
    FAIL() << "must throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("camera 'cam3' (file:/nonexistent/saccade_clip.avi)"), std::string::npos) << m;
    EXPECT_NE(m.find("not found"), std::string::npos) << m;
    EXPECT_NE(m.find("nothing was moved"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "log.csv")) << "no run took place";
  EXPECT_FALSE(std::filesystem::exists(dir / "run.log")) << "no cycle ran";
  std::filesystem::remove_all(dir);
}

TEST(Zhao2011Run, ConfigErrorsNameTheKey) {
  const auto dir = scratch("bad");
  auto expect_key = [&](const std::string& text, const std::string& key, const std::string& part) {
    std::ofstream(dir / "bad.yaml") << text;
    try {
      (void)load_loop_run((dir / "bad.yaml").string());
      ADD_FAILURE() << "must throw for " << key;
    } catch (const model::config::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(": " + key + ": "), std::string::npos) << m;
      EXPECT_NE(m.find(part), std::string::npos) << m;
    }
  };
  expect_key(sim_config_with("cameras:\n  - {name: cam1, uri: \"sim:cam1\"}\n"), "cameras", "exactly cam1, cam2, cam3 and cam4");
  expect_key(std::regex_replace(sim_config_with(""), std::regex("mode=position"), "mode=velocity"), "pan_tilt",
             "position-mode unit");
  expect_key(std::regex_replace(sim_config_with(""), std::regex("devsim\\+dynamixel:\\?"), "dynamixel:/dev/ttyUSB0?"),
             "pan_tilt", "simulated unit");
  expect_key(std::regex_replace(sim_config_with(""), std::regex("uri: \"sim:cam2\""), "uri: \"sim:cam2?fps=3\""), "cameras[1].uri",
             "sim:cam2?fps=3");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
