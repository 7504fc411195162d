// Simulated FLIR / Directed Perception PTU on a pseudo-terminal: the ASCII grammar the driver
// uses (ED/EE, FT/FV, CV/CI, PR/TR, PN/PX/TN/TX, PU/TU/PL/TL, PA/TA, PS/TS, PP/TP, H),
// power-up echo and verbose feedback, a motion model with speed bounds and acceleration,
// asynchronous "!P"/"!T" at the limits, an injectable frozen unit, an optional play between the
// counted steps and the load (world.imperfections.drive.backlash on `saccade run`), and the
// fault injection of PtySimulator.
#pragma once

#include <cstdint>
#include <string>

#include "hw/devsim/pty_simulator.hpp"

namespace saccade::hw::devsim {

/// Simulated unit; defaults are PTU-D46 manual values (resolution 185.1428 arc-seconds, PU
/// 1985 positions/s, PL 31, PA 2000 positions/s^2) with the D300 manual's limits.
struct PtuSimConfig {
  bool crlf = false;          ///< E-series CR LF line ends (D-series: CR)
  bool echo = true;           ///< power-up echo mode
  bool verbose = true;        ///< power-up feedback mode
  double pan_resolution = 185.1428, tilt_resolution = 185.1428;  ///< arc-seconds per position
  long pan_min = -3090, pan_max = 3090, tilt_min = -907, tilt_max = 604;
  long speed_max = 1985, speed_min = 31;  ///< positions/s (both axes)
  double accel = 2000.0;                  ///< positions/s^2 at power-up (both axes; PA/TA set it)
  std::string banner;                     ///< sent once at start (power-up text)
};

/// The simulator. State getters are thread-safe.
class PtuSimulator final : public PtySimulator {
 public:
  explicit PtuSimulator(PtuSimConfig config = {});
  ~PtuSimulator() override;

  /// Positions [positions] and speeds [positions/s] of the model.
  [[nodiscard]] double pan_position() const;
  [[nodiscard]] double tilt_position() const;
  [[nodiscard]] double pan_speed() const;
  [[nodiscard]] double tilt_speed() const;
  [[nodiscard]] bool echo() const;
  [[nodiscard]] bool verbose() const;
  [[nodiscard]] bool velocity_mode() const;
  [[nodiscard]] int halts() const;
  /// Accelerations [positions/s^2] (PA / TA).
  [[nodiscard]] double pan_acceleration() const;
  [[nodiscard]] double tilt_acceleration() const;
  /// Freezes (or releases) the motion of both axes: the unit goes on answering and accepting
  /// commands, but its positions stay put and its speeds read 0 (an unpowered unit).
  void freeze(bool frozen = true);
  /// Places the axes (for tests that need known positions); the loads with them (the motor
  /// centred in the play).
  void set_position(double pan, double tilt);
  /// The play (backlash) between each axis's motor, whose step count PP/TP report, and its
  /// load, what the camera turns with [positions, total width, >= 0; 0: none]. The load follows
  /// the play operator of model/imperfections/backlash.hpp, stepped at the end of every motion
  /// step (the motion is monotone within one, so this is the play of the continuous motion).
  /// Starts with each motor centred in its gap. @throws std::invalid_argument for a negative or
  /// non-finite width.
  void set_backlash(double pan_width, double tilt_width);
  /// Load angles [positions] and rates [positions/s]: the motor's without a play.
  [[nodiscard]] double pan_load() const;
  [[nodiscard]] double tilt_load() const;
  [[nodiscard]] double pan_load_speed() const;
  [[nodiscard]] double tilt_load_speed() const;

 protected:
  void on_bytes(std::span<const std::uint8_t> bytes) override;
  void advance(double dt) override;
  [[nodiscard]] std::size_t corrupt_index(std::span<const std::uint8_t> reply) const override;
  /// A command cut by the disconnect is not completed by the next connection's bytes.
  void on_reconnected() override { token_.clear(); }

 private:
  struct Axis {
    char letter;
    double resolution;
    long min, max;
    double accel;  ///< positions/s^2
    double pos = 0.0, speed = 0.0, target_speed = 0.0, target_pos = 0.0, ps = 1000.0;
    double play = 0.0;                     ///< backlash [positions]
    double load = 0.0, load_speed = 0.0;   ///< the load behind the play [positions, positions/s]
  };
  /// One motion step of a (mutex_ held).
  void move(Axis& a, double dt);
  /// Steps a's load through the play after a motion step (mutex_ held).
  static void step_load(Axis& a);
  void execute(const std::string& token);
  void answer(const std::string& token, bool ok, const std::string& terse, const std::string& verbose);
  [[nodiscard]] std::string eol() const { return config_.crlf ? "\r\n" : "\r"; }

  PtuSimConfig config_;
  Axis pan_, tilt_;
  bool echo_, verbose_, velocity_ = false;
  int halts_ = 0;
  bool frozen_ = false;
  std::string token_;
  bool banner_sent_ = false;
};

}  // namespace saccade::hw::devsim
