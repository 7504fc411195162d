// The device simulators' drive play (world.imperfections.drive.backlash on `saccade run`):
// PtuSimulator::set_backlash and DynamixelSimulator::set_backlash, driven by the real drivers over
// the pty, on the external clock (the model moves only by advance_by, so every position below is
// a hand calculation). PTU: the load trails the motor by half the play while a flank pushes,
// stands still for exactly the play's width after a reversal, and the camera's angles
// (PtuSimAngles) are the load's while PP reports the motor (a PTU counts steps). DYNAMIXEL: the
// encoder is on the output shaft, so the position loop brings the load, not the motor, to the
// goal, and the present position and the camera (DynamixelSimAngles) are the load's.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "hw/devsim/dynamixel_simulator.hpp"
#include "hw/devsim/ptu_simulator.hpp"
#include "hw/dynamixel/dynamixel_pan_tilt.hpp"
#include "hw/dynamixel/x_series.hpp"
#include "hw/ptu/ptu_device.hpp"
#include "hw/sim/devsim_angles.hpp"
#include "hw/transport/serial_transport.hpp"
#include "tests/hw/eventually.hpp"

namespace saccade::hw {
namespace {

using namespace std::chrono_literals;

// 185.1428 arc-seconds per position (PTU-D46 manual 4.3.3) in radians.
constexpr double kStep = 185.1428 / 3600.0 * std::numbers::pi / 180.0;

ptu::PtuConfig driver_config() {
  ptu::PtuConfig c;
  c.name = "ptu-sim";
  c.command_timeout = 1000ms;  // a reply merely late on a loaded machine is no fault here
  return c;
}

TEST(PtuBacklash, TheLoadTrailsByHalfThePlayAndAReversalLosesExactlyThePlay) {
  constexpr double kPlay = 10.0;  // positions
  constexpr double kDt = 1e-3;    // s, one motion step
  auto sim = std::make_shared<devsim::PtuSimulator>();
  ptu::PtuDevice dev(std::make_unique<SerialTransport>(SerialConfig{sim->port(), 38400, false}), driver_config());
  ASSERT_TRUE(dev.configure().ok());
  ASSERT_TRUE(dev.activate().ok());
  sim->set_external_time(true);
  sim->set_position(0.0, 0.0);
  sim->set_backlash(kPlay, kPlay);
  EXPECT_EQ(sim->pan_load(), 0.0);  // the motor centred in its gap

  // Forward: 0.2 rad/s = 223 positions/s (PtuPty.VelocitySessionMovesAndHaltsOnDeactivate),
  // reached after 223 / 2000 s at the factory 2000 positions/s^2. The load stands until the
  // motor has crossed half the gap, then follows b/2 behind at the motor's rate.
  ASSERT_TRUE(dev.write_velocity(0.2, 0.0).ok());
  for (int k = 0; k < 500; ++k) sim->advance_by(kDt);
  ASSERT_EQ(sim->pan_speed(), 223.0);
  EXPECT_NEAR(sim->pan_load(), sim->pan_position() - kPlay / 2, 1e-9);
  EXPECT_EQ(sim->pan_load_speed(), 223.0);
  EXPECT_EQ(sim->tilt_load(), 0.0);  // the tilt axis never moved

  // The camera looks with the load; PP reports the motor's step count.
  const hw::sim::PtuSimAngles camera(sim, 185.1428, 185.1428);
  EXPECT_NEAR(camera.angles().pan, sim->pan_load() * kStep, 1e-12);
  EXPECT_NEAR(camera.angles().pan_rate, 223.0 * kStep, 1e-12);
  PanTiltState st;
  ASSERT_TRUE(dev.read(st).ok());
  EXPECT_NEAR(st.pan, std::round(sim->pan_position()) * kStep, 1e-12);
  EXPECT_GT(std::abs(st.pan - camera.angles().pan), 4.0 * kStep);

  // Reverse to -223 positions/s. The motor turns at its maximum M; the load stays at M - b/2
  // (rate 0) until the motor is back at M - b, then follows b/2 ahead of it.
  ASSERT_TRUE(dev.write_velocity(-0.2, 0.0).ok());
  double top = sim->pan_position();
  int standing = 0;
  for (int k = 0; k < 500; ++k) {
    sim->advance_by(kDt);
    top = std::max(top, sim->pan_position());
    if (sim->pan_speed() < 0.0 && sim->pan_position() >= top - kPlay) {
      ++standing;
      EXPECT_NEAR(sim->pan_load(), top - kPlay / 2, 1e-9) << k;
      EXPECT_EQ(sim->pan_load_speed(), 0.0) << k;
    }
  }
  // 10 positions at up to 223 positions/s take at least 10 / 223 s = 45 steps of 1 ms.
  EXPECT_GE(standing, 45);
  ASSERT_EQ(sim->pan_speed(), -223.0);
  EXPECT_NEAR(sim->pan_load(), sim->pan_position() + kPlay / 2, 1e-9);
  EXPECT_EQ(sim->pan_load_speed(), -223.0);
  EXPECT_NEAR(camera.angles().pan, (sim->pan_position() + kPlay / 2) * kStep, 1e-12);
  (void)dev.deactivate();
}

TEST(PtuBacklash, WithoutAPlayTheLoadIsTheMotor) {
  auto sim = std::make_shared<devsim::PtuSimulator>();
  ptu::PtuDevice dev(std::make_unique<SerialTransport>(SerialConfig{sim->port(), 38400, false}), driver_config());
  ASSERT_TRUE(dev.configure().ok());
  ASSERT_TRUE(dev.activate().ok());
  sim->set_external_time(true);
  ASSERT_TRUE(dev.write_velocity(0.2, -0.1).ok());
  for (int k = 0; k < 300; ++k) {
    sim->advance_by(1e-3);
    ASSERT_EQ(sim->pan_load(), sim->pan_position());
    ASSERT_EQ(sim->tilt_load(), sim->tilt_position());
    ASSERT_EQ(sim->pan_load_speed(), sim->pan_speed());
    ASSERT_EQ(sim->tilt_load_speed(), sim->tilt_speed());
  }
  EXPECT_THROW(sim->set_backlash(-1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(sim->set_backlash(0.0, std::nan("")), std::invalid_argument);
  (void)dev.deactivate();
}

dynamixel::DynamixelPanTiltConfig dynamixel_config(PanTiltMode mode) {
  dynamixel::DynamixelPanTiltConfig c;
  c.name = "dxl-sim";
  c.timeout = 1000ms;  // as tests/hw/devsim/dynamixel_pty_test.cpp: a late status is no fault here
  c.watchdog = 2540ms;
  c.max_failures = 5;
  c.mode = mode;
  return c;
}

TEST(DynamixelBacklash, ThePositionLoopClosesOnTheOutputShaft) {
  namespace xs = dynamixel::xseries;
  constexpr double kPlay = 20.0;  // counts
  auto sim = std::make_shared<devsim::DynamixelSimulator>();
  dynamixel::DynamixelPanTilt dev(std::make_unique<SerialTransport>(SerialConfig{sim->port(), 4000000, false}),
                                  dynamixel_config(PanTiltMode::kPosition));
  ASSERT_TRUE(dev.configure().ok());
  ASSERT_TRUE(dev.activate().ok());
  sim->set_external_time(true);
  sim->set_backlash(kPlay);
  // Goal 200 counts above the centre (2048); 2 s of the 10 /s proportional loop (e^-20), short
  // of the 2.54 s bus watchdog.
  ASSERT_TRUE(dev.write_position(200 * xs::kRadPerCount, 0.0).ok());
  // A Sync Write has no status: wait until the simulator has taken the goal.
  ASSERT_TRUE(testing::eventually([&] { return sim->table_u32(1, xs::kGoalPosition) == 2248u; }));
  for (int k = 0; k < 2000; ++k) sim->advance_by(1e-3);
  EXPECT_NEAR(sim->load_position(1), 2248.0, 1e-3);  // the load at the goal ...
  EXPECT_NEAR(std::abs(sim->position(1) - sim->load_position(1)), kPlay / 2, 1e-9);  // ... the motor b/2 from it
  EXPECT_EQ(sim->table_u32(1, xs::kPresentPosition), 2248u);  // the encoder reads the load
  const hw::sim::DynamixelSimAngles camera(sim, 1, 2);
  EXPECT_NEAR(camera.angles().pan, (sim->load_position(1) - 2048.0) * xs::kRadPerCount, 1e-12);
  EXPECT_EQ(sim->load_position(2), 2048.0);  // tilt never moved
  (void)dev.deactivate();
}

TEST(DynamixelBacklash, AReversalLosesExactlyThePlayAndWithoutOneTheLoadIsTheMotor) {
  constexpr double kPlay = 20.0;  // counts
  auto sim = std::make_shared<devsim::DynamixelSimulator>();
  dynamixel::DynamixelPanTilt dev(std::make_unique<SerialTransport>(SerialConfig{sim->port(), 4000000, false}),
                                  dynamixel_config(PanTiltMode::kVelocity));
  ASSERT_TRUE(dev.configure().ok());
  ASSERT_TRUE(dev.activate().ok());
  sim->set_external_time(true);
  namespace xs = dynamixel::xseries;
  // Without a play: 1.0 rad/s = 42 units (DynamixelPty.VelocitySessionSyncWriteAndSyncRead).
  ASSERT_TRUE(dev.write_velocity(1.0, 0.0).ok());
  ASSERT_TRUE(testing::eventually([&] { return sim->table_u32(1, xs::kGoalVelocity) == 42u; }));
  for (int k = 0; k < 100; ++k) {
    sim->advance_by(1e-3);
    ASSERT_EQ(sim->load_position(1), sim->position(1));
    ASSERT_EQ(sim->load_velocity(1), sim->velocity(1));
  }
  ASSERT_EQ(sim->velocity(1), 42.0);
  sim->set_backlash(kPlay);  // the motor centred in its gap: the load stands for b/2 first
  for (int k = 0; k < 200; ++k) sim->advance_by(1e-3);
  EXPECT_NEAR(sim->load_position(1), sim->position(1) - kPlay / 2, 1e-9);
  EXPECT_EQ(sim->load_velocity(1), 42.0);
  ASSERT_TRUE(dev.write_velocity(-1.0, 0.0).ok());
  ASSERT_TRUE(testing::eventually([&] { return static_cast<std::int32_t>(sim->table_u32(1, xs::kGoalVelocity)) == -42; }));
  double top = sim->position(1);
  int standing = 0;
  for (int k = 0; k < 300; ++k) {
    sim->advance_by(1e-3);
    top = std::max(top, sim->position(1));
    if (sim->velocity(1) < 0.0 && sim->position(1) >= top - kPlay) {
      ++standing;
      EXPECT_NEAR(sim->load_position(1), top - kPlay / 2, 1e-9) << k;
      EXPECT_EQ(sim->load_velocity(1), 0.0) << k;
    }
  }
  EXPECT_GT(standing, 0);
  ASSERT_EQ(sim->velocity(1), -42.0);
  EXPECT_NEAR(sim->load_position(1), sim->position(1) + kPlay / 2, 1e-9);
  EXPECT_EQ(sim->load_velocity(1), -42.0);
  EXPECT_THROW(sim->set_backlash(-1.0), std::invalid_argument);
  (void)dev.deactivate();
}

}  // namespace
}  // namespace saccade::hw
