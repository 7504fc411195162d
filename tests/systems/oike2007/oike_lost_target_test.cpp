// The lost-target rule in Oike et al.'s simulated closed loop (the same controller wiring as
// `saccade run`): the doll of configs/oike2007/pendulum.yaml moves sideways at 0.4 m/s (about
// 0.1 rad/s of pan at 4 m), leaves both fields of view at t = 0.8 s (moved 20 m aside), and
// comes back at t = 1.6 s to the point where it left, standing still. Checked against the
// simulation's ground truth: the rule goes LOST only while the doll is away; while LOST the
// commands ramp to zero by at most a_max T per frame and the units come to rest; when the doll
// is back the rule resumes tracking and the trackers are on the doll again. Small images (160 x
// 120, four times the pixel pitch: the same field of view) keep the test short.
#include <gtest/gtest.h>

#include <cmath>

#include "model/scene/renderer.hpp"
#include "systems/oike2007/oike_experiments.hpp"

namespace saccade::systems::oike2007 {
namespace {

constexpr double kLeave = 0.8, kBack = 1.6;  // s

/// Sideways at v until kLeave, 20 m aside until kBack, then still where it left.
class LeaveAndReturn final : public model::scene::Trajectory {
 public:
  LeaveAndReturn(Eigen::Vector3d p0, Eigen::Vector3d v) : p0_(std::move(p0)), v_(std::move(v)) {}
  [[nodiscard]] model::scene::TargetState at(double t) const override {
    if (t < kLeave) return {p0_ + v_ * t, v_};
    if (t < kBack) return {p0_ + v_ * kLeave + Eigen::Vector3d(20.0, 0.0, 0.0), Eigen::Vector3d::Zero()};
    return {p0_ + v_ * kLeave, Eigen::Vector3d::Zero()};
  }

 private:
  Eigen::Vector3d p0_, v_;
};

TEST(OikeLostTarget, UnitsStopWithinTheLimitWhileTheTargetIsAwayAndTrackingResumes) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/pendulum.yaml");
  auto config = OikeSystemConfig::from_yaml(doc.root());
  config.frames = 75;  // 2.5 s
  config.camera.width = config.camera.sensor.width = 160;
  config.camera.height = config.camera.sensor.height = 120;
  config.camera.pixel_pitch *= 4.0;
  // A gentle acceleration limit, so the ramp takes several frames: a_max T = 0.6 / 30 = 0.02 rad/s.
  const double a_max = 0.6, T = 1.0 / config.frame_rate;
  for (auto& l : config.lost_target.limits) l.acceleration_max = a_max;
  ASSERT_EQ(config.lost_target.policy, controllers::ReacquirePolicy::kHold);
  const auto base = OikeScene::from_yaml(doc.root().child("scene"), config.frames / config.frame_rate);
  OikeScene scene = base;
  auto moved = std::make_shared<model::scene::Scene>(*base.scene);
  const Eigen::Vector3d p0 = base.trajectory->at(0.0).p_W;
  scene.trajectory = std::make_shared<LeaveAndReturn>(p0, Eigen::Vector3d(0.4, 0.0, 0.0));
  moved->targets.at(0).trajectory = scene.trajectory;
  scene.scene = moved;

  const auto run = run_oike_system(config, scene, estimation::kmeans::CouplingMethod::kRelativeReliability, {});
  ASSERT_EQ(run.lost.size(), 75u);
  const auto frame = [&](double t) { return static_cast<size_t>(std::lround(t / T)); };
  // Tracking while the doll is in view and moving: never LOST, the units follow it, and both
  // trackers' centres are within 1 px of the doll's true projection (measured: at most 0.64 px
  // over frames 0..23): the trackers' accuracy on this scene, the yardstick for after its return.
  for (size_t k = 0; k < frame(kLeave); ++k) {
    EXPECT_EQ(run.lost[k], 0.0) << "frame " << k;
    for (size_t i = 0; i < 2; ++i) EXPECT_LT((run.centre[k][i] - run.truth_px[k][i]).norm(), 1.0) << "frame " << k << " camera " << i;
  }
  EXPECT_GT(std::abs(run.rate_command[frame(kLeave) - 1][0][0]), 0.05) << "the left unit was panning when the doll left";
  // LOST while it is away (after lost_cycles frames of lost status), and only then.
  size_t first_lost = run.lost.size(), last_lost = 0;
  for (size_t k = 0; k < run.lost.size(); ++k) {
    if (run.lost[k] != 0.0) {
      first_lost = std::min(first_lost, k);
      last_lost = k;
    }
  }
  ASSERT_LT(first_lost, run.lost.size()) << "the rule never went LOST";
  EXPECT_GE(first_lost, frame(kLeave));
  EXPECT_LE(first_lost, frame(kLeave) + static_cast<size_t>(config.lost_target.lost_cycles) + 1);
  EXPECT_LT(last_lost, frame(kBack) + 15) << "tracking resumed within half a second of the doll's return";
  // While LOST: each command moves toward 0 by at most a_max T per frame and reaches it.
  for (size_t k = first_lost; k <= last_lost; ++k) {
    for (size_t i = 0; i < 2; ++i) {
      for (int a = 0; a < 2; ++a) {
        const double now = run.rate_command[k][i][a], before = run.rate_command[k - 1][i][a];
        EXPECT_LE(std::abs(now - before), a_max * T + 1e-12) << "frame " << k << " unit " << i << " axis " << a;
        EXPECT_LE(std::abs(now), std::abs(before) + 1e-12) << "frame " << k;
      }
    }
  }
  const size_t rest = frame(kBack) - 1;  // the doll's last frame away
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(run.rate_command[rest][i][0], 0.0);
    EXPECT_EQ(run.rate_command[rest][i][1], 0.0);
    EXPECT_LT(run.rates[rest][i].norm(), 1e-3) << "unit " << i << " at rest (the plant's measured rates)";
  }
  // Back: both trackers on the doll (status ok) at the end. KNOWN DEFECT, left as found: a
  // tracker can re-acquire a few px beside the doll's true projection (cause not found; the
  // K-means tracker, not the control) and its PID then holds that biased centre at the image
  // centre. With the gains of 2026-12-13 it was the left camera (4.2 px at the first good frame,
  // 6.3 px at the end) while the right one came back to 0.11 px; with the gains designed for
  // issue 14 (docs/oike2007.md, "PID gains: the design") the right one is 4.3 px off at the end
  // (ground truth of this run; which camera is hit changes with the gains: K_d = 0 gives 6.1 px,
  // K_d = 0.2 < 1 px). Both bounds are the merge's 8 px until the cause is found
  // (docs/safety.md, "A lost target").
  const size_t end = run.lost.size() - 1;
  EXPECT_EQ(run.lost[end], 0.0);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(run.status[end][i], 0.0) << "camera " << i;
  const double right_error = (run.centre[end][1] - run.truth_px[end][1]).norm();
  const double left_error = (run.centre[end][0] - run.truth_px[end][0]).norm();
  RecordProperty("right_error_px_at_end", std::to_string(right_error));
  RecordProperty("left_error_px_at_end", std::to_string(left_error));
  EXPECT_LT(right_error, 8.0) << "right camera";
  EXPECT_LT(left_error, 8.0) << "left camera";
}

}  // namespace
}  // namespace saccade::systems::oike2007
