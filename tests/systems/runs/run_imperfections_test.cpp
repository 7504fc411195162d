// world.imperfections on `saccade run`'s simulated world (systems/runs/simulated_world_config.hpp):
// a section with every imperfection off is today's run, bit for bit (lockstep, the same log.csv
// and summary figures as without the section); what the run path cannot model is refused when
// the config is read, naming the paper config, the key and why. The camera side's effect against
// a hand calculation is tested on the sim: camera itself (SimFrameSource.FrameLatency...).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

const std::string kSrc = std::string(SACCADE_SOURCE_DIR);

// The shipped configs/hw/oike2007_sim.yaml on a copy of pendulum.yaml with cheap renders (as in
// LockstepRun.SameConfigSameRunTwice) and `imperfections` appended as its world: section.
std::filesystem::path oike_run(const std::filesystem::path& dir, const std::string& imperfections) {
  std::filesystem::create_directories(dir);
  std::string world = testing::read_text(kSrc + "/configs/oike2007/pendulum.yaml");
  world = std::regex_replace(world, std::regex("render:\\n(  quality: [^\\n]*\\n)?  max_subsamples: 8\\n  subsample_pixels: 2.0\\n"),
                             "render:\n  max_subsamples: 1\n  motion_blur: false\n  defocus: false\n");
  EXPECT_NE(world.find("motion_blur: false"), std::string::npos);
  if (!imperfections.empty()) world += "world:\n  imperfections:\n" + imperfections;
  std::ofstream(dir / "pendulum.yaml") << world;
  const std::string text = std::regex_replace(testing::shipped_hw_config("oike2007_sim.yaml"),
                                              std::regex(kSrc + "/configs/oike2007/pendulum.yaml"), (dir / "pendulum.yaml").string());
  std::ofstream(dir / "run.yaml") << text;
  return dir / "run.yaml";
}

std::string refusal(const std::filesystem::path& run) {
  try {
    (void)load_loop_run(run.string(), hw::RunClock::kLockstep);
  } catch (const model::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunImperfections, AllOffIsTodaysRunBitForBit) {
  const auto dir = testing::scratch_dir("run_imperfections_off");
  const std::string all_off =
      "    seed: 7\n"
      "    calibration: {focal_length: 0.0, principal_point: 0.0, rotation: 0.0, centre: 0.0}\n"
      "    pan_tilt_readout: {resolution: 0.0, delay: 0.0}\n"
      "    command_link: {jitter: 0.0}\n"
      "    partner_link: {delay: 0.0}\n"
      "    drive: {backlash: 0.0, dead_band: 0.0}\n"
      "    camera_timing: {exposure_jitter: 0.0, frame_latency: 0.0}\n"
      "    optics: {psf_sigma: 0.0, olpf_separation: 0.0}\n"
      "    auto_exposure: {time_constant: 0.0}\n"
      "    white_balance: {time_constant: 0.0}\n";
  const auto today = oike_run(dir / "today", ""), off = oike_run(dir / "off", all_off);
  load_loop_run(today.string(), hw::RunClock::kLockstep)->run(dir / "today", 0.4);
  load_loop_run(off.string(), hw::RunClock::kLockstep)->run(dir / "off", 0.4);
  const std::string a = testing::read_text(dir / "today" / "log.csv"), b = testing::read_text(dir / "off" / "log.csv");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  const auto sa = nlohmann::json::parse(testing::read_text(dir / "today" / "summary.json"));
  const auto sb = nlohmann::json::parse(testing::read_text(dir / "off" / "summary.json"));
  for (const char* key : {"table1", "table2", "ground_truth", "cycles_both_tracking"}) EXPECT_EQ(sa[key], sb[key]) << key;
  std::filesystem::remove_all(dir);
}

TEST(RunImperfections, WhatTheRunCannotModelIsRefusedNamingTheKeyAndWhy) {
  const auto dir = testing::scratch_dir("run_imperfections_refused");
  const std::pair<const char*, const char*> cases[] = {
      {"    pan_tilt_readout: {resolution: 8.976e-4}\n", "world.imperfections.pan_tilt_readout.resolution: is not modelled by `saccade run`: the controller reads and commands the unit through its real driver"},
      {"    pan_tilt_readout: {delay: 0.01}\n", "world.imperfections.pan_tilt_readout.delay: is not modelled by `saccade run`"},
      {"    command_link: {jitter: 0.01}\n", "world.imperfections.command_link.jitter: is not modelled by `saccade run`"},
      {"    drive: {dead_band: 4.488e-4}\n", "world.imperfections.drive.dead_band: is not modelled by `saccade run`: the command reaches the unit through its real driver, whose protocol sets the dead band"},
  };
  int i = 0;
  for (const auto& [section, message] : cases) {
    const auto run = oike_run(dir / std::to_string(i++), section);
    const std::string e = refusal(run);
    EXPECT_NE(e.find("pendulum.yaml: " + std::string(message)), std::string::npos) << e;
  }
  // What the run models passes (the camera side; the partner link is the controller's; the
  // drive's play, on the simulated PTUs: tests/hw/devsim/ptu_backlash_test.cpp).
  EXPECT_EQ(refusal(oike_run(dir / "camera", "    camera_timing: {exposure_jitter: 3.18e-5, frame_latency: 0.0333333333333333333}\n"
                                             "    optics: {psf_sigma: 3.0e-6}\n    partner_link: {delay: 0.03}\n"
                                             "    drive: {backlash: 8.976e-4}\n")),
            "");
  std::filesystem::remove_all(dir);
}

// The column `name` of a log.csv.
std::vector<double> log_column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  int index = -1, i = 0;
  for (std::istringstream h(line); std::getline(h, cell, ','); ++i) {
    if (cell == name) index = i;
  }
  EXPECT_GE(index, 0) << name;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    for (i = 0; std::getline(r, cell, ','); ++i) {
      if (i == index) out.push_back(std::stod(cell));
    }
  }
  return out;
}

// The world's drive play reaches the simulated PTUs (PtuSimulator::set_backlash; its play
// against hand values: tests/hw/devsim/drive_backlash_test.cpp): the first frame, before either
// unit has moved, is the same (each motor starts centred in its gap, so the camera looks where
// the unit does); once the units pursue the doll the cameras trail their motors and the true
// image of the doll differs.
TEST(RunImperfections, TheWorldsPlayReachesTheSimulatedUnits) {
  const auto dir = testing::scratch_dir("run_imperfections_play");
  const auto none = oike_run(dir / "none", ""), play = oike_run(dir / "play", "    drive: {backlash: 0.02}\n");
  load_loop_run(none.string(), hw::RunClock::kLockstep)->run(dir / "none", 0.4);
  load_loop_run(play.string(), hw::RunClock::kLockstep)->run(dir / "play", 0.4);
  const std::string a = testing::read_text(dir / "none" / "log.csv"), b = testing::read_text(dir / "play" / "log.csv");
  const auto ua = log_column(a, "truth_left_u"), ub = log_column(b, "truth_left_u");
  ASSERT_EQ(ua.size(), ub.size());
  ASSERT_GE(ua.size(), 10u);
  EXPECT_EQ(ua[0], ub[0]);
  double largest = 0.0;
  for (std::size_t k = 0; k < ua.size(); ++k) largest = std::max(largest, std::abs(ua[k] - ub[k]));
  // Half the play, 0.01 rad, is 16 px at the 12 mm lens on 7.4 um pixels: a camera that trails
  // its unit by part of it moves the doll's true image by pixels.
  EXPECT_GT(largest, 1.0);
  std::filesystem::remove_all(dir);
}

// Zhao et al.'s world renders the light and the optics (zhao2011::scene_renderer and
// world_camera_render_settings, which the run's sim: cameras use too) and its simulated servos
// carry the drive's play, so its run accepts them;
// the cameras' fixed exposure refuses auto exposure in the system's own reader.
TEST(RunImperfections, ZhaoRunAcceptsTheLightOpticsAndPlayItsWorldHasAndRefusesAutoExposure) {
  const auto dir = testing::scratch_dir("run_imperfections_zhao");
  std::string scene = testing::read_text(kSrc + "/configs/zhao2011/rotation.yaml");
  scene = std::regex_replace(scene, std::regex("file: camera_head\\.yaml"), "file: " + kSrc + "/configs/zhao2011/camera_head.yaml");
  const std::string run = std::regex_replace(testing::shipped_hw_config("zhao2011_sim.yaml"),
                                             std::regex(kSrc + "/configs/zhao2011/rotation\\.yaml"), (dir / "rotation.yaml").string());
  std::ofstream(dir / "run.yaml") << run;
  std::ofstream(dir / "rotation.yaml") << scene + "world:\n  imperfections:\n    optics: {psf_sigma: 3.0e-6}\n";
  EXPECT_EQ(refusal(dir / "run.yaml"), "");
  // The DYNAMIXEL servos' play (tests/hw/devsim/drive_backlash_test.cpp); the dead band of the
  // PWM stage is not in their position loop.
  std::ofstream(dir / "rotation.yaml") << scene + "world:\n  imperfections:\n    drive: {backlash: 4.363323129985824e-3}\n";
  EXPECT_EQ(refusal(dir / "run.yaml"), "");
  std::ofstream(dir / "rotation.yaml") << scene + "world:\n  imperfections:\n    drive: {dead_band: 6.8e-3}\n";
  EXPECT_NE(refusal(dir / "run.yaml").find("rotation.yaml: world.imperfections.drive.dead_band: is not modelled by `saccade run`"),
            std::string::npos);
  std::ofstream(dir / "rotation.yaml") << scene + "world:\n  imperfections:\n    auto_exposure: {time_constant: 0.1}\n";
  const std::string e = refusal(dir / "run.yaml");
  EXPECT_NE(e.find("rotation.yaml: world.imperfections.auto_exposure"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
