// render.quality: fast against reference on Oike et al.'s closed loop (issue 12, DESIGN.md sec. 8
// "Performance paths keep a reference"): 200 frames (frames 0..99 of both cameras) at the PTU
// angles, focal lengths and focus distances of a closed-loop run of configs/oike2007/pendulum.yaml
// (Method 3), each rendered by both renderers with the same pose, lens and noise seed (the pan
// and tilt rates over the exposure are the central differences of the logged angles). Per frame:
// mean |fast - reference| <= 2 DN, and one K-means tracker step from the same state (the
// reference sequence's) puts the target centre within 0.3 px on both images, on all but 1 % of
// the steps, each of those explained (the tracker moves as far on the reference frame with its
// noise redrawn). Then the pendulum summary of both modes on the shipped run.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimation/kmeans/kmeans_tracker.hpp"
#include "model/config/yaml_config.hpp"
#include "model/scene/camera_render_block.hpp"
#include "systems/oike2007/oike_experiments.hpp"

namespace saccade::systems::oike2007 {
namespace {

using model::scene::RenderQuality;

struct Pendulum {
  OikeSystemConfig config;
  OikeScene scene;
};

Pendulum shipped_pendulum() {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/pendulum.yaml");
  auto config = OikeSystemConfig::from_yaml(doc.root());
  auto scene = OikeScene::from_yaml(doc.root().child("scene"), config.frames / config.frame_rate);
  return {config, scene};
}

TEST(OikeRenderQuality, ShippedPendulumRendersFast) {
  EXPECT_EQ(shipped_pendulum().config.render.quality, RenderQuality::kFast);
}

TEST(OikeRenderQuality, FastFramesAndTrackerMatchReferenceOnClosedLoopPoses) {
  const Pendulum p = shipped_pendulum();
  const OikeSystemConfig& c = p.config;
  const OikeRun run = run_oike_system(c, p.scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  ASSERT_GE(run.angles.size(), 101u);

  model::scene::RenderSettings reference_settings = c.render, fast_settings = c.render;
  reference_settings.quality = RenderQuality::kReference;
  fast_settings.quality = RenderQuality::kFast;
  const auto reference = std::make_shared<const model::scene::SceneRenderer>(p.scene.scene, reference_settings);
  const auto fast = std::make_shared<const model::scene::SceneRenderer>(p.scene.scene, fast_settings);
  const estimation::kmeans::KMeansTracker tracker(c.tracker);
  const double T = 1.0 / c.frame_rate;
  const Eigen::Vector3d p0 = p.scene.trajectory->at(0.0).p_W;

  int frames = 0, steps = 0;
  int beyond = 0;  // tracker steps whose centres differ by more than 0.3 px
  std::string explained;
  double worst_diff = 0.0, worst_centre = 0.0;
  for (int i = 0; i < 2; ++i) {
    const auto head = fv_ptz_head(c, i);
    const model::scene::CameraRenderSettings settings = fv_ptz_render_settings(c, i);
    const model::scene::CameraRenderBlock block(reference, head, settings);
    model::scene::RenderCache cache_reference, cache_fast;
    cv::Mat a, b, diff;
    estimation::kmeans::KMeansTrackerState state;
    for (size_t k = 0; k < 100; ++k) {
      const size_t ii = static_cast<size_t>(i);
      const Eigen::Vector2d q = run.angles[k][ii];
      const Eigen::Vector2d q_dot =
          (run.angles[k + 1][ii] - run.angles[k == 0 ? 0 : k - 1][ii]) / ((k == 0 ? 1.0 : 2.0) * T);
      const double t = static_cast<double>(k) * T;
      const model::scene::PoseAtTime X_WC = [&](double ts) {
        return head->X_WC(settings.camera_number, q.x() + q_dot.x() * (ts - t), q.y() + q_dot.y() * (ts - t));
      };
      const model::scene::CameraOptics optics = block.optics_for(run.focal_length[k][ii], run.focus_distance[k][ii]);
      const std::uint64_t seed = block.noise_seed(static_cast<long long>(k));
      reference->render(optics, settings.sensor, X_WC, t, settings.exposure, seed, cache_reference, a);
      fast->render(optics, settings.sensor, X_WC, t, settings.exposure, seed, cache_fast, b);
      ++frames;
      cv::absdiff(a, b, diff);
      const cv::Scalar m = cv::mean(diff);
      const double mean_diff = (m[0] + m[1] + m[2]) / 3.0;
      worst_diff = std::max(worst_diff, mean_diff);
      EXPECT_LE(mean_diff, 2.0) << "camera " << i << " frame " << k;
      if (k == 0) {
        state = tracker.initialise_from_box(a, oike_initial_box(c, p.scene, p0, i), c.box_target_centres);
        continue;
      }
      const auto on_reference = tracker.step(a, state);
      const auto on_fast = tracker.step(b, state);
      ASSERT_EQ(on_reference.status, on_fast.status) << "camera " << i << " frame " << k;
      const double dc = (on_reference.state.ellipse.centre - on_fast.state.ellipse.centre).norm();
      worst_centre = std::max(worst_centre, dc);
      ++steps;
      if (dc > 0.3) {
        // A step beyond issue 12's 0.3 px (at most 1 % of them, below) must be one on which the
        // tracker itself is that sensitive: the same reference frame with its noise redrawn
        // moves the step's centre at least as far (median over three other seeds). The cause
        // is the tracker's, not the renderer's: its non-target centres are single contour
        // pixels, and on such a frame the cluster assignment near the contour is bistable.
        ++beyond;
        std::vector<double> noise_dc;
        cv::Mat reseeded;
        for (std::uint64_t extra = 1; extra <= 3; ++extra) {
          reference->render(optics, settings.sensor, X_WC, t, settings.exposure, seed + extra, cache_reference, reseeded);
          noise_dc.push_back((tracker.step(reseeded, state).state.ellipse.centre - on_reference.state.ellipse.centre).norm());
        }
        std::sort(noise_dc.begin(), noise_dc.end());
        EXPECT_GE(noise_dc[1], dc) << "camera " << i << " frame " << k;
        explained += "camera " + std::to_string(i) + " frame " + std::to_string(k) + ": " + std::to_string(dc) +
                     " px (reseeded reference: " + std::to_string(noise_dc[1]) + " px); ";
      }
      state = on_reference.state;
    }
  }
  EXPECT_EQ(frames, 200);
  EXPECT_EQ(steps, 198);
  // Issue 12's 0.3 px on all but 1 % of the steps, and those explained above (camera 1, frame
  // 82: 1.21 px, where redrawing the reference's noise alone moves the centre by 0.5-4.9 px).
  EXPECT_LE(beyond, 2) << "worst " << worst_centre << " px; " << explained;
  ::testing::Test::RecordProperty("worst_mean_abs_diff_dn", std::to_string(worst_diff));
  ::testing::Test::RecordProperty("worst_centre_px", std::to_string(worst_centre));
  ::testing::Test::RecordProperty("steps_beyond_explained", explained);
}

TEST(OikeRenderQuality, PendulumSummaryMatchesReference) {
  // The shipped 120-frame pendulum under Method 3 in each mode: the target stays in both central
  // thirds equally often (to 2 frames of 120) and the Table 1 error agrees to 0.1 deg.
  Pendulum p = shipped_pendulum();
  p.config.render.quality = RenderQuality::kFast;
  const OikeRun fast = run_oike_system(p.config, p.scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  const double fast_third = central_third_fraction(p.config, fast);
  const auto fast_error = optical_axis_plane_error(p.config, fast);
  p.config.render.quality = RenderQuality::kReference;
  const OikeRun reference = run_oike_system(p.config, p.scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  const double reference_third = central_third_fraction(p.config, reference);
  const auto reference_error = optical_axis_plane_error(p.config, reference);
  EXPECT_NEAR(fast_third, reference_third, 2.0 / 120.0);
  auto mean_abs_deg = [](const std::vector<double>& e) {
    double s = 0.0;
    for (const double v : e) s += std::abs(v);
    return s / static_cast<double>(e.size()) * 180.0 / 3.141592653589793;
  };
  EXPECT_NEAR(mean_abs_deg(fast_error), mean_abs_deg(reference_error), 0.1);
  ::testing::Test::RecordProperty("table1_avg_deg_fast", std::to_string(mean_abs_deg(fast_error)));
  ::testing::Test::RecordProperty("table1_avg_deg_reference", std::to_string(mean_abs_deg(reference_error)));
}

}  // namespace
}  // namespace saccade::systems::oike2007
