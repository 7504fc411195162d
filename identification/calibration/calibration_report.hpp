// The calibration report (report.json of `saccade identify cameras --json`): per-camera and
// overall RMS, intrinsics with standard deviations, extrinsics, per-view errors, outlier
// views, solver figures, and the same figures from OpenCV on the same corners.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "identification/calibration/calibrate_cameras.hpp"

namespace saccade::identification::calibration {

/// The report. Keys (units in the names: _px pixels, _m metres, _rad radians):
///   board {type ("chessboard" | "charuco"), spec (the --board text), cols, rows (inner corners),
///          square_m; charuco only: squares [x, y], marker_m, dictionary}
///   cameras[] {name, folder, image_size [w, h], rms_px, K (3x3), distortion [5],
///              std {fx, fy, cx, cy, k1, k2, p1, p2, k3} (null if unavailable),
///              views_used [files], views_rejected [files], view_rms_px [per view, null if unused],
///              corners_used (corners over the views used),
///              coverage (fraction of the 10 x 10 image cells with a corner), coverage_cells,
///              tilt_deg {min, max, range}, view_tilt_deg [per view, null if unused]}
///   extrinsics[] {from, to, R (3x3), t [3], baseline_m, rvec_std_rad [3], t_std_m [3], baseline_std_m}
///   rms_px, sigma_px, covariance_available
///   parameter_covariance {description, parameters [names], units, mean, covariance (row-major
///          n x n)}: the joint covariance of every intrinsic and camera-from-camera-1 pose
///          (calibration_covariance.hpp), null when covariance_available is false
///   outliers[] {camera, view, file, rms_px, threshold_px}
///   settings {huber_scale_px, outlier_factor, outlier_min_px, min_views}
///   solver {iterations, initial_cost, final_cost, converged, termination}
///   opencv {cameras[] {name, rms_px, K, distortion, views_used},
///           extrinsics[] {from, to, R, t, baseline_m, rms_px, views, flags},
///           rms_px (the assembled OpenCV rig scored on all corners; null if not assembled),
///           cameras_rms_px (that rig per camera)}
///   warnings [strings]
/// NaN figures are written as null.
nlohmann::json calibration_report_json(const CalibrationResult& result);

/// Writes the report to `path` atomically (pretty-printed, 2-space indent).
/// @throws std::runtime_error naming the file when it cannot be written.
void write_calibration_report(const CalibrationResult& result, const std::filesystem::path& path);

/// coverage_<camera>.png (coverage_image(), <camera> = file_safe_name) of every camera, in `dir`.
std::vector<std::pair<std::filesystem::path, std::string>> coverage_image_files(const CalibrationResult& result,
                                                                                const std::filesystem::path& dir);

/// Writes the YAML and, when given, the report with the coverage images next to it, and the
/// `extra` files (exports), so that all or none are replaced.
/// @throws std::runtime_error naming the file that could not be written.
void write_calibration_outputs(const CalibrationResult& result, const std::filesystem::path& yaml,
                               const std::optional<std::filesystem::path>& json,
                               const std::vector<std::pair<std::filesystem::path, std::string>>& extra = {});

}  // namespace saccade::identification::calibration
