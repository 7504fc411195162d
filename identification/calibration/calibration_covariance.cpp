// The rig's parameter covariance in a calibration report; see calibration_covariance.hpp.
#include "identification/calibration/calibration_covariance.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "model/config/yaml_config.hpp"

namespace saccade::identification::calibration {

namespace {
constexpr std::array<const char*, 6> kPoseNames = {"rvec_x", "rvec_y", "rvec_z", "t_x", "t_y", "t_z"};

Eigen::Index parameter_count(std::size_t cameras) {
  return static_cast<Eigen::Index>(9 * cameras + 6 * (cameras > 0 ? cameras - 1 : 0));
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }
}  // namespace

std::vector<std::string> rig_parameter_names(const std::vector<std::string>& cameras) {
  std::vector<std::string> names;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    for (const char* p : Intrinsics::kNames) names.push_back(cameras[c] + "." + p);
    if (c == 0) continue;
    for (const char* p : kPoseNames) names.push_back(cameras[c] + "." + p);
  }
  return names;
}

std::vector<std::string> rig_parameter_units(std::size_t cameras) {
  std::vector<std::string> units;
  for (std::size_t c = 0; c < cameras; ++c) {
    for (const char* u : {"px", "px", "px", "px", "1", "1", "1", "1", "1"}) units.emplace_back(u);
    if (c == 0) continue;
    for (const char* u : {"rad", "rad", "rad", "m", "m", "m"}) units.emplace_back(u);
  }
  return units;
}

Eigen::VectorXd rig_parameter_vector(const RigCalibration& rig) {
  const std::size_t n = rig.cameras.size();
  if (rig.extrinsics.size() + 1 != n) throw std::invalid_argument("rig_parameter_vector: one extrinsic per camera after the first");
  Eigen::VectorXd x(parameter_count(n));
  Eigen::Index row = 0;
  for (std::size_t c = 0; c < n; ++c) {
    for (double v : rig.cameras[c].intrinsics.to_array()) x(row++) = v;
    if (c == 0) continue;
    const CalibratedExtrinsic& e = rig.extrinsics[c - 1];
    if (e.from != rig.cameras[0].name || e.to != rig.cameras[c].name) {
      throw std::invalid_argument(fmt::format("rig_parameter_vector: extrinsic {} leads from '{}' to '{}', not from '{}' to '{}'",
                                              c - 1, e.from, e.to, rig.cameras[0].name, rig.cameras[c].name));
    }
    x.segment<3>(row) = RigidTransform{e.R, e.t}.rvec();
    x.segment<3>(row + 3) = e.t;
    row += 6;
  }
  return x;
}

RigCalibration rig_with_parameters(const RigCalibration& layout, const Eigen::VectorXd& x) {
  const std::size_t n = layout.cameras.size();
  if (x.size() != parameter_count(n)) {
    throw std::invalid_argument(fmt::format("rig_with_parameters: {} parameters for {} cameras", x.size(), n));
  }
  RigCalibration rig;
  Eigen::Index row = 0;
  for (std::size_t c = 0; c < n; ++c) {
    CalibratedCamera cam = layout.cameras[c];
    cam.intrinsics = Intrinsics::from_array(x.data() + row);
    row += 9;
    rig.cameras.push_back(cam);
    if (c == 0) continue;
    const RigidTransform X = RigidTransform::from_rvec_tvec(x.segment<3>(row), x.segment<3>(row + 3));
    rig.extrinsics.push_back(CalibratedExtrinsic{layout.cameras[0].name, cam.name, X.R, X.t, X.t.norm()});
    row += 6;
  }
  return rig;
}

nlohmann::json parameter_covariance_json(const CalibrationResult& result) {
  const auto& s = result.solution;
  if (!s.covariance_available) return nullptr;
  std::vector<std::string> cameras;
  for (const auto& c : result.rig.cameras) cameras.push_back(c.name);
  // The mean: the bundle adjustment's own blocks (the angle-axis vector unconverted).
  Eigen::VectorXd mean(parameter_count(cameras.size()));
  Eigen::Index row = 0;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    for (double v : s.rig.intrinsics[c].to_array()) mean(row++) = v;
    if (c == 0) continue;
    mean.segment<3>(row) = s.rig.camera_from_first[c].rvec();
    mean.segment<3>(row + 3) = s.rig.camera_from_first[c].t;
    row += 6;
  }
  const Eigen::MatrixXd& C = s.parameter_covariance;
  if (C.rows() != mean.size() || C.cols() != mean.size()) throw std::logic_error("parameter_covariance_json: size");
  nlohmann::json flat = nlohmann::json::array();
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    for (Eigen::Index j = 0; j < C.cols(); ++j) flat.push_back(C(i, j));
  }
  return {{"description",
           "Ceres covariance of the bundle adjustment (intrinsics and camera-from-camera-1 poses; board poses are nuisance "
           "parameters), scaled by sigma_px^2; covariance row-major n x n in the parameters' units"},
          {"parameters", rig_parameter_names(cameras)},
          {"units", rig_parameter_units(cameras.size())},
          {"mean", std::vector<double>(mean.data(), mean.data() + mean.size())},
          {"covariance", flat}};
}

CalibrationCovariance load_calibration_covariance(const std::string& report) {
  const auto doc = model::config::ConfigDocument::load_file(report);
  const model::config::ConfigNode root = doc.root();
  CalibrationCovariance out;
  out.source = report;
  RigCalibration layout;
  const auto cameras = root.children("cameras");
  if (cameras.empty()) root.fail("cameras", "must list at least one camera");
  for (const auto& node : cameras) {
    CalibratedCamera cam;
    cam.name = node.get<std::string>("name");
    const auto size = node.get_list<int>("image_size");
    if (size.size() != 2 || size[0] <= 0 || size[1] <= 0) node.fail("image_size", "must be [width, height] > 0");
    cam.image_size = cv::Size(size[0], size[1]);
    layout.cameras.push_back(cam);
  }
  // Absent or null (a calibration whose covariance Ceres could not compute).
  const auto optional_block = root.optional_child("parameter_covariance");
  if (!optional_block) {
    root.fail("parameter_covariance", "is missing or null (a report of `saccade identify cameras` with a covariance is needed)");
  }
  const model::config::ConfigNode& block = *optional_block;
  out.parameters = verification::read_parameter_covariance(block);
  std::vector<std::string> names;
  for (const auto& c : layout.cameras) names.push_back(c.name);
  if (out.parameters.names != rig_parameter_names(names)) {
    block.fail("parameters", fmt::format("must be the rig's {} parameters in the order of cameras[] (docs/camera-calibration.md)",
                                         parameter_count(names.size())));
  }
  if (!out.parameters.units.empty() && out.parameters.units != rig_parameter_units(names.size())) {
    block.fail("units", "must be px (fx, fy, cx, cy), 1 (k1..k3), rad (rvec), m (t)");
  }
  out.estimate = rig_with_parameters(layout, out.parameters.mean);
  // The block must belong to this report: its mean is the report's calibration.
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const auto K = cameras[c].get_matrix("K", 3, 3);
    const auto d = cameras[c].get_numbers("distortion", 5);
    const auto& k = out.estimate.cameras[c].intrinsics;
    const auto a = k.to_array();
    if (!close(K[0], a[0]) || !close(K[4], a[1]) || !close(K[2], a[2]) || !close(K[5], a[3])) {
      cameras[c].fail("K", "disagrees with parameter_covariance.mean");
    }
    for (std::size_t i = 0; i < 5; ++i) {
      if (!close(d[i], a[4 + i])) cameras[c].fail("distortion", "disagrees with parameter_covariance.mean");
    }
  }
  const auto extrinsics = root.children("extrinsics");
  if (extrinsics.size() + 1 != cameras.size()) root.fail("extrinsics", "must hold one entry per camera after the first");
  for (std::size_t e = 0; e < extrinsics.size(); ++e) {
    const auto& m = out.estimate.extrinsics[e];
    if (extrinsics[e].get<std::string>("from") != m.from || extrinsics[e].get<std::string>("to") != m.to) {
      extrinsics[e].fail("to", fmt::format("must lead from '{}' to '{}' (the order of cameras[])", m.from, m.to));
    }
    const auto t = extrinsics[e].get_numbers("t", 3);
    const auto R = extrinsics[e].get_matrix("R", 3, 3);
    for (int i = 0; i < 3; ++i) {
      if (!close(t[static_cast<std::size_t>(i)], m.t(i))) extrinsics[e].fail("t", "disagrees with parameter_covariance.mean");
      for (int j = 0; j < 3; ++j) {
        if (!close(R[static_cast<std::size_t>(3 * i + j)], m.R(i, j))) extrinsics[e].fail("R", "disagrees with parameter_covariance.mean");
      }
    }
  }
  return out;
}

RigCalibration draw_rig(const CalibrationCovariance& c, double scale, std::uint64_t seed) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed & 0xffffffffu), static_cast<std::uint32_t>(seed >> 32)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd z(c.parameters.mean.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = scale * normal(rng);
  return rig_with_parameters(c.estimate, verification::draw_from(c.parameters, z));
}

}  // namespace saccade::identification::calibration
