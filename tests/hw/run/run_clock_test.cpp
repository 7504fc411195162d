// What a run's unit drivers get under each clock (hw/run/run_clock.hpp driver_defaults, through
// hw/driver_defaults.hpp): their own reply timeouts on the wall clock; in lockstep a simulated
// unit's driver waits up to the lockstep settle timeout for a reply, unless the URI sets its
// own; and a real unit is refused in lockstep naming its key. The URIs are opened as written.
#include "hw/run/run_clock.hpp"

#include <gtest/gtest.h>

#include <string>

#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/dynamixel/dynamixel_pan_tilt.hpp"
#include "hw/lockstep_clock.hpp"
#include "hw/pan_tilt_uri.hpp"
#include "hw/ptu/ptu_device.hpp"
#include "hw/visca/visca_pan_tilt.hpp"
#include "hw/visca/visca_zoom_focus.hpp"
#include "hw/zoom_focus_uri.hpp"
#include "model/optics/lens_map.hpp"

namespace saccade::hw {
namespace {

using std::chrono::milliseconds;

// The reply timeout the driver behind `uri` was built with, opened with `clock`'s defaults.
milliseconds reply_timeout(RunClock clock, const std::string& uri) {
  auto unit = make_pan_tilt(uri, "unit", std::nullopt, driver_defaults(clock));
  auto* devsim = dynamic_cast<devsim::DevsimPanTilt*>(unit.get());
  PanTiltDevice* driver = devsim ? &devsim->driver() : unit.get();
  if (const auto* ptu = dynamic_cast<const ptu::PtuDevice*>(driver)) return ptu->config().command_timeout;
  if (const auto* dxl = dynamic_cast<const dynamixel::DynamixelPanTilt*>(driver)) return std::chrono::duration_cast<milliseconds>(dxl->config().timeout);
  if (auto* visca = dynamic_cast<visca::ViscaPanTilt*>(driver)) return visca->link().config().command_timeout;
  ADD_FAILURE() << "unknown driver behind " << uri;
  return milliseconds(0);
}

TEST(DriverDefaults, WallClockLeavesEachDriverItsOwnReplyTimeout) {
  EXPECT_FALSE(driver_defaults(RunClock::kWall).min_reply_timeout.has_value());
  // The drivers' defaults: PTU 100 ms per reply, DYNAMIXEL 20 ms per status (hw/pan_tilt_uri.hpp).
  EXPECT_EQ(reply_timeout(RunClock::kWall, "devsim+ptu:"), milliseconds(100));
  EXPECT_EQ(reply_timeout(RunClock::kWall, "devsim+dynamixel:?ids=1,2&mode=position"), milliseconds(20));
  EXPECT_EQ(reply_timeout(RunClock::kWall, "devsim+visca:wall_clock_defaults"), milliseconds(100));
}

TEST(DriverDefaults, LockstepGivesEverySimulatedDriverTheSettleTimeoutPerReply) {
  // LockstepClock::kSettleTimeout is 5 s: 5000 ms.
  ASSERT_EQ(LockstepClock::kSettleTimeout, std::chrono::seconds(5));
  EXPECT_EQ(driver_defaults(RunClock::kLockstep).min_reply_timeout, milliseconds(5000));
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+ptu:"), milliseconds(5000));
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+dynamixel:?ids=1,2&mode=position"), milliseconds(5000));
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+visca:lockstep_defaults"), milliseconds(5000));
  // The lens of a VISCA camera is on the same link, built with the same defaults.
  const auto map = model::optics::LensMap::geometric_parfocal(0.006, 0.072, 1.0, 10.0);
  auto lens = make_zoom_focus("devsim+visca:lockstep_lens", "lens", map, driver_defaults(RunClock::kLockstep));
  EXPECT_EQ(dynamic_cast<visca::ViscaZoomFocus&>(*lens).link().config().command_timeout, milliseconds(5000));
}

// On the wall clock the URI's own timeout wins; in lockstep the settle timeout is a floor under
// it (a wall-time bound written for a real link must not make a late simulator reply a device
// error there), and a longer one stands.
TEST(DriverDefaults, TheUrisOwnTimeoutWinsOnTheWallClockAndIsFlooredInLockstep) {
  EXPECT_EQ(reply_timeout(RunClock::kWall, "devsim+ptu:?timeout_ms=250"), milliseconds(250));
  EXPECT_EQ(reply_timeout(RunClock::kWall, "devsim+dynamixel:?ids=1,2&timeout_ms=40"), milliseconds(40));
  EXPECT_EQ(reply_timeout(RunClock::kWall, "devsim+visca:own_timeout_wall?timeout_ms=500"), milliseconds(500));
  EXPECT_EQ(driver_defaults(RunClock::kLockstep).min_reply_timeout, milliseconds(5000));
  EXPECT_FALSE(driver_defaults(RunClock::kWall).min_reply_timeout.has_value());
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+ptu:?timeout_ms=250"), milliseconds(5000));
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+dynamixel:?ids=1,2&timeout_ms=40"), milliseconds(5000));
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+visca:own_timeout?timeout_ms=500"), milliseconds(5000));
  EXPECT_EQ(reply_timeout(RunClock::kLockstep, "devsim+ptu:?timeout_ms=9000"), milliseconds(9000));
}

TEST(RequireSimulatedPanTilt, LockstepRefusesARealUnitNamingTheKey) {
  auto doc = model::config::ConfigDocument::load_string("pan_tilt: x\n", "run.yaml");
  EXPECT_NO_THROW(require_simulated_pan_tilt(RunClock::kWall, doc.root(), "pan_tilt", "ptu:/dev/ttyUSB0"));
  EXPECT_NO_THROW(require_simulated_pan_tilt(RunClock::kLockstep, doc.root(), "pan_tilt", "devsim+ptu:"));
  try {
    require_simulated_pan_tilt(RunClock::kLockstep, doc.root(), "pan_tilt", "ptu:/dev/ttyUSB0");
    FAIL() << "no error";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.yaml: pan_tilt: names the real device 'ptu:/dev/ttyUSB0'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace saccade::hw
