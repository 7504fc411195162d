// Pan-tilt hand-eye calibration on the rendered dataset of synthetic_hand_eye.hpp: corners
// detected in the rendered views plus 0.2 px Gaussian noise; the truth is the setup's X_TC and
// tilt-axis offset. Also the file round trip into a head config, and bad input.
#include "identification/calibration/hand_eye.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "identification/calibration/corner_detection.hpp"
#include "identification/calibration/hand_eye_output.hpp"
#include "identification/calibration/synthetic_hand_eye.hpp"
#include "model/optics/camera_head_config.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::identification::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kRad2Deg = 180.0 / std::numbers::pi;
constexpr double kNoisePx = 0.2;
// Acceptance of the brief: the camera-in-tilt pose within 1 mm and 0.1 degree of the truth.
constexpr double kTranslationTolM = 1e-3;
constexpr double kRotationTolDeg = 0.1;

const ChessboardSpec kBoard{9, 6, 0.025};

struct Rendered {
  SyntheticHandEye setup;
  CameraCorners clean;
};

const Rendered& rendered() {
  static const Rendered r = [] {
    Rendered out{example_hand_eye_setup(), {}};
    const auto images = render_hand_eye_views(kBoard, out.setup);
    out.clean.name = out.setup.name;
    out.clean.folder = "rendered";
    out.clean.image_size = out.setup.image_size;
    for (std::size_t v = 0; v < images.size(); ++v) {
      CameraView view;
      view.file = "view_" + std::to_string(v);
      if (auto c = detect_chessboard(images[v], kBoard)) {
        view.found = true;
        view.corners = *c;
      }
      out.clean.views.push_back(view);
    }
    return out;
  }();
  return r;
}

HandEyeCamera noisy_camera(std::uint32_t seed) {
  const auto& r = rendered();
  const CameraCorners noisy = add_corner_noise({r.clean}, kNoisePx, seed).front();
  HandEyeCamera cam{r.setup.name, "rendered", r.setup.intrinsics, r.setup.image_size, {}};
  for (std::size_t v = 0; v < noisy.views.size(); ++v) {
    cam.views.push_back({noisy.views[v].file, r.setup.angles[v], noisy.views[v].found, noisy.views[v].corners, noisy.views[v].ids});
  }
  return cam;
}

double rotation_error_deg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle() * kRad2Deg;
}

TEST(HandEye, EveryViewOfTheRenderedDatasetShowsTheBoard) {
  EXPECT_EQ(rendered().clean.found_count(), 25);
}

TEST(HandEye, RecoversTheCameraInTiltPoseWithTheOffsetHeld) {
  const auto& truth = rendered().setup;
  HandEyeOptions options;
  options.tilt_axis_offset = truth.tilt_axis_offset;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const HandEyeResult r = solve_hand_eye(kBoard, {noisy_camera(seed)}, options);
    ASSERT_EQ(r.cameras.size(), 1u);
    const auto& c = r.cameras[0];
    EXPECT_TRUE(r.converged) << r.termination;
    EXPECT_LT((c.X_TC.t - truth.X_TC.t).norm(), kTranslationTolM) << "seed " << seed;
    EXPECT_LT(rotation_error_deg(c.X_TC.R, truth.X_TC.R), kRotationTolDeg) << "seed " << seed;
    // Residuals at the noise floor: E|e|^2 = 2 sigma^2 per corner.
    EXPECT_GT(r.rms_px, 0.85 * std::sqrt(2.0) * kNoisePx);
    EXPECT_LT(r.rms_px, 1.15 * std::sqrt(2.0) * kNoisePx);
    ASSERT_TRUE(r.covariance_available);
    // The translation error within 5 reported standard deviations per axis.
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(std::abs(c.X_TC.t[i] - truth.X_TC.t[i]), 5.0 * c.translation_std_m[static_cast<std::size_t>(i)])
          << "axis " << i << " seed " << seed;
    }
    EXPECT_EQ(c.views_used.size(), 25u);
    EXPECT_TRUE(c.views_rejected.empty());
  }
}

TEST(HandEye, EstimatesTheTiltAxisOffsetAlongTheOpticalAxis) {
  const auto& truth = rendered().setup;
  HandEyeOptions options;
  options.estimate_tilt_axis_offset = true;  // start at o = 0, truth o_z = 15 mm
  const HandEyeResult r = solve_hand_eye(kBoard, {noisy_camera(4)}, options);
  const auto& c = r.cameras[0];
  EXPECT_LT(std::abs(r.tilt_axis_offset.z() - truth.tilt_axis_offset.z()), kTranslationTolM);
  EXPECT_LT((c.X_TC.t - truth.X_TC.t).norm(), kTranslationTolM);
  EXPECT_LT(rotation_error_deg(c.X_TC.R, truth.X_TC.R), kRotationTolDeg);
  EXPECT_TRUE(std::isfinite(r.tilt_axis_offset_z_std_m));
  EXPECT_GT(r.tilt_axis_offset_z_std_m, 0.0);
}

TEST(HandEye, HeldWrongOffsetIsVisibleInTheResiduals) {
  // Holding o_z at 0 while the truth is 15 mm: X_TC absorbs part of it but not all, since the
  // offset is not turned by the tilt. The fit is worse than the noise floor.
  const HandEyeResult r = solve_hand_eye(kBoard, {noisy_camera(5)}, HandEyeOptions{});
  EXPECT_GT(r.rms_px, 1.3 * std::sqrt(2.0) * kNoisePx);
}

TEST(HandEye, TooFewViewsOrAnglesAreErrorsNamingTheCamera) {
  HandEyeCamera cam = noisy_camera(6);
  for (std::size_t v = 2; v < cam.views.size(); ++v) cam.views[v].found = false;
  EXPECT_THAT([&] { (void)solve_hand_eye(kBoard, {cam}, {}); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("camera 'cam' (rendered)"), HasSubstr("found in 2 of 25 images, at least 3"),
                        HasSubstr("view_2"))));
  HandEyeCamera pan_only = noisy_camera(6);
  for (auto& v : pan_only.views) v.angles.tilt_rad = 0.0;
  EXPECT_THAT([&] { (void)solve_hand_eye(kBoard, {pan_only}, {}); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("span 5 pan and 1 tilt angle(s)")));
}

class HandEyeFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = saccade::test_support::scratch_root() /
           ("saccade_hand_eye_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    write_hand_eye_dataset(dir_, kBoard, rendered().setup);
  }
  void TearDown() override { fs::remove_all(dir_); }
  HandEyeRequest request() const {
    HandEyeRequest r;
    r.board = kBoard;
    r.calibration = dir_ / "calibration.yaml";
    r.cameras = {{"cam", dir_ / "cam"}};
    r.angles = dir_ / "angles.csv";
    r.options.tilt_axis_offset = rendered().setup.tilt_axis_offset;
    return r;
  }
  std::string error(const HandEyeRequest& r) const {
    try {
      (void)calibrate_hand_eye(r);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(HandEyeFiles, OutputLoadsIntoAHeadConfigAsTheTruePlatform) {
  model::optics::CameraCalibrationFile prior;
  const HandEyeResult r = calibrate_hand_eye(request(), &prior);
  write_hand_eye_outputs(r, prior, dir_ / "hand_eye.yaml", dir_ / "report.json");
  ASSERT_TRUE(fs::exists(dir_ / "report.json"));
  // A one-camera head on a platform whose config says nothing of the offsets: the hand-eye file
  // sets X_HC (head offset 5 mm, so X_HC = X_TH^-1 X_TC) and the tilt-axis offset.
  std::ofstream(dir_ / "head.yaml") << R"(
sensor: {width_px: 640, height_px: 480, pixel_pitch: 10.0e-6}
object_width_m: 0.05
switching_points: computed
calibration: hand_eye.yaml
mount: {head_offset_m: [0.0, 0.0, 0.005]}
cameras:
  - {number: 1, name: cam, focal_length_m: 0.0042, f_number: 4, focus_distance_m: 0.5, position_m: [0, 0, 0]}
)";
  const auto head = model::optics::load_camera_head_config((dir_ / "head.yaml").string()).head;
  const auto& truth = rendered().setup;
  for (const auto& q : std::vector<PanTiltAngles>{{0.0, 0.0}, {0.5, -0.3}, {-0.7, 0.4}}) {
    // The true camera pose X_WC = X_WP X_PT X_TC of the setup.
    const RigidTransform X_CB = hand_eye_camera_from_board(truth, q);
    const RigidTransform X_WC_true = truth.X_WB * X_CB.inverse();
    const Eigen::Isometry3d X_WC = head.X_WC(1, q.pan_rad, q.tilt_rad);
    EXPECT_LT((X_WC.translation() - X_WC_true.t).norm(), kTranslationTolM);
    EXPECT_LT(rotation_error_deg(X_WC.linear(), X_WC_true.R), kRotationTolDeg);
  }
  EXPECT_EQ(head.camera(1).intrinsics.fx(), 420.0);
}

TEST_F(HandEyeFiles, MissingRowAndColumnAreErrorsNamingTheFiles) {
  const fs::path csv = dir_ / "angles.csv";
  std::ifstream in(csv);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::string without_row = text;
  without_row.erase(without_row.find("view_07.png"), without_row.find('\n', without_row.find("view_07.png")) -
                                                         without_row.find("view_07.png") + 1);
  std::ofstream(csv) << without_row;
  EXPECT_THAT(error(request()), AllOf(HasSubstr(csv.string()), HasSubstr("no row for image 'view_07.png'")));
  std::string no_tilt = text;
  no_tilt.replace(no_tilt.find("tilt_rad"), 8, "tilt");
  std::ofstream(csv) << no_tilt;
  EXPECT_THAT(error(request()), AllOf(HasSubstr(csv.string()), HasSubstr("line 1: column tilt_rad: is missing")));
  std::ofstream(csv) << text;
  HandEyeRequest other = request();
  other.cameras = {{"left", dir_ / "cam"}};
  EXPECT_THAT(error(other), AllOf(HasSubstr("calibration.yaml"), HasSubstr("camera 'left' is not in the calibration")));
}

TEST_F(HandEyeFiles, BoardInFewerThanThreeViewsIsAnErrorNamingTheFolder) {
  // Keep three images, blank two of them: the board is found in one.
  for (int v = 3; v < 25; ++v) fs::remove(dir_ / "cam" / ("view_" + std::string(v < 10 ? "0" : "") + std::to_string(v) + ".png"));
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  cv::imwrite((dir_ / "cam" / "view_01.png").string(), blank);
  cv::imwrite((dir_ / "cam" / "view_02.png").string(), blank);
  EXPECT_THAT(error(request()), AllOf(HasSubstr((dir_ / "cam").string()), HasSubstr("found in 1 of 3 images"),
                                      HasSubstr("view_01.png, view_02.png")));
}

}  // namespace
}  // namespace saccade::identification::calibration
