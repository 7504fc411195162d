// The real-time path does not allocate: heap allocations are counted while the loop runs
// its cycles, from the first device read of slot 0 (so the first cycle, which evaluates every
// block once and runs the first instant, is counted) to the last one, with a P controller on
// a SimulatedMotorDevice.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hw/fixed_rate_loop.hpp"
#include "hw/simulated_motor_device.hpp"
#include "loop_test_support.hpp"
#include "model/diagram_builder.hpp"
#include "tests/hw/allocation_counter.hpp"
#include "tests/hw/allocation_window.hpp"

namespace saccade::hw {
namespace {

class NoAllocation : public ::testing::TestWithParam<model::IntegrationMethod> {};

TEST_P(NoAllocation, NoCycleAllocatesTheFirstIncluded) {
  const double T = 0.002;
  FakeClock clock;
  SimulatedMotorDevice::Settings s;
  s.integrator.method = GetParam();
  SimulatedMotorDevice motor("motor", std::make_shared<testing::FirstOrderLag>(0.05), clock, s);
  model::DiagramBuilder b;
  b.add<testing::PController>("p", T, 0.5, 4.0);
  b.export_input("position", "p.position");
  b.export_output("voltage", "p.voltage");
  LoopConfig c;
  c.period = T;
  c.watchdog_thread = false;
  GuardRule rule;
  rule.signal = "motor.position";
  rule.min = -1.0;
  rule.max = 1.0;
  rule.max_rate = 100.0;
  c.guard.push_back(rule);
  testing::StartCountingOnFirstRead start;
  FixedRateLoop loop(b.build(), {&start, &motor}, clock, c);
  testing::CountingWindow window(499);
  loop.set_observer(&window);
  loop.configure();
  loop.activate();
  SACCADE_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const LoopResult r = loop.run(500);
  EXPECT_EQ(r.reason, StopReason::kCompleted);
  EXPECT_EQ(loop.stats().cycles, 500);
  EXPECT_EQ(window.counted(), 0) << "allocations during cycles 0..499";
}

// RK4 only: counted at the C-allocator level, SUNDIALS' CVODE makes a few malloc calls per
// integrate/re-initialise (about 3 per cycle here). That is inside the *simulated* plant, not
// the loop or the blocks; docs/fixed-rate-loop.md says so, and a real-time simulated device
// should use RK4.
INSTANTIATE_TEST_SUITE_P(Integrators, NoAllocation, ::testing::Values(model::IntegrationMethod::kRk4));

}  // namespace
}  // namespace saccade::hw
