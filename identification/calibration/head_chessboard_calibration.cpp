// Calibrating a head on chessboard views rendered through its true cameras; see
// head_chessboard_calibration.hpp.
#include "identification/calibration/head_chessboard_calibration.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include "identification/calibration/calibration_yaml.hpp"
#include "identification/calibration/synthetic_chessboard.hpp"
#include "model/optics/head_calibration.hpp"

namespace saccade::identification::calibration {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// X_C1B of a board whose centre is at `centre` (camera 1 frame), turned by Rz(roll) Ry(yaw)
// Rx(pitch) (degrees) about that centre.
RigidTransform board_at(const ChessboardSpec& b, const Eigen::Vector3d& centre, double pitch, double yaw, double roll) {
  const Eigen::Vector3d c_B((b.cols - 1) * b.square_m / 2.0, (b.rows - 1) * b.square_m / 2.0, 0.0);
  RigidTransform X;
  X.R = (Eigen::AngleAxisd(roll * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(pitch * kDeg, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  X.t = centre - X.R * c_B;
  return X;
}

RigidTransform rigid(const Eigen::Isometry3d& X) { return {X.linear(), X.translation()}; }

}  // namespace

HeadChessboardSession zhao2011_chessboard_session(const Eigen::Vector3d& centre_in_first) {
  HeadChessboardSession s;
  s.board = ChessboardSpec{9, 6, 0.012};
  struct Pose {
    double x, y, z, pitch, yaw, roll;
  };
  // Far and middle: the whole board inside the 12 mm cameras' +-12 degree field, and the 3.5 mm
  // camera's corners still 7-11 px apart, so every camera sees these views and they tie the
  // narrow cameras to camera 1.
  const Pose far[] = {{0.00, 0.00, 0.55, 0, 0, 0},      {0.01, -0.01, 0.50, 35, 0, 5},    {-0.01, 0.01, 0.55, -35, 0, -5},
                      {0.01, 0.01, 0.52, 0, 38, 10},    {-0.01, -0.01, 0.56, 0, -38, -10}, {0.01, 0.01, 0.48, 28, 28, 180},
                      {-0.01, 0.01, 0.58, -28, 28, 0},  {0.01, -0.01, 0.54, 28, -28, 90}, {-0.01, -0.01, 0.50, -28, -28, 15},
                      {0.00, 0.01, 0.57, 20, -35, -20}, {0.01, 0.00, 0.46, 38, 12, 0},    {-0.01, -0.01, 0.54, -12, -38, 200},
                      {0.00, 0.00, 0.40, 0, 0, 90},     {0.02, 0.01, 0.40, 20, 20, 0},    {-0.02, -0.01, 0.42, -20, -20, 180},
                      {0.02, -0.01, 0.41, -25, 15, 45}, {-0.02, 0.01, 0.43, 25, -15, -45}, {0.00, 0.00, 0.38, 10, -30, 0}};
  // Near: spread over the 3.5 and 6 mm cameras' fields (+-36 and +-23 degrees), whose corners
  // then reach the image borders and pin down their distortion.
  const Pose near[] = {{0.00, 0.00, 0.26, 0, 0, 0},       {-0.10, -0.08, 0.26, 20, 25, 0},  {0.10, -0.08, 0.26, 20, -25, 90},
                       {-0.10, 0.08, 0.26, -20, 25, 0},   {0.10, 0.08, 0.26, -20, -25, 180}, {-0.13, 0.00, 0.28, 0, 30, 10},
                       {0.13, 0.00, 0.28, 0, -30, -10},   {0.00, -0.11, 0.28, 30, 0, 0},    {0.00, 0.11, 0.28, -30, 0, 5},
                       {-0.06, -0.05, 0.22, 35, 15, 0},   {0.06, 0.05, 0.22, -35, -15, 0},  {-0.06, 0.05, 0.30, -25, 35, 30},
                       {0.06, -0.05, 0.30, 25, -35, -30}, {0.04, 0.00, 0.24, 0, 40, 0},     {-0.04, 0.00, 0.24, 40, 0, 180},
                       {0.00, 0.03, 0.29, -15, -40, 60}};
  for (const Pose& p : far) s.first_from_board.push_back(board_at(s.board, centre_in_first + Eigen::Vector3d(p.x, p.y, p.z), p.pitch, p.yaw, p.roll));
  for (const Pose& p : near) s.first_from_board.push_back(board_at(s.board, centre_in_first + Eigen::Vector3d(p.x, p.y, p.z), p.pitch, p.yaw, p.roll));
  return s;
}

CalibrationResult calibrate_head_on_chessboards(const model::optics::CameraHead& truth, const std::vector<std::string>& names,
                                               const HeadChessboardSession& session, const CalibrationOptions& options) {
  if (names.size() != truth.cameras().size()) {
    throw std::invalid_argument(fmt::format("calibrate_head_on_chessboards: {} names for {} cameras", names.size(), truth.cameras().size()));
  }
  const Eigen::Isometry3d X_HC1 = truth.camera(1).X_HC();
  std::vector<SyntheticCamera> cameras;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const model::optics::HeadCamera& cam = truth.cameras()[k];
    const Eigen::Isometry3d X_CkC1 = cam.X_HC().inverse() * X_HC1;
    cameras.push_back({names[k], cam.intrinsics.parameters(), cv::Size(cam.intrinsics.width(), cam.intrinsics.height()), rigid(X_CkC1)});
  }
  const auto images = render_rig_views(session.board, cameras, session.first_from_board);
  const std::vector<CameraCorners> corners = detect_rendered_views(session.board, cameras, images);
  return calibrate_from_corners(session.board, corners, options);
}

model::optics::CameraHead calibrated_head(const model::optics::CameraHead& nominal, const std::vector<std::string>& names,
                                          const CalibrationResult& result) {
  return calibrated_head(nominal, names, result.rig, "chessboard calibration");
}

model::optics::CameraHead calibrated_head(const model::optics::CameraHead& nominal, const std::vector<std::string>& names,
                                          const RigCalibration& rig, const std::string& source) {
  const model::optics::CameraIntrinsics& k1 = nominal.camera(1).intrinsics;
  const model::optics::HeadCalibration calibration =
      model::optics::match_head_calibration(to_calibration_file(rig), source, names, k1.width(), k1.height());
  std::vector<model::optics::HeadCamera> cameras = nominal.cameras();
  model::optics::PanTiltMount mount = nominal.mount();
  calibration.apply_to(cameras, mount);
  return model::optics::CameraHead(std::move(cameras), mount);
}

}  // namespace saccade::identification::calibration
