// The URI a run opens for its pan-tilt or zoom-focus unit under each clock (hw/run/run_clock.hpp): unchanged on
// the wall clock; in lockstep a simulated unit's driver waits up to the lockstep settle timeout
// for a reply, unless the URI sets its own, and a real unit is refused naming its key.
#include "hw/run/run_clock.hpp"

#include <gtest/gtest.h>

#include <string>

#include "hw/lockstep_clock.hpp"
#include "hw/pan_tilt_uri.hpp"

namespace saccade::hw {
namespace {

std::string opened(RunClock clock, const std::string& uri) {
  auto doc = model::config::ConfigDocument::load_string("pan_tilt: x\n", "run.yaml");
  return run_unit_uri(clock, doc.root(), "pan_tilt", uri);
}

TEST(RunUnitUri, WallClockOpensTheConfiguredUri) {
  EXPECT_EQ(opened(RunClock::kWall, "devsim+dynamixel:?ids=1,2&mode=position"), "devsim+dynamixel:?ids=1,2&mode=position");
  EXPECT_EQ(opened(RunClock::kWall, "ptu:/dev/ttyUSB0"), "ptu:/dev/ttyUSB0");
}

TEST(RunUnitUri, LockstepGivesASimulatedUnitTheSettleTimeoutPerReply) {
  // LockstepClock::kSettleTimeout is 5 s: 5000 ms.
  ASSERT_EQ(LockstepClock::kSettleTimeout, std::chrono::seconds(5));
  EXPECT_EQ(opened(RunClock::kLockstep, "devsim+dynamixel:?ids=1,2&mode=position"),
            "devsim+dynamixel:?ids=1,2&mode=position&timeout_ms=5000");
  EXPECT_EQ(opened(RunClock::kLockstep, "devsim+ptu:"), "devsim+ptu:?timeout_ms=5000");
  EXPECT_EQ(opened(RunClock::kLockstep, "devsim+visca:left"), "devsim+visca:left?timeout_ms=5000");
  // The URI's own timeout is kept.
  EXPECT_EQ(opened(RunClock::kLockstep, "devsim+ptu:?timeout_ms=250"), "devsim+ptu:?timeout_ms=250");
  // The drivers accept the key (the URI parses and names a velocity-mode PTU as before).
  EXPECT_NO_THROW((void)make_pan_tilt(opened(RunClock::kLockstep, "devsim+ptu:"), "unit"));
}

TEST(RunUnitUri, LockstepRefusesARealUnitNamingTheKey) {
  try {
    (void)opened(RunClock::kLockstep, "ptu:/dev/ttyUSB0");
    FAIL() << "no error";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.yaml: pan_tilt: names the real device 'ptu:/dev/ttyUSB0'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace saccade::hw
