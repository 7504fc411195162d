// FixedRateLoop on a FakeClock: nominal instants, multi-rate sampling, overrun policies with
// hand-counted outcomes, timing statistics from scripted latencies, safe stops (NaN command,
// guard limit, watchdog stall, device fault), stop flags, binding errors, and closed loops
// against a simulated plant compared with their exact discrete-time (ZOH) solutions.
#include "hw/fixed_rate_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <limits>

#include "hw/signal_stop.hpp"
#include "hw/simulated_motor_device.hpp"
#include "loop_test_support.hpp"
#include "model/diagram_builder.hpp"
#include "model/discrete_stepper.hpp"

namespace saccade::hw {
namespace {

using model::DiagramBuilder;
using model::Period;
using model::PortSpec;
using testing::ProbeDevice;
using testing::TimeProbe;
using namespace std::chrono_literals;

LoopConfig config_for(double T, OverrunPolicy policy = OverrunPolicy::kSkip) {
  LoopConfig c;
  c.period = T;
  c.overrun = policy;
  c.watchdog_thread = false;  // tests drive Watchdog::check() themselves
  c.watchdog_timeout = 1.0;   // far beyond any fake stall unless a test says otherwise
  return c;
}

// A diagram with one probe at period P exported as "t" (and its update count as "count").
std::shared_ptr<const model::Diagram> probe_diagram(Period p) {
  DiagramBuilder b;
  b.add<TimeProbe>("probe", p);
  b.export_output("t", "probe.t");
  b.export_output("count", "probe.count");
  return b.build();
}

std::unique_ptr<ProbeDevice> probe_device() {
  return std::make_unique<ProbeDevice>("probe_dev", std::vector{PortSpec::vector("t", 1, "s"), PortSpec::vector("count", 1, "1")});
}

TEST(FixedRateLoop, BlocksSeeNominalInstantsDespiteJitter) {
  const double T = 0.001;
  FakeClock clock;
  // Wake latency (2n mod 5) x 100 us and execution time (n mod 4) x 100 us: at most 0.7 ms
  // of a 1 ms period, so no overrun; every value below is counted by hand from these scripts.
  clock.set_latency_script([](long long n) { return Nanoseconds{(2 * n % 5) * 100'000}; });
  auto dev = probe_device();
  dev->hook = [&clock](long long n) { clock.advance(Nanoseconds{(n % 4) * 100'000}); };
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, config_for(T));
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(1000);
  EXPECT_EQ(r.reason, StopReason::kCompleted);
  ASSERT_EQ(dev->writes_t.size(), 1000u);
  for (size_t k = 0; k < 1000; ++k) {
    const double tk = static_cast<double>(k) * T;
    ASSERT_EQ(dev->reads_t[k], tk) << k;
    ASSERT_EQ(dev->periods[k], T) << k;
    ASSERT_EQ(dev->commands_seen[0][k], tk) << "the block saw t = " << dev->commands_seen[0][k] << " at k = " << k;
    ASSERT_EQ(dev->commands_seen[1][k], static_cast<double>(k)) << "held x_d before the update at k";
  }
  const LoopStats& s = loop.stats();
  EXPECT_EQ(s.cycles, 1000);
  EXPECT_EQ(s.overruns, 0);
  EXPECT_EQ(s.skipped_periods, 0);
  // Latencies 0,1,2,3,4 x 100 us, 200 each: nearest-rank p50 = 200 us, p99 = 400 us.
  EXPECT_EQ(s.wake_latency.percentile(50.0), 200us);
  EXPECT_EQ(s.wake_latency.percentile(99.0), 400us);
  EXPECT_EQ(s.wake_latency.max(), 400us);
  // Execution 0,1,2,3 x 100 us, 250 each: p50 = 100 us, p99 = 300 us.
  EXPECT_EQ(s.execution_time.percentile(50.0), 100us);
  EXPECT_EQ(s.execution_time.percentile(99.0), 300us);
  // Period error |L(n) - L(n-1)|: 200 us for n = 1, 2, 4 (mod 5), 300 us for n = 0, 3 (mod 5):
  // 600 and 399 of the 999 periods.
  EXPECT_EQ(s.period_error.count(), 999);
  EXPECT_EQ(s.period_error.percentile(50.0), 200us);
  EXPECT_EQ(s.period_error.percentile(99.0), 300us);
  EXPECT_EQ(s.period_error.max(), 300us);
  EXPECT_EQ(dev->state(), DeviceState::kInactive) << "a normal end deactivates without a fault";
}

TEST(FixedRateLoop, MultiRateBlocksFireAtTheirOwnInstants) {
  const double T = 0.001;
  DiagramBuilder b;
  b.add<TimeProbe>("fast", Period{T, 0.0});
  b.add<TimeProbe>("slow", Period{3 * T, T});  // instants 1, 4, 7 ms
  b.export_output("fast_t", "fast.t");
  b.export_output("slow_t", "slow.t");
  b.export_output("slow_count", "slow.count");
  auto diagram = b.build();
  ProbeDevice dev("d", {PortSpec::vector("fast_t", 1, "s"), PortSpec::vector("slow_t", 1, "s"),
                        PortSpec::vector("slow_count", 1, "1")});
  FakeClock clock;
  FixedRateLoop loop(diagram, {&dev}, clock, config_for(T));
  loop.configure();
  loop.activate();
  loop.run(9);
  // The slow block is initialised at t = 0 (held output t = 0), then evaluated at 1, 4, 7 ms
  // and holds in between.
  const std::vector<double> slow_t = {0.0, 0.001, 0.001, 0.001, 0.004, 0.004, 0.004, 0.007, 0.007};
  const std::vector<double> slow_count = {0, 0, 0, 0, 1, 1, 1, 2, 2};
  for (size_t k = 0; k < 9; ++k) {
    EXPECT_EQ(dev.commands_seen[0][k], static_cast<double>(k) * T);
    EXPECT_DOUBLE_EQ(dev.commands_seen[1][k], slow_t[k]) << k;
    EXPECT_EQ(dev.commands_seen[2][k], slow_count[k]) << k;
  }
}

TEST(FixedRateLoop, OverrunSkipSkipsWholePeriods) {
  const double T = 0.001;
  DiagramBuilder b;
  b.add<TimeProbe>("probe", Period{T, 0.0});
  b.add<TimeProbe>("half", Period{2 * T, 0.0}, "t2");  // instants 0, 2, 4, 6, 8 ms
  b.export_output("t", "probe.t");
  b.export_output("count", "half.count");
  auto diagram = b.build();
  FakeClock clock;
  auto dev = probe_device();
  // Cycle 3 runs 2.5 ms: starts at 3 ms, ends at 5.5 ms, past the deadlines of slots 4 and 5.
  dev->hook = [&clock](long long n) { clock.advance(n == 3 ? 2500us : 0us); };
  FixedRateLoop loop(diagram, {dev.get()}, clock, config_for(T, OverrunPolicy::kSkip));
  loop.configure();
  loop.activate();
  loop.run(10);
  const std::vector<double> expected = {0, 1e-3, 2e-3, 3e-3, 6e-3, 7e-3, 8e-3, 9e-3};
  ASSERT_EQ(dev->commands_seen[0].size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(dev->commands_seen[0][i], expected[i]) << i;
  EXPECT_EQ(loop.stats().cycles, 8);
  EXPECT_EQ(loop.stats().overruns, 1);
  EXPECT_EQ(loop.stats().skipped_periods, 2);
  // The 2 ms block ran at 0, 2, 6, 8 ms (4 ms was skipped): its count after the run is 4,
  // and at the write of slot 8 it held the count from before its update at 8 ms, 3.
  EXPECT_EQ(loop.context().state(diagram->block_index("half")).xd[0], 4.0);
  EXPECT_EQ(dev->commands_seen[1][6], 3.0);
  EXPECT_EQ(loop.stats().execution_time.max(), 2500us);

  // The loop steps its diagram through model::DiscreteStepper: a stepper driven by hand at the
  // instants the loop executed (start at the first, resume_at each later one) leaves both blocks
  // in exactly the loop's state.
  model::DiagramContext ctx = diagram->create_context();
  model::DiscreteStepper stepper(*diagram);
  for (size_t i = 0; i < dev->reads_t.size(); ++i) {
    const double t = dev->reads_t[i];
    if (i == 0) {
      stepper.start(t, ctx);
    } else {
      stepper.resume_at(t);
    }
    stepper.step(t, ctx, {});
  }
  for (const char* name : {"probe", "half"}) {
    const int block = diagram->block_index(name);
    EXPECT_EQ(loop.context().state(block).xd, ctx.state(block).xd) << name;
  }
}

TEST(FixedRateLoop, OverrunCatchUpRunsMissedCyclesBackToBack) {
  const double T = 0.001;
  FakeClock clock;
  auto dev = probe_device();
  dev->hook = [&clock](long long n) { clock.advance(n == 3 ? 2500us : 0us); };
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, config_for(T, OverrunPolicy::kCatchUp));
  loop.configure();
  loop.activate();
  loop.run(10);
  ASSERT_EQ(dev->commands_seen[0].size(), 10u);
  for (size_t k = 0; k < 10; ++k) EXPECT_EQ(dev->commands_seen[0][k], static_cast<double>(k) * T);
  // Slot 3 ends at 5.5 ms (> D_4 = 4 ms); slot 4 runs at once and ends at 5.5 ms (> D_5 =
  // 5 ms): two overruns. Slot 5 ends at 5.5 ms < D_6: on time again.
  EXPECT_EQ(loop.stats().cycles, 10);
  EXPECT_EQ(loop.stats().overruns, 2);
  EXPECT_EQ(loop.stats().skipped_periods, 0);
  EXPECT_EQ(loop.stats().wake_latency.max(), 1500us);  // slot 4 woke at 5.5 ms for D_4 = 4 ms
}

// Lag plant on a SimulatedMotorDevice, driven by a source that turns NaN at t = 5 T.
struct NanRig {
  static constexpr double kT = 0.01;
  FakeClock clock;
  SimulatedMotorDevice motor{"motor", std::make_shared<testing::FirstOrderLag>(0.1), clock};
  std::shared_ptr<const model::Diagram> diagram;
  NanRig() {
    DiagramBuilder b;
    b.add<testing::StepSource>("source", kT, 2.0, 5 * kT, std::numeric_limits<double>::quiet_NaN(), "V");
    b.export_output("voltage", "source.u");
    diagram = b.build();
  }
};

TEST(FixedRateLoop, NanCommandIsASafeStop) {
  NanRig rig;
  FixedRateLoop loop(rig.diagram, {&rig.motor}, rig.clock, config_for(NanRig::kT));
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(100);
  EXPECT_EQ(r.reason, StopReason::kGuard);
  EXPECT_TRUE(r.safe_stop());
  EXPECT_EQ(r.slot, 5);
  EXPECT_NE(r.message.find("non-finite command 'motor.voltage'"), std::string::npos) << r.message;
  EXPECT_EQ(rig.motor.state(), DeviceState::kFault);
  EXPECT_TRUE(rig.motor.stopped());
  EXPECT_EQ(rig.motor.held_command(0)[0], 0.0);
  // Driven at 2 V over [0, 5T) from rest: x(5T) = 2 (1 - e^{-0.05/0.1}); then it coasts at
  // 0 V: x(5T + 0.1) = x(5T) e^{-1}.
  const double x5 = 2.0 * (1.0 - std::exp(-0.5));
  EXPECT_NEAR(rig.motor.plant_state()[0], x5, 1e-6);
  rig.motor.advance_to(5 * NanRig::kT + 0.1);
  EXPECT_NEAR(rig.motor.plant_state()[0], x5 * std::exp(-1.0), 1e-6);
  EXPECT_EQ(loop.stats().cycles, 5);
}

TEST(FixedRateLoop, GuardPositionLimitStopsTheMotor) {
  const double T = 0.01;
  FakeClock clock;
  SimulatedMotorDevice motor("motor", std::make_shared<testing::DoubleIntegrator>(), clock);
  DiagramBuilder b;
  b.add<testing::StepSource>("source", T, 1.0, 1e9, 0.0, "rad/s^2");
  b.export_output("acceleration", "source.u");
  auto diagram = b.build();
  LoopConfig c = config_for(T);
  GuardRule rule;
  rule.signal = "motor.position";
  rule.max = 0.505;
  c.guard.push_back(rule);
  FixedRateLoop loop(diagram, {&motor}, clock, c);
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(1000);
  // p = t^2 / 2 under 1 rad/s^2: 0.5 at t = 1.00 s, 0.51005 at t = 1.01 s (slot 101).
  EXPECT_EQ(r.reason, StopReason::kGuard);
  EXPECT_EQ(r.slot, 101);
  EXPECT_NEAR(r.value, 0.51005, 1e-6);
  EXPECT_NE(r.message.find("'motor.position' above max"), std::string::npos) << r.message;
  EXPECT_EQ(motor.state(), DeviceState::kFault);
  EXPECT_EQ(motor.held_command(0)[0], 0.0);
}

TEST(FixedRateLoop, WatchdogTripsWhenACycleStalls) {
  const double T = 0.001;
  FakeClock clock;
  LoopConfig c = config_for(T);
  c.watchdog_timeout = 0.010;
  DiagramBuilder b;
  b.add<testing::StepSource>("source", T, 3.0, 1e9, 0.0, "V");
  b.export_output("voltage", "source.u");
  auto diagram = b.build();
  SimulatedMotorDevice motor("motor", std::make_shared<testing::FirstOrderLag>(0.05), clock);
  ProbeDevice staller("staller", {});
  FixedRateLoop* loop_ptr = nullptr;
  bool tripped_in_stall = false, tripped_before = true;
  staller.hook = [&](long long n) {
    if (n != 5) return;
    // Cycle 5 hangs in its read: the watchdog (driven here with the fake time, as its thread
    // would) looks at 14 ms, exactly the 10 ms timeout after the last heartbeat (end of cycle
    // 4 at 4 ms): not yet; and again at 55 ms: tripped.
    clock.advance(9ms);
    tripped_before = loop_ptr->watchdog().check(clock.now());
    clock.advance(41ms);
    tripped_in_stall = loop_ptr->watchdog().check(clock.now());
  };
  FixedRateLoop loop(diagram, {&staller, &motor}, clock, c);
  loop_ptr = &loop;
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(100);
  EXPECT_FALSE(tripped_before);
  EXPECT_TRUE(tripped_in_stall);
  EXPECT_EQ(r.reason, StopReason::kWatchdog);
  EXPECT_EQ(r.slot, 5);
  EXPECT_EQ(motor.state(), DeviceState::kFault);
  EXPECT_EQ(staller.state(), DeviceState::kInactive) << "a non-actuator is deactivated, not faulted";
  EXPECT_TRUE(motor.stopped());
  EXPECT_EQ(staller.writes_t.size(), 5u) << "nothing is written in the stalled cycle";
  // 3 V held from t = 0 until the stop at the trip (t = 5 ms + 50 ms = 55 ms of clock time):
  // x = 3 (1 - e^{-0.055/0.05}).
  EXPECT_NEAR(motor.plant_state()[0], 3.0 * (1.0 - std::exp(-0.055 / 0.05)), 1e-6);
}

TEST(FixedRateLoop, DeviceDeactivateStatusIsASafeStop) {
  const double T = 0.001;
  FakeClock clock;
  auto dev = probe_device();
  dev->hook = [&](long long n) {
    if (n == 2) dev->read_status = Status::deactivate("probe: link lost");
  };
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, config_for(T));
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(10);
  EXPECT_EQ(r.reason, StopReason::kDeviceFault);
  EXPECT_EQ(r.device, "probe_dev");
  EXPECT_EQ(r.message, "probe: link lost");
  EXPECT_EQ(r.slot, 2);
  EXPECT_EQ(dev->state(), DeviceState::kFault);
}

TEST(FixedRateLoop, ConsecutiveErrorsBeyondTheLimitStop) {
  const double T = 0.001;
  FakeClock clock;
  auto dev = probe_device();
  // Errors at reads 1, 3, 4, 5: the run of three from read 3 reaches max_consecutive_errors = 3.
  dev->hook = [&](long long n) {
    dev->read_status = (n == 1 || n >= 3) ? Status::error("probe: timeout") : Status::success();
  };
  LoopConfig c = config_for(T);
  c.max_consecutive_errors = 3;
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, c);
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(10);
  EXPECT_EQ(r.reason, StopReason::kDeviceErrors);
  EXPECT_EQ(r.slot, 5);
  EXPECT_EQ(loop.stats().device_errors, 4);
}

TEST(FixedRateLoop, StopFlagEndsTheRunAtTheNextCycle) {
  const double T = 0.001;
  FakeClock clock;
  auto dev = probe_device();
  std::atomic<bool> flag{false};
  dev->hook = [&](long long n) {
    if (n == 7) flag.store(true);
  };
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, config_for(T));
  loop.set_stop_flag(&flag);
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(0);  // unbounded: only the flag ends it
  EXPECT_EQ(r.reason, StopReason::kStopRequested);
  EXPECT_FALSE(r.safe_stop());
  EXPECT_EQ(r.slot, 8);
  EXPECT_EQ(loop.stats().cycles, 8);
  EXPECT_EQ(dev->state(), DeviceState::kInactive);
}

TEST(FixedRateLoop, SigintStopsTheLoopAndTheMotor) {
  const double T = 0.001;
  FakeClock clock;
  SimulatedMotorDevice motor("motor", std::make_shared<testing::FirstOrderLag>(0.1), clock);
  ProbeDevice raiser("raiser", {});
  raiser.hook = [](long long n) {
    if (n == 3) std::raise(SIGINT);
  };
  DiagramBuilder b;
  b.add<testing::StepSource>("source", T, 1.0, 1e9, 0.0, "V");
  b.export_output("voltage", "source.u");
  FixedRateLoop loop(b.build(), {&raiser, &motor}, clock, config_for(T));
  SignalStop signals;
  loop.set_stop_flag(&SignalStop::flag());
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(0);
  EXPECT_EQ(r.reason, StopReason::kStopRequested);
  EXPECT_EQ(r.slot, 4);
  EXPECT_EQ(SignalStop::signal_number(), SIGINT);
  EXPECT_EQ(motor.state(), DeviceState::kInactive);
  EXPECT_TRUE(motor.stopped());
  EXPECT_EQ(motor.held_command(0)[0], 0.0);
}

TEST(FixedRateLoop, ExplicitBindingsMapDevicePortsToDiagramPorts) {
  const double T = 0.001;
  DiagramBuilder b;
  b.add<TimeProbe>("probe", Period{T, 0.0});
  b.export_output("probe_time", "probe.t");
  b.export_output("probe_count", "probe.count");
  auto diagram = b.build();
  ProbeDevice dev("dev", {PortSpec::vector("stamp", 1, "s")});
  FakeClock clock;
  LoopConfig c = config_for(T);
  c.bindings.push_back({"dev", {}, {{"stamp", "probe_time"}}});
  FixedRateLoop loop(diagram, {&dev}, clock, c);
  loop.configure();
  loop.activate();
  loop.run(3);
  EXPECT_EQ(dev.commands_seen[0][2], 2 * T);
}

TEST(FixedRateLoop, BindingErrorsNameTheCulprits) {
  const double T = 0.001;
  FakeClock clock;
  auto expect_error = [&](std::shared_ptr<const model::Diagram> d, std::vector<LoopDevice*> devs, LoopConfig c,
                          const std::string& needle) {
    FixedRateLoop loop(std::move(d), std::move(devs), clock, std::move(c));
    try {
      loop.configure();
      ADD_FAILURE() << "expected an error containing: " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {  // a command with no diagram output
    ProbeDevice dev("dev", {PortSpec::vector("voltage", 1, "V")});
    expect_error(probe_diagram({T, 0.0}), {&dev}, config_for(T), "device 'dev' command 'voltage' is not bound");
  }
  {  // unit mismatch
    ProbeDevice dev("dev", {PortSpec::vector("t", 1, "rad"), PortSpec::vector("count", 1, "1")});
    expect_error(probe_diagram({T, 0.0}), {&dev}, config_for(T), "command 't' (size 1 [rad]) does not match diagram output 't' (size 1 [s])");
  }
  {  // a diagram input fed by nobody
    DiagramBuilder b;
    b.add<testing::PController>("pid", T, 1.0, 2.0);
    b.export_input("angle", "pid.position");
    b.export_output("voltage", "pid.voltage");
    ProbeDevice dev("dev", {PortSpec::vector("voltage", 1, "V")});
    expect_error(b.build(), {&dev}, config_for(T), "diagram input 'angle' is fed by no device state");
  }
  {  // a block rate that is not a multiple of the loop period
    ProbeDevice dev("probe_dev", {PortSpec::vector("t", 1, "s"), PortSpec::vector("count", 1, "1")});
    expect_error(probe_diagram({0.0015, 0.0}), {&dev}, config_for(T), "block 'probe': period 0.0015 s");
  }
  {  // continuous state in the loop's diagram
    DiagramBuilder b;
    b.add<testing::FirstOrderLag>("plant", 0.1);
    b.export_input("voltage", "plant.voltage");
    b.export_output("position", "plant.position");
    ProbeDevice dev("dev", {PortSpec::vector("position", 1, "rad")}, {PortSpec::vector("voltage", 1, "V")});
    expect_error(b.build(), {&dev}, config_for(T), "blocks with continuous state (plant)");
  }
  {  // a binding for a device that is not in the loop
    ProbeDevice dev("probe_dev", {PortSpec::vector("t", 1, "s"), PortSpec::vector("count", 1, "1")});
    LoopConfig c = config_for(T);
    c.bindings.push_back({"pan", {}, {}});
    expect_error(probe_diagram({T, 0.0}), {&dev}, c, "no device named 'pan'");
  }
}

TEST(FixedRateLoop, DestroyingALoopWithActiveDevicesStopsThem) {
  const double T = 0.001;
  FakeClock clock;
  SimulatedMotorDevice motor("motor", std::make_shared<testing::FirstOrderLag>(0.1), clock);
  DiagramBuilder b;
  b.add<testing::StepSource>("source", T, 1.0, 1e9, 0.0, "V");
  b.export_output("voltage", "source.u");
  {
    FixedRateLoop loop(b.build(), {&motor}, clock, config_for(T));
    loop.configure();
    loop.activate();
    EXPECT_EQ(motor.state(), DeviceState::kActive);
  }
  EXPECT_EQ(motor.state(), DeviceState::kInactive);
  EXPECT_TRUE(motor.stopped());
}

TEST(FixedRateLoop, RealtimeRefusalIsReportedAndTheLoopStillRuns) {
  const double T = 0.001;
  FakeClock clock;
  auto dev = probe_device();
  LoopConfig c = config_for(T);
  c.realtime.cpus = {100000};
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, c);
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(3);
  EXPECT_EQ(r.reason, StopReason::kCompleted);
  ASSERT_EQ(loop.realtime_report().outcomes.size(), 1u);
  EXPECT_FALSE(loop.realtime_report().outcomes[0].applied);
}

// Closed loop: P controller at T on a lag plant in a SimulatedMotorDevice. With zero-order
// hold the exact discrete closed loop is x[k+1] = a x[k] + (1 - a) kp (r - x[k]),
// a = e^{-T/tau}, so x[k] = x* (1 - lambda^k) with lambda = a - (1 - a) kp and
// x* = kp r / (1 + kp).
TEST(FixedRateLoop, ClosedLoopOnSimulatedLagMatchesTheExactDiscreteSolution) {
  const double T = 0.002, tau = 0.05, kp = 4.0, r = 0.5;
  FakeClock clock;
  SimulatedMotorDevice motor("motor", std::make_shared<testing::FirstOrderLag>(tau), clock);
  DiagramBuilder b;
  b.add<testing::PController>("p", T, r, kp);
  b.export_input("position", "p.position");
  b.export_output("voltage", "p.voltage");
  // A second consumer of the same output records the voltage u[k] = kp (r - x[k]).
  ProbeDevice recorder("recorder", {PortSpec::vector("u", 1, "V")});
  LoopConfig c = config_for(T);
  c.bindings.push_back({"recorder", {}, {{"u", "voltage"}}});
  FixedRateLoop loop(b.build(), {&motor, &recorder}, clock, c);
  loop.configure();
  loop.activate();
  const int n = 200;
  loop.run(n);
  const double a = std::exp(-T / tau), lambda = a - (1.0 - a) * kp, xs = kp * r / (1.0 + kp);
  auto x = [&](int k) { return xs * (1.0 - std::pow(lambda, k)); };
  ASSERT_EQ(recorder.commands_seen[0].size(), static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) ASSERT_NEAR(recorder.commands_seen[0][static_cast<size_t>(k)], kp * (r - x(k)), 1e-6) << k;
  // The run ends right after the write of slot n - 1 (no time passes on the fake clock).
  EXPECT_NEAR(motor.plant_state()[0], x(n - 1), 1e-7);
}

// Closed loop: PD at T on a double integrator. Exact ZOH discretisation:
//   p[k+1] = p + T v + T^2/2 a,  v[k+1] = v + T a,  a = kp (r - p) - kd v.
TEST(FixedRateLoop, ClosedLoopPdOnDoubleIntegratorReachesTheSetpoint) {
  const double T = 0.002, r = 0.2, kp = 400.0, kd = 40.0;  // continuous poles at -20, -20
  FakeClock clock;
  SimulatedMotorDevice::Settings s;
  s.integrator.method = model::IntegrationMethod::kRk4;
  s.integrator.rk4_step = T / 4;  // RK4 is exact for a polynomial trajectory under constant a
  SimulatedMotorDevice motor("motor", std::make_shared<testing::DoubleIntegrator>(), clock, s);
  DiagramBuilder b;
  b.add<testing::PdController>("pd", T, r, kp, kd);
  b.export_input("position", "pd.position");
  b.export_input("velocity", "pd.velocity");
  b.export_output("acceleration", "pd.acceleration");
  ProbeDevice recorder("recorder", {PortSpec::vector("a", 1, "rad/s^2")});
  LoopConfig c = config_for(T);
  c.bindings.push_back({"recorder", {}, {{"a", "acceleration"}}});
  FixedRateLoop loop(b.build(), {&motor, &recorder}, clock, c);
  loop.configure();
  loop.activate();
  const int n = 1000;  // 2 s: 40 closed-loop time constants
  loop.run(n);
  double p = 0.0, v = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = kp * (r - p) - kd * v;
    ASSERT_NEAR(recorder.commands_seen[0][static_cast<size_t>(k)], a, 1e-9) << k;
    p += T * v + 0.5 * T * T * a;
    v += T * a;
  }
  EXPECT_NEAR(p, r, 1e-6) << "the exact sequence settles on the setpoint";
  EXPECT_NEAR(motor.plant_state()[0], r, 1e-6);
}

}  // namespace
}  // namespace saccade::hw

namespace saccade::hw {
namespace {

TEST(FixedRateLoopResume, ContinuesOnTheSameTimeBaseAfterAResetDevice) {
  // T = 10 ms. The device reports a lost link at its fourth read (slot 3): safe stop, nothing
  // of slot 3 written. The device is reset, configured and activated again, and 35 ms of
  // pause pass (now = D_3 + 35 ms = 65 ms). resume(10) starts at the first slot after 3 whose
  // deadline is ahead: floor(65 / 10) + 1 = 7, and runs 7, 8, 9 at the nominal t = 0.07 ..
  // 0.09 s; the probe block's update count goes on from 3 (slots 0, 1, 2 updated it): the
  // diagram's state was kept.
  const double T = 0.01;
  FakeClock clock;
  auto dev = probe_device();
  dev->hook = [&](long long n) { dev->read_status = n == 3 ? Status::deactivate("probe: link lost") : Status::success(); };
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, config_for(T));
  EXPECT_THROW((void)loop.resume(10), std::logic_error) << "nothing to resume yet";
  loop.configure();
  loop.activate();
  const LoopResult first = loop.run(10);
  ASSERT_EQ(first.reason, StopReason::kDeviceFault);
  EXPECT_EQ(first.slot, 3);
  ASSERT_EQ(dev->state(), DeviceState::kFault);
  ASSERT_TRUE(dev->reset().ok());
  ASSERT_TRUE(dev->configure().ok());
  loop.activate();
  clock.advance(35ms);
  const LoopResult second = loop.resume(10);
  EXPECT_EQ(second.reason, StopReason::kCompleted) << second.message;
  EXPECT_EQ(second.slot, 10);
  const std::vector<double> written{0.0, 0.01, 0.02, 0.07, 0.08, 0.09};
  ASSERT_EQ(dev->writes_t.size(), written.size());
  for (size_t i = 0; i < written.size(); ++i) {
    EXPECT_NEAR(dev->writes_t[i], written[i], 1e-12) << i;
    EXPECT_NEAR(dev->commands_seen[0][i], written[i], 1e-12) << "the block's t, " << i;
    // Slots 0, 1, 2 see counts 0, 1, 2; slots 7, 8, 9 go on with 3, 4, 5 (not 0 again).
    EXPECT_EQ(dev->commands_seen[1][i], static_cast<double>(i)) << "update count, " << i;
  }
  EXPECT_EQ(loop.stats().cycles, 6);
  EXPECT_EQ(dev->state(), DeviceState::kInactive) << "a normal end deactivates";
}

}  // namespace
}  // namespace saccade::hw

namespace saccade::hw {
namespace {

// Records each executed cycle's deadline.
class DeadlineRecorder final : public CycleObserver {
 public:
  std::vector<Nanoseconds> deadlines;
  void on_cycle(const CycleRecord& r, const model::DiagramContext&, const std::vector<LoopDevice*>&) noexcept override {
    deadlines.push_back(r.deadline);
  }
};

// A 10 ms probe loop on a fake clock at 100 ms, configured and active, recording deadlines.
struct StartRig {
  static constexpr double T = 0.01;
  FakeClock clock{100ms};
  std::unique_ptr<ProbeDevice> dev = probe_device();
  FixedRateLoop loop{probe_diagram({T, 0.0}), {dev.get()}, clock, config_for(T)};
  DeadlineRecorder rec;
  StartRig() {
    loop.set_observer(&rec);
    loop.configure();
    loop.activate();
  }
};

TEST(FixedRateLoopStart, ARequestedTimeBaseAheadIsSlotZerosDeadline) {
  // T = 10 ms, the clock at 100 ms, the base requested at 103.7 ms: deadlines 103.7, 113.7,
  // 123.7 ms; the blocks still see t_k = k T.
  StartRig rig;
  rig.loop.start_next_run_at(103'700us);
  ASSERT_EQ(rig.loop.run(3).reason, StopReason::kCompleted);
  ASSERT_EQ(rig.rec.deadlines.size(), 3u);
  EXPECT_EQ(rig.rec.deadlines[0], 103'700us);
  EXPECT_EQ(rig.rec.deadlines[1], 113'700us);
  EXPECT_EQ(rig.rec.deadlines[2], 123'700us);
  EXPECT_NEAR(rig.dev->commands_seen[0][2], 0.02, 1e-15);
}

TEST(FixedRateLoopStart, APassedTimeBaseMovesOnByWholePeriodsAndKeepsItsPhase) {
  // The base requested at 72.5 ms with the clock at 100 ms: the first deadline ahead on that
  // phase is 72.5 + 3 x 10 = 102.5 ms. A base exactly at now is now. The next run() without a
  // request starts at its own now again.
  StartRig rig;
  auto& [clock, dev, loop, rec] = rig;
  loop.start_next_run_at(72'500us);
  ASSERT_EQ(loop.run(2).reason, StopReason::kCompleted);
  ASSERT_EQ(rec.deadlines.size(), 2u);
  EXPECT_EQ(rec.deadlines[0], 102'500us);
  EXPECT_EQ(rec.deadlines[1], 112'500us);

  rec.deadlines.clear();
  loop.activate();
  const Nanoseconds now = clock.now();
  loop.start_next_run_at(now);
  ASSERT_EQ(loop.run(1).reason, StopReason::kCompleted);
  ASSERT_EQ(rec.deadlines.size(), 1u);
  EXPECT_EQ(rec.deadlines[0], now);

  rec.deadlines.clear();
  loop.activate();
  clock.advance(1'234us);
  const Nanoseconds later = clock.now();
  ASSERT_EQ(loop.run(1).reason, StopReason::kCompleted);
  ASSERT_EQ(rec.deadlines.size(), 1u);
  EXPECT_EQ(rec.deadlines[0], later) << "a request applies to one run";
}

TEST(FixedRateLoopStart, TheWatchdogDoesNotTripWhileTheLoopWaitsForABaseAhead) {
  // Watchdog timeout 50 ms, the base 80 ms ahead of run()'s start (100 -> 180 ms): a check
  // during slot 0's read, at 180 ms, would find 80 ms since an arming at 100 ms and trip; armed
  // from the base it finds 0.
  const double T = 0.01;
  FakeClock clock(100ms);
  auto dev = probe_device();
  LoopConfig c = config_for(T);
  c.watchdog_timeout = 0.05;
  FixedRateLoop loop(probe_diagram({T, 0.0}), {dev.get()}, clock, c);
  dev->hook = [&](long long n) {
    if (n == 0) {
      EXPECT_EQ(clock.now(), 180ms);
      EXPECT_FALSE(loop.watchdog().check(clock.now()));
    }
  };
  loop.configure();
  loop.activate();
  loop.start_next_run_at(180ms);
  EXPECT_EQ(loop.run(2).reason, StopReason::kCompleted);
}

}  // namespace
}  // namespace saccade::hw
