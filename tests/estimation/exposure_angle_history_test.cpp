// ExposureAngleHistory: the unit's angles at a past instant from its reads at earlier cycles,
// against the analytic angles of a unit turning at a constant rate and at a constant
// acceleration (the cubic Hermite interpolant is exact for both), before enough reads exist
// (the oldest read held), at age 0 (the current read) and its parameter checks.
#include "estimation/exposure_angle_history.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <vector>

namespace saccade::estimation {
namespace {

// Feeds (angle, rate) at t to `block`, returns its outputs and advances its state.
class Harness {
 public:
  explicit Harness(const ExposureAngleHistory& block, int outputs)
      : block_(block), x_(block.initial_state()), outputs_(outputs) {}
  std::vector<Eigen::Vector2d> step(double t, const Eigen::Vector2d& angle, const Eigen::Vector2d& rate) {
    std::array<model::PortValue, 2> in;
    in[0].vector = angle;
    in[1].vector = rate;
    std::array<const model::PortValue*, 2> ptrs{&in[0], &in[1]};
    const model::InputPorts u(std::span<const model::PortValue* const>(ptrs.data(), 2));
    std::vector<model::PortValue> out(static_cast<size_t>(outputs_));
    for (auto& o : out) o.vector = Eigen::VectorXd::Zero(2);
    model::OutputPorts y(std::span<model::PortValue>(out.data(), out.size()));
    block_.output(t, x_, u, y);
    Eigen::VectorXd next = x_.xd;
    block_.update(t, x_, u, next);
    x_.xd = next;
    std::vector<Eigen::Vector2d> r;
    for (const auto& o : out) r.emplace_back(o.vector);
    return r;
  }

 private:
  const ExposureAngleHistory& block_;
  model::BlockState x_;
  int outputs_;
};

// A frame of latency L = T and the exposure's middle L + e/2 (T = 1/30 s, e = 1/60 s).
constexpr double kT = 1.0 / 30.0, kE = 1.0 / 60.0;

ExposureAngleHistoryParams frame_latency_params() {
  ExposureAngleHistoryParams p;
  p.period = kT;
  p.ages = {kT, kT + 0.5 * kE, 0.0};
  return p;
}

void expect_exact(const std::function<Eigen::Vector2d(double)>& q, const std::function<Eigen::Vector2d(double)>& r) {
  const auto p = frame_latency_params();
  ASSERT_EQ(p.capacity(), 3);  // ceil((T + e/2) / T) + 1
  const ExposureAngleHistory block(p);
  Harness h(block, 3);
  for (int k = 0; k < 8; ++k) {
    const double t = k * kT;
    const auto out = h.step(t, q(t), r(t));
    EXPECT_EQ(out[2], q(t)) << "age 0 is the current read, k = " << k;
    if (k == 0) {
      // Nothing read before t = 0: the unit stood at its first read.
      EXPECT_EQ(out[0], q(0.0));
      EXPECT_EQ(out[1], q(0.0));
      continue;
    }
    // One frame ago is the read of the last cycle, exactly.
    EXPECT_NEAR((out[0] - q(t - kT)).norm(), 0.0, 1e-15) << k;
    if (k >= 2) {
      EXPECT_NEAR((out[1] - q(t - kT - 0.5 * kE)).norm(), 0.0, 1e-14) << k;
    } else {
      EXPECT_EQ(out[1], q(0.0));  // older than the first read
    }
  }
}

TEST(ExposureAngleHistory, AConstantRateIsInterpolatedExactly) {
  // q(t) = (0.1, -0.05) + (0.6, -0.2) t: one frame ago is q - (0.02, -0.006666...).
  const Eigen::Vector2d q0(0.1, -0.05), w(0.6, -0.2);
  expect_exact([&](double t) -> Eigen::Vector2d { return q0 + w * t; }, [&](double) -> Eigen::Vector2d { return w; });
}

TEST(ExposureAngleHistory, AConstantAccelerationIsInterpolatedExactly) {
  // q = a t^2 / 2 (a quadratic: the cubic Hermite interpolant of its values and rates is itself).
  const Eigen::Vector2d a(3.0, -1.5);
  expect_exact([&](double t) -> Eigen::Vector2d { return 0.5 * a * t * t; },
               [&](double t) -> Eigen::Vector2d { return a * t; });
}

TEST(ExposureAngleHistory, HandValueBetweenTwoReads) {
  // Reads (t = 0: q = 0, r = 0), (t = 0.1: q = 0.1, r = 2) with h = 0.1, age 0.05 (s = 1/2):
  // q = h00 0 + h10 0.1 0 + h01 0.1 + h11 0.1 2 = 0.5 * 0.1 + (-0.125) * 0.2 = 0.025.
  ExposureAngleHistoryParams p;
  p.period = 0.1;
  p.ages = {0.05};
  const ExposureAngleHistory block(p);
  Harness h(block, 1);
  (void)h.step(0.0, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0));
  const auto out = h.step(0.1, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(2.0, 0.0));
  EXPECT_NEAR(out[0][0], 0.025, 1e-15);
  EXPECT_EQ(out[0][1], 0.0);
}

TEST(ExposureAngleHistory, RejectsBadParameters) {
  ExposureAngleHistoryParams p;
  p.ages = {};
  EXPECT_THROW(ExposureAngleHistory{p}, std::invalid_argument);
  p.ages = {-0.01};
  EXPECT_THROW(ExposureAngleHistory{p}, std::invalid_argument);
  p.ages = {std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW(ExposureAngleHistory{p}, std::invalid_argument);
  p.ages = {0.03};
  p.period = 0.0;
  EXPECT_THROW(ExposureAngleHistory{p}, std::invalid_argument);
}

}  // namespace
}  // namespace saccade::estimation
