// Drawing and applying a camera's calibration error; see calibration_error.hpp.
#include "model/imperfections/calibration_error.hpp"

#include <Eigen/Geometry>

#include <random>

namespace saccade::model::imperfections {

bool CameraCalibrationError::is_zero() const {
  return focal_scale == 1.0 && principal_point.isZero(0.0) && rotation.isZero(0.0) && centre.isZero(0.0);
}

optics::CameraIntrinsics CameraCalibrationError::true_intrinsics(const optics::CameraIntrinsics& m) const {
  return optics::CameraIntrinsics(focal_scale * m.fx(), focal_scale * m.fy(), m.cx() + principal_point.x(),
                                  m.cy() + principal_point.y(), m.width(), m.height(), m.distortion());
}

Eigen::Matrix3d CameraCalibrationError::true_rotation(const Eigen::Matrix3d& R_model) const {
  const double angle = rotation.norm();
  if (angle == 0.0) return R_model;
  return R_model * Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
}

CameraCalibrationError draw_calibration_error(const CalibrationErrorSpec& spec, std::uint64_t seed, int camera) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(camera), 0x63616cu /* "cal" */};
  std::mt19937_64 gen(seq);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Always nine draws in the same order, so each component's value depends only on its own sd.
  double z[9];
  for (double& v : z) v = n01(gen);
  const double s = spec.scale;
  CameraCalibrationError e;
  e.focal_scale = 1.0 + s * spec.focal_length * z[0];
  e.principal_point = s * spec.principal_point * Eigen::Vector2d(z[1], z[2]);
  e.rotation = s * spec.rotation * Eigen::Vector3d(z[3], z[4], z[5]);
  e.centre = s * spec.centre * Eigen::Vector3d(z[6], z[7], z[8]);
  return e;
}

}  // namespace saccade::model::imperfections
