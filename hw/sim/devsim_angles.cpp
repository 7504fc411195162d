// Conversions are the drivers' own (cited in the header), written against the simulators'
// units: counts and velocity units for Dynamixel, positions for the PTU.
#include "hw/sim/devsim_angles.hpp"

#include <numbers>
#include <stdexcept>

#include "hw/dynamixel/x_series.hpp"

namespace saccade::hw::sim {

DynamixelSimAngles::DynamixelSimAngles(std::shared_ptr<const devsim::DynamixelSimulator> simulator, std::uint8_t pan_id,
                                       std::uint8_t tilt_id, std::int32_t zero_count)
    : sim_(std::move(simulator)), pan_id_(pan_id), tilt_id_(tilt_id), zero_(static_cast<double>(zero_count)) {
  if (!sim_) throw std::invalid_argument("DynamixelSimAngles: simulator is null");
  if (pan_id_ == tilt_id_) throw std::invalid_argument("DynamixelSimAngles: pan and tilt IDs are equal");
}

PlatformAngles DynamixelSimAngles::angles() const {
  namespace xs = dynamixel::xseries;
  PlatformAngles a;
  // The output shaft's: what the camera turns with (behind the drive's play, if any).
  a.pan = (sim_->load_position(pan_id_) - zero_) * xs::kRadPerCount;
  a.tilt = (sim_->load_position(tilt_id_) - zero_) * xs::kRadPerCount;
  a.pan_rate = sim_->load_velocity(pan_id_) * xs::kRadPerSecPerUnit;
  a.tilt_rate = sim_->load_velocity(tilt_id_) * xs::kRadPerSecPerUnit;
  return a;
}

PtuSimAngles::PtuSimAngles(std::shared_ptr<const devsim::PtuSimulator> simulator, double pan_resolution,
                           double tilt_resolution)
    : sim_(std::move(simulator)) {
  if (!sim_) throw std::invalid_argument("PtuSimAngles: simulator is null");
  if (!(pan_resolution > 0.0) || !(tilt_resolution > 0.0)) throw std::invalid_argument("PtuSimAngles: resolution must be > 0");
  constexpr double kRadPerArcsec = std::numbers::pi / (180.0 * 3600.0);
  pan_r_ = pan_resolution * kRadPerArcsec;
  tilt_r_ = tilt_resolution * kRadPerArcsec;
}

PlatformAngles PtuSimAngles::angles() const {
  PlatformAngles a;
  // The load's angles: what the camera turns with (behind the drive's play, if the simulator
  // has one; PP/TP report the motor's step count).
  a.pan = sim_->pan_load() * pan_r_;
  a.tilt = sim_->tilt_load() * tilt_r_;
  a.pan_rate = sim_->pan_load_speed() * pan_r_;
  a.tilt_rate = sim_->tilt_load_speed() * tilt_r_;
  return a;
}

}  // namespace saccade::hw::sim
