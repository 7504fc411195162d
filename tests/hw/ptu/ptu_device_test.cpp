// PTU driver against a scripted transport: the start-up sequence byte for byte, unit
// conversions, saturation and dead band, rejected commands, resynchronisation after a missed
// reply, and reconnect after a dropped link. Unit values are the PTU-D46 manual's examples
// (PR 185.1428 arc-seconds = 0.0514285 deg per position, PU 1985, PL 31) and the D300
// manual's limits (PN -3090, PX 3090, TN -907, TX 604).
#include "hw/ptu/ptu_device.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "hw/transport/scripted_transport.hpp"

namespace saccade::hw::ptu {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStepDeg = 185.1428 / 3600.0;  // D46 manual 4.3.3: 185.1428 arc-seconds = 0.0514285 deg

std::vector<ScriptStep> startup_script() {
  return {
      ScriptStep::text("ED ", "ED *\r"),  // echo still on for this one
      ScriptStep::text("FT ", "*\r"),
      ScriptStep::text("CV ", "* \r"),
      ScriptStep::text("PR ", "* Pan resolution 185.1428 seconds arc per position\r"),  // verbose survives
      ScriptStep::text("TR ", "* 185.1428\r"),
      ScriptStep::text("PN ", "* -3090\r"),
      ScriptStep::text("PX ", "* 3090\r"),
      ScriptStep::text("TN ", "* -907\r"),
      ScriptStep::text("TX ", "* 604\r"),
      ScriptStep::text("PU ", "* 1985\r"),
      ScriptStep::text("TU ", "* 1985\r"),
      ScriptStep::text("PL ", "* 31\r"),
      ScriptStep::text("TL ", "* 31\r"),
      ScriptStep::text("PS0 TS0 ", "*\r*\r"),
  };
}

// startup_script() with the acceleration programmed: PA/TA go after the bounds are read (the
// resolution converts rad/s^2 to positions/s^2) and before the initial speed command.
std::vector<ScriptStep> startup_script_with_acceleration(const char* pa_reply) {
  auto s = startup_script();
  const ScriptStep initial_speed = s.back();
  s.pop_back();
  // 10 rad/s^2 / (185.1428 arc-seconds = 8.97598e-4 rad) = 11140.8 -> 11141 positions/s^2.
  s.push_back(ScriptStep::text("PA11141 TA11141 ", pa_reply));
  if (std::string_view(pa_reply).find('!') == std::string_view::npos) {
    s.push_back(ScriptStep::text("PA ", "* 11141\r"));
    s.push_back(ScriptStep::text("TA ", "* 11141\r"));
    s.push_back(initial_speed);
  }
  return s;
}

struct Fixture {
  ScriptedTransport* t = nullptr;
  std::unique_ptr<PtuDevice> dev;
  explicit Fixture(std::vector<ScriptStep> script, double acceleration_rad_s2 = 0.0) {
    auto tr = std::make_unique<ScriptedTransport>(std::move(script));
    t = tr.get();
    PtuConfig c;
    c.name = "ptu-test";
    c.acceleration_rad_s2 = acceleration_rad_s2;
    dev = std::make_unique<PtuDevice>(std::move(tr), c);
  }
};

TEST(PtuDevice, StartupReadsResolutionLimitsAndBounds) {
  Fixture f(startup_script());
  ASSERT_TRUE(f.dev->configure().ok()) << f.t->mismatch();
  EXPECT_TRUE(f.t->finished()) << f.t->mismatch();
  EXPECT_EQ(f.dev->state(), DeviceState::kInactive);
  EXPECT_NEAR(f.dev->pan_step(), kStepDeg * kDeg, 1e-9);
  const auto l = f.dev->limits();
  EXPECT_NEAR(l.pan_max, 3090 * kStepDeg * kDeg, 1e-6);   // 158.9 deg
  EXPECT_NEAR(l.tilt_min, -907 * kStepDeg * kDeg, 1e-6);  // -46.6 deg
  EXPECT_NEAR(l.pan_rate_max, 1985 * kStepDeg * kDeg, 1e-6);
  EXPECT_EQ(f.dev->parameters().pan_speed_min, 31);
}

TEST(PtuDevice, StartupProgramsTheAccelerationAndReadsItBack) {
  Fixture f(startup_script_with_acceleration("*\r*\r"), 10.0);
  ASSERT_TRUE(f.dev->configure().ok()) << f.t->mismatch();
  EXPECT_TRUE(f.t->finished()) << f.t->mismatch();
  EXPECT_EQ(f.dev->parameters().pan_acceleration, 11141);
  EXPECT_EQ(f.dev->parameters().tilt_acceleration, 11141);
}

TEST(PtuDevice, RejectedAccelerationFailsStartUpNamingIt) {
  Fixture f(startup_script_with_acceleration("! Pan acceleration out of range\r*\r"), 10.0);
  const Status s = f.dev->configure();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("ptu 'ptu-test': setting the acceleration (PA11141 TA11141 )"), std::string::npos) << s.message;
  EXPECT_NE(f.dev->state(), DeviceState::kInactive);
}

TEST(PtuDevice, AccelerationReadBackThatDiffersFailsStartUp) {
  // A unit that accepts PA/TA but reports another value (e.g. clamped to its own maximum).
  auto s = startup_script();
  s.pop_back();
  s.push_back(ScriptStep::text("PA11141 TA11141 ", "*\r*\r"));
  s.push_back(ScriptStep::text("PA ", "* 8000\r"));
  s.push_back(ScriptStep::text("TA ", "* 11141\r"));
  Fixture f(std::move(s), 10.0);
  const Status st = f.dev->configure();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("reports acceleration PA 8000 TA 11141 positions/s^2 after PA11141 TA11141"), std::string::npos)
      << st.message;
}

TEST(PtuDevice, NegativeOrNonFiniteAccelerationIsRefusedAtConstruction) {
  for (double a : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    PtuConfig c;
    c.acceleration_rad_s2 = a;
    EXPECT_THROW(PtuDevice(std::make_unique<ScriptedTransport>(std::vector<ScriptStep>{}), c), std::invalid_argument);
  }
}

TEST(PtuDevice, VelocitySessionConvertsSaturatesAndReadsEvents) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r\n*\r\n"));       // activate (E-series CR LF)
  s.push_back(ScriptStep::text("PS414 TS-414 ", "*\r\n*\r\n"));  // 21.3 deg/s: D46 manual 4.3.3 (21.3/0.0514285 = 414.2)
  s.push_back(ScriptStep::text("PP TP ", "* 100\r\n!P\r\n* -50\r\n"));
  s.push_back(ScriptStep::text("PS1985 TS0 ", "*\r*\r"));  // 3 rad/s saturates; 0.5 deg/s = 9.7 pos/s < PL 31
  s.push_back(ScriptStep::text("H ", "*\r"));              // deactivate
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok()) << f.t->mismatch();
  EXPECT_TRUE(f.dev->write_velocity(21.3 * kDeg, -21.3 * kDeg).ok()) << f.t->mismatch();
  PanTiltState st;
  ASSERT_TRUE(f.dev->read(st).ok()) << f.t->mismatch();
  EXPECT_NEAR(st.pan, 100 * kStepDeg * kDeg, 1e-6);
  EXPECT_NEAR(st.tilt, -50 * kStepDeg * kDeg, 1e-6);
  EXPECT_FALSE(st.has_rate);
  EXPECT_EQ(st.pan_limit_events, 1u);
  EXPECT_EQ(st.tilt_limit_events, 0u);
  EXPECT_TRUE(f.dev->write_velocity(3.0, 0.5 * kDeg).ok()) << f.t->mismatch();
  EXPECT_EQ(f.dev->counters().saturated, 1u);
  EXPECT_EQ(f.dev->counters().dead_band, 1u);
  EXPECT_TRUE(f.dev->deactivate().ok());
  EXPECT_TRUE(f.t->finished()) << f.t->mismatch();
}

TEST(PtuDevice, RejectedCommandIsAnErrorButKeepsTheLink) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r*\r"));
  s.push_back(ScriptStep::text("PS414 TS0 ", "! Pan speed cannot exceed 1985 positions/sec\r*\r"));
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok());
  const Status st = f.dev->write_velocity(21.3 * kDeg, 0.0);
  EXPECT_EQ(st.code, StatusCode::kError);
  EXPECT_EQ(st.message, "ptu: command rejected by the unit ('!')");
  EXPECT_EQ(f.dev->link().state, LinkState::kOnline);
}

TEST(PtuDevice, MissedReplyResynchronisesOnTheProbe) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r*\r"));
  s.push_back(ScriptStep::text("PP TP ", "* 100\r"));                  // tilt reply lost
  s.push_back(ScriptStep::text("PR ", "* -50\rjunk\r* 185.1428\r"));  // late reply + noise, then the probe
  s.push_back(ScriptStep::text("PP TP ", "* 100\r* -50\r"));
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok());
  PanTiltState st;
  const Status first = f.dev->read(st);
  EXPECT_EQ(first.code, StatusCode::kError);
  EXPECT_EQ(f.dev->link().state, LinkState::kResync);
  ASSERT_TRUE(f.dev->read(st).ok()) << f.t->mismatch();
  EXPECT_NEAR(st.tilt, -50 * kStepDeg * kDeg, 1e-6);
  EXPECT_EQ(f.dev->link().state, LinkState::kOnline);
  EXPECT_EQ(f.dev->counters().resyncs, 1u);
  EXPECT_EQ(f.dev->counters().noise_lines, 1u);
}

TEST(PtuDevice, RepeatedMissesLoseTheLinkAndDeactivate) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r*\r"));
  s.push_back(ScriptStep::text("PP TP ", ""));  // miss 1
  s.push_back(ScriptStep::text("PR ", ""));     // miss 2 (probe unanswered)
  s.push_back(ScriptStep::text("PR ", ""));     // miss 3 -> lost
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok());
  PanTiltState st;
  EXPECT_EQ(f.dev->read(st).code, StatusCode::kError);
  EXPECT_EQ(f.dev->read(st).code, StatusCode::kError);
  const Status third = f.dev->read(st);
  EXPECT_EQ(third.code, StatusCode::kDeactivate);
  EXPECT_EQ(f.dev->link().state, LinkState::kLost);
  EXPECT_EQ(f.dev->read(st).code, StatusCode::kDeactivate);
}

TEST(PtuDevice, DroppedLinkReconnectsAndHaltsOnDeactivate) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r*\r"));
  s.push_back(ScriptStep::drop_after("PP TP "));
  s.push_back(ScriptStep::text("ED ", "ED *\r"));  // unit power-cycled: echo back on
  s.push_back(ScriptStep::text("FT ", "*\r"));
  s.push_back(ScriptStep::text("CV ", "*\r"));
  s.push_back(ScriptStep::text("H ", "*\r"));
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok());
  PanTiltState st;
  const Status r = f.dev->read(st);
  EXPECT_EQ(r.code, StatusCode::kDeactivate);
  EXPECT_EQ(f.dev->link().state, LinkState::kLost);
  EXPECT_TRUE(f.dev->deactivate().ok()) << f.t->mismatch();
  EXPECT_EQ(f.dev->state(), DeviceState::kInactive);
  EXPECT_EQ(f.dev->link().state, LinkState::kOnline);
  EXPECT_EQ(f.dev->counters().reconnects, 1u);
  EXPECT_TRUE(f.t->finished()) << f.t->mismatch();
}

TEST(PtuDevice, UnreachableAfterDropLatchesFault) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r*\r"));
  s.push_back(ScriptStep::drop_after("PS0 TS0 "));
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok());
  EXPECT_EQ(f.dev->write_velocity(0.0, 0.0).code, StatusCode::kDeactivate);
  f.t->fail_next_opens(1);
  const Status d = f.dev->deactivate();
  EXPECT_FALSE(d.ok());
  EXPECT_NE(d.message.find("ptu-test"), std::string_view::npos);
  EXPECT_NE(d.message.find("could not be halted"), std::string_view::npos);
  EXPECT_EQ(f.dev->state(), DeviceState::kFault);
}

TEST(PtuDevice, NonFiniteCommandHaltsAndDeactivates) {
  auto s = startup_script();
  s.push_back(ScriptStep::text("PS0 TS0 ", "*\r*\r"));
  s.push_back(ScriptStep::text("H ", "*\r"));
  Fixture f(std::move(s));
  ASSERT_TRUE(f.dev->configure().ok());
  ASSERT_TRUE(f.dev->activate().ok());
  const Status st = f.dev->write_velocity(std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_EQ(st.code, StatusCode::kDeactivate);
  EXPECT_TRUE(f.t->finished()) << f.t->mismatch();
}

TEST(PtuDevice, OpenFailureNamesTheDevice) {
  Fixture f({});
  f.t->fail_next_opens(1);
  const Status st = f.dev->configure();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("ptu 'ptu-test': cannot open scripted"), std::string_view::npos) << st.message;
  EXPECT_EQ(f.dev->state(), DeviceState::kUnconfigured);
}

TEST(PtuDevice, RealTimeCallsRefusedWhenNotActive) {
  Fixture f({});
  PanTiltState st;
  EXPECT_EQ(f.dev->read(st).message, "read: device not active");
  EXPECT_EQ(f.dev->write_velocity(0, 0).message, "write: device not active");
}

TEST(PtuDevice, BadConfigThrowsNamingTheField) {
  PtuConfig c;
  c.max_failures = 0;
  try {
    PtuDevice d(std::make_unique<ScriptedTransport>(), c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_failures"), std::string::npos);
  }
}

TEST(PtuLink, TransitionTable) {
  Link l{};
  l = next_link(l, LinkEvent::kStarted, 3);
  EXPECT_EQ(l.state, LinkState::kOnline);
  l = next_link(l, LinkEvent::kMissed, 3);
  EXPECT_EQ(l.state, LinkState::kResync);
  l = next_link(l, LinkEvent::kReplyOk, 3);
  EXPECT_EQ(l.state, LinkState::kOnline);
  EXPECT_EQ(l.failures, 0);
  l = next_link(next_link(next_link(l, LinkEvent::kMissed, 3), LinkEvent::kMissed, 3), LinkEvent::kMissed, 3);
  EXPECT_EQ(l.state, LinkState::kLost);
  EXPECT_EQ(next_link(l, LinkEvent::kReplyOk, 3).state, LinkState::kLost);  // only a restart leaves kLost
  EXPECT_EQ(next_link(l, LinkEvent::kStarted, 3).state, LinkState::kOnline);
  EXPECT_EQ(next_link(Link{LinkState::kOnline, 0}, LinkEvent::kIoFailure, 3).state, LinkState::kLost);
  EXPECT_EQ(next_link(l, LinkEvent::kClosed, 3).state, LinkState::kClosed);
}

}  // namespace
}  // namespace saccade::hw::ptu
