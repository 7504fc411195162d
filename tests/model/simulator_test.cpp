// Simulator: CVODE and RK4 against closed forms, and Drake-style sample-and-hold semantics.
#include "model/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/diagram_builder.hpp"
#include "model/primitives/sources.hpp"
#include "model/recorder.hpp"
#include "tests/model/test_blocks.hpp"

namespace saccade::model {
namespace {

using testing::Counter;
using testing::FirstOrderLag;
using testing::Oscillator;
using testing::SampleDelay;

SimulatorConfig tight(IntegrationMethod m) {
  SimulatorConfig c;
  c.integrator.method = m;
  c.integrator.rtol = 1e-11;
  c.integrator.atol = 1e-13;
  c.integrator.rk4_step = 1e-4;
  return c;
}

class ClosedForms : public ::testing::TestWithParam<IntegrationMethod> {};

// tau x' = u - x with u = 1, x(0) = 0: x(t) = 1 - exp(-t / tau).
TEST_P(ClosedForms, FirstOrderLag) {
  DiagramBuilder b;
  b.add<ConstantSource>("one", Eigen::VectorXd::Ones(1), "1");
  b.add<FirstOrderLag>("lag", 0.05);
  b.connect("one.y", "lag.u");
  Simulator sim(b.build(), tight(GetParam()));
  for (double t : {0.01, 0.05, 0.2, 0.5}) {
    sim.advance_to(t);
    const double x = sim.context().state(1).xc[0];
    const double exact = 1.0 - std::exp(-t / 0.05);
    EXPECT_LT(std::abs(x - exact) / exact, 1e-6) << "t = " << t;
  }
}

// x'' = -w^2 x, x(0) = 1: x = cos(w t), after 10 periods x = 1 and x' = 0.
TEST_P(ClosedForms, UndampedOscillatorOverTenPeriods) {
  DiagramBuilder b;
  const double w = 2.0 * std::numbers::pi * 5.0;  // 5 Hz
  b.add<Oscillator>("osc", w, 1.0);
  Simulator sim(b.build(), tight(GetParam()));
  const double ten_periods = 10.0 / 5.0;
  sim.advance_to(0.25 / 5.0);  // a quarter period: x = 0, x' = -w
  EXPECT_LT(std::abs(sim.context().state(0).xc[0]), 1e-6);
  EXPECT_LT(std::abs(sim.context().state(0).xc[1] + w) / w, 1e-6);
  sim.advance_to(ten_periods);
  const Eigen::VectorXd& x = sim.context().state(0).xc;
  EXPECT_LT(std::abs(x[0] - 1.0), 1e-6);
  EXPECT_LT(std::abs(x[1]) / w, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Methods, ClosedForms,
                         ::testing::Values(IntegrationMethod::kBdf, IntegrationMethod::kAdams, IntegrationMethod::kRk4),
                         [](const auto& info) { return to_string(info.param); });

// Drake's discrete_systems example: x[n+1] = x[n] + 1, y[n] = 10 x[n], x[0] = 0 at 50 Hz.
// At t_n = 0.02 n the held output is y[n] = 10 n, t = 0 included.
TEST(SampleAndHold, TextbookSequenceAtTheSampleInstants) {
  DiagramBuilder b;
  b.add<Counter>("counter", Period{0.02, 0.0});
  Simulator sim(b.build());
  Recorder rec(sim, Period{0.02, 0.0}, {"counter.y"});
  sim.advance_to(0.2 + 1e-9);
  ASSERT_EQ(rec.times().size(), 11u);
  for (size_t n = 0; n < rec.times().size(); ++n) {
    EXPECT_NEAR(rec.times()[n], 0.02 * static_cast<double>(n), 1e-15);
    EXPECT_DOUBLE_EQ(rec.column("counter.y")[n], 10.0 * static_cast<double>(n));
  }
  EXPECT_EQ(sim.update_count(0), 11);
}

// A sampled clock is the instant plus its offset at each sample and holds between samples (a
// Recorder at 0.01 s sees each 0.03 s sample three times).
TEST(SampleAndHold, ClockSourceHoldsTheSampleInstantPlusItsOffset) {
  DiagramBuilder b;
  b.add<ClockSource>("clock", -0.005, Period{0.03, 0.0});
  Simulator sim(b.build());
  Recorder rec(sim, Period{0.01, 0.0}, {"clock.y"});
  sim.advance_to(0.12 + 1e-9);
  ASSERT_EQ(rec.times().size(), 13u);
  for (size_t n = 0; n < rec.times().size(); ++n) {
    const double last_sample = 0.03 * static_cast<double>(n / 3);
    EXPECT_NEAR(rec.column("clock.y")[n], last_sample - 0.005, 1e-12) << "t = " << rec.times()[n];
  }
  EXPECT_THROW(ClockSource(std::nan(""), Period{0.03, 0.0}), std::invalid_argument);
  EXPECT_THROW(ClockSource(0.0, Period{0.0, 0.0}), std::invalid_argument);
}

// 0.015 s does not divide 10 s: instants 0, 0.015, ..., 666 * 0.015 = 9.99 s, i.e. 667 of them.
TEST(SampleAndHold, NonDividingPeriodRunsToTheEndWithoutStalling) {
  DiagramBuilder b;
  b.add<Counter>("counter", Period{0.015, 0.0});
  Simulator sim(b.build());
  sim.advance_to(10.0);
  EXPECT_EQ(sim.update_count(0), 667);
  EXPECT_DOUBLE_EQ(sim.time(), 10.0);
  EXPECT_DOUBLE_EQ(sim.context().state(0).xd[0], 667.0);
}

// 500 Hz and 30 Hz in one diagram, each block recording the instants it is updated at.
class InstantLogger final : public Block {
 public:
  InstantLogger(Period p, std::vector<double>* log) : period_(p), log_(log) { declare_discrete_state(1); declare_output(PortSpec::vector("y", 1, "1")); }
  std::optional<Period> period() const override { return period_; }
  void update(double t, const BlockState& x, const InputPorts&, Eigen::Ref<Eigen::VectorXd> xd_next) const override {
    log_->push_back(t);
    xd_next[0] = x.xd[0] + 1.0;
  }
  void output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const override { y[0][0] = x.xd[0]; }
  bool direct_feedthrough(int, int) const override { return false; }

 private:
  Period period_;
  std::vector<double>* log_;
};

TEST(SampleAndHold, TwoRatesFireAtExactlyTheirInstants) {
  std::vector<double> fast, slow;
  DiagramBuilder b;
  b.add<InstantLogger>("fast", Period{1.0 / 500.0, 0.0}, &fast);
  b.add<InstantLogger>("slow", Period{1.0 / 30.0, 0.0}, &slow);
  b.add<FirstOrderLag>("lag", 0.1);  // continuous state, so CVODE runs between the instants
  b.connect("fast.y", "lag.u");
  Simulator sim(b.build());
  sim.advance_to(1.0);
  ASSERT_EQ(fast.size(), 500u);
  ASSERT_EQ(slow.size(), 30u);
  for (size_t k = 0; k < fast.size(); ++k) EXPECT_DOUBLE_EQ(fast[k], static_cast<double>(k) / 500.0);
  for (size_t k = 0; k < slow.size(); ++k) EXPECT_DOUBLE_EQ(slow[k], static_cast<double>(k) / 30.0);
}

// A lag driven by a held staircase u = k on [k T, (k+1) T): exact solution piecewise, which
// only comes out right if CVODE stops and re-initialises at every instant.
TEST(SampleAndHold, ContinuousBlockSeesZeroOrderHoldAndCvodeReinitialises) {
  const double T = 0.01, tau = 0.02;
  DiagramBuilder b;
  b.add<Counter>("counter", Period{T, 0.0});  // y = 10 k on [k T, (k+1) T)
  b.add<FirstOrderLag>("lag", tau);
  b.connect("counter.y", "lag.u");
  Simulator sim(b.build(), tight(IntegrationMethod::kBdf));
  sim.advance_to(0.1);
  double x = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double u = 10.0 * k;
    x = u + (x - u) * std::exp(-T / tau);
  }
  EXPECT_LT(std::abs(sim.context().state(1).xc[0] - x) / x, 1e-6);
  // One reset at start plus one per instant whose held value changed (k = 1 .. 9).
  EXPECT_EQ(sim.integrator_stats().resets, 10);
}

// Two chained sampled blocks at the same rate: each adds one sample of delay.
TEST(SampleAndHold, ChainedSampledBlocksSeePreUpdateValues) {
  DiagramBuilder b;
  b.add<Counter>("counter", Period{0.1, 0.0});
  b.add<SampleDelay>("delay", Period{0.1, 0.0});
  b.connect("counter.y", "delay.u");
  Simulator sim(b.build());
  Recorder rec(sim, Period{0.1, 0.0}, {"counter.y", "delay.y"});
  sim.advance_to(0.45);
  // delay.y at t_k holds what counter.y was at t_{k-1}.
  const std::vector<double> counter{0, 10, 20, 30, 40}, delayed{0, 0, 10, 20, 30};
  EXPECT_EQ(rec.column("counter.y"), counter);
  EXPECT_EQ(rec.column("delay.y"), delayed);
}

TEST(SampleAndHold, AdvanceInPiecesEqualsAdvanceAtOnce) {
  auto run = [](std::vector<double> stops) {
    DiagramBuilder b;
    b.add<Counter>("counter", Period{0.02, 0.0});
    b.add<FirstOrderLag>("lag", 0.05);
    b.connect("counter.y", "lag.u");
    Simulator sim(b.build());
    for (double t : stops) sim.advance_to(t);
    return std::pair{sim.context().state(0).xd[0], sim.context().state(1).xc[0]};
  };
  const auto once = run({1.0});
  const auto pieces = run({0.2, 0.4, 0.5, 1.0});
  EXPECT_EQ(once.first, pieces.first);
  EXPECT_NEAR(once.second, pieces.second, 1e-7 * std::abs(once.second));
}

}  // namespace
}  // namespace saccade::model
