// The screened front end equals the exact path on frames rendered in closed loop (issue 12
// item 3): 300 frames (75 instants x 4 cameras) at the platform poses of a closed-loop run of
// configs/zhao2011/back_and_forth.yaml, rendered with the shipped renderer settings, the
// sensor's shot and read noise and each camera's own defocus (the well-focused camera's edges
// are sharp, with their demosaic fringes). Per frame: M0, MX, MY and n_b of ScreenMode::kScreened
// equal those of ScreenMode::kExhaustive (eq. (8) decided at every pixel), and on every 25th
// frame the binary image B of both, pixel by pixel.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "estimation/bayer_front_end.hpp"
#include "model/config/yaml_config.hpp"
#include "model/scene/camera_render_block.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {
namespace {

TEST(Zhao2011FrontEndIdentity, ScreenedEqualsExhaustiveOnClosedLoopFrames) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) +
                                                      "/configs/zhao2011/back_and_forth.yaml");
  (void)doc.root().get<std::string>("experiment");
  Zhao2011Config c = parse_zhao2011_config(doc.root());
  doc.check_all_used();
  c.duration = 0.3;
  const Zhao2011Run run = run_zhao2011(c, true, false, "test");

  auto scene = std::make_shared<model::scene::Scene>();
  scene->background = std::make_shared<const model::scene::Background>(c.background_settings);
  scene->targets.push_back({model::scene::EllipsoidTarget::zhao2011_flower(), c.trajectory});
  const auto renderer = std::make_shared<const model::scene::SceneRenderer>(scene, c.render);
  const auto head = std::make_shared<const model::optics::CameraHead>(c.head->head);
  const estimation::BayerHueFrontEnd screened(c.vision.thresholds, c.vision.pattern, c.vision.width,
                                              c.vision.height, estimation::ScreenMode::kScreened);
  const estimation::BayerHueFrontEnd exact(c.vision.thresholds, c.vision.pattern, c.vision.width, c.vision.height,
                                           estimation::ScreenMode::kExhaustive);

  const auto& pan = run.column("platform.angles[0]");
  const auto& tilt = run.column("platform.angles[1]");
  const auto& pan_rate = run.column("platform.velocities[0]");
  const auto& tilt_rate = run.column("platform.velocities[1]");
  int frames = 0, frames_with_target = 0;
  std::int64_t selected = 0;
  for (int i = 1; i <= 4; ++i) {
    const model::scene::CameraRenderSettings p = camera_render_settings(c, i);
    const model::scene::CameraRenderBlock block(renderer, head, p);
    const model::scene::CameraOptics optics = block.optics_for(std::nullopt, std::nullopt);
    model::scene::RenderCache cache;
    cv::Mat frame;
    for (size_t k = 0; k < run.t.size() && frames < 75 * i; k += 2) {
      const double t = run.t[k];
      const model::scene::PoseAtTime X_WC = [&](double ts) {
        return head->X_WC(i, pan[k] + pan_rate[k] * (ts - t), tilt[k] + tilt_rate[k] * (ts - t));
      };
      renderer->render(optics, p.sensor, X_WC, t, p.exposure, block.noise_seed(std::llround(t / c.frame_period)),
                       cache, frame);
      ++frames;
      estimation::ImageMoments a, b;
      ASSERT_EQ(screened.process(frame, a), estimation::FrontEndStatus::kOk);
      ASSERT_EQ(exact.process(frame, b), estimation::FrontEndStatus::kOk);
      EXPECT_EQ(a.m0, b.m0) << "camera " << i << " t " << t;
      EXPECT_EQ(a.mx, b.mx) << "camera " << i << " t " << t;
      EXPECT_EQ(a.my, b.my) << "camera " << i << " t " << t;
      EXPECT_EQ(a.n_b, b.n_b) << "camera " << i << " t " << t;
      if (frames % 25 == 0) {
        // The inspectable path (the kernel handing every survivor over, eq. (8) from the table):
        // B itself, pixel by pixel.
        EXPECT_EQ(cv::countNonZero(screened.binary_image(frame) != exact.binary_image(frame)), 0)
            << "camera " << i << " t " << t;
      }
      frames_with_target += b.m0 > 0 ? 1 : 0;
      selected += b.m0;
    }
  }
  EXPECT_EQ(frames, 300);
  EXPECT_GE(frames_with_target, 150);  // the flower is in view in most frames
  ::testing::Test::RecordProperty("selected_pixels", std::to_string(selected));
}

}  // namespace
}  // namespace saccade::systems::zhao2011
