// Device URIs: the example forms build the right driver; bad URIs throw naming the part.
#include "hw/pan_tilt_uri.hpp"

#include <gtest/gtest.h>

#include "hw/devsim/ptu_simulator.hpp"
#include "hw/dynamixel/dynamixel_pan_tilt.hpp"
#include "hw/ptu/ptu_device.hpp"

namespace saccade::hw {
namespace {

TEST(PanTiltUri, BuildsEachDriver) {
  auto p = make_pan_tilt("ptu:/dev/ttyUSB0?baud=38400", "oike_head");
  EXPECT_NE(dynamic_cast<ptu::PtuDevice*>(p.get()), nullptr);
  EXPECT_EQ(p->name(), "oike_head");
  auto d = make_pan_tilt("dynamixel:/dev/ttyUSB0?baud=4000000&ids=1,2&watchdog_ms=40&mode=position");
  EXPECT_NE(dynamic_cast<dynamixel::DynamixelPanTilt*>(d.get()), nullptr);
  EXPECT_EQ(d->mode(), PanTiltMode::kPosition);
  auto t = make_pan_tilt("ptu+tcp://192.168.1.110:4000");
  EXPECT_NE(dynamic_cast<ptu::PtuDevice*>(t.get()), nullptr);
}

TEST(PanTiltUri, WorksEndToEndOnASimulatedUnit) {
  devsim::PtuSimulator sim;
  auto dev = make_pan_tilt("ptu:" + sim.port() + "?baud=38400&timeout_ms=1000");
  const Status s = dev->configure();
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(sim.velocity_mode());
}

TEST(PanTiltUri, AccelKeyProgramsThePtu) {
  devsim::PtuSimulator sim;
  auto dev = make_pan_tilt("ptu:" + sim.port() + "?accel=2.5&timeout_ms=1000");
  const Status s = dev->configure();
  ASSERT_TRUE(s.ok()) << s.message;
  // 2.5 rad/s^2 / (185.1428 arc-seconds = 8.97598e-4 rad) = 2785.2 -> 2785 positions/s^2.
  EXPECT_EQ(sim.pan_acceleration(), 2785.0);
  EXPECT_EQ(sim.tilt_acceleration(), 2785.0);
}

TEST(PanTiltUri, BadUrisNameTheProblem) {
  auto expect_msg = [](const std::string& uri, const std::string& part) {
    try {
      (void)make_pan_tilt(uri);
      ADD_FAILURE() << "no throw for " << uri;
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("'" + uri + "'"), std::string::npos) << m;
      EXPECT_NE(m.find(part), std::string::npos) << m;
    }
  };
  expect_msg("serial:/dev/ttyUSB0", "unknown scheme 'serial'");
  expect_msg("ptu:/dev/ttyUSB0?bad=1", "unknown key 'bad'");
  expect_msg("ptu:/dev/ttyUSB0?baud=fast", "'baud' is not an integer");
  expect_msg("dynamixel:/dev/ttyUSB0?ids=1", "'ids' must be 'pan,tilt'");
  expect_msg("ptu+tcp://host", "missing ':port'");
  expect_msg("ptu:/dev/ttyUSB0?mode=torque", "'mode' must be velocity or position");
  expect_msg("/dev/ttyUSB0", "missing scheme");
  expect_msg("ptu:/dev/ttyUSB0?accel=-3", "'accel' must be a positive number");
  expect_msg("ptu:/dev/ttyUSB0?accel=fast", "'accel' must be a positive number");
  expect_msg("dynamixel:/dev/ttyUSB0?accel=3", "unknown key 'accel'");
}

// A fuzzer finding (CI, stop 27): a timeout of 14750226666666666 ms overflowed the signed
// conversion to the Dynamixel bus's microseconds (UBSan). Every driver's timeout_ms is now
// bounded to 1..60000 ms where the URI is read, the same bound for each scheme.
TEST(PanTiltUri, ReplyTimeoutsAreBoundedForEveryScheme) {
  for (const std::string uri : {"dynamixel:/dev/ttyUSB0?timeout_ms=14750226666666666", "ptu:/dev/ttyUSB0?timeout_ms=60001",
                                "ptu+tcp://host:4000?timeout_ms=0", "dynamixel:/dev/ttyUSB0?timeout_ms=-20",
                                "visca:/dev/ttyUSB0?timeout_ms=9223372036854775807"}) {
    try {
      (void)make_pan_tilt(uri);
      ADD_FAILURE() << "no throw for " << uri;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'timeout_ms' must be 1..60000 ms, got "), std::string::npos) << e.what();
    }
  }
  // The bounds themselves are accepted.
  EXPECT_NO_THROW((void)make_pan_tilt("dynamixel:/dev/ttyUSB0?timeout_ms=60000"));
  EXPECT_NO_THROW((void)make_pan_tilt("ptu:/dev/ttyUSB0?timeout_ms=1"));
  EXPECT_NO_THROW((void)make_pan_tilt("visca:/dev/ttyUSB0?timeout_ms=60000"));
}

}  // namespace
}  // namespace saccade::hw
