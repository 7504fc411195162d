// The joint parameter covariance of a rig calibration, as `saccade identify cameras` writes it
// into its report (report.json `parameter_covariance`) and as world.imperfections.calibration
// with `model: report` reads it back to draw a true rig about the calibrated one
// (docs/camera-calibration.md, "Parameter covariance"; docs/imperfections.md).
//
// The parameter vector: per camera in the report's order, its nine intrinsics fx, fy, cx, cy
// [px], k1, k2, p1, p2, k3 [1], and for cameras 2..N after them the pose X_CkC1 as the angle-axis
// vector rvec_x, rvec_y, rvec_z [rad] and the translation t_x, t_y, t_z [m] (the bundle
// adjustment's own parameter blocks, bundle_adjustment.hpp). Names are "<camera>.<parameter>".
// The block has the format of an identification's covariance file (verification/monte_carlo.hpp:
// parameters, units, mean, covariance row-major n x n, description) and is checked by its reader
// (symmetric, positive semi-definite, finite).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "identification/calibration/calibrate_cameras.hpp"
#include "identification/calibration/rig_calibration.hpp"
#include "verification/monte_carlo.hpp"

namespace saccade::identification::calibration {

/// The parameter names of a rig of `cameras` (names in order; cameras[0] is camera 1).
[[nodiscard]] std::vector<std::string> rig_parameter_names(const std::vector<std::string>& cameras);
/// Their units ("px", "1", "rad", "m"), same order.
[[nodiscard]] std::vector<std::string> rig_parameter_units(std::size_t cameras);
/// The parameter vector of `rig` (extrinsics[k - 2] must lead from camera 1 to camera k).
/// @throws std::invalid_argument if the extrinsics do not.
[[nodiscard]] Eigen::VectorXd rig_parameter_vector(const RigCalibration& rig);
/// `layout` (names, image sizes) with the parameters `x` (its vector's order): intrinsics, and
/// the extrinsics from rvec and t (R = Exp(rvec), baseline |t|).
/// @throws std::invalid_argument if x has the wrong size.
[[nodiscard]] RigCalibration rig_with_parameters(const RigCalibration& layout, const Eigen::VectorXd& x);

/// report.json's `parameter_covariance` of a result (null without a covariance).
[[nodiscard]] nlohmann::json parameter_covariance_json(const CalibrationResult& result);

/// A report's calibration and its covariance.
struct CalibrationCovariance {
  std::string source;                        ///< the report file
  RigCalibration estimate;                   ///< the calibrated rig (the block's mean)
  verification::ParameterCovariance parameters;
};

/// Reads `parameter_covariance`, cameras[] {name, image_size, K, distortion} and extrinsics[]
/// {from, to} of a report. The block's names must be rig_parameter_names of the report's
/// cameras, its mean the report's K, distortion and extrinsics (to 1e-9 relative).
/// @throws model::config::ConfigError "FILE: key: problem" (missing, no covariance, not
///         symmetric / positive semi-definite / finite, names or mean that disagree).
[[nodiscard]] CalibrationCovariance load_calibration_covariance(const std::string& report);

/// One true rig drawn about the estimate: x = mean + scale F z (F F^T = covariance,
/// verification::draw_from), z standard normal from std::mt19937_64 seeded with
/// std::seed_seq{seed_lo, seed_hi} (the 64-bit seed's halves), in the vector's order.
[[nodiscard]] RigCalibration draw_rig(const CalibrationCovariance& c, double scale, std::uint64_t seed);

}  // namespace saccade::identification::calibration
