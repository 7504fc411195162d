// Closed loop of Oike et al.'s head-tracking experiment (Sec. 6.2, configs/oike2007/head.yaml):
// with the config's tracker settings, under Method 3, both cameras keep the walking head for all
// 120 frames: the tracker's centre stays within half the head's true image half-width of the
// true projection of the head's centre (simulation ground truth), in both cameras, every frame,
// and the true projection stays in the central third of both images in every frame (issue 14).
// To keep the test short the images are 320 x 240 with twice the pixel pitch (the same field of
// view and focal length, as in oike_closed_loop_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>

#include "systems/oike2007/oike_experiments.hpp"

namespace saccade::systems::oike2007 {
namespace {

TEST(OikeHeadClosedLoop, Method3KeepsTheHeadInBothCamerasFor120Frames) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/head.yaml");
  auto config = OikeSystemConfig::from_yaml(doc.root());
  const auto scene = OikeScene::from_yaml(doc.root().child("scene"), config.frames / config.frame_rate);
  ASSERT_EQ(config.frames, 120);
  ASSERT_EQ(doc.root().get_or("method", 0), 3);
  config.camera.width = config.camera.sensor.width = 320;
  config.camera.height = config.camera.sensor.height = 240;
  config.camera.pixel_pitch *= 2.0;
  const auto run = run_oike_system(config, scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  ASSERT_EQ(run.truth_px.size(), 120u);
  const double head_half_width = scene.target.semi_axes().x();  // m
  double worst = 0.0;
  for (size_t k = 0; k < run.truth_px.size(); ++k) {
    for (size_t i = 0; i < 2; ++i) {
      // The head's true image half-width (pinhole): f * a / (Z * pitch).
      const double half_px =
          run.focal_length[k][i] * head_half_width / (run.true_distance[k][i] * config.camera.pixel_pitch);
      const double err = (run.centre[k][i] - run.truth_px[k][i]).norm();
      worst = std::max(worst, err / half_px);
      EXPECT_LT(err, 0.5 * half_px) << "frame " << k << " camera " << i << ": centre "
                                    << run.centre[k][i].transpose() << ", truth " << run.truth_px[k][i].transpose();
    }
  }
  RecordProperty("worst_error_over_half_width", std::to_string(worst));
  EXPECT_EQ(central_third_fraction(config, run), 1.0);
  // The head really crosses the scene: the pan angle of the right camera turns by more than 0.6 rad.
  double lo = 1e9, hi = -1e9;
  for (const auto& q : run.angles) lo = std::min(lo, q[1][0]), hi = std::max(hi, q[1][0]);
  EXPECT_GT(hi - lo, 0.6);
}

}  // namespace
}  // namespace saccade::systems::oike2007
