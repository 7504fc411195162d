// Zhao et al.'s head: the lockstep hardware run (`saccade run configs/hw/zhao2011_sim.yaml
// --clock lockstep`: the real DYNAMIXEL driver against devsim servos on a pseudo-terminal,
// sim: cameras, the supervisor) against simulate of the same scene (run_zhao2011, the Simulator
// on the same controller: zhao2011_definition.hpp), 0.4 s of the rotation (Fig. 9).
//
// The controller, the scene, the renderers and the start pose are the same; what differs is
// the hardware path's actuator and safety, so the runs are not sample-equal (docs/zhao2011.md,
// "Lockstep run against simulate"):
//   - the angles are read in DYNAMIXEL counts, 2 pi / 4096 = 1.534 mrad (half a count 0.767 mrad);
//   - the unit is the devsim's position loop (commanded velocity position_gain x error, 10 1/s
//     by default, acceleration limited to 47.96 rad/s^2, velocity to the supervisor's 4 rad/s)
//     where simulate has the JointServo + RSF-5A platform model (hundreds of 1/s);
//   - the supervisor slews the position command at <= 4 rad/s (limit_action: clamp).
// Each test pins how far apart the two may be, and records the measured values as properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <string>

#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"
#include "systems/zhao2011/zhao2011_metrics.hpp"
#include "../runs/run_test_support.hpp"

namespace saccade::systems::zhao2011 {
namespace {

const std::string kSrc = std::string(SACCADE_SOURCE_DIR);
constexpr double kDuration = 0.4;                      // s: two revolutions at 5 rev/s
constexpr int kCycles = 200;                           // 0.4 s at 500 Hz
constexpr double kHalfCount = std::numbers::pi / 4096.0;  // rad: half a DYNAMIXEL count (0.767 mrad)
constexpr double kSlewPerCycle = 4.0 * 0.002;          // rad: the supervisor's 4 rad/s over one 2 ms cycle

// The shipped rotation, kDuration long and without the predictor comparison, in `dir`, and the
// shipped configs/hw/`run_config` on it (system and world).
std::filesystem::path write_configs(const std::filesystem::path& dir, const std::string& run_config) {
  std::string scene = testing::read_text(kSrc + "/configs/zhao2011/rotation.yaml");
  scene = std::regex_replace(scene, std::regex("\\nduration_s: 2\\.0 "), "\nduration_s: 0.4 ");
  scene = std::regex_replace(scene, std::regex("\\ncompare_predictor: true"), "\ncompare_predictor: false");
  // The run's unit is in position mode and takes no reference rate, so simulate's servo is
  // compared without its feed-forward (the controller, window and weights stay the shipped ones).
  scene = std::regex_replace(scene, std::regex("feed_forward_gain: motor"), "feed_forward_gain: 0.0");
  scene = std::regex_replace(scene, std::regex("file: camera_head\\.yaml"), "file: " + kSrc + "/configs/zhao2011/camera_head.yaml");
  EXPECT_NE(scene.find("duration_s: 0.4"), std::string::npos);
  EXPECT_EQ(scene.find("feed_forward_gain: motor"), std::string::npos);
  std::ofstream(dir / "rotation.yaml") << scene;
  const std::string run = std::regex_replace(testing::shipped_hw_config(run_config),
                                       std::regex(kSrc + "/configs/zhao2011/rotation\\.yaml"), (dir / "rotation.yaml").string());
  std::ofstream(dir / "run.yaml") << run;
  return dir / "run.yaml";
}

Zhao2011Config scene_config(const std::filesystem::path& dir) {
  const auto doc = model::config::ConfigDocument::load_file((dir / "rotation.yaml").string());
  return parse_zhao2011_config(doc.root());
}

struct Comparison {
  double worst_angle = 0.0;  // rad, any axis, any cycle
  double first_command_error = 0.0;  // rad: the run's first command vs simulate's, slewed (see below)
  Zhao2011Metrics sim;
  nlohmann::json run;        // the lockstep run's summary.json
};

// Runs both and compares what both record: the angles at every cycle, and the summaries.
Comparison compare(const std::filesystem::path& dir) {
  load_loop_run((dir / "run.yaml").string(), hw::RunClock::kLockstep)->run(dir, kDuration);
  const Zhao2011Config c = scene_config(dir);
  const Zhao2011Run sim = run_zhao2011(c, controller_options(c).use_prediction, false, "test");
  Comparison out;
  out.sim = compute_metrics(c, sim);
  out.run = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  const auto log = testing::read_csv_columns(dir / "log.csv");
  EXPECT_EQ(log.at("t").size(), static_cast<size_t>(kCycles));
  EXPECT_EQ(sim.t.size(), static_cast<size_t>(kCycles + 1)) << "simulate also records t = duration";
  const char* run_column[2] = {"angle_pan", "angle_tilt"};
  for (size_t k = 0; k < std::min(log.at("t").size(), sim.t.size()); ++k) {
    EXPECT_NEAR(log.at("t")[k], sim.t[k], 1e-9);
    for (int a = 0; a < 2; ++a) {
      const double d = std::abs(log.at(run_column[a])[k] - sim.column(fmt::format("platform.angles[{}]", a))[k]);
      out.worst_angle = std::max(out.worst_angle, d);
      // Both start at start_angles(): the run's servos placed there, read back in counts.
      if (k == 0) {
        EXPECT_LE(d, kHalfCount) << run_column[a];
      }
    }
  }
  // The first command (t = 2 ms, from the frames both rendered at t = 0) is simulate's first
  // command slewed by the supervisor: at most kSlewPerCycle from the run's held start angles.
  for (int a = 0; a < 2; ++a) {
    const char* command[2] = {"command_pan", "command_tilt"};
    const double held = log.at(command[a])[0];
    const double sim_first = sim.column(fmt::format("lost_target.command[{}]", a))[1];
    const double expected = held + std::clamp(sim_first - held, -kSlewPerCycle, kSlewPerCycle);
    out.first_command_error = std::max(out.first_command_error, std::abs(log.at(command[a])[1] - expected));
  }
  // The summary's tracking figures exist and come from the run's ground truth (frames after
  // the 20 ms acquisition, as simulate counts them: t = 0.02 ... 0.398 s).
  for (const char* key : {"well_focused_correct_fraction", "centroid_error_rms_px", "tracking_losses"}) {
    EXPECT_TRUE(out.run.contains(key) && out.run[key].is_number()) << key << " in " << out.run.dump();
  }
  EXPECT_EQ(out.run["frames"].get<int>(), kCycles - 10);
  EXPECT_EQ(out.sim.frames, kCycles - 10 + 1) << "plus t = 0.4 s";
  EXPECT_EQ(out.run["camera_set"]["reads_with_stale_frames"].get<int>(), 0);
  EXPECT_EQ(out.run["stop_reason"], "completed");
  // In lockstep no reply is late (the world waits): a reading lost to a wall-clock timeout would
  // make the run depend on the machine's load (hw::driver_defaults).
  const auto stats = nlohmann::json::parse(testing::read_text(dir / "loop_stats.json"));
  EXPECT_EQ(stats["device_errors"], 0);
  // What rendering cost: four cameras at 500 Hz are due 2000 frames a second, and in lockstep
  // every due frame is rendered (at least one per camera and cycle).
  const auto& rendering = out.run["rendering"];
  EXPECT_DOUBLE_EQ(rendering["frames_due_per_s"].get<double>(), 4 * 500.0);
  EXPECT_GE(rendering["frames"].get<long long>(), 4LL * kCycles);
  EXPECT_GT(rendering["cpu_s"].get<double>(), 0.0);
  EXPECT_NEAR(rendering["cores_for_every_frame"].get<double>(),
              rendering["cpu_s"].get<double>() / rendering["frames"].get<double>() * 2000.0, 1e-12);
  return out;
}

void record(const Comparison& c, const std::string& prefix) {
  ::testing::Test::RecordProperty(prefix + "worst_angle_difference_rad", std::to_string(c.worst_angle));
  ::testing::Test::RecordProperty(prefix + "first_command_error_rad", std::to_string(c.first_command_error));
  ::testing::Test::RecordProperty(prefix + "centroid_rms_px_run", c.run["centroid_error_rms_px"].dump());
  ::testing::Test::RecordProperty(prefix + "centroid_rms_px_simulate", std::to_string(c.sim.centroid_error_rms_px));
  ::testing::Test::RecordProperty(prefix + "well_focused_run", c.run["well_focused_correct_fraction"].dump());
  ::testing::Test::RecordProperty(prefix + "well_focused_simulate", std::to_string(c.sim.well_focused_correct_fraction));
  ::testing::Test::RecordProperty(prefix + "tracking_losses_run", c.run["tracking_losses"].dump());
  ::testing::Test::RecordProperty(prefix + "tracking_losses_simulate", std::to_string(c.sim.tracking_losses));
}

// The shipped run (the devsim's default 1.6 Hz position loop). The head swings +-0.09 rad at
// 5 Hz in simulate; the devsim unit follows with about a third of that amplitude and a lag
// (docs/zhao2011.md), so the angles differ by up to the swing itself: kAngleTolerance 0.13 rad
// (measured 0.104 rad over these 0.4 s). The camera selection does not depend on the pointing (the
// flower stays at 350 mm, mid-way in camera 2's range 215-453 mm): both >= 0.95 and within
// 0.05. The centroid error is larger in the run by the lag, and the lag is the unit's: 53.1 px
// (simulate 39.1) before the tracking window and the selected weights (docs/zhao2011.md section
// 9), 51.6 px (simulate 12.5, its servo without feed-forward) after them, which shrink
// simulate's error but cannot make the unit faster. Pinned: simulate's < run <= 60 px. The run
// is bit-deterministic (docs/zhao2011.md section 8), so these tolerances bound the model
// difference, not run-to-run scatter.
TEST(Zhao2011LockstepEquivalence, ShippedRunFollowsSimulateWithinTheDevsimServoLag) {
  const auto dir = testing::scratch_dir("zhao_lockstep_equivalence");
  write_configs(dir, "zhao2011_sim.yaml");
  const Comparison c = compare(dir);
  record(c, "");
  constexpr double kAngleTolerance = 0.13;
  EXPECT_LE(c.worst_angle, kAngleTolerance);
  EXPECT_GE(c.run["well_focused_correct_fraction"].get<double>(), 0.95);
  EXPECT_GE(c.sim.well_focused_correct_fraction, 0.95);
  EXPECT_NEAR(c.run["well_focused_correct_fraction"].get<double>(), c.sim.well_focused_correct_fraction, 0.05);
  EXPECT_GT(c.run["centroid_error_rms_px"].get<double>(), c.sim.centroid_error_rms_px) << "the slower unit lags more";
  EXPECT_LE(c.run["centroid_error_rms_px"].get<double>(), 60.0);
  // The start poses differ by up to half a count, and the first reference (q + delta, eq. (15))
  // by as much again through the centroids of frames rendered half a count apart.
  EXPECT_LE(c.first_command_error, 2.0 * kHalfCount);
  std::filesystem::remove_all(dir);
}

// The diagnosis of the difference (configs/hw/zhao2011_sim_fast_servo.yaml): the same run with
// the devsim unit's position loop made as fast as simulate's servo (gain 300 1/s, acceleration limit 10^4 rad/s^2; the 4 rad/s velocity
// limit and the count quantisation stay). The lag is gone: the angles follow simulate's to
// 0.025 rad (measured 0.0134 rad; what is left is the supervisor's 4 rad/s slew of the noisy
// reference and the two loops' different transients, against 0.104 rad with the shipped unit),
// and the centroid error comes back to simulate's (pinned within 10 px; measured 33.2 vs 39.1).
TEST(Zhao2011LockstepEquivalence, WithAFastDevsimServoTheRunMatchesSimulate) {
  const auto dir = testing::scratch_dir("zhao_lockstep_fast_servo");
  write_configs(dir, "zhao2011_sim_fast_servo.yaml");
  const Comparison c = compare(dir);
  record(c, "fast_servo_");
  EXPECT_LE(c.worst_angle, 0.025);
  EXPECT_LE(c.first_command_error, 2.0 * kHalfCount);
  EXPECT_NEAR(c.run["well_focused_correct_fraction"].get<double>(), c.sim.well_focused_correct_fraction, 0.05);
  EXPECT_NEAR(c.run["centroid_error_rms_px"].get<double>(), c.sim.centroid_error_rms_px, 10.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems::zhao2011
