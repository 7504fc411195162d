// The safety supervisor's check() does not allocate, on any of its paths (pass-through,
// velocity / acceleration clamps, braking, stale ramp-down, trip, latched re-trip), and a whole
// supervised loop cycle through the pan-tilt adapter does not either. Allocations are counted
// on the calling thread (../allocation_counter.hpp), as tests/hw/no_allocation_test.cpp does.
#include <gtest/gtest.h>

#include "tests/hw/allocation_counter.hpp"
#include "tests/hw/allocation_window.hpp"
#include "hw/fixed_rate_loop.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/safety/safety_supervisor.hpp"
#include "model/diagram_builder.hpp"
#include "safety_test_support.hpp"

namespace saccade::hw::safety {
namespace {

TEST(SafetyNoAllocation, CheckDoesNotAllocateOnAnyPath) {
  SACCADE_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  testing::AxisDevice dev;
  std::vector<LoopDevice*> devices{&dev};
  const AxisLimits l{-1.0, 1.0, 1.0, 2.0};
  SafetyConfig clamp = SafetyConfig::for_pan_tilt("pan_tilt", CommandKind::kVelocity, l, l);
  clamp.stale_timeout = 0.05;
  SafetyConfig trip = clamp;
  trip.limit_action = LimitAction::kTrip;
  SafetySupervisor a(clamp), b(trip);
  a.bind(devices);
  b.bind(devices);
  long count = -1;
  int stale = 0, braked = 0, trips = 0;
  {
    hw::testing::AllocationCounter counting;
    const double T = 0.01;
    for (int k = 0; k < 600; ++k) {
      // Alternate fast changes (clamps), a constant stretch (stale), then a fresh approach to
      // +1 rad (braking).
      const double request = k < 200 ? 3.0 * ((k % 2) ? 1 : -1) : (k < 400 ? 0.7 : 0.9 + 1e-6 * k);
      dev.set_angle(0, 0.002 * (k % 500));
      dev.command(0) = request;
      dev.command(1) = -request;
      (void)a.check(k * T, k == 0 ? 0.0 : T);
      if (a.state() == SupervisorState::kStale) ++stale;
      dev.command(0) = request;
      if (b.check(k * T, k == 0 ? 0.0 : T).tripped) ++trips;
    }
    braked = static_cast<int>(a.counters().braking_limited);
    b.reset_fault();
    count = counting.count();
  }
  EXPECT_GT(stale, 0);
  EXPECT_GT(braked, 0);
  EXPECT_GT(a.counters().velocity_clamps, 0);
  EXPECT_GT(trips, 1) << "a trip and latched re-trips were exercised";
  EXPECT_EQ(count, 0);
}

TEST(SafetyNoAllocation, SupervisedPanTiltCyclesDoNotAllocate) {
  SACCADE_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const double T = 0.002;
  FakeClock clock;
  PanTiltLoopDevice dev("pan_tilt", std::make_unique<testing::IdealPanTilt>(clock, testing::wide_limits()));
  const std::array<double, 2> rate{1.5, -0.5};  // clamped at 1 rad/s, braked near 0.5 rad
  model::DiagramBuilder b;
  b.add<testing::SettableRate>("source", T, &rate);
  b.export_output("rate_command", "source.rate_command");
  const AxisLimits l{-0.5, 0.5, 1.0, 5.0};
  const SafetyConfig sc = SafetyConfig::for_pan_tilt("pan_tilt", CommandKind::kVelocity, l, l);
  LoopConfig c;
  c.period = T;
  c.watchdog_thread = false;
  c.guard = SafetySupervisor::guard_rules(sc);
  hw::testing::StartCountingOnFirstRead start;
  FixedRateLoop loop(b.build(), {&start, &dev}, clock, c);
  auto owned = std::make_unique<SafetySupervisor>(sc);
  const SafetySupervisor& sup = *owned;
  loop.add_filter(std::move(owned));
  hw::testing::CountingWindow window(499);
  loop.set_observer(&window);
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(500);
  hw::testing::set_allocation_counting(false);
  EXPECT_EQ(r.reason, StopReason::kCompleted) << r.message;
  EXPECT_GT(sup.counters().braking_limited, 0);
  EXPECT_EQ(window.counted(), 0) << "allocations during cycles 0..499";
}

}  // namespace
}  // namespace saccade::hw::safety
