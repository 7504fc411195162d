// `saccade run --clock lockstep`: a config that names a real device is refused when it is read
// (naming the key and the device, nothing opened), for every run kind with devices; the
// shipped simulated-hardware configs are accepted; and a lockstep run is a deterministic
// function of its config: the same Oike run twice writes the same log.csv and summary figures
// byte for byte (fixed renderer seeds, world time only).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

const std::string kSrc = std::string(SACCADE_SOURCE_DIR);

std::string refusal(const std::string& path) {
  try {
    (void)load_loop_run(path, hw::RunClock::kLockstep);
  } catch (const model::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LockstepRun, ConfigsNamingRealDevicesAreRefusedNamingTheDevice) {
  const std::string hw_configs = kSrc + "/configs/hw/";
  const std::string ptu = refusal(hw_configs + "ptu_sine.yaml");
  EXPECT_NE(ptu.find("ptu_sine.yaml"), std::string::npos) << ptu;
  EXPECT_NE(ptu.find("device"), std::string::npos) << ptu;
  EXPECT_NE(ptu.find("names the real device 'ptu:/dev/ttyUSB0?baud=38400'"), std::string::npos) << ptu;
  // The cameras are checked first: the first real one is named.
  const std::string oike = refusal(hw_configs + "oike2007.yaml");
  EXPECT_NE(oike.find("cameras"), std::string::npos) << oike;
  EXPECT_NE(oike.find("camera 'left' names the real device 'v4l2:/dev/video0"), std::string::npos) << oike;
  const std::string zhao = refusal(hw_configs + "zhao2011.yaml");
  EXPECT_NE(zhao.find("camera 'cam1' names the real device 'aravis:HEAD-CAM1"), std::string::npos) << zhao;
  // Simulated cameras with a real unit: the unit is named.
  const auto dir = testing::scratch_dir("lockstep_refused");
  std::string text = testing::shipped_hw_config("oike2007_sim.yaml");
  text = std::regex_replace(text, std::regex("right: \"devsim\\+ptu:\\?accel=10\""), "right: \"ptu:/dev/ttyUSB1\"");
  ASSERT_NE(text.find("ptu:/dev/ttyUSB1"), std::string::npos);
  std::ofstream(dir / "run.yaml") << text;
  const std::string unit = refusal((dir / "run.yaml").string());
  EXPECT_NE(unit.find("pan_tilt.right"), std::string::npos) << unit;
  EXPECT_NE(unit.find("names the real device 'ptu:/dev/ttyUSB1'"), std::string::npos) << unit;
  // The shipped simulated-hardware configs are accepted in lockstep.
  for (const char* name : {"oike2007_sim.yaml", "zhao2011_sim.yaml"}) {
    EXPECT_NO_THROW((void)load_loop_run(hw_configs + name, hw::RunClock::kLockstep)) << name;
  }
  EXPECT_NO_THROW((void)load_loop_run(kSrc + "/configs/run/pan_step_sim.yaml", hw::RunClock::kLockstep));
}

// A short Oike run in lockstep (the shipped config, cheap renders as in oike2007_run_test),
// twice: identical log.csv, identical tracking figures.
TEST(LockstepRun, SameConfigSameRunTwice) {
  const auto dir = testing::scratch_dir("lockstep_determinism");
  std::string world = testing::read_text(kSrc + "/configs/oike2007/pendulum.yaml");
  world = std::regex_replace(world, std::regex("render:\\n(  quality: [^\\n]*\\n)?  max_subsamples: 8\\n  subsample_pixels: 2.0\\n"),
                             "render:\n  max_subsamples: 1\n  motion_blur: false\n  defocus: false\n");
  ASSERT_NE(world.find("motion_blur: false"), std::string::npos);
  std::ofstream(dir / "pendulum.yaml") << world;
  const std::string text = std::regex_replace(testing::shipped_hw_config("oike2007_sim.yaml"),
                                              std::regex(kSrc + "/configs/oike2007/pendulum.yaml"), (dir / "pendulum.yaml").string());
  std::ofstream(dir / "run.yaml") << text;
  for (const char* out : {"a", "b"}) {
    std::filesystem::create_directories(dir / out);
    load_loop_run((dir / "run.yaml").string(), hw::RunClock::kLockstep)->run(dir / out, 0.5);
  }
  const std::string a = testing::read_text(dir / "a" / "log.csv"), b = testing::read_text(dir / "b" / "log.csv");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  const auto sa = nlohmann::json::parse(testing::read_text(dir / "a" / "summary.json"));
  const auto sb = nlohmann::json::parse(testing::read_text(dir / "b" / "summary.json"));
  EXPECT_EQ(sa["cycles"], 15);
  EXPECT_EQ(sa["clock"], "lockstep");
  for (const char* key : {"ground_truth", "table1", "table2", "central_third_fraction", "camera_set"}) {
    ASSERT_TRUE(sa.contains(key)) << key;
    EXPECT_EQ(sa[key], sb[key]) << key;
  }
  EXPECT_EQ(sa["camera_set"]["reads_with_stale_frames"], 0) << "every frame fresh in lockstep";
  const auto stats = nlohmann::json::parse(testing::read_text(dir / "a" / "loop_stats.json"));
  EXPECT_EQ(stats["clock"], "lockstep");
  EXPECT_EQ(stats["overruns"], 0);
  EXPECT_EQ(stats["device_errors"], 0) << "no reply is late in lockstep, however loaded the machine";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
