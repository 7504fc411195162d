// The deadline of one reply on a Transport, for the protocol drivers' receive loops (PTU
// lines, DYNAMIXEL status packets, VISCA replies): reads wait for bytes until the deadline, and
// once it has passed what is already buffered is still read before the reply counts as missed.
//
// Why: a driver computes its deadline, sends, and then reads. A thread that is descheduled
// past the deadline in between (a loaded machine, a stalled loop) used to find its deadline
// gone at the first look and declare a timeout without reading, although the reply had
// arrived in time and sat in the OS buffer (seen as a flake of
// FastSyncRead.CorruptedStatusIsACrcErrorAndATimeout under stress-ng). Whether a reply came in
// time is a property of the link, not of the reader's scheduling. The late reads are
// zero-timeout reads, at most kLateReads of them, so a device that keeps sending cannot hold a
// reader past its deadline for longer than that many reads of buffered bytes.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>

#include "hw/transport/transport.hpp"

namespace saccade::hw {

class ReplyDeadline {
 public:
  using Clock = std::chrono::steady_clock;
  /// Zero-timeout reads allowed after the deadline (each takes what is buffered).
  static constexpr int kLateReads = 16;

  explicit ReplyDeadline(Clock::time_point at) : at_(at) {}
  /// The deadline `timeout` from now.
  [[nodiscard]] static ReplyDeadline after(Clock::duration timeout) { return ReplyDeadline(Clock::now() + timeout); }

  [[nodiscard]] Clock::time_point at() const { return at_; }

  /// Reads what is available into `buf`: waits for the first byte until the deadline; once it
  /// has passed, takes only what is already buffered (zero-timeout reads, kLateReads in all).
  /// kTimeout means the reply is missed: nothing arrived by the deadline, or the late reads
  /// are used up. Other codes are the transport's. Real-time path: no allocation.
  IoResult read(Transport& transport, std::span<std::uint8_t> buf);

 private:
  Clock::time_point at_;
  int late_reads_ = 0;
};

}  // namespace saccade::hw
