// Where a simulated camera's platform points: the pan/tilt angles (and rates) a SimulatedWorld
// reads when it renders a frame. Implementations read a device simulator's motion model
// (hw/sim/devsim_angles.hpp), so a closed loop runs through the real driver, or hold fixed
// angles (tests, a still head).
#pragma once

#include <mutex>

namespace saccade::hw::sim {

/// Platform angles at one instant (rad, rad/s), in the CameraHead's sign convention
/// (model/optics/camera_head.hpp: positive pan turns the optical axes towards +x, positive
/// tilt up, towards -y).
struct PlatformAngles {
  double pan = 0.0, tilt = 0.0;            ///< rad
  double pan_rate = 0.0, tilt_rate = 0.0;  ///< rad/s
};

/// A source of the true platform angles. angles() is called from render threads: it must be
/// thread-safe and must not block for long.
class PanTiltAngleProvider {
 public:
  virtual ~PanTiltAngleProvider() = default;
  [[nodiscard]] virtual PlatformAngles angles() const = 0;
};

/// Angles set by hand (a still platform, or a test moving it).
class FixedAngles final : public PanTiltAngleProvider {
 public:
  explicit FixedAngles(PlatformAngles a = {}) : angles_(a) {}
  [[nodiscard]] PlatformAngles angles() const override {
    const std::lock_guard lock(mutex_);
    return angles_;
  }
  void set(PlatformAngles a) {
    const std::lock_guard lock(mutex_);
    angles_ = a;
  }

 private:
  mutable std::mutex mutex_;
  PlatformAngles angles_;
};

}  // namespace saccade::hw::sim
