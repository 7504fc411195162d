// The calibration YAML as identification sees it: RigCalibration in and out of the calibration
// file format, which is defined (with its schema, writer and strict reader) in
// model/optics/camera_calibration_file.hpp so that the system configs load the very same file.
// `saccade identify cameras --out calib.yaml` writes it through write_calibration_yaml().
#pragma once

#include <filesystem>
#include <string>

#include "identification/calibration/calibrate_cameras.hpp"
#include "identification/calibration/rig_calibration.hpp"
#include "model/optics/camera_calibration_file.hpp"

namespace saccade::identification::calibration {

/// The file content of a rig: cameras in order, extrinsics from camera 1; `rms_px` and `board`
/// are recorded when given (rms_px < 0 or board.cols == 0 omit them).
/// @throws std::invalid_argument naming the camera if its intrinsics are not valid
///         (fx, fy <= 0, non-finite values, empty image size)
model::optics::CameraCalibrationFile to_calibration_file(const RigCalibration& rig, double rms_px = -1.0,
                                                         const ChessboardSpec& board = {});

/// The rig of a file (the hand-eye section, if any, is not part of a RigCalibration).
RigCalibration rig_from_calibration_file(const model::optics::CameraCalibrationFile& file);

/// The YAML text of a calibration (numbers with 17 significant digits: exact round trip).
std::string calibration_yaml_text(const RigCalibration& rig, double rms_px = -1.0,
                                  const ChessboardSpec& board = {});

/// Writes the YAML of `result` to `path` atomically.
/// @throws std::runtime_error naming the file when it cannot be written.
void write_calibration_yaml(const CalibrationResult& result, const std::filesystem::path& path);

/// Reads a calibration from YAML text with the strict reader; `source` names the file in
/// messages. Checks as model::optics::parse_camera_calibration; unknown keys are errors.
/// @throws model::config::ConfigError "SOURCE: key 'KEY' problem" naming the file and the key.
RigCalibration parse_calibration_yaml(const std::string& text, const std::string& source);

/// Loads a calibration YAML file.
/// @throws model::config::ConfigError naming the file (missing, unparsable) and the key.
RigCalibration load_calibration_yaml(const std::filesystem::path& path);

}  // namespace saccade::identification::calibration
