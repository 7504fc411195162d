// A PanTiltDevice (PTU, Dynamixel pair, or a test unit) played as a LoopDevice, so the
// fixed-rate loop, its guard, its watchdog and the safety supervisor drive a real pan-tilt head.
//
// | port           | kind    | size | unit  | meaning                                        |
// |----------------|---------|------|-------|------------------------------------------------|
// | angle          | state   | 2    | rad   | measured (pan, tilt)                           |
// | rate           | state   | 2    | rad/s | measured rates; if the unit reports none (PTU  |
// |                |         |      |       | in velocity mode), (angle_k - angle_j) /       |
// |                |         |      |       | (t_k - t_j) over the previous successful read j |
// |                |         |      |       | (not T: periods may be skipped; 0 at first)     |
// | limit_events   | state   | 2    | 1     | asynchronous limit hits seen (pan, tilt)       |
// | rate_command   | command | 2    | rad/s | velocity mode: (pan, tilt) rates               |
// | angle_command  | command | 2    | rad   | position mode: (pan, tilt) angles              |
// Exactly one of the two commands exists, by the unit's mode.
//
// Lifecycle: configure / activate / deactivate / cleanup forward to the unit and name the
// device and its URI (or description) in their messages; reset() brings the unit back to
// unconfigured whatever state it was left in. read()/write() forward the unit's Status
// unchanged (kError counted by the loop, kDeactivate a safe stop).
//
// emergency_stop() (any thread, e.g. the watchdog's) first raises a stop flag, which makes
// any write() that has not started return kDeactivate without touching the unit, then takes
// the unit's lock (waiting at most for the one driver call in progress, bounded by the
// driver's reply timeouts) and sends halt(). Writes stay refused until the next activate();
// reads go on (a halted unit may be read).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "hw/driver_defaults.hpp"
#include "hw/loop_device.hpp"
#include "hw/pan_tilt_device.hpp"
#include "hw/safety/joint_limit_source.hpp"

namespace saccade::hw {

class PanTiltLoopDevice final : public LoopDevice, public safety::JointLimitSource {
 public:
  /// @param description  how messages name the unit (its URI); empty: the unit's name.
  /// @throws std::invalid_argument if `unit` is null.
  PanTiltLoopDevice(std::string name, std::unique_ptr<PanTiltDevice> unit, std::string description = {});
  ~PanTiltLoopDevice() override;

  /// A device for a URI (hw/pan_tilt_uri.hpp). `host_limits`, when given, are programmed into
  /// units that take limits (Dynamixel: position limits and velocity limit; the PTU reports
  /// its own). Nothing is opened until configure().
  /// @throws std::invalid_argument naming the URI.
  static std::unique_ptr<PanTiltLoopDevice> from_uri(std::string_view uri, std::string name = "pan_tilt",
                                                     const std::optional<PanTiltLimits>& host_limits = std::nullopt,
                                                     const DriverDefaults& defaults = {});

  Status read(double t, double period) noexcept override;
  Status write(double t, double period) noexcept override;
  [[nodiscard]] bool is_actuator() const override { return true; }
  void emergency_stop() noexcept override;

  /// Pan (element 0) / tilt (1) range of state "angle" from the unit's limits (after configure).
  [[nodiscard]] std::optional<safety::JointRange> joint_range(std::string_view state, int element) const override;

  [[nodiscard]] PanTiltMode mode() const { return mode_; }
  [[nodiscard]] PanTiltDevice& unit() { return *unit_; }
  [[nodiscard]] const PanTiltDevice& unit() const { return *unit_; }
  [[nodiscard]] const std::string& description() const { return description_; }
  /// Whether an emergency stop is latched (until the next activate()).
  [[nodiscard]] bool emergency_stopped() const { return stop_requested_.load(); }
  /// Number of halt() commands sent by emergency_stop().
  [[nodiscard]] int emergency_halts() const { return emergency_halts_.load(); }

 protected:
  Status on_configure() override;
  Status on_activate() override;
  Status on_deactivate() override;
  Status on_cleanup() override;
  Status on_reset() override;

 private:
  Status named(Status s, std::string_view what);

  std::unique_ptr<PanTiltDevice> unit_;
  std::string description_;
  PanTiltMode mode_;
  int angle_ = -1, rate_ = -1, limit_events_ = -1, command_ = -1;
  std::mutex mutex_;  // serialises unit calls between the loop thread and emergency_stop()
  std::atomic<bool> stop_requested_{false};
  std::atomic<int> emergency_halts_{0};
  PanTiltState measured_{};
  double previous_pan_ = 0.0, previous_tilt_ = 0.0, previous_t_ = 0.0;
  bool have_previous_ = false;
  std::string message_;
};

}  // namespace saccade::hw
