// The controller's compensation of a known camera latency (`controller.frame_latency`,
// docs/oike2007.md "A frame of camera latency"): absent or 0 it builds the diagram of before and
// runs bit for bit the same; in head_realistic.yaml (one frame of grabber latency in the world)
// it keeps the walking head in the central third of both images in every frame (the
// simulation's ground truth), where the same walk without it is lost. Short runs: 320 x 240
// (oike_short_config.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "systems/oike2007/oike_experiments.hpp"
#include "tests/systems/oike2007/oike_short_config.hpp"

namespace saccade::systems::oike2007 {
namespace {

using estimation::kmeans::CouplingMethod;

TEST(OikeCameraLatency, ZeroIsTheDiagramOfBeforeBitForBit) {
  const std::string text = oike_config_text("pendulum.yaml");
  const auto plain = short_oike_run(text, "", 8);
  const auto zero = short_oike_run(text, "controller:\n  frame_latency: 0.0\n", 8);
  const auto on = short_oike_run(text, "controller:\n  frame_latency: 0.0333333333333333333\n", 8);
  EXPECT_EQ(zero.config.camera_latency.frame_latency, 0.0);
  EXPECT_EQ(on.config.camera_latency.frame_latency, 1.0 / 30.0);
  // No block of the compensation exists at 0: the tracker and the PIDs are wired as before.
  const auto d0 = build_oike_diagram(zero.config, zero.scene, CouplingMethod::kRelativeReliability);
  const auto d1 = build_oike_diagram(on.config, on.scene, CouplingMethod::kRelativeReliability);
  EXPECT_EQ(d0.diagram->num_blocks() + 4, d1.diagram->num_blocks());
  for (const char* name : {"frame_angles_left", "late_offset_left", "frame_angles_right", "late_offset_right"}) {
    EXPECT_THROW((void)d0.diagram->block_index(name), std::invalid_argument) << name;
    EXPECT_NO_THROW((void)d1.diagram->block_index(name)) << name;
  }
  for (const auto method : {CouplingMethod::kFullConstraint, CouplingMethod::kRelativeReliability}) {
    const auto a = run_oike_system(plain.config, plain.scene, method, {});
    const auto b = run_oike_system(zero.config, zero.scene, method, {});
    ASSERT_EQ(a.centre.size(), b.centre.size());
    for (size_t k = 0; k < a.centre.size(); ++k) {
      for (size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(a.centre[k][i], b.centre[k][i]) << k;
        EXPECT_EQ(a.angles[k][i], b.angles[k][i]) << k;
        EXPECT_EQ(a.rate_command[k][i], b.rate_command[k][i]) << k;
      }
    }
  }
}

TEST(OikeCameraLatency, ReaderErrors) {
  const std::string text = oike_config_text("pendulum.yaml");
  try {
    (void)short_oike_run(text, "controller:\n  frame_latency: -0.01\n", 4);
    FAIL() << "no throw";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pendulum.yaml: controller.frame_latency"), std::string::npos) << e.what();
  }
  try {
    (void)short_oike_run(text, "controller:\n  latency_predictor: true\n", 4);
    FAIL() << "no throw";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.latency_predictor: needs controller.frame_latency > 0"),
              std::string::npos)
        << e.what();
  }
}

// The shipped head_realistic.yaml: one frame of latency in the world and the controller's nominal
// value of it. The true projection of the head's centre stays in the central third of both
// images in every frame, and the tracker's centre on the head (within the head's true image
// half-width of it: measured 0.90 of it at worst, against 0.36 in the perfect world of
// OikeHeadClosedLoop, the calibration error and the readout included); with the controller's value set to 0 (the frames taken as exposed at their arrival) the
// same walk leaves the central third.
TEST(OikeCameraLatency, TheCompensatedControllerKeepsTheWalkingHeadInTheCentralThird) {
  const std::string text = oike_config_text("head_realistic.yaml");
  auto run = short_oike_run(text, "", 120, "head_realistic.yaml");
  ASSERT_EQ(run.config.imperfections.camera_timing.frame_latency, 1.0 / 30.0);
  ASSERT_EQ(run.config.camera_latency.frame_latency, 1.0 / 30.0);
  ASSERT_FALSE(run.config.camera_latency.predictor);
  const auto r = run_oike_system(run.config, run.scene, CouplingMethod::kRelativeReliability, {});
  ASSERT_EQ(r.truth_px.size(), 120u);
  EXPECT_EQ(central_third_fraction(run.config, r), 1.0);
  const double head_half_width = run.scene.target.semi_axes().x();
  double worst = 0.0;
  for (size_t k = 0; k < r.truth_px.size(); ++k) {
    for (size_t i = 0; i < 2; ++i) {
      const double half_px = r.focal_length[k][i] * head_half_width / (r.true_distance[k][i] * run.config.camera.pixel_pitch);
      worst = std::max(worst, (r.centre[k][i] - r.truth_px[k][i]).norm() / half_px);
    }
  }
  RecordProperty("worst_error_over_half_width", std::to_string(worst));
  EXPECT_LT(worst, 1.0);

  run.config.camera_latency.frame_latency = 0.0;
  const auto lost = run_oike_system(run.config, run.scene, CouplingMethod::kRelativeReliability, {});
  EXPECT_LT(central_third_fraction(run.config, lost), 0.5);
}

}  // namespace
}  // namespace saccade::systems::oike2007
