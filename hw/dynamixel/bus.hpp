// Protocol 2.0 transactions over a Transport: ping, read, write, reboot, Sync Read, Sync Write.
//
// Each transaction flushes stale input, sends one instruction packet and, except for
// broadcast writes, waits for the status packet(s) of the addressed IDs, each within
// `timeout` of the previous one. Status mapping (real-time safe, static messages):
//   link closed / OS error            -> kDeactivate "dynamixel: link lost"
//   no (valid) status before timeout  -> kError      "dynamixel: status timeout"
//   error byte bit 7 (hardware alert) -> kDeactivate "dynamixel: hardware alert" (torque is off)
//   error number 1..7                 -> kError      error_text(number)
// In a Sync Read the first valid status of each listed ID is taken; a second one for the same
// ID (a late answer to an earlier timed-out transaction) and statuses of other IDs are dropped.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>

#include "hw/device.hpp"
#include "hw/dynamixel/protocol2.hpp"
#include "hw/transport/reply_deadline.hpp"
#include "hw/transport/transport.hpp"

namespace saccade::hw::dynamixel {

/// Counters for diagnostics.
struct BusCounters {
  std::uint32_t timeouts = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t stale_packets = 0;  ///< duplicates or unexpected IDs dropped
  std::uint32_t device_errors = 0;  ///< status packets with a non-zero error byte
};

/// A Protocol 2.0 bus master. Holds fixed buffers; no allocation after construction.
class Bus {
 public:
  static constexpr std::size_t kMaxIds = 8;

  Bus(Transport& transport, std::chrono::microseconds timeout) : transport_(transport), timeout_(timeout) {}

  Status ping(std::uint8_t id, std::uint16_t& model, std::uint8_t& firmware);
  /// Reads out.size() bytes from `address`.
  Status read(std::uint8_t id, std::uint16_t address, std::span<std::uint8_t> out);
  /// Writes `data` at `address` and waits for the status.
  Status write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data);
  Status write_u8(std::uint8_t id, std::uint16_t address, std::uint8_t v) { return write(id, address, {&v, 1}); }
  Status write_u32(std::uint8_t id, std::uint16_t address, std::uint32_t v);
  Status reboot(std::uint8_t id);
  /// Sync Write: `data` holds ids.size() blocks of `length` bytes (no status is returned).
  Status sync_write(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                    std::span<const std::uint8_t> data);
  /// Sync Read: `out` receives ids.size() blocks of `length` bytes, in the order of `ids`.
  Status sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                   std::span<std::uint8_t> out);

  /// Fast Sync Read (0x8A): the same result as sync_read() from one status packet for all
  /// `ids` (protocol2.hpp). Servos without it answer nothing (a timeout) or an instruction
  /// error: use it only where every servo supports it.
  Status fast_sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                        std::span<std::uint8_t> out);

  /// Error byte of the last status packet that had one set (0 if none).
  [[nodiscard]] std::uint8_t last_error() const { return last_error_; }
  [[nodiscard]] const BusCounters& counters() const { return counters_; }
  void set_timeout(std::chrono::microseconds t) { timeout_ = t; }

 private:
  Status send(std::uint8_t id, Instruction inst, std::span<const std::uint8_t> params);
  /// Waits for the next status packet from any ID into packet_; a status restarts the
  /// deadline (each status of a Sync Read gets the timeout).
  Status receive(ReplyDeadline& deadline);
  Status check_error(std::uint8_t error);
  Status transact(std::uint8_t id, Instruction inst, std::span<const std::uint8_t> params);

  Transport& transport_;
  std::chrono::microseconds timeout_;
  PacketDecoder decoder_;
  Packet packet_;
  std::array<std::uint8_t, kMaxPacketSize> tx_{};
  std::array<std::uint8_t, kMaxPayload> params_{};
  std::array<std::uint8_t, 256> rx_{};
  std::uint8_t last_error_ = 0;
  BusCounters counters_{};
};

}  // namespace saccade::hw::dynamixel
