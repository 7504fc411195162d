// Closed loop of Oike et al.'s binocular active cameras on the pendulum of configs/oike2007/
// pendulum.yaml: under Method 3 both cameras keep the target's true centre in the central third of
// their images for all 120 frames. To keep the test short the images are 320 x 240 with twice the
// pixel pitch (14.8 um): the same field of view and focal length, so angles, blur in radians and
// the control loop are the same; the target covers a quarter of the pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "systems/oike2007/oike_experiments.hpp"

namespace saccade::systems::oike2007 {
namespace {

// The image and its central third for 640 x 480, by hand: pixel centres at integers, so the
// image is [-0.5, 639.5) x [-0.5, 479.5) and the central third [212.83, 426.17) x [159.5, 319.5).
TEST(OikeClosedLoop, ImageAndCentralThirdBoundaries) {
  OikeSystemConfig c;
  c.camera.width = 640;
  c.camera.height = 480;
  EXPECT_TRUE(in_image(c, {-0.5, -0.5}));
  EXPECT_FALSE(in_image(c, {639.5, 100.0}));
  EXPECT_FALSE(in_image(c, {100.0, -0.51}));
  EXPECT_TRUE(in_central_third(c, {212.84, 159.5}));
  EXPECT_FALSE(in_central_third(c, {212.82, 200.0}));
  EXPECT_FALSE(in_central_third(c, {300.0, 319.5}));
  EXPECT_FALSE(in_image(c, {std::nan(""), 100.0}));
  EXPECT_FALSE(in_central_third(c, {std::nan(""), 200.0}));
}

TEST(OikeClosedLoop, Method3KeepsPendulumInCentralThirdFor120Frames) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/pendulum.yaml");
  auto config = OikeSystemConfig::from_yaml(doc.root());
  const auto scene = OikeScene::from_yaml(doc.root().child("scene"), config.frames / config.frame_rate);
  ASSERT_EQ(config.frames, 120);
  config.camera.width = config.camera.sensor.width = 320;
  config.camera.height = config.camera.sensor.height = 240;
  config.camera.pixel_pitch *= 2.0;
  const auto run = run_oike_system(config, scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  ASSERT_EQ(run.truth_px.size(), 120u);
  for (size_t k = 0; k < run.truth_px.size(); ++k) {
    for (int i = 0; i < 2; ++i) {
      const auto& p = run.truth_px[k][static_cast<size_t>(i)];
      EXPECT_TRUE(p.x() >= 320.0 / 3 - 0.5 && p.x() < 640.0 / 3 - 0.5 && p.y() >= 80 - 0.5 && p.y() < 160 - 0.5)
          << "frame " << k << " camera " << i << " at " << p.transpose();
    }
  }
  EXPECT_EQ(central_third_fraction(config, run), 1.0);
  // The pendulum really moves the cameras: the pan angle swings by more than the image's third.
  double lo = 1e9, hi = -1e9;
  for (const auto& q : run.angles) lo = std::min(lo, q[1][0]), hi = std::max(hi, q[1][0]);
  EXPECT_GT(hi - lo, 0.15);
}

// Methods 1 and 3 differ only in the coupling: Method 1 never shifts (w = 0), Method 3 applies
// eq. (13)'s w, which lies in [0.5, 1] whenever both cameras track.
TEST(OikeClosedLoop, MethodsSetTheCouplingWeight) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/pendulum.yaml");
  auto config = OikeSystemConfig::from_yaml(doc.root());
  const auto scene = OikeScene::from_yaml(doc.root().child("scene"), 1.0);
  config.frames = 10;
  config.camera.width = config.camera.sensor.width = 160;
  config.camera.height = config.camera.sensor.height = 120;
  config.camera.pixel_pitch *= 4.0;
  const auto m1 = run_oike_system(config, scene, estimation::kmeans::CouplingMethod::kIndependent, {});
  const auto m3 = run_oike_system(config, scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  for (size_t k = 0; k < m1.weight.size(); ++k) {
    EXPECT_EQ(m1.weight[k], 0.0);
    EXPECT_GE(m3.weight[k], 0.5);
    EXPECT_LE(m3.weight[k], 1.0);
  }
}

}  // namespace
}  // namespace saccade::systems::oike2007
