// Simulated DYNAMIXEL X-series servos on one pseudo-terminal bus: a control table per ID
// (X-series addresses of hw/dynamixel/x_series.hpp), the Protocol 2.0 instructions ping, read,
// write, reboot, Sync Read, Fast Sync Read (if configured) and Sync Write, EEPROM write protection while torque is on, a
// velocity / position motion model with an acceleration limit, the bus watchdog, an
// injectable hardware alert, an injectable frozen axis, an optional play between the motor and
// the output shaft (world.imperfections.drive.backlash on `saccade run`: the encoder is on the
// output shaft, so the position loop and the present position are the load's), and the fault
// injection of PtySimulator.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hw/devsim/pty_simulator.hpp"
#include "hw/dynamixel/protocol2.hpp"

namespace saccade::hw::devsim {

/// Simulated bus contents.
struct DynamixelSimConfig {
  std::vector<std::uint8_t> ids{1, 2};
  std::uint16_t model = 1030;  ///< XM430-W210 (e-manual ping example)
  std::uint8_t firmware = 38;
  double accel = 2000.0;       ///< velocity units per second (0.229 rpm / s): 47.96 rad/s^2
  /// Position mode: the commanded velocity is position_gain x (goal - position), capped at the
  /// velocity limit [1/s] (10: a 1.6 Hz position loop).
  double position_gain = 10.0;
  std::vector<std::int32_t> initial_positions{2048, 2048};  ///< counts, per entry of `ids`
  /// Answers Fast Sync Read (0x8A) as X430 firmware v45+ does; without it the instruction is
  /// ignored (no status), as by older firmware. Set `firmware` to match (e.g. 46).
  bool fast_sync_read = false;
};

/// The simulator (its thread starts at construction). Getters are thread-safe.
class DynamixelSimulator final : public PtySimulator {
 public:
  explicit DynamixelSimulator(DynamixelSimConfig config = {});
  ~DynamixelSimulator() override;

  [[nodiscard]] std::uint32_t table_u32(std::uint8_t id, std::uint16_t address) const;
  [[nodiscard]] std::uint8_t table_u8(std::uint8_t id, std::uint16_t address) const;
  /// Model position [counts] and velocity [units] of the motor.
  [[nodiscard]] double position(std::uint8_t id) const;
  [[nodiscard]] double velocity(std::uint8_t id) const;
  /// The output shaft's (the load's) position [counts] and velocity [units]: what the encoder
  /// reports and the camera turns with; the motor's without a play.
  [[nodiscard]] double load_position(std::uint8_t id) const;
  [[nodiscard]] double load_velocity(std::uint8_t id) const;
  /// The play (backlash) between the motor and the output shaft of every servo [counts, total
  /// width, >= 0; 0: none], stepped by model/imperfections/backlash.hpp's play operator at the
  /// end of every motion step (the motion is monotone within one). Starts with each motor
  /// centred in its gap. @throws std::invalid_argument for a negative or non-finite width.
  void set_backlash(double width);
  [[nodiscard]] bool watchdog_tripped(std::uint8_t id) const;
  /// Places servo `id` at `counts` (model, present and goal position), for a run that starts
  /// a simulated head aimed somewhere. @throws std::invalid_argument for an unknown ID.
  void set_position(std::uint8_t id, double counts);
  /// Raises the hardware alert of `id` (torque off; bit 7 in every status).
  void raise_hardware_alert(std::uint8_t id);
  /// Freezes (or releases) the motion of `id`: it goes on answering and taking goals, but its
  /// position stays put and its present velocity reads 0 (an unpowered or blocked axis).
  void freeze(std::uint8_t id, bool frozen = true);
  /// Instruction packets processed so far.
  [[nodiscard]] std::uint32_t instructions() const;

 protected:
  void on_bytes(std::span<const std::uint8_t> bytes) override;
  void advance(double dt) override;

 private:
  struct Servo {
    std::uint8_t id = 0;
    std::array<std::uint8_t, 256> table{};
    double pos = 0.0, vel = 0.0;             ///< the motor [counts, units]
    double load = 0.0, load_vel = 0.0;       ///< the output shaft behind the play [counts, units]
    bool alert = false;
    bool watchdog_tripped = false;
    bool frozen = false;
  };
  Servo* find(std::uint8_t id);
  const Servo* find(std::uint8_t id) const;
  void handle(const dynamixel::Packet& p);
  void status(const Servo& s, std::uint8_t error, std::span<const std::uint8_t> params);
  /// The one Fast Sync Read status of the listed servos (protocol2.hpp), unstuffed.
  void fast_sync_read_status(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids);
  std::uint8_t write_table(Servo& s, std::uint16_t address, std::span<const std::uint8_t> data);

  DynamixelSimConfig config_;
  double play_ = 0.0;  ///< backlash [counts]
  std::vector<Servo> servos_;
  dynamixel::PacketDecoder decoder_;
  double since_rx_ = 0.0;
  std::uint32_t instructions_ = 0;
};

}  // namespace saccade::hw::devsim
