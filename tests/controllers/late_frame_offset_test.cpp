// LateFrameOffset: the target's offset about the unit's current angles from a frame exposed a
// known latency earlier. A hand case (a unit panning at a known rate through a frame of latency
// shifts s by minus rate x latency), the geometric definition at a tilted unit (the corrected
// offset, applied at the current angles, points along the same world ray as the image offset at
// the exposure's angles), the identity at zero latency, the predictor's extrapolation by the
// target's rate, and a NaN input.
#include "controllers/late_frame_offset.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "model/optics/pan_tilt_kinematics.hpp"

namespace saccade::controllers {
namespace {

class Harness {
 public:
  explicit Harness(const LateFrameOffset& block) : block_(block), x_(block.initial_state()) {}
  Eigen::Vector2d step(const Eigen::Vector2d& s_image, const Eigen::Vector2d& exposure, const Eigen::Vector2d& reference) {
    std::array<model::PortValue, 3> in;
    in[0].vector = s_image;
    in[1].vector = exposure;
    in[2].vector = reference;
    std::array<const model::PortValue*, 3> ptrs{&in[0], &in[1], &in[2]};
    const model::InputPorts u(std::span<const model::PortValue* const>(ptrs.data(), 3));
    model::PortValue out;
    out.vector = Eigen::VectorXd::Zero(2);
    model::OutputPorts y(std::span<model::PortValue>(&out, 1));
    block_.output(0.0, x_, u, y);
    Eigen::VectorXd next = x_.xd;
    block_.update(0.0, x_, u, next);
    x_.xd = next;
    return out.vector;
  }

 private:
  const LateFrameOffset& block_;
  model::BlockState x_;
};

constexpr double kT = 1.0 / 30.0;

TEST(LateFrameOffset, APanningUnitShiftsTheOffsetByRateTimesLatency) {
  // The unit pans at 0.6 rad/s; the frame arrives L = 1/30 s after its exposure. Now the unit is
  // at pan 0.2 (tilt 0), at the exposure it was at 0.2 - 0.6/30 = 0.18. The tracker sees the
  // target 0.05 rad right of and 0.03 rad above the axis then: its direction is pan 0.23
  // (rotations about y add), tilt 0.03, so about the unit now s = (0.23 - 0.2, 0.03) = (0.03, 0.03):
  // the correction is -0.6 x 1/30 = -0.02 rad in pan and none in tilt.
  const Eigen::Vector2d s = late_frame_offset({0.05, 0.03}, {0.2 - 0.6 * kT, 0.0}, {0.2, 0.0}, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(s[0], 0.03, 1e-15);
  EXPECT_NEAR(s[1], 0.03, 1e-15);
}

TEST(LateFrameOffset, TheOffsetPointsAlongTheRaySeenAtTheExposure) {
  // A tilted unit turning in both axes, a camera turned in its unit: the offset s about q_r
  // names the world ray R(q_e) R_HC R(s_img) e_z.
  const Eigen::Matrix3d R_HC = Eigen::AngleAxisd(0.01, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  const Eigen::Vector2d s_img(-0.04, 0.07), q_e(0.31, 0.22), q_r(0.35, 0.19);
  const Eigen::Vector2d s = late_frame_offset(s_img, q_e, q_r, R_HC);
  const auto R = [](const Eigen::Vector2d& a) { return model::optics::pan_tilt_rotation(a[0], a[1]); };
  const Eigen::Vector3d seen = R(q_e) * R_HC * R(s_img) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d now = R(q_r) * R_HC * R(s) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((seen - now).norm(), 0.0, 1e-14);
  // About the first-order guess s_img + q_e - q_r = (-0.08, 0.10) only to second order.
  EXPECT_NEAR(s[0], -0.08, 0.01);
  EXPECT_NEAR(s[1], 0.10, 0.01);
  // The same angles: the image offset itself.
  const Eigen::Vector2d same = late_frame_offset(s_img, q_r, q_r, R_HC);
  EXPECT_NEAR((same - s_img).norm(), 0.0, 1e-15);
}

TEST(LateFrameOffset, ThePredictorCarriesTheTargetsRateOverTheHorizon) {
  // The unit stands at 0; the target's direction turns at 0.4 rad/s in pan. With a horizon of
  // L = 1/30 s the second frame's s is its offset 0.1 + 0.4 T plus 0.4 L.
  LateFrameOffsetParams p;
  p.period = kT;
  p.predictor_horizon = kT;
  const LateFrameOffset block(p);
  Harness h(block);
  const Eigen::Vector2d q = Eigen::Vector2d::Zero();
  const Eigen::Vector2d first = h.step({0.1, 0.0}, q, q);
  EXPECT_NEAR(first[0], 0.1, 1e-15);  // no rate before two frames
  const Eigen::Vector2d second = h.step({0.1 + 0.4 * kT, 0.0}, q, q);
  EXPECT_NEAR(second[0], 0.1 + 0.4 * kT + 0.4 * kT, 1e-14);
  EXPECT_NEAR(second[1], 0.0, 1e-15);
  // A NaN offset (no valid zoom) passes as NaN and leaves the memory: the next frame's rate is
  // taken against the last finite one, 2 frames back: (0.1 + 1.2 T - (0.1 + 0.4 T)) / T = 0.8 rad/s.
  const Eigen::Vector2d bad = h.step(Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()), q, q);
  EXPECT_TRUE(bad.array().isNaN().all());
  const Eigen::Vector2d third = h.step({0.1 + 1.2 * kT, 0.0}, q, q);
  EXPECT_NEAR(third[0], 0.1 + 1.2 * kT + 0.8 * kT, 1e-14);
}

TEST(LateFrameOffset, RejectsBadParameters) {
  LateFrameOffsetParams p;
  p.period = 0.0;
  EXPECT_THROW(LateFrameOffset{p}, std::invalid_argument);
  p.period = kT;
  p.predictor_horizon = -1.0;
  EXPECT_THROW(LateFrameOffset{p}, std::invalid_argument);
  p.predictor_horizon = 0.0;
  p.R_HC = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(LateFrameOffset{p}, std::invalid_argument);
}

}  // namespace
}  // namespace saccade::controllers
