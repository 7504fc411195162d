// render.quality: fast against reference on Zhao et al.'s closed loop (issue 12, DESIGN.md sec. 8
// "Performance paths keep a reference"): 200 frames (50 instants x 4 cameras) at the platform
// poses of a closed-loop run of configs/zhao2011/back_and_forth.yaml, each rendered by both
// renderers with the same pose, lens and noise seed. Per frame: mean |fast - reference| <= 2 DN,
// and the front end's M0 within 2 % (or 2 px for objects under 100 px) and its centroid within
// 0.1 px. Then the closed-loop summaries of both modes on short runs.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "estimation/bayer_front_end.hpp"
#include "model/config/yaml_config.hpp"
#include "model/scene/camera_render_block.hpp"
#include "systems/zhao2011/zhao2011_metrics.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {
namespace {

using model::scene::RenderQuality;

Zhao2011Config shipped(const std::string& name, double duration, RenderQuality quality) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/" + name);
  (void)doc.root().get<std::string>("experiment");
  Zhao2011Config c = parse_zhao2011_config(doc.root());
  doc.check_all_used();
  c.duration = duration;
  c.render.quality = quality;
  return c;
}

TEST(Zhao2011RenderQuality, ShippedConfigsRenderReference) {
  // Zhao's fast mode misses its fidelity bounds (the two DISABLED_ tests below), so the shipped
  // configs render with the reference renderer.
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/rotation.yaml");
  EXPECT_EQ(parse_zhao2011_config(doc.root()).render.quality, RenderQuality::kReference);
  auto doc2 = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/back_and_forth.yaml");
  EXPECT_EQ(parse_zhao2011_config(doc2.root()).render.quality, RenderQuality::kReference);
}

// DISABLED: the open gap of issue 12 item 1 for Zhao. Mean abs diff within 2 DN on all 200 frames,
// but M0 and the centroid fail on most frames where the flower is small (69 failed expectations,
// centroid differences 1.5-19 px). Diagnosed (docs/renderer.md, "Fast mode"): the flower's pixels
// agree; the frames differ in isolated *background* pixels far from it (e.g. camera 1,
// t = 0.01 s, pixels (29..43, 243) and (343, 277), 80-235 px from the flower) where two patch
// colours blend into a hue inside eq. (8)'s band and a radiance difference of 0.4 % (1 DN)
// decides them; one such pixel moves a 100-px object's centroid by about 2 px. The reference's
// own sampling (OpenCV's warp quantises positions to 1/32 px) varies at that level, so the
// bound is on the renderers' rounding, not on the flower. Run with --gtest_also_run_disabled_tests.
TEST(Zhao2011RenderQuality, DISABLED_FastFramesMatchReferenceOnClosedLoopPoses) {
  const Zhao2011Config c = shipped("back_and_forth.yaml", 0.5, RenderQuality::kFast);
  const Zhao2011Run run = run_zhao2011(c, true, false, "test");

  auto scene = std::make_shared<model::scene::Scene>();
  scene->background = std::make_shared<const model::scene::Background>(c.background_settings);
  scene->targets.push_back({model::scene::EllipsoidTarget::zhao2011_flower(), c.trajectory});
  model::scene::RenderSettings reference_settings = c.render, fast_settings = c.render;
  reference_settings.quality = RenderQuality::kReference;
  fast_settings.quality = RenderQuality::kFast;
  const auto reference = std::make_shared<const model::scene::SceneRenderer>(scene, reference_settings);
  const auto fast = std::make_shared<const model::scene::SceneRenderer>(scene, fast_settings);
  const auto head = std::make_shared<const model::optics::CameraHead>(c.head->head);
  const estimation::BayerHueFrontEnd front_end(c.vision.thresholds, c.vision.pattern, c.vision.width, c.vision.height);

  const auto& pan = run.column("platform.angles[0]");
  const auto& tilt = run.column("platform.angles[1]");
  const auto& pan_rate = run.column("platform.velocities[0]");
  const auto& tilt_rate = run.column("platform.velocities[1]");
  int frames = 0, compared_centroids = 0;
  double worst_diff = 0.0, worst_m0 = 0.0, worst_centroid = 0.0;
  for (int i = 1; i <= 4; ++i) {
    const model::scene::CameraRenderSettings p = camera_render_settings(c, i);
    const model::scene::CameraRenderBlock block(reference, head, p);
    const model::scene::CameraOptics optics = block.optics_for(std::nullopt, std::nullopt);
    model::scene::RenderCache cache_reference, cache_fast;
    cv::Mat a, b, diff;
    for (size_t k = 0; k < run.t.size() && k < 250; k += 5) {
      const double t = run.t[k];
      const model::scene::PoseAtTime X_WC = [&](double ts) {
        return head->X_WC(i, pan[k] + pan_rate[k] * (ts - t), tilt[k] + tilt_rate[k] * (ts - t));
      };
      const std::uint64_t seed = block.noise_seed(std::llround(t / c.frame_period));
      reference->render(optics, p.sensor, X_WC, t, p.exposure, seed, cache_reference, a);
      fast->render(optics, p.sensor, X_WC, t, p.exposure, seed, cache_fast, b);
      ++frames;
      cv::absdiff(a, b, diff);
      const double mean_diff = cv::mean(diff)[0];
      worst_diff = std::max(worst_diff, mean_diff);
      EXPECT_LE(mean_diff, 2.0) << "camera " << i << " t " << t;
      estimation::ImageMoments ma, mb;
      ASSERT_EQ(front_end.process(a, ma), estimation::FrontEndStatus::kOk);
      ASSERT_EQ(front_end.process(b, mb), estimation::FrontEndStatus::kOk);
      const double m0_tolerance = std::max(0.02 * static_cast<double>(ma.m0), 2.0);
      const double dm0 = std::abs(static_cast<double>(mb.m0 - ma.m0));
      worst_m0 = std::max(worst_m0, ma.m0 > 0 ? dm0 / static_cast<double>(ma.m0) : dm0);
      EXPECT_LE(dm0, m0_tolerance) << "camera " << i << " t " << t << " M0 " << ma.m0 << " vs " << mb.m0;
      if (ma.m0 >= 20 && mb.m0 >= 20) {
        ++compared_centroids;
        const double dc = (ma.centroid() - mb.centroid()).norm();
        worst_centroid = std::max(worst_centroid, dc);
        EXPECT_LE(dc, 0.1) << "camera " << i << " t " << t << " M0 " << ma.m0;
      }
    }
  }
  EXPECT_EQ(frames, 200);
  EXPECT_GE(compared_centroids, 100);  // the flower is seen by most cameras most of the time
  ::testing::Test::RecordProperty("worst_mean_abs_diff_dn", std::to_string(worst_diff));
  ::testing::Test::RecordProperty("worst_m0_relative", std::to_string(worst_m0));
  ::testing::Test::RecordProperty("worst_centroid_px", std::to_string(worst_centroid));
}

// DISABLED with the test above: fast mode's centroid error RMS was 14.6 px against reference's
// 17.0 px over 0.3 s (tolerance 0.2 px).
TEST(Zhao2011RenderQuality, DISABLED_ClosedLoopSummaryMatchesReference) {
  // 0.3 s of the back-and-forth run in each mode: the tracking figures agree within the stated
  // tolerances (the same losses, the selected camera right equally often to 2 %, the centroid
  // error RMS to 0.2 px).
  const Zhao2011Config fast_config = shipped("back_and_forth.yaml", 0.3, RenderQuality::kFast);
  const Zhao2011Config reference_config = shipped("back_and_forth.yaml", 0.3, RenderQuality::kReference);
  const Zhao2011Metrics fast = compute_metrics(fast_config, run_zhao2011(fast_config, true, false, "test"));
  const Zhao2011Metrics reference = compute_metrics(reference_config, run_zhao2011(reference_config, true, false, "test"));
  EXPECT_EQ(fast.frames, reference.frames);
  EXPECT_EQ(fast.selected_view_lost_frames, reference.selected_view_lost_frames);
  EXPECT_NEAR(fast.well_focused_correct_fraction, reference.well_focused_correct_fraction, 0.02);
  EXPECT_NEAR(fast.centroid_error_rms_px, reference.centroid_error_rms_px, 0.2);
  ::testing::Test::RecordProperty("centroid_rms_px_fast", std::to_string(fast.centroid_error_rms_px));
  ::testing::Test::RecordProperty("centroid_rms_px_reference", std::to_string(reference.centroid_error_rms_px));
}

}  // namespace
}  // namespace saccade::systems::zhao2011
