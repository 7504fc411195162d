// What `saccade identify hand-eye` writes: hand_eye.yaml, the prior calibration with a hand_eye
// section (model/optics/camera_calibration_file.hpp), so that a head config loads it with
// `calibration: hand_eye.yaml` exactly as a plain calibration (head_calibration.hpp: each
// camera with a hand-eye entry is placed by X_TC, the tilt-axis offset replaces the config's),
// and report.json with uncertainties and per-view errors.
#pragma once

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "identification/calibration/hand_eye.hpp"
#include "model/optics/camera_calibration_file.hpp"

namespace saccade::identification::calibration {

/// `prior` (cameras, extrinsics, rms_px, board kept) with its hand_eye section replaced by
/// `result`: every solved camera's X_TC and rms_px, and the tilt-axis offset used (always
/// written: the X_TC are relative to it).
model::optics::CameraCalibrationFile hand_eye_calibration_file(const model::optics::CameraCalibrationFile& prior,
                                                               const HandEyeResult& result);

/// The report. Keys: board {cols, rows, square_m}; cameras[] {name, folder, rms_px, R_TC (3x3),
/// t_TC_m [3], rvec_TC_std_rad [3], t_TC_std_m [3], rotation_std_deg (norm of the rvec std),
/// board_R_WB, board_t_WB_m, views_used, views_rejected, view_rms_px}; tilt_axis_offset_m [3],
/// tilt_axis_offset_estimated, tilt_axis_offset_z_std_m; rms_px, sigma_px, covariance_available;
/// solver {iterations, converged, termination}. NaN is written as null.
nlohmann::json hand_eye_report_json(const HandEyeResult& result);

/// Writes the YAML and, when given, the report so that both or neither are replaced.
/// @throws std::runtime_error naming the file that could not be written.
void write_hand_eye_outputs(const HandEyeResult& result, const model::optics::CameraCalibrationFile& prior,
                            const std::filesystem::path& yaml, const std::optional<std::filesystem::path>& json);

}  // namespace saccade::identification::calibration
