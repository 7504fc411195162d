// FLIR / Directed Perception PTU (D46/D48/E46 ASCII protocol) as a PanTiltDevice.
//
// Start-up (configure): open the transport, flush, then one command at a time
//   ED (echo off) FT (terse) CV|CI (pure velocity | independent mode)
//   PR TR (resolution, arc-seconds per position) PN PX TN TX (limits, positions)
//   PU TU PL TL (upper / lower speed bounds, positions/s)
//   with an acceleration set: PA<a> TA<a>, then PA TA read back (must be what was sent)
//   velocity mode: PS0 TS0;   position mode: PS<PU> TS<TU> (move at the upper bound)
// In velocity mode the unit ramps to every commanded speed at its acceleration (PA/TA; the
// D46's factory 2000 positions/s^2 is 1.8 rad/s^2), so a loop that commands rates faster than
// that ramp sees the unit lag; `acceleration_rad_s2` programs it (a reconnect restores it).
// Conversions, with r = resolution * pi / (180 * 3600) [rad/position]:
//   angle = positions * r,  rate = (positions/s) * r.
// A speed command is rounded to the nearest position/s, saturated at the upper bound
// (counted), and a magnitude below the lower bound is sent as 0 (the unit would refuse it;
// counted as a dead-band hit). Position commands are clamped to [PN, PX] / [TN, TX].
// Real-time cycle: write = "PS<a> TS<b> " (two replies), read = "PP TP " (two values); each
// reply must arrive within command_timeout of the previous one. Link handling follows the
// state machine of hw/transport/link_state.hpp; in kResync the next call first
// sends the probe PR (its decimal answer cannot equal a position or speed reply) and drops
// every line until the probe is answered. The unit has no watchdog: the host must stop it, so
// deactivate() reconnects if needed and sends H; if that fails the device latches kFault.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "hw/pan_tilt_device.hpp"
#include "hw/transport/link_state.hpp"
#include "hw/transport/reply_deadline.hpp"
#include "hw/ptu/ptu_reply.hpp"
#include "hw/transport/transport.hpp"

namespace saccade::hw::ptu {

/// Driver settings.
struct PtuConfig {
  std::string name = "ptu";
  PanTiltMode mode = PanTiltMode::kVelocity;
  std::chrono::milliseconds command_timeout{100};   ///< per reply, real-time path
  std::chrono::milliseconds startup_timeout{1000};  ///< per reply, lifecycle path
  int max_failures = 3;                             ///< consecutive misses before the link is lost
  double acceleration_rad_s2 = 0.0;                 ///< PA/TA to program [rad/s^2]; 0: keep the unit's
};

/// What the unit reported at start-up (raw units).
struct PtuParameters {
  double pan_resolution_arcsec = 0.0, tilt_resolution_arcsec = 0.0;
  long pan_min = 0, pan_max = 0, tilt_min = 0, tilt_max = 0;      ///< positions
  long pan_speed_max = 0, tilt_speed_max = 0;                     ///< positions/s
  long pan_speed_min = 0, tilt_speed_min = 0;                     ///< positions/s
  long pan_acceleration = 0, tilt_acceleration = 0;               ///< positions/s^2 read back after PA/TA (0: not set)
};

/// Counters for diagnostics (never reset while configured).
struct PtuCounters {
  std::uint32_t noise_lines = 0;      ///< lines without a reply marker
  std::uint32_t timeouts = 0;         ///< replies that did not arrive in time
  std::uint32_t bad_replies = 0;      ///< replies without the expected value
  std::uint32_t rejected = 0;         ///< '!' replies to our commands
  std::uint32_t resyncs = 0;          ///< successful resynchronisations
  std::uint32_t reconnects = 0;       ///< successful reconnects
  std::uint32_t saturated = 0;        ///< speed commands clipped at the upper bound
  std::uint32_t dead_band = 0;        ///< speed commands below the lower bound sent as 0
};

/// The PTU driver.
class PtuDevice final : public PanTiltDevice {
 public:
  /// @throws std::invalid_argument if `transport` is null or a timeout / max_failures is not positive.
  PtuDevice(std::unique_ptr<Transport> transport, PtuConfig config);
  ~PtuDevice() override;

  /// Sends H (halt both axes). Works in any state with an open link.
  Status halt() override;
  [[nodiscard]] PanTiltLimits limits() const override { return limits_; }
  [[nodiscard]] PanTiltMode mode() const override { return config_.mode; }

  /// Reopens the transport and restores ED FT and the mode, then halts (lifecycle path).
  Status reconnect();

  [[nodiscard]] Link link() const { return link_; }
  [[nodiscard]] const PtuParameters& parameters() const { return params_; }
  [[nodiscard]] const PtuCounters& counters() const { return counters_; }
  /// The settings it was built with (the URI's and the run's, hw/pan_tilt_uri.hpp).
  [[nodiscard]] const PtuConfig& config() const { return config_; }
  /// Radians per position step of each axis (valid after configure()).
  [[nodiscard]] double pan_step() const { return pan_step_; }
  [[nodiscard]] double tilt_step() const { return tilt_step_; }

 protected:
  Status on_configure() override;
  Status on_activate() override;
  Status on_deactivate() override;
  Status on_cleanup() override;
  Status on_read(PanTiltState& out) override;
  Status on_write_velocity(double pan_rate, double tilt_rate) override;
  Status on_write_position(double pan, double tilt) override;

 private:
  struct Answer {
    ReplyKind kind = ReplyKind::kSuccess;
    bool has_value = false;
    double value = 0.0;
  };
  static constexpr std::size_t kMaxAnswers = 4;

  /// Sends `commands` and collects `expected` replies into answers_.
  Status exchange(std::string_view commands, std::size_t expected, std::chrono::milliseconds timeout);
  /// exchange() for a single query that must return a number.
  Status query(std::string_view command, double& value, std::chrono::milliseconds timeout);
  Status startup_modes();
  /// Programs PA/TA from config_.acceleration_rad_s2 and reads both back (nothing if it is 0).
  Status program_acceleration();
  bool resync();
  void on_event(LinkEvent e) { link_ = next_link(link_, e, config_.max_failures); }
  /// Reads and parses input until a line is complete; kOk, kTimeout or kClosed/kError.
  IoCode next_line(ReplyDeadline& deadline);
  Status fail(std::string message);

  std::unique_ptr<Transport> transport_;
  PtuConfig config_;
  Link link_{};
  PtuParameters params_{};
  PanTiltLimits limits_{};
  PtuCounters counters_{};
  double pan_step_ = 0.0, tilt_step_ = 0.0;
  std::uint32_t pan_limit_events_ = 0, tilt_limit_events_ = 0;

  LineReader lines_;
  std::array<std::uint8_t, 256> rx_{};
  std::size_t rx_pos_ = 0, rx_len_ = 0;
  std::array<Answer, kMaxAnswers> answers_{};
  std::string last_error_;
};

}  // namespace saccade::hw::ptu
