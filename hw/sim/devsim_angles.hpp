// The true platform angles of a device simulator's motion model (hw/devsim), converted with
// the same rules as the real drivers, so a simulated camera looks where the simulated unit
// actually is while the host only knows what the driver reads back over the pty.
//
//   Dynamixel (hw/dynamixel/x_series.hpp): angle = (count - zero_count) 2 pi / 4096,
//                                          rate  = units 0.229 rpm = units 0.229 2 pi / 60 rad/s,
//                                          of the output shaft (DynamixelSimulator::set_backlash;
//                                          without a play, the motor's)
//   PTU (hw/ptu/ptu_device.hpp):           angle = positions r, rate = (positions/s) r,
//                                          r = resolution [arc-seconds] pi / (180 3600),
//                                          of the load behind the unit's play (PtuSimulator::
//                                          set_backlash; without one, the motor's)
// Signs are the drivers' (positive counts = positive angle), which configs must match to the
// CameraHead's convention (positive pan towards +x, positive tilt up).
#pragma once

#include <cstdint>
#include <memory>

#include "hw/devsim/dynamixel_simulator.hpp"
#include "hw/devsim/ptu_simulator.hpp"
#include "hw/sim/pan_tilt_angle_provider.hpp"

namespace saccade::hw::sim {

/// Reads two servos of a DynamixelSimulator (thread-safe getters).
class DynamixelSimAngles final : public PanTiltAngleProvider {
 public:
  /// @throws std::invalid_argument for a null simulator or equal IDs.
  DynamixelSimAngles(std::shared_ptr<const devsim::DynamixelSimulator> simulator, std::uint8_t pan_id,
                     std::uint8_t tilt_id, std::int32_t zero_count = 2048);
  [[nodiscard]] PlatformAngles angles() const override;

 private:
  std::shared_ptr<const devsim::DynamixelSimulator> sim_;
  std::uint8_t pan_id_, tilt_id_;
  double zero_;
};

/// Reads the axes of a PtuSimulator (thread-safe getters).
class PtuSimAngles final : public PanTiltAngleProvider {
 public:
  /// @param pan_resolution, tilt_resolution  arc-seconds per position (the simulator's PR/TR)
  /// @throws std::invalid_argument for a null simulator or a resolution <= 0.
  PtuSimAngles(std::shared_ptr<const devsim::PtuSimulator> simulator, double pan_resolution, double tilt_resolution);
  [[nodiscard]] PlatformAngles angles() const override;

 private:
  std::shared_ptr<const devsim::PtuSimulator> sim_;
  double pan_r_, tilt_r_;  // rad per position
};

}  // namespace saccade::hw::sim
