// The covariance of the motor estimates (identify_motor.hpp, "covariance") against an
// independent computation: the Gauss-Newton covariance (J^T J)^-1 of the whitened residuals with
// J from central differences of the log replay (not CVODES' sensitivities, not
// ceres::Covariance), mapped to the parameters by the delta method; and the text that
// `saccade identify motor --covariance` writes. The scatter of the estimates over noise seeds
// is IdentifyMotor.ReportedStandardDeviationsMatchTheSpreadOverTwentySeeds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "identification/motor/excitation_log.hpp"
#include "identification/motor/identify_motor.hpp"
#include "identification/motor/input_design.hpp"
#include "identification/motor/log_replay.hpp"
#include "identification/motor/motor_report.hpp"
#include "model/config/yaml_config.hpp"
#include "tests/identification/motor/motor_test_logs.hpp"

namespace saccade::identification::motor {
namespace {

using test_logs::kAngleNoise;
using test_logs::kCurrentNoise;

/// J, R and b free from a 0.15 s log chirp with the current logged (1 kHz), the noise levels
/// given and the Huber corner far out, so the fit is plain weighted least squares whose
/// covariance is exactly (J^T J)^-1 at the solution.
MotorIdentificationResult fit(const MotorLog& log) {
  auto guess = model::plants::DcMotorParams{};
  guess.load_inertia *= 1.2;
  guess.resistance *= 0.85;
  guess.viscous_friction *= 1.3;
  MotorIdentificationRequest request{log, guess, {}};
  request.options.free = {MotorParameter::kInertia, MotorParameter::kResistance, MotorParameter::kViscousFriction};
  request.options.angle_noise_std = kAngleNoise;
  request.options.current_noise_std = kCurrentNoise;
  request.options.huber_scale = 1e6;
  request.options.rtol = 1e-8;
  request.options.atol = 1e-10;
  return identify_motor(request);
}

MotorLog simulated_log() {
  return simulate_excitation(model::plants::DcMotorParams{}, test_logs::short_chirp(), test_logs::sensors(true), {}, 21)
      .measured;
}

TEST(MotorCovariance, MatchesTheGaussNewtonCovarianceFromFiniteDifferences) {
  const MotorLog log = simulated_log();
  const MotorIdentificationResult r = fit(log);
  ASSERT_TRUE(r.covariance_available);
  const auto m = static_cast<Eigen::Index>(r.estimates.size());

  // Whitened residual Jacobian in (log p, offset) by central differences of the replay.
  ReplaySpec spec;
  spec.t = log.t;
  spec.input = log.input;
  spec.input_kind = log.input_kind;
  spec.fixed = r.params;
  spec.free = *r.options.free;
  spec.rtol = 1e-10;
  spec.atol = 1e-12;
  std::vector<double> theta;
  for (const auto& e : r.estimates) theta.push_back(std::log(e.estimate));
  const auto n = static_cast<Eigen::Index>(log.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2 * n, m + 1);
  constexpr double kStep = 1e-4;
  for (Eigen::Index j = 0; j < m; ++j) {
    std::vector<double> up = theta, down = theta;
    up[static_cast<size_t>(j)] += kStep;
    down[static_cast<size_t>(j)] -= kStep;
    const Eigen::MatrixXd dx = (replay_log(spec, up.data(), false).x - replay_log(spec, down.data(), false).x) / (2 * kStep);
    J.col(j).head(n) = dx.col(1) / kAngleNoise;   // angle rows (r = (y - yhat)/sigma: sign irrelevant for J^T J)
    J.col(j).tail(n) = dx.col(0) / kCurrentNoise; // current rows
  }
  J.col(m).head(n).setConstant(1.0 / kAngleNoise);  // the angle offset enters the angle rows only
  const Eigen::MatrixXd cov_theta = (J.transpose() * J).inverse().topLeftCorner(m, m);
  Eigen::VectorXd p(m);
  for (Eigen::Index j = 0; j < m; ++j) p[j] = r.estimates[static_cast<size_t>(j)].estimate;
  const Eigen::MatrixXd expected = p.asDiagonal() * cov_theta * p.asDiagonal();

  ASSERT_EQ(r.covariance.rows(), m);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < m; ++b) {
      const double scale = std::sqrt(expected(a, a) * expected(b, b));
      EXPECT_NEAR(r.covariance(a, b), expected(a, b), 0.02 * scale) << a << ", " << b;
    }
    // The reported std is the square root of the diagonal.
    EXPECT_NEAR(r.estimates[static_cast<size_t>(a)].std, std::sqrt(r.covariance(a, a)), 1e-12 * p[a]);
  }
  // The three are correlated (J with b through the speed, R with both through the current), so
  // the test sees the off-diagonal terms, not only the variances.
  EXPECT_GT(std::abs(expected(0, 2)) / std::sqrt(expected(0, 0) * expected(2, 2)), 0.05);
}

TEST(MotorCovariance, YamlHoldsTheEstimatesAndTheCovarianceExactly) {
  const MotorIdentificationResult r = fit(simulated_log());
  const std::string text = motor_covariance_yaml(r);
  const auto doc = model::config::ConfigDocument::load_string(text, "cov.yaml");
  const auto root = doc.root();
  EXPECT_THAT(root.get_list<std::string>("parameters"),
              ::testing::ElementsAre("inertia", "resistance", "viscous_friction"));
  const auto mean = root.get_numbers("mean", 3);
  const auto cov = root.get_numbers("covariance", 9);
  for (size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(mean[a], r.estimates[a].estimate);
    for (size_t b = 0; b < 3; ++b) EXPECT_EQ(cov[3 * a + b], r.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
  }
  EXPECT_THAT(root.get<std::string>("description"), ::testing::HasSubstr(r.source));
  doc.check_all_used();
}

TEST(MotorCovariance, ARankDeficientFitHasNoCovarianceToWrite) {
  MotorIdentificationResult r;
  r.source = "flat.csv";
  r.covariance_available = false;
  try {
    (void)motor_covariance_yaml(r);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("flat.csv"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("rank deficient"));
  }
}

}  // namespace
}  // namespace saccade::identification::motor
