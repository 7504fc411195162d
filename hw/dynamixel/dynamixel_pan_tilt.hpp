// Two DYNAMIXEL X-series servos (pan ID, tilt ID) on one Protocol 2.0 bus as a PanTiltDevice,
// for fast loops (500 Hz at 4 Mbit/s).
//
// configure(): open, ping both IDs, torque off, then the EEPROM settings
//   return delay time (9) = 0, operating mode (11) = 1 velocity | 3 position,
//   velocity limit (44), max/min position limits (48/52).
// activate():  bus watchdog (98) = 0 (clears a watchdog trip), goal velocity 0 or goal
//   position = present position, torque enable (64) = 1, bus watchdog = watchdog / 20 ms.
// Each cycle: write = one Sync Write of goal velocity (104) or goal position (116);
//   read = one Sync Read of bus watchdog .. present position (98..135, 38 bytes) from both: the
//   positions and velocities, and the watchdog byte, which reads 0xFF once the watchdog has
//   tripped. A trip is reported by that same read as kDeactivate "dynamixel: bus watchdog
//   tripped on the pan|tilt servo ..." (a safe stop and a latched fault): no extra round trip,
//   and never silence, since the goals the servo then ignores are Sync Writes without a status.
// deactivate(): goal velocity 0 (position mode: goal = last read position), watchdog off,
//   torque stays on (a tilt axis would otherwise drop under load). cleanup(): torque off, close.
// The cycle read is a Fast Sync Read (one status packet for both servos, instruction 0x8A) when
// fast_sync_read says so (auto: both servos' model number and firmware support it, from the
// ping at configure). configure() also reads the FTDI latency timer of the port's USB serial
// device (hw/transport/usb_latency.hpp) and warns, naming the file and the fix, above 1 ms.
// Conversions and the model assumption: hw/dynamixel/x_series.hpp. Commands are saturated at
// the configured limits (counted). If the host stops talking, the servos' bus watchdog stops
// them on its own after `watchdog`: this is the device-side safety the PTU lacks.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hw/dynamixel/bus.hpp"
#include "hw/dynamixel/x_series.hpp"
#include "hw/pan_tilt_device.hpp"
#include "hw/transport/link_state.hpp"
#include "hw/transport/transport.hpp"

namespace saccade::hw::dynamixel {

/// Which Sync Read the cycle uses.
enum class FastSyncRead {
  kAuto,  ///< Fast Sync Read (0x8A) if both servos' model and firmware support it (ping)
  kOn,    ///< always (the servos must support it)
  kOff,   ///< always the plain Sync Read (0x82)
};

/// Driver settings (SI units).
struct DynamixelPanTiltConfig {
  std::string name = "dynamixel";
  std::uint8_t pan_id = 1;
  std::uint8_t tilt_id = 2;
  PanTiltMode mode = PanTiltMode::kVelocity;
  std::chrono::microseconds timeout{20000};        ///< per status packet
  std::chrono::milliseconds watchdog{100};         ///< bus watchdog, a multiple of 20 ms, 20..2540
  double rate_limit = 3.0;                         ///< rad/s, both axes (velocity limit, 44)
  double pan_min = -1.5, pan_max = 1.5;            ///< rad about the zero count
  double tilt_min = -0.8, tilt_max = 0.8;          ///< rad about the zero count
  std::int32_t zero_count = 2048;                  ///< count that reads as 0 rad
  int max_failures = 3;                            ///< consecutive timeouts before the link is lost
  FastSyncRead fast_sync_read = FastSyncRead::kAuto;
  /// The serial device (or its /dev/serial/by-id link) whose FTDI latency timer start-up
  /// checks (empty: not a local serial port, no check).
  std::string serial_port;
  std::string sysfs_root = "/sys";                 ///< where that check looks (tests: a fake tree)
};

/// The driver.
class DynamixelPanTilt final : public PanTiltDevice {
 public:
  /// @throws std::invalid_argument naming the field for a null transport, equal IDs,
  /// a watchdog that is not a multiple of 20 ms in 20..2540 ms, non-positive rate limit,
  /// empty or out-of-range position limits.
  DynamixelPanTilt(std::unique_ptr<Transport> transport, DynamixelPanTiltConfig config);
  ~DynamixelPanTilt() override;

  Status halt() override;
  [[nodiscard]] PanTiltLimits limits() const override { return limits_; }
  [[nodiscard]] PanTiltMode mode() const override { return config_.mode; }
  [[nodiscard]] Link link() const { return link_; }
  [[nodiscard]] const BusCounters& bus_counters() const { return bus_.counters(); }
  /// The settings it was built with (the URI's and the run's, hw/pan_tilt_uri.hpp).
  [[nodiscard]] const DynamixelPanTiltConfig& config() const { return config_; }
  [[nodiscard]] std::uint32_t saturated() const { return saturated_; }
  [[nodiscard]] std::uint16_t model_number(int axis) const { return models_[static_cast<std::size_t>(axis)]; }
  /// Whether the cycle read is a Fast Sync Read (decided at configure()).
  [[nodiscard]] bool uses_fast_sync_read() const { return fast_sync_read_; }
  /// Start-up warnings (e.g. the FTDI latency timer), also printed to stderr at configure().
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  /// Reads that found a tripped bus watchdog.
  [[nodiscard]] std::uint32_t watchdog_trips() const { return watchdog_trips_; }

 protected:
  Status on_configure() override;
  Status on_activate() override;
  Status on_deactivate() override;
  Status on_cleanup() override;
  Status on_read(PanTiltState& out) override;
  Status on_write_velocity(double pan_rate, double tilt_rate) override;
  Status on_write_position(double pan, double tilt) override;

 private:
  Status both_u8(std::uint16_t address, std::uint8_t v);
  Status both_u32(std::uint16_t address, std::uint32_t pan_v, std::uint32_t tilt_v);
  Status sync_goal(std::uint16_t address, std::int32_t pan_v, std::int32_t tilt_v);
  /// The per-cycle items of one servo, decoded from the last cycle read.
  struct CycleBlock {
    std::uint8_t bus_watchdog;
    std::int32_t present_velocity, present_position;
  };
  /// The one Sync Read of each cycle (xseries::kCycleReadStart, kCycleReadLength) into cycle_rx_.
  Status sync_read_cycle_block();
  [[nodiscard]] CycleBlock cycle_block(std::size_t axis) const;
  /// Feeds the link state machine with a real-time call's outcome.
  Status track(Status s);
  Status fail(std::string message);

  std::unique_ptr<Transport> transport_;
  DynamixelPanTiltConfig config_;
  Bus bus_;
  Link link_{};
  PanTiltLimits limits_{};
  std::array<std::uint8_t, 2> ids_{};
  std::array<std::uint16_t, 2> models_{};
  std::array<std::uint8_t, 2> firmwares_{};
  bool fast_sync_read_ = false;
  std::vector<std::string> warnings_;
  std::int32_t rate_limit_units_ = 0;
  std::array<std::int32_t, 2> min_count_{}, max_count_{};
  std::array<std::int32_t, 2> last_position_{};
  std::array<std::uint8_t, 2 * xseries::kCycleReadLength> cycle_rx_{};
  std::uint32_t saturated_ = 0;
  std::uint32_t watchdog_trips_ = 0;
  std::string last_error_;
};

}  // namespace saccade::hw::dynamixel
