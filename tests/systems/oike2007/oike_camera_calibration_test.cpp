// `camera.calibration:` in an Oike system config: the FV-PTZ cameras named left and right take
// the calibrated intrinsics, the right unit's pan axis moves to the calibrated right optical
// centre and its camera turns by the calibrated rotation. Expected values are the hand-made
// file's (right camera 0.31 m to the right, 5 mm forward, yawed -1 degree relative to left).
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/optics/camera_calibration_file.hpp"
#include "systems/oike2007/oike_system.hpp"

namespace saccade::systems::oike2007 {
namespace {

namespace fs = std::filesystem;
namespace optics = model::optics;
using ::testing::HasSubstr;

// X_C1C2 (right in left's frame): 0.31 m along x, 5 mm forward, yawed -1 degree.
Eigen::Isometry3d X_left_right() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(-std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.31, 0.0, 0.005);
  return X;
}

optics::CameraCalibrationFile stereo_file(int width) {
  optics::CameraCalibrationFile f;
  f.cameras.push_back({"left", optics::CameraIntrinsics(1630.0, 1628.0, 321.0, 242.0, width, 480)});
  f.cameras.push_back({"right", optics::CameraIntrinsics(1610.0, 1611.0, 317.0, 236.0, width, 480,
                                                         optics::Distortion{-0.05, 0.0, 0.0, 0.0, 0.0})});
  f.extrinsics.push_back({"left", "right", X_left_right().inverse()});
  return f;
}

class OikeCalibration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("saccade_oike_cal_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // configs/oike2007/head.yaml with `calibration: calib.yaml` under `camera:`, next to the file.
  OikeSystemConfig load(const optics::CameraCalibrationFile& file) const {
    std::ofstream(dir_ / "calib.yaml") << optics::camera_calibration_yaml(file);
    std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/head.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("camera:\n"), 8, "camera:\n  calibration: calib.yaml\n");
    std::ofstream(dir_ / "head.yaml") << text;
    const auto doc = model::config::ConfigDocument::load_file((dir_ / "head.yaml").string());
    return OikeSystemConfig::from_yaml(doc.root());
  }
  fs::path dir_;
};

TEST_F(OikeCalibration, CamerasTakeTheCalibratedIntrinsicsAndRelativePose) {
  const OikeSystemConfig c = load(stereo_file(640));
  // Left: nominal centre (-b/2, 0, 0) with b = 0.30 m; right: left + (0.31, 0, 0.005).
  EXPECT_LT((c.centre(0) - Eigen::Vector3d(-0.15, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((c.centre(1) - Eigen::Vector3d(0.16, 0.0, 0.005)).norm(), 1e-12);
  const auto left = fv_ptz_head(c, 0);
  const auto right = fv_ptz_head(c, 1);
  EXPECT_EQ(left->camera(1).intrinsics.fx(), 1630.0);
  EXPECT_EQ(right->camera(1).intrinsics.cy(), 236.0);
  EXPECT_EQ(right->camera(1).intrinsics.distortion().k1, -0.05);
  EXPECT_LT((right->mount().base_offset - Eigen::Vector3d(0.16, 0.0, 0.005)).norm(), 1e-12);
  // The right optical axis at home is yawed -1 degree: towards -x.
  const Eigen::Vector3d axis = right->X_WC(1, 0.0, 0.0).linear().col(2);
  EXPECT_NEAR(axis.x(), -std::sin(std::numbers::pi / 180.0), 1e-12);
  EXPECT_TRUE(left->camera(1).R_HC.isIdentity(1e-15));
}

TEST_F(OikeCalibration, ErrorsNameTheFileAndTheCamera) {
  optics::CameraCalibrationFile renamed = stereo_file(640);
  renamed.cameras[1].name = "r";
  renamed.extrinsics[0].to = "r";
  EXPECT_THAT([&] { (void)load(renamed); },
              ::testing::ThrowsMessage<model::config::ConfigError>(
                  ::testing::AllOf(HasSubstr("key 'camera.calibration'"), HasSubstr("calib.yaml: camera 'right' is not in"))));
  EXPECT_THAT([&] { (void)load(stereo_file(320)); },
              ::testing::ThrowsMessage<model::config::ConfigError>(HasSubstr("camera 'left' was calibrated at 320x480 px")));
  optics::CameraCalibrationFile with_hand_eye = stereo_file(640);
  with_hand_eye.hand_eye = optics::HandEyeFileSection{std::nullopt, {{"left", Eigen::Isometry3d::Identity(), std::nullopt}}};
  EXPECT_THAT([&] { (void)load(with_hand_eye); },
              ::testing::ThrowsMessage<model::config::ConfigError>(HasSubstr("hand_eye section is not supported")));
}

}  // namespace
}  // namespace saccade::systems::oike2007
