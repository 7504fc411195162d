// The stalled-axis rule (hw/safety/stall_rule.hpp) on hand-made sequences, then inside the
// supervisor on a device whose angle never changes (a deterministic FakeClock loop), with the
// trip slot computed by hand.
#include "hw/safety/stall_rule.hpp"

#include <gtest/gtest.h>

#include "../loop_test_support.hpp"
#include "hw/fixed_rate_loop.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/safety/safety_supervisor.hpp"
#include "model/diagram_builder.hpp"
#include "safety_test_support.hpp"

namespace saccade::hw::safety {
namespace {

constexpr StallParams kParams{0.1, 0.05};  // t_stall 0.1 s, r_min 0.05 rad/s -> s_tol 2.5 mrad

TEST(StallRule, ToleranceIsHalfTheLeastDistanceCommanded) { EXPECT_DOUBLE_EQ(kParams.tolerance(), 0.0025); }

TEST(StallRule, StillAxisCommandedThroughTheWholeWindowStalls) {
  StallRule r;
  // k = 0 starts the window at t = 0; commanded from then on, the axis never moves.
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(r.update(kParams, 0.01 * k, 0.3, 1)) << k;
  EXPECT_TRUE(r.update(kParams, 0.10, 0.3, 1));  // 0.10 - 0 >= t_stall
}

TEST(StallRule, MovingAxisNeverStalls) {
  StallRule r;
  // 0.05 rad/s exactly: 0.5 mrad a cycle, 2.5 mrad after 5 cycles: the window restarts then.
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(r.update(kParams, 0.01 * k, 0.0005 * k, 1)) << k;
}

TEST(StallRule, ACycleNotCommandedRestartsTheWindow) {
  StallRule r;
  for (int k = 0; k < 9; ++k) EXPECT_FALSE(r.update(kParams, 0.01 * k, 0.0, 1));
  EXPECT_FALSE(r.update(kParams, 0.09, 0.0, 0));  // window restarts at 0.09
  for (int k = 10; k < 19; ++k) EXPECT_FALSE(r.update(kParams, 0.01 * k, 0.0, 1)) << k;
  EXPECT_TRUE(r.update(kParams, 0.19, 0.0, 1));
}

TEST(StallRule, ACommandThatChangesSignRestartsTheWindow) {
  // A velocity loop chattering (+, -, +, ...) moves a healthy axis back and forth within s_tol:
  // every sign change restarts the window, so it never stalls; the same still axis commanded
  // one way throughout stalls after t_stall (the first test).
  StallRule r;
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(r.update(kParams, 0.01 * k, 0.001 * (k % 2), k % 2 == 0 ? 1 : -1)) << k;
  // Two cycles one way, then the other way for the whole window: the window starts at the
  // sign change (t = 1.02) and the stall is at 1.02 + t_stall.
  StallRule s;
  EXPECT_FALSE(s.update(kParams, 1.00, 0.0, 1));
  EXPECT_FALSE(s.update(kParams, 1.01, 0.0, 1));
  for (int k = 2; k < 12; ++k) EXPECT_FALSE(s.update(kParams, 1.0 + 0.01 * k, 0.0, -1)) << k;
  EXPECT_TRUE(s.update(kParams, 1.12, 0.0, -1));
}

TEST(StallRule, SlowCreepBelowTheToleranceStillStalls) {
  StallRule r;
  // 0.2 mrad a cycle: 2.0 mrad after 10 cycles < 2.5 mrad.
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(r.update(kParams, 0.01 * k, 0.0002 * k, 1)) << k;
  EXPECT_TRUE(r.update(kParams, 0.10, 0.0020, 1));
  EXPECT_NEAR(r.moved(0.0020), 0.0020, 1e-15);
}

TEST(StallRule, OffWhenTheTimeIsZero) {
  StallRule r;
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(r.update(StallParams{0.0, 0.05}, 0.01 * k, 0.0, 1));
}

using hw::testing::ProbeDevice;

// A FakeClock loop at T = 10 ms requesting 0.5 rad/s of a unit whose angle never changes, under
// a supervisor with kParams (a_max 100 rad/s^2, so the request passes in one cycle).
struct StillUnitLoop {
  static constexpr double kT = 0.01;
  FakeClock clock;
  ProbeDevice unit{"pan_tilt", {model::PortSpec::vector("rate_command", 2, "rad/s")}, {model::PortSpec::vector("angle", 2, "rad")}};
  std::array<double, 2> rate{0.5, 0.0};
  FixedRateLoop loop{testing::constant_rate(kT, &rate), {&unit}, clock, loop_config()};
  SafetySupervisor& supervisor = add_supervisor(loop);

  static LoopConfig loop_config() {
    LoopConfig c;
    c.period = kT;
    c.watchdog_thread = false;
    return c;
  }
  static SafetySupervisor& add_supervisor(FixedRateLoop& loop) {
    const AxisLimits l{-1.0, 1.0, 2.0, 100.0};
    SafetyConfig sc = SafetyConfig::for_pan_tilt("pan_tilt", CommandKind::kVelocity, l, l);
    sc.stall = kParams;
    auto owned = std::make_unique<SafetySupervisor>(sc);
    SafetySupervisor& s = *owned;
    loop.add_filter(std::move(owned));
    return s;
  }
  LoopResult run() {
    loop.configure();
    loop.activate();
    return loop.run(1000);
  }
};

TEST(StallRule, SupervisorTripsAStillUnitAtTheHandComputedSlot) {
  // T = 10 ms, rate 0.5 rad/s requested, a_max 100 rad/s^2. The supervisor's first output is
  // 0 (u_prev = 0, dt = 0), the second 0.5. The rule sees u_{k-1}: not commanded at k = 0, 1
  // (the window restarts at t = 0.01), commanded from k = 2; stall when t_k - 0.01 >= 0.1:
  // k = 11. The unit's angle never changes.
  StillUnitLoop rig;
  SafetySupervisor& supervisor = rig.supervisor;
  ProbeDevice& unit = rig.unit;
  const double T = StillUnitLoop::kT;
  const LoopResult r = rig.run();
  EXPECT_EQ(r.reason, StopReason::kGuard);
  EXPECT_EQ(r.slot, 11);
  // (s_tol prints as the double nearest 0.5 * 0.05 * 0.1, which may carry trailing digits.)
  EXPECT_EQ(r.message.rfind("supervisor: axis 'pan' stalled: commanded to move for 0.1 s but moved less than 0.0025", 0), 0u)
      << r.message;
  EXPECT_NE(r.message.find("rad (unpowered, blocked or ignoring its goals)"), std::string::npos) << r.message;
  EXPECT_EQ(supervisor.counters().stalls, 1);
  EXPECT_TRUE(supervisor.faulted());
  // The loop's guard stop deactivates the unit: kInactive, not kFault (the loop latches the
  // fault on actuators and on a failing device; this probe is neither, and the latched fault
  // lives in the supervisor, which needs the explicit reset).
  EXPECT_EQ(unit.state(), DeviceState::kInactive);
  // Nothing of the trip cycle was written: slots 0..10 wrote, slot 11 only read. What they
  // wrote is the hand-computed supervised command: 0 first (u_prev = 0, dt = 0), then the
  // request 0.5 (a_max dt = 1 rad/s per cycle allows the step).
  EXPECT_EQ(unit.reads_t.size(), 12u);
  ASSERT_EQ(unit.writes_t.size(), 11u);
  EXPECT_DOUBLE_EQ(unit.writes_t.back(), 10 * T);
  EXPECT_EQ(unit.commands_seen[0][0], 0.0);
  for (size_t k = 1; k < 11; ++k) EXPECT_DOUBLE_EQ(unit.commands_seen[0][k], 0.5) << "slot " << k;
}

TEST(StallRule, SupervisorLeavesAMovingUnitAlone) {
  // The ideal unit moves at the commanded rate: 1000 cycles, no trip.
  const double T = 0.01;
  FakeClock clock;
  auto ideal = std::make_unique<testing::IdealPanTilt>(clock, testing::wide_limits());
  PanTiltLoopDevice dev("pan_tilt", std::move(ideal));
  const std::array<double, 2> rate{0.06, -0.06};  // just above r_min: 0.6 mrad a cycle
  LoopConfig c;
  c.period = T;
  c.watchdog_thread = false;
  FixedRateLoop loop(testing::constant_rate(T, &rate), {&dev}, clock, c);
  const AxisLimits l{-10.0, 10.0, 2.0, 100.0};
  SafetyConfig sc = SafetyConfig::for_pan_tilt("pan_tilt", CommandKind::kVelocity, l, l);
  sc.stall = kParams;
  loop.add_filter(std::make_unique<SafetySupervisor>(sc));
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(1000);
  EXPECT_EQ(r.reason, StopReason::kCompleted) << r.message;
}

// A loop overrun is not a stalled axis: the read of slot 5 spends 35 ms of fake-clock time (a
// loaded machine), so the loop skips the periods it missed; the supervisor restarts its
// stalled-axis window at the first cycle after them, and the still unit trips t_stall of
// on-time cycles later, not at slot 11 as without the overrun.
TEST(StallRule, AnOverrunRestartsTheWindow) {
  using namespace std::chrono_literals;
  StillUnitLoop rig;
  const double T = StillUnitLoop::kT;
  rig.unit.hook = [&](long long n) {
    if (n == 5) rig.clock.advance(35ms);
  };
  const LoopResult r = rig.run();
  const ProbeDevice& unit = rig.unit;
  EXPECT_EQ(r.reason, StopReason::kGuard);
  ASSERT_GE(unit.reads_t.size(), 7u);
  const double resumed = unit.reads_t[6];
  EXPECT_GT(resumed, 6 * T + 1e-9) << "the overrun skipped periods";
  // The window restarts at the resumed cycle; the trip is t_stall later (to the slot grid).
  EXPECT_NEAR(static_cast<double>(r.slot) * T, resumed + kParams.time, 1e-9);
}

}  // namespace
}  // namespace saccade::hw::safety
