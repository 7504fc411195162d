// Tests of the head geometry, numbering and pan-tilt forward kinematics at known poses.
#include "model/optics/camera_head.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace saccade::model::optics {
namespace {

using ::testing::HasSubstr;
constexpr double kQuarter = std::numbers::pi / 2;

PanTiltMount offset_mount() {
  PanTiltMount m;
  m.tilt_axis_offset = {0.0, -0.05, 0.02};  // tilt axis 50 mm above, 20 mm ahead of the pan axis
  m.head_offset = {0.0, 0.0, 0.03};         // optical centres 30 mm ahead of the tilt axis
  return m;
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_LT((a - b).norm(), 1e-12) << "got " << a.transpose() << ", expected " << b.transpose();
}

TEST(CameraHead, ZhaoNumberingClockwiseFromLowerLeftSeenFromBehind) {
  // Seen along +z with x right and y down: lower left = (-x, +y).
  expect_near(zhao2011_camera_position(1, 0.023), {-0.0115, 0.0115, 0});
  expect_near(zhao2011_camera_position(2, 0.023), {-0.0115, -0.0115, 0});
  expect_near(zhao2011_camera_position(3, 0.023), {0.0115, -0.0115, 0});
  expect_near(zhao2011_camera_position(4, 0.023), {0.0115, 0.0115, 0});
  EXPECT_THROW((void)zhao2011_camera_position(0, 0.023), std::out_of_range);
}

TEST(CameraHead, ZhaoLensesOfSectionIIIA) {
  EXPECT_DOUBLE_EQ(zhao2011_lens(1).focal_length(), 0.0035);
  EXPECT_DOUBLE_EQ(zhao2011_lens(2).focus_distance(), 0.400);
  EXPECT_DOUBLE_EQ(zhao2011_lens(3).focal_length(), 0.012);  // not 3.5 mm (VCL-03S12XM misprint)
  EXPECT_DOUBLE_EQ(zhao2011_lens(4).focus_distance(), 0.870);
  EXPECT_DOUBLE_EQ(zhao2011_lens(4).f_number(), 6.0);
  const CameraHead head = zhao2011_camera_head();
  EXPECT_DOUBLE_EQ(head.camera(3).intrinsics.fx(), 1200.0);  // 12 mm / 10 um
  const CameraHead head_b = zhao2011_camera_head(10e-6, {}, PinholeDistance::kImageDistance);
  // b = 1/(1/12 - 1/630) mm = 12.2330097 mm -> 1223.30097 px.
  EXPECT_NEAR(head_b.camera(3).intrinsics.fx(), 1223.30097, 1e-5);
}

TEST(CameraHead, HomePoseIsTheHeadLayout) {
  const CameraHead head = zhao2011_camera_head(10e-6, offset_mount());
  const Eigen::Isometry3d X = head.X_WC(1, 0.0, 0.0);
  EXPECT_TRUE(X.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  // (0, -0.05, 0.02) + (0, 0, 0.03) + (-0.0115, 0.0115, 0).
  expect_near(X.translation(), {-0.0115, -0.0385, 0.05});
}

TEST(CameraHead, PanNinetyDegreesLooksRight) {
  const CameraHead head = zhao2011_camera_head(10e-6, offset_mount());
  const Eigen::Isometry3d X = head.X_WC(1, kQuarter, 0.0);
  // R_y(90 deg) maps (x, y, z) to (z, y, -x): optical axis +z -> +x (right);
  // centre (-0.0115, -0.0385, 0.05) -> (0.05, -0.0385, 0.0115).
  expect_near(X.linear() * Eigen::Vector3d::UnitZ(), {1, 0, 0});
  expect_near(X.linear() * Eigen::Vector3d::UnitY(), {0, 1, 0});
  expect_near(X.translation(), {0.05, -0.0385, 0.0115});
}

TEST(CameraHead, TiltNinetyDegreesLooksUp) {
  const CameraHead head = zhao2011_camera_head(10e-6, offset_mount());
  const Eigen::Isometry3d X = head.X_WC(1, 0.0, kQuarter);
  // R_x(90 deg) maps (x, y, z) to (x, -z, y): optical axis -> (0, -1, 0) = up. Centre:
  // tilt point (0, -0.05, 0.02) + R_x (-0.0115, 0.0115, 0.03) = (0, -0.05, 0.02)
  // + (-0.0115, -0.03, 0.0115) = (-0.0115, -0.08, 0.0315).
  expect_near(X.linear() * Eigen::Vector3d::UnitZ(), {0, -1, 0});
  expect_near(X.translation(), {-0.0115, -0.08, 0.0315});
}

TEST(CameraHead, PanThenTiltNinetyDegrees) {
  const CameraHead head = zhao2011_camera_head(10e-6, offset_mount());
  const Eigen::Isometry3d X = head.X_WC(4, kQuarter, kQuarter);
  // Tilt is carried by pan: R = R_y(90) R_x(90). Axis: R_x z = (0,-1,0), R_y keeps it: up.
  // Camera x axis: R_x x = x, R_y x = (0, 0, -1). Centre of camera 4:
  // R_y [(0,-0.05,0.02) + R_x (0.0115, 0.0115, 0.03)] = R_y [(0,-0.05,0.02) + (0.0115,-0.03,0.0115)]
  // = R_y (0.0115, -0.08, 0.0315) = (0.0315, -0.08, -0.0115).
  expect_near(X.linear() * Eigen::Vector3d::UnitZ(), {0, -1, 0});
  expect_near(X.linear() * Eigen::Vector3d::UnitX(), {0, 0, -1});
  expect_near(X.translation(), {0.0315, -0.08, -0.0115});
  const PanTiltAxes axes = head.axes(kQuarter, kQuarter);
  expect_near(axes.tilt_direction_W, {0, 0, -1});
  expect_near(axes.tilt_point_W, {0.02, -0.05, 0.0});
}

TEST(CameraHead, BaseOffsetMovesThePanAxisAndEverythingOnIt) {
  // Pan axis through (0.15, 0, 0): X_WC = Translation(base) X_WC(base = 0), at every pose.
  PanTiltMount mount = offset_mount();
  mount.base_offset = {0.15, 0.0, 0.0};
  const CameraHead head = zhao2011_camera_head(10e-6, mount);
  // Pan 90 deg, camera 1: the centre of PanNinetyDegreesLooksRight, (0.05, -0.0385, 0.0115),
  // shifted by the base offset.
  const Eigen::Isometry3d X = head.X_WC(1, kQuarter, 0.0);
  expect_near(X.linear() * Eigen::Vector3d::UnitZ(), {1, 0, 0});
  expect_near(X.translation(), {0.20, -0.0385, 0.0115});
  // Pan and tilt 90 deg: axes of PanThenTiltNinetyDegrees, points shifted by 0.15 in x.
  const PanTiltAxes axes = head.axes(kQuarter, kQuarter);
  expect_near(axes.pan_direction_W, {0, 1, 0});
  expect_near(axes.pan_point_W, {0.15, 0, 0});
  expect_near(axes.tilt_direction_W, {0, 0, -1});
  expect_near(axes.tilt_point_W, {0.17, -0.05, 0.0});
  // The optical centre turns about the pan axis: its distance from the vertical line through
  // (0.15, *, 0) is constant over pan, |(0, 0.02 + 0.03)| in the xz-plane at tilt 0.
  for (const double pan : {-1.0, 0.0, 0.4, 2.0}) {
    const Eigen::Vector3d o = head.X_WC(1, pan, 0.0).translation();
    EXPECT_NEAR(std::hypot(o.x() - 0.15, o.z()), std::hypot(-0.0115, 0.05), 1e-12) << pan;
  }
}

TEST(CameraHead, FvPtzHeadsOnABaseline) {
  // Oike et al.'s FV-PTZ camera: one camera, optical centre on the pan/tilt intersection (all
  // offsets zero) and the pan axis at -b/2 or +b/2: the optical centre stays there at any angle.
  const ThinLens lens(0.012, 2.0, 4.0);
  const auto intrinsics = CameraIntrinsics::from_lens(0.012, 7.4e-6, 640, 480);
  for (const double x : {-0.15, 0.15}) {
    PanTiltMount mount;
    mount.base_offset = {x, 0.0, 0.0};
    const CameraHead head({HeadCamera{1, Eigen::Vector3d::Zero(), lens, intrinsics}}, mount);
    for (const auto& [pan, tilt] : {std::pair{0.0, 0.0}, std::pair{0.5, -0.3}, std::pair{-1.2, 0.8}}) {
      const Eigen::Isometry3d X = head.X_WC(1, pan, tilt);
      expect_near(X.translation(), {x, 0.0, 0.0});
      // Optical axis R_y(pan) R_x(tilt) z = (sin pan cos tilt, -sin tilt, cos pan cos tilt).
      expect_near(X.linear() * Eigen::Vector3d::UnitZ(),
                  {std::sin(pan) * std::cos(tilt), -std::sin(tilt), std::cos(pan) * std::cos(tilt)});
    }
  }
}

TEST(CameraHead, RejectsMisnumberedCameras) {
  std::vector<HeadCamera> cameras = zhao2011_camera_head().cameras();
  std::swap(cameras[0], cameras[1]);
  EXPECT_THAT([&] { (void)CameraHead(cameras, {}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("expected 1")));
  EXPECT_THAT([] { (void)zhao2011_camera_head().camera(5); },
              ::testing::ThrowsMessage<std::out_of_range>(HasSubstr("camera number 5")));
  PanTiltMount bad;
  bad.head_offset.x() = NAN;
  EXPECT_THAT([&] { (void)zhao2011_camera_head(10e-6, bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("head_offset")));
  PanTiltMount bad_base;
  bad_base.base_offset.z() = INFINITY;
  EXPECT_THAT([&] { (void)zhao2011_camera_head(10e-6, bad_base); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("base_offset")));
}

TEST(CameraHead, CameraOrientationInTheHeadTurnsItsAxis) {
  // Camera 2 yawed by 90 degrees in H: its optical axis (+z_C) is +x_H, its x axis is -z_H.
  std::vector<HeadCamera> cameras = zhao2011_camera_head().cameras();
  cameras[1].R_HC = Eigen::AngleAxisd(kQuarter, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const CameraHead head(cameras, offset_mount());
  const Eigen::Isometry3d X_WC = head.X_WC(2, 0.0, 0.0);
  expect_near(X_WC.linear().col(2), Eigen::Vector3d::UnitX());
  expect_near(X_WC.linear().col(0), -Eigen::Vector3d::UnitZ());
  // The optical centre is unchanged: position_H + head offset + tilt-axis offset.
  expect_near(X_WC.translation(), zhao2011_camera_position(2, kZhao2011ArrayPitch) + Eigen::Vector3d(0.0, -0.05, 0.05));
  cameras[1].R_HC(0, 0) = 2.0;
  EXPECT_THAT([&] { (void)CameraHead(cameras, {}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("camera 2 orientation R_HC is not a rotation")));
}

}  // namespace
}  // namespace saccade::model::optics
