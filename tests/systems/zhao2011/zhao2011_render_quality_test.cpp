// render.quality: fast against reference on Zhao et al.'s closed loop (issue 12, DESIGN.md sec. 8
// "Performance paths keep a reference"): 200 frames (50 instants x 4 cameras) at the platform
// poses of a closed-loop run of configs/zhao2011/back_and_forth.yaml, each rendered by both
// renderers with the same pose, lens and noise seed. Per frame: mean |fast - reference| <= 2 DN,
// and, on the tracking window around the flower, the front end's M0 within 2 % (or 2 px for
// objects under 100 px) and its centroid within 0.1 px, on all but 1 % of the frames, each of
// those explained (pixels on eq. (8)'s boundary). Then the closed-loop summaries of both modes
// on short runs.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <memory>
#include <string>
#include <vector>

#include "estimation/bayer_front_end.hpp"
#include "estimation/zhao_vision_block.hpp"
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

TEST(Zhao2011RenderQuality, ShippedConfigsRenderFast) {
  // The shipped closed loops render in fast mode (the fidelity tests below hold).
  for (const char* name : {"rotation.yaml", "back_and_forth.yaml"}) {
    auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/" + name);
    EXPECT_EQ(parse_zhao2011_config(doc.root()).render.quality, RenderQuality::kFast) << name;
  }
}

// The front end is measured where the closed loop measures it: on the vision.window_px window
// (128 x 128 in the shipped configs) around the flower, placed by the vision block's rule (origin
// on an even pixel, clamped inside the frame) around the flower's true projection at the end of
// the exposure, the same window for both frames. Whole-frame moments are not the fidelity
// measure (docs/renderer.md, "Fast mode", fidelity): far from the flower, isolated background
// pixels where two patch colours blend into a hue inside eq. (8)'s band are decided by 1 DN
// (0.4 % of the radiance), and one of them moves a 100-px object's whole-frame centroid by
// about 2 px; the closed loop never sees them (its window), so they measure the renderers'
// rounding, not what the loop tracks. The mean |fast - reference| stays a whole-frame bound.
TEST(Zhao2011RenderQuality, FastFramesMatchReferenceOnClosedLoopPoses) {
  const Zhao2011Config c = shipped("back_and_forth.yaml", 0.5, RenderQuality::kFast);
  ASSERT_GT(c.vision.window, 0) << "the shipped config tracks in a window";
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
  const int w = c.vision.window;
  const estimation::BayerHueFrontEnd front_end(c.vision.thresholds, c.vision.pattern, w, w);

  const auto& pan = run.column("platform.angles[0]");
  const auto& tilt = run.column("platform.angles[1]");
  const auto& pan_rate = run.column("platform.velocities[0]");
  const auto& tilt_rate = run.column("platform.velocities[1]");
  int frames = 0, windowed = 0, compared_centroids = 0, beyond = 0;
  std::string explained;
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
      const Eigen::Vector3d p_C = X_WC(t).inverse() * c.trajectory->at(t).p_W;
      const auto uv = p_C.z() > 0.0 ? optics.intrinsics.project(p_C) : std::nullopt;
      if (!uv) continue;  // behind the camera: the loop has nothing to window
      const cv::Rect window(estimation::ZhaoVisionBlock::window_origin(uv->x(), w, a.cols),
                            estimation::ZhaoVisionBlock::window_origin(uv->y(), w, a.rows), w, w);
      ++windowed;
      estimation::ImageMoments ma, mb;
      ASSERT_EQ(front_end.process(a(window), ma), estimation::FrontEndStatus::kOk);
      ASSERT_EQ(front_end.process(b(window), mb), estimation::FrontEndStatus::kOk);
      const double m0_tolerance = std::max(0.02 * static_cast<double>(ma.m0), 2.0);
      const double dm0 = std::abs(static_cast<double>(mb.m0 - ma.m0));
      worst_m0 = std::max(worst_m0, ma.m0 > 0 ? dm0 / static_cast<double>(ma.m0) : dm0);
      const bool centroids = ma.m0 >= 20 && mb.m0 >= 20;
      const double dc = centroids ? (ma.centroid() - mb.centroid()).norm() : 0.0;
      if (centroids) {
        ++compared_centroids;
        worst_centroid = std::max(worst_centroid, dc);
      }
      // The centroid's bound, 0.1 px, or what the M0 bound's two pixels move it by at the edge
      // of an object of M0 pixels (radius sqrt(M0 / pi)): 2 / sqrt(pi M0), 0.12 px at M0 = 21;
      // the same floor as M0's 2 px for small objects.
      const double centroid_tolerance = std::max(0.1, 2.0 / std::sqrt(std::numbers::pi * static_cast<double>(ma.m0)));
      if (dm0 <= m0_tolerance && dc <= centroid_tolerance) continue;
      // A frame beyond a bound (at most 1 % of them, checked below) must be explained by pixels
      // on eq. (8)'s boundary: every pixel the two frames select differently has demosaiced
      // colours within 2 DN a channel in the two frames (the renderers agree there, and 1 DN
      // decides the hue test). For scale, the median change when only the reference frame's
      // noise is redrawn (three other seeds) is recorded with it.
      ++beyond;
      const cv::Mat wa = a(window).clone(), wb = b(window).clone();
      const cv::Mat ba = front_end.binary_image(wa), bb = front_end.binary_image(wb);
      for (int y = 0; y < w; ++y) {
        for (int x = 0; x < w; ++x) {
          if (ba.at<std::uint8_t>(y, x) == bb.at<std::uint8_t>(y, x)) continue;
          const auto ra = front_end.demosaic_rgb(wa, x, y), rb = front_end.demosaic_rgb(wb, x, y);
          for (size_t k = 0; k < 3; ++k) {
            EXPECT_LE(std::abs(ra[k] - rb[k]), 2) << "camera " << i << " t " << t << " pixel " << x + window.x << ", " << y + window.y;
          }
        }
      }
      std::vector<double> noise_dm0, noise_dc;
      cv::Mat reseeded;
      for (std::uint64_t extra = 1; extra <= 3; ++extra) {
        reference->render(optics, p.sensor, X_WC, t, p.exposure, seed + extra, cache_reference, reseeded);
        estimation::ImageMoments mr;
        ASSERT_EQ(front_end.process(reseeded(window), mr), estimation::FrontEndStatus::kOk);
        noise_dm0.push_back(std::abs(static_cast<double>(mr.m0 - ma.m0)));
        noise_dc.push_back(mr.m0 > 0 ? (mr.centroid() - ma.centroid()).norm() : 0.0);
      }
      std::sort(noise_dm0.begin(), noise_dm0.end());
      std::sort(noise_dc.begin(), noise_dc.end());
      explained += "camera " + std::to_string(i) + " t " + std::to_string(t) + ": M0 " + std::to_string(ma.m0) + " vs " +
                   std::to_string(mb.m0) + ", centroid " + std::to_string(dc) + " px (reseeded reference: M0 " +
                   std::to_string(noise_dm0[1]) + ", " + std::to_string(noise_dc[1]) + " px); ";
    }
  }
  // Issue 12's bounds hold on all but 1 % of the frames, and those are explained above.
  EXPECT_LE(beyond, 2) << explained;
  EXPECT_EQ(frames, 200);
  EXPECT_GE(windowed, 150);
  EXPECT_GE(compared_centroids, 100);  // the flower is seen by most cameras most of the time
  ::testing::Test::RecordProperty("worst_mean_abs_diff_dn", std::to_string(worst_diff));
  ::testing::Test::RecordProperty("worst_m0_relative", std::to_string(worst_m0));
  ::testing::Test::RecordProperty("worst_centroid_px", std::to_string(worst_centroid));
  ::testing::Test::RecordProperty("frames_beyond_a_bound", std::to_string(beyond));
  ::testing::Test::RecordProperty("frames_beyond_explained", explained);
}

TEST(Zhao2011RenderQuality, ClosedLoopSummaryMatchesReference) {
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

TEST(Zhao2011RenderThreads, FourCamerasRenderedSideBySideGiveTheSameRun) {
  // render.threads 2: the four camera blocks of each instant render two at a time
  // (Block::concurrent_outputs, model/diagram.hpp) and each frame's rows split over two threads;
  // every logged column of 0.1 s of the back-and-forth run equals the serial run's, bit for bit.
  Zhao2011Config serial = shipped("back_and_forth.yaml", 0.1, RenderQuality::kFast);
  serial.render.threads = 1;
  Zhao2011Config parallel = serial;
  parallel.render.threads = 2;
  const Zhao2011Run a = run_zhao2011(serial, true, false, "test");
  const Zhao2011Run b = run_zhao2011(parallel, true, false, "test");
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.t, b.t);
  ASSERT_GT(a.t.size(), 40u);  // 50 frames at 500 Hz
  // Equal values, or NaN in both (a column with no measurement yet, e.g. the first frame's).
  for (const std::string& c : a.columns) {
    const std::vector<double>& x = a.column(c);
    const std::vector<double>& y = b.column(c);
    ASSERT_EQ(x.size(), y.size()) << c;
    for (size_t k = 0; k < x.size(); ++k) {
      if (std::isnan(x[k]) && std::isnan(y[k])) continue;
      EXPECT_EQ(x[k], y[k]) << c << " at sample " << k;
    }
  }
}

}  // namespace
}  // namespace saccade::systems::zhao2011
