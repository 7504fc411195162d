// Loading a calibration file into the head config: intrinsics replaced by name, camera 1 at its
// nominal position, the others placed by the calibrated relative poses, hand-eye poses and the
// tilt-axis offset, and errors naming the config, the calibration file and the camera. Expected
// poses are written by hand from the relative poses of the hand-made files.
#include "model/optics/head_calibration.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/optics/camera_head_config.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::model::optics {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

constexpr const char* kHead = R"(
sensor: {width_px: 512, height_px: 512, pixel_pitch: 10.0e-6}
object_width_m: 0.007
switching_points: computed
calibration: calib.yaml
mount: {head_offset_m: [0.0, 0.0, 0.01]}
cameras:
  - {number: 1, focal_length_m: 0.0035, f_number: 6, focus_distance_m: 0.165}
  - {number: 2, focal_length_m: 0.006, f_number: 6, focus_distance_m: 0.400}
  - {number: 3, focal_length_m: 0.012, f_number: 6, focus_distance_m: 0.630}
  - {number: 4, focal_length_m: 0.012, f_number: 6, focus_distance_m: 0.870}
)";

// Camera 2 sits 30 mm above camera 1 (-y), yawed by 2 degrees: X_C1C2 = [R_y(2 deg), (0, -0.03, 0)].
// Written as the extrinsic from 1 to 2, X_C2C1 = X_C1C2^-1.
Eigen::Isometry3d X_C1C2() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.0, -0.03, 0.0);
  return X;
}

CameraCalibrationFile hand_made_file() {
  CameraCalibrationFile f;
  for (int k = 1; k <= 4; ++k) {
    f.cameras.push_back({std::to_string(k), CameraIntrinsics(340.0 + k, 341.0 + k, 250.0 + k, 260.0 - k, 512, 512,
                                                             Distortion{-0.1 * k, 0.01, 0.001, -0.002, 0.0005})});
  }
  const auto translation = [](double x, double y, double z) {
    return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
  };
  f.extrinsics.push_back({"1", "2", X_C1C2().inverse()});
  f.extrinsics.push_back({"1", "3", translation(0.03, 0.03, 0.0).inverse()});
  f.extrinsics.push_back({"1", "4", translation(0.03, 0.0, 0.001).inverse()});
  return f;
}

class HeadCalibrationFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = saccade::test_support::scratch_root() /
           ("saccade_headcal_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  std::string head_file() const { return (dir_ / "head.yaml").string(); }
  std::string calib_file() const { return (dir_ / "calib.yaml").string(); }
  std::string load_error(const std::string& head_text) {
    write("head.yaml", head_text);
    try {
      (void)load_camera_head_config(head_file());
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(HeadCalibrationFiles, CalibrationReplacesIntrinsicsAndPlacesCamerasByRelativePose) {
  write("calib.yaml", camera_calibration_yaml(hand_made_file()));
  write("head.yaml", kHead);
  const CameraHeadConfig c = load_camera_head_config(head_file());
  EXPECT_EQ(c.calibration_file, calib_file());
  EXPECT_EQ(c.camera_names, (std::vector<std::string>{"1", "2", "3", "4"}));
  for (int k = 1; k <= 4; ++k) {
    const CameraIntrinsics& K = c.head.camera(k).intrinsics;
    EXPECT_EQ(K.fx(), 340.0 + k);
    EXPECT_EQ(K.fy(), 341.0 + k);
    EXPECT_EQ(K.cx(), 250.0 + k);
    EXPECT_EQ(K.cy(), 260.0 - k);
    EXPECT_EQ(K.distortion().k1, -0.1 * k);
    EXPECT_EQ(K.distortion().p2, -0.002);
  }
  // Camera 1 keeps its nominal position (lower left of the 23 mm array) and orientation.
  const double h = 0.0115;
  EXPECT_LT((c.head.camera(1).position_H - Eigen::Vector3d(-h, h, 0)).norm(), 1e-15);
  EXPECT_TRUE(c.head.camera(1).R_HC.isIdentity(1e-15));
  // Camera 2: 30 mm above camera 1 and yawed by 2 degrees; cameras 3 and 4 translated.
  EXPECT_LT((c.head.camera(2).position_H - Eigen::Vector3d(-h, h - 0.03, 0)).norm(), 1e-12);
  EXPECT_LT((c.head.camera(2).R_HC - Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix()).norm(), 1e-12);
  EXPECT_LT((c.head.camera(3).position_H - Eigen::Vector3d(-h + 0.03, h + 0.03, 0)).norm(), 1e-12);
  EXPECT_LT((c.head.camera(4).position_H - Eigen::Vector3d(-h + 0.03, h, 0.001)).norm(), 1e-12);
  // The world pose at pan = tilt = 0 follows: the head offset 10 mm forward, camera 2's optical
  // axis yawed 2 degrees to the right.
  const Eigen::Isometry3d X_WC2 = c.head.X_WC(2, 0.0, 0.0);
  EXPECT_LT((X_WC2.translation() - Eigen::Vector3d(-h, h - 0.03, 0.01)).norm(), 1e-12);
  EXPECT_NEAR(X_WC2.linear().col(2).x(), std::sin(2.0 * kDeg), 1e-12);
}

TEST_F(HeadCalibrationFiles, RelativePosesChainThroughTheFilesReferenceCamera) {
  // The same rig written with camera 3 as the file's reference: X_Ck,C3 = X_Ck,C1 X_C1,C3.
  CameraCalibrationFile f = hand_made_file();
  std::swap(f.cameras[0], f.cameras[2]);
  const Eigen::Isometry3d X_C1C3(Eigen::Translation3d(0.03, 0.03, 0.0));
  f.extrinsics = {{"3", "1", X_C1C3}, {"3", "2", X_C1C2().inverse() * X_C1C3},
                  {"3", "4", Eigen::Isometry3d(Eigen::Translation3d(0.03, 0.0, 0.001)).inverse() * X_C1C3}};
  write("calib.yaml", camera_calibration_yaml(f));
  write("head.yaml", kHead);
  const CameraHeadConfig c = load_camera_head_config(head_file());
  const double h = 0.0115;
  EXPECT_LT((c.head.camera(2).position_H - Eigen::Vector3d(-h, h - 0.03, 0)).norm(), 1e-12);
  EXPECT_LT((c.head.camera(4).position_H - Eigen::Vector3d(-h + 0.03, h, 0.001)).norm(), 1e-12);
  EXPECT_EQ(c.head.camera(3).intrinsics.fx(), 343.0);
}

TEST_F(HeadCalibrationFiles, HandEyePosesReplaceTheMount) {
  CameraCalibrationFile f = hand_made_file();
  HandEyeFileSection he;
  he.tilt_axis_offset = Eigen::Vector3d(0.0, 0.0, 0.02);
  Eigen::Isometry3d X_TC1 = Eigen::Isometry3d::Identity();
  X_TC1.linear() = Eigen::AngleAxisd(-1.0 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_TC1.translation() = Eigen::Vector3d(-0.012, 0.011, 0.015);
  he.cameras.push_back({"1", X_TC1, 0.2});
  f.hand_eye = he;
  write("calib.yaml", camera_calibration_yaml(f));
  write("head.yaml", kHead);
  const CameraHeadConfig c = load_camera_head_config(head_file());
  // X_HC1 = X_TH^-1 X_TC1 with the 10 mm head offset; the tilt-axis offset is the file's.
  EXPECT_LT((c.head.camera(1).position_H - Eigen::Vector3d(-0.012, 0.011, 0.005)).norm(), 1e-15);
  EXPECT_LT((c.head.camera(1).R_HC - X_TC1.linear()).norm(), 1e-15);
  EXPECT_EQ(c.head.mount().tilt_axis_offset, Eigen::Vector3d(0.0, 0.0, 0.02));
  // Camera 3 is camera 1's hand-eye pose composed with (0.03, 0.03, 0).
  const Eigen::Vector3d p3 = X_TC1 * Eigen::Vector3d(0.03, 0.03, 0.0) - Eigen::Vector3d(0, 0, 0.01);
  EXPECT_LT((c.head.camera(3).position_H - p3).norm(), 1e-12);
  EXPECT_LT((c.head.camera(3).R_HC - X_TC1.linear()).norm(), 1e-12);
}

TEST_F(HeadCalibrationFiles, ErrorsNameTheConfigTheCalibrationFileAndTheCamera) {
  CameraCalibrationFile f = hand_made_file();
  write("calib.yaml", camera_calibration_yaml(f));
  const std::string head = kHead;
  // Missing camera: the head names camera 4 "right".
  std::string renamed = head;
  renamed.replace(renamed.find("{number: 4,"), 11, "{number: 4, name: right,");
  EXPECT_THAT(load_error(renamed), AllOf(HasSubstr(head_file() + ": calibration:"), HasSubstr(calib_file()),
                                         HasSubstr("camera 'right' is not in the calibration")));
  // Calibrated at another resolution.
  std::string small = head;
  small.replace(small.find("width_px: 512"), 13, "width_px: 640");
  EXPECT_THAT(load_error(small), AllOf(HasSubstr(calib_file()), HasSubstr("camera '1' was calibrated at 512x512 px"),
                                       HasSubstr("640x512")));
  // No relative pose for camera 4.
  f.extrinsics.pop_back();
  write("calib.yaml", camera_calibration_yaml(f));
  EXPECT_THAT(load_error(head), AllOf(HasSubstr(calib_file()), HasSubstr("no extrinsics link camera '4'")));
  // Malformed and unknown-key calibration files, and a missing one.
  write("calib.yaml", "cameras: [\n");
  EXPECT_THAT(load_error(head), AllOf(HasSubstr(calib_file()), HasSubstr("malformed YAML")));
  write("calib.yaml", camera_calibration_yaml(hand_made_file()) + "colour: red\n");
  EXPECT_THAT(load_error(head), AllOf(HasSubstr(calib_file()), HasSubstr("colour: unknown key")));
  fs::remove(dir_ / "calib.yaml");
  EXPECT_THAT(load_error(head), AllOf(HasSubstr(calib_file()), HasSubstr("cannot open")));
  // Calibration and per-camera intrinsics exclude each other.
  write("calib.yaml", camera_calibration_yaml(hand_made_file()));
  std::string both = head;
  both.replace(both.find("{number: 2,"), 11, "{number: 2, distortion: [0, 0, 0, 0, 0],");
  EXPECT_THAT(load_error(both), HasSubstr("cameras[1].distortion: cannot be given together with 'calibration'"));
}

TEST(CameraCalibrationFile, RoundTripIsExactIncludingHandEye) {
  CameraCalibrationFile f = hand_made_file();
  f.rms_px = 0.125;
  f.board = CalibrationFileBoard{9, 6, 0.025};
  HandEyeFileSection he;
  he.tilt_axis_offset = Eigen::Vector3d(0.001, -0.002, 1.0 / 3.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1 / 3.0, -0.02, 0.05);
  he.cameras.push_back({"2", X, std::nullopt});
  f.hand_eye = he;
  const auto doc = config::ConfigDocument::load_string(camera_calibration_yaml(f), "mem.yaml");
  const CameraCalibrationFile g = parse_camera_calibration(doc.root());
  doc.check_all_used();
  ASSERT_EQ(g.cameras.size(), 4u);
  EXPECT_EQ(g.cameras[1].intrinsics.fx(), 342.0);
  EXPECT_EQ(g.cameras[3].intrinsics.distortion().k1, -0.4);
  ASSERT_EQ(g.extrinsics.size(), 3u);
  EXPECT_EQ(g.extrinsics[0].X_to_from.matrix(), f.extrinsics[0].X_to_from.matrix());
  EXPECT_EQ(g.rms_px, 0.125);
  ASSERT_TRUE(g.board.has_value());
  EXPECT_EQ(g.board->cols, 9);
  ASSERT_TRUE(g.hand_eye.has_value());
  EXPECT_EQ(*g.hand_eye->tilt_axis_offset, *he.tilt_axis_offset);
  ASSERT_NE(g.hand_eye->find("2"), nullptr);
  EXPECT_EQ(g.hand_eye->find("2")->X_TC.matrix(), X.matrix());
  EXPECT_FALSE(g.hand_eye->find("2")->rms_px.has_value());
}

TEST(CameraCalibrationFile, HandEyeNamesMustBeCalibratedCameras) {
  CameraCalibrationFile f = hand_made_file();
  f.hand_eye = HandEyeFileSection{std::nullopt, {{"left", Eigen::Isometry3d::Identity(), std::nullopt}}};
  const auto doc = config::ConfigDocument::load_string(camera_calibration_yaml(f), "mem.yaml");
  EXPECT_THAT([&] { (void)parse_camera_calibration(doc.root()); },
              ::testing::ThrowsMessage<config::ConfigError>(HasSubstr("hand_eye.cameras[0].name: 'left' is not a camera")));
}

}  // namespace
}  // namespace saccade::model::optics
