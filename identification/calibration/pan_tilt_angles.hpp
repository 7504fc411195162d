// The encoder angles of a hand-eye dataset: a CSV file with one row per image, naming the image
// file and the platform's pan and tilt angle when it was taken.
//
//   file,pan_rad,tilt_rad
//   view_00.png,-0.30,0.10
//
// The header row names the columns (any order; other columns are ignored). Angles in rad, in
// the convention of model/optics/camera_head.hpp (positive pan turns the optical axes to +x,
// positive tilt turns them up).
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace saccade::identification::calibration {

/// Platform angles of one image [rad].
struct PanTiltAngles {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

/// Reads the angles CSV: file name -> angles.
/// @throws std::runtime_error naming the CSV file when it cannot be read, a column (file,
///         pan_rad, tilt_rad) is missing from the header, a row has too few fields or a value is
///         not a finite number (with its line), or a file is listed twice.
std::map<std::string, PanTiltAngles> load_pan_tilt_angles(const std::filesystem::path& csv);

}  // namespace saccade::identification::calibration
