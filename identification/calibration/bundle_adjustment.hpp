// The Ceres bundle adjustment of a multi-camera rig on board corners: the intrinsics of
// every camera (OpenCV's nine), the poses X_CkC1 of cameras 2..N and one board pose per view,
// with a Huber loss on each corner's image error, and the covariance of intrinsics and
// extrinsics.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "identification/calibration/chessboard.hpp"
#include "identification/calibration/corner_detection.hpp"
#include "identification/calibration/rig_reprojection.hpp"

namespace saccade::identification::calibration {

/// Options of the bundle adjustment.
struct BundleAdjustmentOptions {
  /// Huber scale a (px) on the corner error norm |e|: rho(s) = s for s <= a^2, else
  /// 2 a sqrt(s) - a^2, with s = |e|^2. 1 px is 3-5 sigma of sub-pixel corners, so good corners
  /// are fitted by plain least squares and only gross errors are down-weighted.
  double huber_scale_px = 1.0;
  int max_iterations = 200;
  bool compute_covariance = true;
};

/// Result of the bundle adjustment.
///
/// Parameter blocks: intrinsics (9, Intrinsics order) per camera; X_CkC1 per camera k >= 2 as
/// (angle-axis rvec (rad), t (m)); X_AB per used view as (rvec, t) in the anchor camera's frame
/// (RigParameters). Camera 1's pose is the identity and not a parameter (gauge); the square
/// size fixes the scale.
///
/// Covariance: Ceres' (J^T J)^-1 of the intrinsics and extrinsics blocks (board poses are
/// nuisance parameters), scaled by sigma^2 = sum |e|^2 / (2 n_corners - n_parameters), the
/// residual variance per image coordinate. `parameter_covariance` is the joint matrix over every
/// camera's blocks in the order camera 1 (fx, fy, cx, cy, k1, k2, p1, p2, k3), camera 2 (its nine
/// intrinsics, then rvec x, y, z and t x, y, z of X_C2C1), camera 3 (likewise), ...: 9 N + 6 (N - 1)
/// rows, units px (fx..cy), 1 (k1..k3), rad (rvec), m (t); the marginal sds are its diagonal.
struct BundleAdjustmentSolution {
  RigParameters rig;
  RigReprojection reprojection;
  bool covariance_available = false;
  Eigen::MatrixXd parameter_covariance;  ///< empty unless covariance_available
  double sigma_px = 0.0;  ///< residual standard deviation per coordinate (px)
  std::vector<std::array<double, 9>> intrinsics_std;  ///< per camera, Intrinsics order; NaN if n/a
  std::vector<std::array<double, 3>> rotation_std_rad;     ///< rvec of X_CkC1; camera 1 zeros
  std::vector<std::array<double, 3>> translation_std_m;    ///< t of X_CkC1; camera 1 zeros
  std::vector<double> baseline_std_m;                      ///< of |t|; camera 1 zero
  int iterations = 0;
  double initial_cost = 0.0;  ///< Ceres cost (1/2 sum rho) at the start
  double final_cost = 0.0;
  bool converged = false;
  std::string termination;    ///< Ceres' summary message
};

/// Runs the bundle adjustment from `initial` (initial_rig()).
/// @throws std::invalid_argument when the sizes of `initial` and `cameras` disagree.
BundleAdjustmentSolution bundle_adjust(const std::vector<CameraCorners>& cameras,
                                       const ChessboardSpec& board, const RigParameters& initial,
                                       const BundleAdjustmentOptions& options);

}  // namespace saccade::identification::calibration
