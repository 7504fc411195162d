// A lock-free triple buffer that hands the newest frame from a grab thread to the real-time
// reader: the producer always has a free slot to write into, the consumer always gets the
// most recent complete frame, and neither ever waits for the other.
//
//   slots:   back (producer writes)   middle (last published)   front (consumer holds)
//   publish: swap(back, middle), mark middle fresh      -- an unread middle is overwritten
//   take:    if middle fresh: swap(front, middle)
//
// The three indices are a permutation of {0, 1, 2}; only `middle` is shared, as one atomic
// byte (index | fresh bit). All three frames are allocated once, before streaming starts.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "hw/camera/frame.hpp"

namespace saccade::hw::camera {

class NewestFrameBuffer {
 public:
  /// Allocates the three frames (rows x cols of `cv_type`). Not real-time.
  void allocate(int rows, int cols, int cv_type) {
    for (Frame& f : slots_) f.image.create(rows, cols, cv_type);
    back_ = 0;
    middle_.store(1);
    front_ = 2;
  }
  /// Producer: the frame to fill next.
  Frame& back() { return slots_[back_]; }
  /// Producer: publishes back() as the newest frame.
  void publish() {
    const std::uint8_t prev = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
  }
  /// Consumer: takes the newest published frame if there is one not taken yet.
  bool take() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    return true;
  }
  /// Drops a published frame not taken yet (between streams, when neither side runs: a restart
  /// must not hand out a frame from before its stop).
  void discard_unread() { middle_.fetch_and(kIndex, std::memory_order_acq_rel); }
  /// Consumer: the frame last taken.
  [[nodiscard]] const Frame& front() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<Frame, 3> slots_;
  std::uint8_t back_ = 0;                 // producer only
  std::atomic<std::uint8_t> middle_{1};  // shared
  std::uint8_t front_ = 2;                // consumer only
};

}  // namespace saccade::hw::camera
