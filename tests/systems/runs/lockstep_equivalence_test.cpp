// The lockstep hardware run against `saccade simulate` of the same scene, for both papers'
// systems. The two differ only at the boundary, and each difference is a device model:
//   Oike et al.: simulate's PTU plant (first-order servo, tau 30 ms, 20 ms command latency,
//   30 rad/s^2) vs the devsim PTU behind the real driver (acceleration-limited velocity at the
//   config's 10 rad/s^2, positions of 185.1428 arc-seconds = 0.898 mrad, no latency), and the
//   zoom/focus drives (simulated in simulate, held at the initial focal length in the run);
//   Zhao et al.: simulate's JointServo + DcMotorAxis (the RSF-5A model) vs the devsim DYNAMIXEL
//   position loop (proportional, velocity- and acceleration-limited) read in 4096 counts/rev
//   (1.53 mrad).
// So the runs are not sample-equal; each test pins how far apart they may be, with the
// measured values recorded as test properties. Short runs (the suite must stay fast).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "model/config/yaml_config.hpp"
#include "systems/oike2007/oike_experiments.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "systems/runs/loop_run.hpp"
#include "systems/zhao2011/zhao2011_metrics.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

const std::string kSrc = std::string(SACCADE_SOURCE_DIR);

// Tolerances of the Oike comparison (1 s, method 3); see the file comment for their causes.
constexpr double kOikeAngleTolerance = 0.015;  // rad, any unit angle at any frame (measured 6.7e-3)
constexpr double kOikeCentreTolerance = 25.0;  // px, any tracker centre at any frame (measured 20.4 with the
                                               // gains of issue 14, docs/oike2007.md; 11.2 with the previous ones)
constexpr double kOikeTable1Tolerance = 0.5;   // deg, Table 1's average

// configs/oike2007/pendulum.yaml rendered without motion blur and defocus (as the other run
// tests), `frames` long, written to dir/pendulum.yaml; the shipped oike2007_sim.yaml on it.
std::filesystem::path oike_configs(const std::filesystem::path& dir, int frames) {
  std::string world = testing::read_text(kSrc + "/configs/oike2007/pendulum.yaml");
  world = std::regex_replace(world, std::regex("render:\\n(  quality: [^\\n]*\\n)?  max_subsamples: 8\\n  subsample_pixels: 2.0\\n"),
                             "render:\n  max_subsamples: 1\n  motion_blur: false\n  defocus: false\n");
  world = std::regex_replace(world, std::regex("\\nframes: 120 "), "\nframes: " + std::to_string(frames) + " ");
  EXPECT_NE(world.find("motion_blur: false"), std::string::npos);
  EXPECT_NE(world.find("frames: " + std::to_string(frames)), std::string::npos);
  std::ofstream(dir / "pendulum.yaml") << world;
  const std::string run = std::regex_replace(testing::shipped_hw_config("oike2007_sim.yaml"),
                                             std::regex(kSrc + "/configs/oike2007/pendulum.yaml"), (dir / "pendulum.yaml").string());
  std::ofstream(dir / "run.yaml") << run;
  return dir / "run.yaml";
}

TEST(LockstepEquivalence, OikeRunFollowsTheSimulationOfTheSameScene) {
  const int frames = 30;  // 1 s at 30 Hz: the release and the first swing
  const auto dir = testing::scratch_dir("lockstep_oike");
  const auto run_yaml = oike_configs(dir, frames);
  load_loop_run(run_yaml.string(), hw::RunClock::kLockstep)->run(dir, frames / 30.0);
  const auto log = testing::read_csv_columns(dir / "log.csv");
  const auto doc = model::config::ConfigDocument::load_file((dir / "pendulum.yaml").string());
  const auto config = oike2007::OikeSystemConfig::from_yaml(doc.root());
  const auto scene = oike2007::OikeScene::from_yaml(doc.root().child("scene"), frames / 30.0);
  const oike2007::OikeRun sim = oike2007::run_oike_system(config, scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  ASSERT_EQ(log.at("t").size(), static_cast<size_t>(frames));
  ASSERT_EQ(sim.angles.size(), static_cast<size_t>(frames));
  const char* side[2] = {"left", "right"};
  const char* axis[2] = {"pan", "tilt"};
  double worst_angle = 0.0, worst_centre = 0.0;
  for (size_t k = 0; k < static_cast<size_t>(frames); ++k) {
    for (int i = 0; i < 2; ++i) {
      for (int a = 0; a < 2; ++a) {
        const double run_angle = log.at(std::string("angle_") + side[i] + "_" + axis[a])[k];
        worst_angle = std::max(worst_angle, std::abs(run_angle - sim.angles[k][static_cast<size_t>(i)][a]));
      }
      const Eigen::Vector2d centre(log.at(std::string("centre_") + side[i] + "_u")[k], log.at(std::string("centre_") + side[i] + "_v")[k]);
      worst_centre = std::max(worst_centre, (centre - sim.centre[k][static_cast<size_t>(i)]).norm());
    }
  }
  RecordProperty("worst_angle_difference_rad", std::to_string(worst_angle));
  RecordProperty("worst_centre_difference_px", std::to_string(worst_centre));
  EXPECT_LE(worst_angle, kOikeAngleTolerance);
  EXPECT_LE(worst_centre, kOikeCentreTolerance);
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  const nlohmann::json figures = oike2007::pendulum_figures(config, sim);
  RecordProperty("central_third_fraction_run", summary["central_third_fraction"]["method3"].dump());
  RecordProperty("central_third_fraction_simulate", figures["central_third_fraction"].dump());
  EXPECT_TRUE(summary["ground_truth"]["kept_in_view"].get<bool>());
  EXPECT_NEAR(summary["table1"]["method3"]["avg_deg"].get<double>(), figures["table1"]["avg_deg"].get<double>(), kOikeTable1Tolerance);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
