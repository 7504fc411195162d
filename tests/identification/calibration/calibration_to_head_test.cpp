// The calibration round trip into a system config: chessboard views rendered through a head
// whose intrinsics and camera-to-camera pose differ from the nominal config (the stereo rig of
// synthetic_rig.hpp), corners detected in the images, the rig calibrated, written with the
// identification writer, loaded by a head config naming it (`calibration: calib.yaml`), and
// the loaded head compared with the true perturbed head by projecting 3-D points.
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "identification/calibration/calibrate_cameras.hpp"
#include "identification/calibration/calibration_yaml.hpp"
#include "model/optics/camera_head_config.hpp"
#include "tests/identification/calibration/synthetic_rig.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::identification::calibration {
namespace {

namespace fs = std::filesystem;
namespace optics = model::optics;

// The nominal config: two 6 mm cameras (fx = 600 px nominal) 120 mm apart, parallel.
constexpr const char* kNominalHead = R"(
sensor: {width_px: 640, height_px: 480, pixel_pitch: 10.0e-6}
object_width_m: 0.05
switching_points: computed
calibration: calib.yaml
cameras:
  - {number: 1, name: left, focal_length_m: 0.006, f_number: 4, focus_distance_m: 0.6, position_m: [-0.06, 0, 0]}
  - {number: 2, name: right, focal_length_m: 0.006, f_number: 4, focus_distance_m: 0.9, position_m: [0.06, 0, 0]}
)";

optics::CameraIntrinsics to_model(const SyntheticCamera& c) {
  const Intrinsics& k = c.intrinsics;
  return optics::CameraIntrinsics(k.fx, k.fy, k.cx, k.cy, c.image_size.width, c.image_size.height,
                                  optics::Distortion{k.k1, k.k2, k.p1, k.p2, k.k3});
}

// The true head: camera 1 at its nominal mount, camera 2 at X_HC1 X_C1C2 with the rig's truth.
optics::CameraHead true_head(const std::vector<SyntheticCamera>& rig, const optics::CameraHead& nominal) {
  std::vector<optics::HeadCamera> cameras = nominal.cameras();
  const Eigen::Isometry3d X_HC1 = cameras[0].X_HC();
  for (std::size_t k = 0; k < rig.size(); ++k) {
    const RigidTransform X_C1Ck = rig[k].camera_from_first.inverse();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = X_C1Ck.R;
    X.translation() = X_C1Ck.t;
    const Eigen::Isometry3d X_HCk = X_HC1 * X;
    cameras[k].intrinsics = to_model(rig[k]);
    cameras[k].position_H = X_HCk.translation();
    cameras[k].R_HC = X_HCk.linear();
  }
  return optics::CameraHead(cameras, nominal.mount());
}

TEST(CalibrationToHead, LoadedHeadProjectsWithinHalfAPixelOfTheTrueHead) {
  // The 16 poses of the stereo tests plus 12 towards the image borders, so the corners cover
  // most of both images (with the central poses alone the principal points, and with them the
  // frame of camera 1 that camera 2 is placed in, are 0.4 px off).
  const auto board = testing::board_9x6();
  testing::RenderedRig rendered;
  rendered.cameras = testing::stereo_rig();
  rendered.first_from_board = testing::sixteen_board_poses(board, 0.06, 0.0);
  for (const auto& [x, y, pitch, yaw] : std::vector<std::array<double, 4>>{
           {-0.12, -0.09, 20, 25}, {0.24, -0.09, 20, -25}, {-0.12, 0.09, -20, 25}, {0.24, 0.09, -20, -25},
           {-0.14, 0.0, 0, 30}, {0.26, 0.0, 0, -30}, {0.06, -0.12, 30, 0}, {0.06, 0.12, -30, 0},
           {-0.05, -0.11, 25, 15}, {0.17, 0.11, -25, -15}, {-0.05, 0.11, -25, 15}, {0.17, -0.11, 25, -15}}) {
    rendered.first_from_board.push_back(testing::board_pose(board, Eigen::Vector3d(x, y, 0.55), pitch, yaw, 0.0));
  }
  rendered.images = render_rig_views(board, rendered.cameras, rendered.first_from_board);
  rendered.clean = testing::detect_rendered(board, rendered.cameras, rendered.images);
  const auto result = calibrate_from_corners(board, rendered.clean, {});

  const fs::path dir = saccade::test_support::scratch_root() / "saccade_calibration_to_head";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_calibration_yaml(result, dir / "calib.yaml");
  std::ofstream(dir / "head.yaml") << kNominalHead;
  const optics::CameraHeadConfig loaded = optics::load_camera_head_config((dir / "head.yaml").string());

  // The nominal head: the same config without the calibration.
  std::string nominal_text = kNominalHead;
  nominal_text.erase(nominal_text.find("calibration: calib.yaml\n"), 24);
  const auto doc = model::config::ConfigDocument::load_string(nominal_text, "nominal.yaml");
  const optics::CameraHead nominal = optics::parse_camera_head_config(doc.root()).head;
  const optics::CameraHead truth = true_head(rendered.cameras, nominal);
  // Sanity: the nominal head is far off the truth (the perturbation is not negligible).
  const Eigen::Vector3d p_probe = truth.X_WC(2, 0, 0) * Eigen::Vector3d(0.1, 0.05, 1.0);
  const auto u_true_probe = truth.camera(2).intrinsics.project(truth.X_WC(2, 0, 0).inverse() * p_probe);
  const auto u_nominal_probe = nominal.camera(2).intrinsics.project(nominal.X_WC(2, 0, 0).inverse() * p_probe);
  ASSERT_TRUE(u_true_probe && u_nominal_probe);
  EXPECT_GT((*u_true_probe - *u_nominal_probe).norm(), 10.0);

  // Per camera the bounding box of every detected corner.
  std::vector<cv::Rect2d> seen;
  for (const auto& camera : rendered.clean) {
    std::vector<cv::Point2f> all;
    for (const auto& view : camera.views) {
      for (const auto& p : view.corners) all.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    }
    const cv::Rect2d box = cv::boundingRect(all);
    seen.push_back(box);
  }
  int compared = 0;
  double worst = 0.0;
  std::string where;
  for (const auto& [pan, tilt] : std::vector<std::pair<double, double>>{{0.0, 0.0}, {0.3, -0.2}}) {
    for (int k = 1; k <= 2; ++k) {
      const Eigen::Isometry3d X_CW_true = truth.X_WC(k, pan, tilt).inverse();
      const Eigen::Isometry3d X_CW_loaded = loaded.head.X_WC(k, pan, tilt).inverse();
      // Points in front of camera 1 at 0.5, 0.7 and 1.5 m (the boards were 0.5-0.72 m away).
      for (double z : {0.5, 0.7, 1.5}) {
        for (double x = -0.6; x <= 0.6; x += 0.05) {
          for (double y = -0.45; y <= 0.45; y += 0.05) {
            const Eigen::Vector3d p_W = truth.X_WC(1, pan, tilt) * Eigen::Vector3d(x * z, y * z, z);
            const auto u_true = truth.camera(k).intrinsics.project(X_CW_true * p_W);
            // Inside the box of the corners the calibration saw: a calibration says nothing
            // beyond its data (the distortion polynomial extrapolates badly there).
            if (!u_true || !seen[static_cast<std::size_t>(k - 1)].contains(cv::Point2d(u_true->x(), u_true->y()))) continue;
            const auto u_loaded = loaded.head.camera(k).intrinsics.project(X_CW_loaded * p_W);
            ASSERT_TRUE(u_loaded.has_value());
            const double e = (*u_loaded - *u_true).norm();
            if (e > worst) {
              worst = e;
              where = fmt::format("camera {} pan {} z {} pixel ({:.0f}, {:.0f})", k, pan, z, u_true->x(), u_true->y());
            }
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_LT(worst, 0.5) << "worst reprojection difference over " << compared << " points, at " << where;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace saccade::identification::calibration
