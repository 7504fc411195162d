// The rig's joint parameter covariance in report.json (calibration_covariance.hpp): the report
// round trip (written by the report writer, read back by the loader, equal), its diagonal is the
// marginal sds the report already gave, draws over many seeds have the report's covariance, and
// a block that is not symmetric, not positive semi-definite or not this report's is refused
// naming file and key.
#include "identification/calibration/calibration_covariance.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "identification/calibration/calibrate_cameras.hpp"
#include "identification/calibration/calibration_report.hpp"
#include "model/config/yaml_config.hpp"
#include "tests/identification/calibration/synthetic_rig.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::identification::calibration {
namespace {

using ::testing::HasSubstr;

const CalibrationResult& stereo_result() {
  static const CalibrationResult r =
      calibrate_from_corners(testing::board_9x6(), add_corner_noise(testing::stereo().clean, 0.2, 21), {});
  return r;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = saccade::test_support::scratch_root() / "calibration_covariance";
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::filesystem::path written_report() {
  static const std::filesystem::path path = [] {
    const auto p = scratch("report.json");
    write_calibration_report(stereo_result(), p);
    return p;
  }();
  return path;
}

TEST(CalibrationCovariance, ReportRoundTripGivesTheSolversCovarianceAndCalibration) {
  const CalibrationResult& r = stereo_result();
  ASSERT_TRUE(r.solution.covariance_available);
  const CalibrationCovariance c = load_calibration_covariance(written_report().string());
  const Eigen::MatrixXd& C = r.solution.parameter_covariance;
  ASSERT_EQ(C.rows(), 9 * 2 + 6);
  EXPECT_EQ(c.parameters.names, rig_parameter_names({r.rig.cameras[0].name, r.rig.cameras[1].name}));
  EXPECT_EQ(c.parameters.names[9], r.rig.cameras[1].name + ".fx");
  EXPECT_EQ(c.parameters.names[18], r.rig.cameras[1].name + ".rvec_x");
  EXPECT_EQ(c.parameters.units[18], "rad");
  EXPECT_EQ(c.parameters.units[23], "m");
  ASSERT_EQ(c.parameters.covariance.rows(), C.rows());
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    for (Eigen::Index j = 0; j < C.cols(); ++j) EXPECT_EQ(c.parameters.covariance(i, j), C(i, j)) << i << ", " << j;
  }
  // The mean is the calibration the report states.
  ASSERT_EQ(c.estimate.cameras.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto a = c.estimate.cameras[k].intrinsics.to_array(), b = r.rig.cameras[k].intrinsics.to_array();
    for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(a[i], b[i]) << k << " " << i;
    EXPECT_EQ(c.estimate.cameras[k].image_size, r.rig.cameras[k].image_size);
  }
  EXPECT_LT((c.estimate.extrinsics[0].R - r.rig.extrinsics[0].R).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((c.estimate.extrinsics[0].t - r.rig.extrinsics[0].t).cwiseAbs().maxCoeff(), 1e-15);
  // Its diagonal is the marginal sds the report gives (fx of camera 2, the baseline's t_x).
  EXPECT_NEAR(std::sqrt(C(9, 9)), r.cameras[1].intrinsics_std[0], 1e-12 * r.cameras[1].intrinsics_std[0]);
  EXPECT_NEAR(std::sqrt(C(21, 21)), r.extrinsics_std[0].translation_std_m[0], 1e-12 * r.extrinsics_std[0].translation_std_m[0]);
  // The joint matrix holds what the marginals do not: camera 2's cx and its pose's rotation
  // about y are correlated (a shifted principal point looks like a turned camera).
  EXPECT_GT(std::abs(C(11, 19)) / std::sqrt(C(11, 11) * C(19, 19)), 0.3);
}

// Draws over seeds 1..N: the sample mean and covariance of the drawn rigs' parameter vectors
// against the report's. For normal draws the sample covariance's standard error is
// sqrt((C_ii C_jj + C_ij^2) / N); every element is asserted within 5 of those (in correlation
// units: |S_ij - C_ij| / sqrt(C_ii C_jj) <= 5 sqrt((1 + rho_ij^2) / N)), the mean within
// 5 sqrt(C_ii / N).
TEST(CalibrationCovariance, DrawsOverManySeedsHaveTheReportsCovariance) {
  const CalibrationCovariance c = load_calibration_covariance(written_report().string());
  const Eigen::MatrixXd& C = c.parameters.covariance;
  const Eigen::VectorXd& m = c.parameters.mean;
  constexpr int kN = 4000;
  Eigen::MatrixXd X(m.size(), kN);
  for (int k = 0; k < kN; ++k) X.col(k) = rig_parameter_vector(draw_rig(c, 1.0, static_cast<std::uint64_t>(k + 1)));
  const Eigen::VectorXd mean = X.rowwise().mean();
  const Eigen::MatrixXd D = X.colwise() - mean;
  const Eigen::MatrixXd S = D * D.transpose() / (kN - 1);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    EXPECT_LE(std::abs(mean(i) - m(i)), 5.0 * std::sqrt(C(i, i) / kN)) << c.parameters.names[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < C.cols(); ++j) {
      const double norm = std::sqrt(C(i, i) * C(j, j));
      const double rho = C(i, j) / norm;
      const double z = std::abs(S(i, j) - C(i, j)) / norm / std::sqrt((1.0 + rho * rho) / kN);
      worst = std::max(worst, z);
      EXPECT_LE(z, 5.0) << c.parameters.names[static_cast<std::size_t>(i)] << " x " << c.parameters.names[static_cast<std::size_t>(j)];
    }
  }
  RecordProperty("worst_standard_errors", std::to_string(worst));
  // The same seed and scale give the same rig; scale s multiplies the deviation by s.
  const Eigen::VectorXd a = rig_parameter_vector(draw_rig(c, 1.0, 7)), b = rig_parameter_vector(draw_rig(c, 2.0, 7));
  EXPECT_EQ(a, rig_parameter_vector(draw_rig(c, 1.0, 7)));
  EXPECT_LT(((b - m) - 2.0 * (a - m)).cwiseAbs().maxCoeff(), 1e-12 * m.cwiseAbs().maxCoeff());
  EXPECT_LT((rig_parameter_vector(draw_rig(c, 0.0, 7)) - m).cwiseAbs().maxCoeff(), 1e-15 * m.cwiseAbs().maxCoeff());
}

std::string error_of(const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(written_report());
  nlohmann::json j = nlohmann::json::parse(in);
  edit(j);
  const auto path = scratch(name);
  std::ofstream(path) << j.dump(1);
  try {
    (void)load_calibration_covariance(path.string());
  } catch (const model::config::ConfigError& e) {
    return e.what();
  }
  return "no ConfigError";
}

TEST(CalibrationCovariance, BadBlocksAreRefusedNamingFileAndKey) {
  const auto n = static_cast<std::size_t>(9 * 2 + 6);
  EXPECT_THAT(error_of("asymmetric.json", [&](nlohmann::json& j) { j["parameter_covariance"]["covariance"][1] = 1.0; }),
              HasSubstr("asymmetric.json: parameter_covariance.covariance: must be symmetric"));
  EXPECT_THAT(error_of("indefinite.json",
                       [&](nlohmann::json& j) {
                         auto& cov = j["parameter_covariance"]["covariance"];
                         cov[0] = -cov[0].get<double>();  // a negative variance of camera 1's fx
                       }),
              HasSubstr("indefinite.json: parameter_covariance.covariance: must be positive semi-definite"));
  EXPECT_THAT(error_of("nan.json", [&](nlohmann::json& j) { j["parameter_covariance"]["covariance"][n + 1] = ".nan"; }),
              HasSubstr("nan.json: parameter_covariance.covariance[25]: must be a finite number, got '.nan'"));
  EXPECT_THAT(error_of("null.json", [&](nlohmann::json& j) { j["parameter_covariance"] = nullptr; }),
              HasSubstr("null.json: parameter_covariance: is missing or null"));
  EXPECT_THAT(error_of("other.json", [&](nlohmann::json& j) { j["cameras"][1]["K"][0][0] = 1.0; }),
              HasSubstr("other.json: cameras[1].K: disagrees with parameter_covariance.mean"));
  EXPECT_THAT(error_of("names.json", [&](nlohmann::json& j) { j["parameter_covariance"]["parameters"][0] = "x.fx"; }),
              HasSubstr("names.json: parameter_covariance.parameters: must be the rig's 24 parameters"));
}

}  // namespace
}  // namespace saccade::identification::calibration
