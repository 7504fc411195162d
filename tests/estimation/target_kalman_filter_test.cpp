// Tests of the target Kalman filter: the steady-state gain against Kalata's closed form,
// zero steady-state error and an exact latency-compensating prediction on a constant-velocity
// target, the alpha-beta steady-state error on a circular target, coasting and reset, the hold
// mode, topology and bad parameters.
#include "estimation/target_kalman_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "tests/support/one_step_check.hpp"

namespace saccade::estimation {
namespace {

// Kalata (1984): for the discrete white-noise-acceleration model the steady-state gain is
// K = [alpha, beta / T] with lambda = sigma_a T^2 / sigma_r,
//   alpha = -(lambda^2 + 8 lambda - (lambda + 4) sqrt(lambda^2 + 8 lambda)) / 8
//   beta  = (lambda^2 + 4 lambda - lambda sqrt(lambda^2 + 8 lambda)) / 4.
TEST(TargetKalmanFilter, SteadyStateGainIsKalatasClosedForm) {
  for (const double sigma_a : {5.0, 50.0, 400.0}) {
    const double T = 0.002, sigma_r = 1e-3;
    const AxisNoise noise{sigma_a, sigma_r};
    AxisFilter f{0.0, 0.0, 1.0, 0.0, 1.0};
    Eigen::Vector2d K;
    for (int k = 0; k < 20000; ++k) f = correct(predict(f, noise, T), noise, 0.0, &K);
    const double lambda = sigma_a * T * T / sigma_r;
    const double root = std::sqrt(lambda * lambda + 8.0 * lambda);
    const double alpha = -(lambda * lambda + 8.0 * lambda - (lambda + 4.0) * root) / 8.0;
    const double beta = (lambda * lambda + 4.0 * lambda - lambda * root) / 4.0;
    EXPECT_NEAR(K[0], alpha, 1e-9) << "sigma_a " << sigma_a;
    EXPECT_NEAR(K[1], beta / T, 1e-6) << "sigma_a " << sigma_a;
  }
}

struct Harness {
  model::PortValue pos, valid;
  std::array<const model::PortValue*, 2> ptrs{&pos, &valid};
  std::array<model::PortValue, 4> out;
  Harness() {
    for (int i = 0; i < 3; ++i) out[static_cast<size_t>(i)].vector.resize(3);
    out[3].vector.resize(1);
  }
  // One instant: output, then update (the simulator's order).
  void step(const TargetFilterBlock& b, model::BlockState& x, const Eigen::Vector3d& p, bool is_valid) {
    pos.vector = p;
    valid.vector = Eigen::VectorXd::Constant(1, is_valid ? 1.0 : 0.0);
    const model::InputPorts u(std::span<const model::PortValue* const>(ptrs.data(), 2));
    model::OutputPorts y(out);
    b.output(0.0, x, u, y);
    Eigen::VectorXd next = x.xd;
    b.update(0.0, x, u, next);
    x.xd = next;
  }
  Eigen::Vector3d prediction() const { return out[0].vector; }
  Eigen::Vector3d velocity() const { return out[1].vector; }
  Eigen::Vector3d estimate() const { return out[2].vector; }
  bool ok() const { return out[3].vector[0] > 0.5; }
};

TEST(TargetKalmanFilter, ConstantVelocityTargetHasZeroSteadyStateErrorAndAnExactPrediction) {
  TargetFilterParams p;
  p.lead = 0.003;
  const TargetFilterBlock b(p);
  model::BlockState x = b.initial_state();
  Harness h;
  const Eigen::Vector3d p0(0.01, -0.02, 0.3), v(0.4, -0.3, 2.0);
  for (int k = 0; k <= 1500; ++k) h.step(b, x, p0 + v * (k * p.period), true);
  const Eigen::Vector3d truth = p0 + v * (1500 * p.period);
  EXPECT_LT((h.estimate() - truth).norm(), 1e-9);
  EXPECT_LT((h.velocity() - v).norm(), 1e-7);
  EXPECT_LT((h.prediction() - (truth + v * p.lead)).norm(), 1e-9);
  EXPECT_TRUE(h.ok());
}

// A target on a circle (Zhao et al.'s Fig. 9: 30 mm at 5 rev/s) through the constant-velocity
// filter: in steady state the filter is the alpha-beta filter with Kalata's gains, a linear
// recursion s_k = A s_{k-1} + K z_k, A = (I - K H) F, whose prediction p + L v answers
// z_k = R e^{j w k T} with G(e^{jwT}) R e^{j w k T}, G(q) = [1 L] (q I - A)^-1 K q. The truth at
// the predicted instant is R e^{j w (k T + L)}, so the prediction misses the circle by the
// constant R |G(e^{jwT}) - e^{j w L}| (x and y are the real and imaginary parts).
TEST(TargetKalmanFilter, CircularTargetHasTheAlphaBetaFiltersSteadyStateError) {
  TargetFilterParams p;
  p.noise = {AxisNoise{50.0, 5e-4}, AxisNoise{50.0, 5e-4}, AxisNoise{50.0, 5e-3}};  // configs/zhao2011/rotation.yaml
  p.lead = 0.0025;
  p.gate_sigma = 0.0;
  const TargetFilterBlock b(p);
  model::BlockState x = b.initial_state();
  Harness h;
  const double R = 0.03, w = 2.0 * std::numbers::pi * 5.0, T = p.period, L = p.lead;
  const auto circle = [&](double t) { return Eigen::Vector3d(R * std::cos(w * t), R * std::sin(w * t), 0.35); };
  // By hand: Kalata's gains and the complex frequency response.
  const double lambda = 50.0 * T * T / 5e-4, root = std::sqrt(lambda * lambda + 8.0 * lambda);
  const double alpha = -(lambda * lambda + 8.0 * lambda - (lambda + 4.0) * root) / 8.0;
  const double beta = (lambda * lambda + 4.0 * lambda - lambda * root) / 4.0;
  const Eigen::Matrix2d F{{1.0, T}, {0.0, 1.0}};
  const Eigen::Vector2d K(alpha, beta / T);
  const Eigen::Matrix2d A = (Eigen::Matrix2d::Identity() - K * Eigen::RowVector2d(1.0, 0.0)) * F;
  const std::complex<double> q = std::polar(1.0, w * T);
  const Eigen::Matrix2cd M = q * Eigen::Matrix2cd::Identity() - A.cast<std::complex<double>>();
  const Eigen::Vector2cd s = M.inverse() * (K.cast<std::complex<double>>() * q);
  const std::complex<double> G = s[0] + L * s[1];
  const double expected = R * std::abs(G - std::polar(1.0, w * L));
  ASSERT_GT(expected, 1e-4);  // the constant-velocity model does lag on a circle
  double lo = 1e9, hi = 0.0;
  for (int k = 0; k <= 5000; ++k) {
    h.step(b, x, circle(k * T), true);
    if (k >= 4900) {
      const double e = (h.prediction() - circle(k * T + L)).head<2>().norm();
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
  }
  EXPECT_NEAR(lo, expected, 1e-6 * expected + 1e-12);
  EXPECT_NEAR(hi, expected, 1e-6 * expected + 1e-12);
  ::testing::Test::RecordProperty("circle_prediction_error_m", std::to_string(expected));
}

TEST(TargetKalmanFilter, CoastsOnThePredictionAndResetsAfterMaxCoast) {
  TargetFilterParams p;
  p.lead = 0.0;
  p.max_coast = 3;
  const TargetFilterBlock b(p);
  model::BlockState x = b.initial_state();
  Harness h;
  const Eigen::Vector3d p0(0.0, 0.0, 0.5), v(1.0, 0.0, 0.0);
  for (int k = 0; k <= 1000; ++k) h.step(b, x, p0 + v * (k * p.period), true);
  for (int j = 1; j <= 3; ++j) {
    h.step(b, x, Eigen::Vector3d::Zero(), false);
    EXPECT_TRUE(h.ok());
    EXPECT_NEAR(h.estimate().x(), (1000 + j) * p.period, 1e-7);  // p + v T per coasted sample
  }
  h.step(b, x, Eigen::Vector3d::Zero(), false);
  EXPECT_FALSE(h.ok());
  EXPECT_TRUE(std::isnan(h.prediction().x()));
  h.step(b, x, Eigen::Vector3d(0.1, 0.2, 0.3), true);  // re-initialised at the measurement
  EXPECT_TRUE(h.ok());
  EXPECT_EQ(h.estimate(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(h.velocity(), Eigen::Vector3d::Zero());
}

TEST(TargetKalmanFilter, InnovationGateRejectsAnOutlierAndCoasts) {
  TargetFilterParams p;
  p.lead = 0.0;
  p.gate_sigma = 6.0;
  const TargetFilterBlock b(p);
  model::BlockState x = b.initial_state();
  Harness h;
  const Eigen::Vector3d p0(0.0, 0.0, 0.5), v(1.0, 0.0, 0.0);
  for (int k = 0; k <= 1000; ++k) h.step(b, x, p0 + v * (k * p.period), true);
  // A 0.3 m jump in depth is hundreds of sigma away (sigma_r = 1 mm): rejected, the estimate is
  // the constant-velocity prediction p0 + v (1001 T).
  h.step(b, x, p0 + v * (1001 * p.period) + Eigen::Vector3d(0.0, 0.0, 0.3), true);
  EXPECT_NEAR(h.estimate().x(), 1001 * p.period, 1e-7);
  EXPECT_NEAR(h.estimate().z(), 0.5, 1e-7);
  // A consistent measurement is accepted again.
  h.step(b, x, p0 + v * (1002 * p.period), true);
  EXPECT_NEAR(h.estimate().x(), 1002 * p.period, 1e-7);
}

TEST(TargetKalmanFilter, HoldModeOutputsTheLastMeasurement) {
  TargetFilterParams p;
  p.mode = TargetFilterMode::kHold;
  const TargetFilterBlock b(p);
  model::BlockState x = b.initial_state();
  Harness h;
  h.step(b, x, Eigen::Vector3d(1, 2, 3), false);
  EXPECT_FALSE(h.ok());
  h.step(b, x, Eigen::Vector3d(0.1, 0.2, 0.3), true);
  EXPECT_TRUE(h.ok());
  EXPECT_EQ(h.prediction(), Eigen::Vector3d(0.1, 0.2, 0.3));
  h.step(b, x, Eigen::Vector3d(9, 9, 9), false);
  EXPECT_EQ(h.prediction(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(h.velocity(), Eigen::Vector3d::Zero());
}

TEST(TargetKalmanFilter, Topology) {
  const TargetFilterBlock b(TargetFilterParams{});
  ASSERT_EQ(b.num_inputs(), 2);
  EXPECT_EQ(b.input_ports()[0].name, "position");
  EXPECT_EQ(b.input_ports()[0].unit, "m");
  EXPECT_EQ(b.input_ports()[1].name, "valid");
  ASSERT_EQ(b.num_outputs(), 4);
  EXPECT_EQ(b.output_ports()[0].name, "prediction");
  EXPECT_EQ(b.output_ports()[1].unit, "m/s");
  EXPECT_EQ(b.output_ports()[3].name, "valid");
  EXPECT_EQ(b.num_discrete_states(), TargetFilterBlock::kStateSize);
  EXPECT_TRUE(b.direct_feedthrough(0, 0));
}

TEST(TargetKalmanFilter, RejectsBadParameters) {
  TargetFilterParams p;
  p.lead = -1.0;
  try {
    const TargetFilterBlock b(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("TargetFilterParams.lead"), std::string::npos) << e.what();
  }
  p = TargetFilterParams{};
  p.noise[2].sigma_r = 0.0;
  EXPECT_THROW(TargetFilterBlock{p}, std::invalid_argument);
}

// One filter step gives what output() then update() give: before the first measurement (NaN
// outputs), while measured, and coasting on an invalid one.
TEST(TargetKalmanFilter, OneStepEqualsOutputThenUpdate) {
  const TargetFilterBlock b(TargetFilterParams{});
  std::vector<std::vector<Eigen::VectorXd>> inputs;
  for (int k = 0; k < 10; ++k) {
    const bool valid = k != 0 && k != 6;
    inputs.push_back({Eigen::Vector3d(0.01 * k, -0.002 * k, 0.4), Eigen::VectorXd::Constant(1, valid ? 1.0 : 0.0)});
  }
  test_support::expect_one_step_equals_output_then_update(b, inputs, TargetFilterParams{}.period);
}

}  // namespace
}  // namespace saccade::estimation

namespace saccade::estimation {
namespace {

// Constant-acceleration model by hand: s = [1, 2, 3], T = 0.5, F s = [1 + 1 + 0.375, 2 + 1.5, 3];
// from P = 0 the predicted covariance is Q = (sigma_j T)^2 G G^T with G = [0.125, 0.5, 1] and
// sigma_j T = 1; with sigma_r = 0.125 the innovation variance is Q00 + 0.015625 = 0.03125, so
// K = Q.col(0) / 0.03125 = [0.5, 2, 4].
TEST(TargetKalmanFilterConstantAcceleration, OnePredictAndCorrectByHand) {
  AxisFilterCA f;
  f.s << 1.0, 2.0, 3.0;
  const AxisFilterCA p = predict(f, 2.0, 0.5);
  EXPECT_DOUBLE_EQ(p.s[0], 2.375);
  EXPECT_DOUBLE_EQ(p.s[1], 3.5);
  EXPECT_DOUBLE_EQ(p.s[2], 3.0);
  EXPECT_DOUBLE_EQ(p.P(0, 0), 0.015625);
  EXPECT_DOUBLE_EQ(p.P(0, 1), 0.0625);
  EXPECT_DOUBLE_EQ(p.P(0, 2), 0.125);
  EXPECT_DOUBLE_EQ(p.P(2, 2), 1.0);
  Eigen::Vector3d K;
  const AxisFilterCA c = correct(p, 0.125, 2.375 + 0.1, &K);
  EXPECT_DOUBLE_EQ(K[0], 0.5);
  EXPECT_DOUBLE_EQ(K[1], 2.0);
  EXPECT_DOUBLE_EQ(K[2], 4.0);
  EXPECT_DOUBLE_EQ(c.s[0], 2.375 + 0.05);
  EXPECT_DOUBLE_EQ(c.s[2], 3.0 + 0.4);
  // (I - K H) P^-: the position variance halves.
  EXPECT_DOUBLE_EQ(c.P(0, 0), 0.0078125);
}

// A target under constant acceleration a (the near end of Fig. 10's motion, 79 m/s^2): the
// constant-velocity filter lags it by the alpha-beta filter's steady-state bias
// (1 - alpha) a T^2 / beta (alpha, beta from Kalata's closed form), the constant-acceleration
// filter follows it without bias and predicts p(t + L) = p + L v + L^2 a / 2 exactly.
TEST(TargetKalmanFilterConstantAcceleration, ConstantAccelerationIsFollowedWithoutTheVelocityModelsBias) {
  const double T = 0.002, a = 79.0, L = 0.0025, sigma_a = 100.0, sigma_r = 0.005;
  auto run = [&](MotionModel model, Eigen::Vector3d* prediction, double* t_end) {
    TargetFilterParams p;
    p.noise.fill(AxisNoise{sigma_a, sigma_r});
    p.motion_model = model;
    p.lead = L;
    const TargetFilterBlock b(p);
    model::BlockState x = b.initial_state();
    Harness h;
    Eigen::Vector3d est = Eigen::Vector3d::Zero();
    const int n = 6000;
    for (int k = 0; k <= n; ++k) {
      const double t = k * T;
      h.step(b, x, Eigen::Vector3d(0.0, 0.0, 0.5 * a * t * t), true);
      est = h.estimate();
      *prediction = h.prediction();
      *t_end = t;
    }
    return est;
  };
  Eigen::Vector3d pred_cv, pred_ca;
  double t = 0.0;
  const Eigen::Vector3d cv = run(MotionModel::kConstantVelocity, &pred_cv, &t);
  const Eigen::Vector3d ca = run(MotionModel::kConstantAcceleration, &pred_ca, &t);
  const double truth = 0.5 * a * t * t;
  const double lambda = sigma_a * T * T / sigma_r;
  const double root = std::sqrt(lambda * lambda + 8.0 * lambda);
  const double alpha = -(lambda * lambda + 8.0 * lambda - (lambda + 4.0) * root) / 8.0;
  const double beta = (lambda * lambda + 4.0 * lambda - lambda * root) / 4.0;
  const double bias = (1.0 - alpha) * a * T * T / beta;
  EXPECT_NEAR(truth - cv.z(), bias, 1e-3 * bias);
  EXPECT_GT(bias, 1e-3);  // a millimetre and more: the lag the constant-acceleration model removes
  EXPECT_NEAR(ca.z(), truth, 1e-9 * truth);
  EXPECT_NEAR(pred_ca.z(), 0.5 * a * (t + L) * (t + L), 1e-9 * truth);
}

}  // namespace
}  // namespace saccade::estimation
