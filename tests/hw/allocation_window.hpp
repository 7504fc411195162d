// The counting window of the loop's allocation tests: from the first thing the real-time path
// does (the first device's read of slot 0, so the first cycle's initialisation of every block
// and its first instant are counted) to the end of slot `last`. Put `StartCountingOnFirstRead`
// first in the loop's device list and set `CountingWindow` as the loop's observer.
#pragma once

#include <vector>

#include "hw/fixed_rate_loop.hpp"
#include "hw/loop_device.hpp"
#include "tests/hw/allocation_counter.hpp"

namespace saccade::hw::testing {

/// A device with no ports whose first read() starts counting on the loop's thread.
class StartCountingOnFirstRead final : public LoopDevice {
 public:
  StartCountingOnFirstRead() : LoopDevice("start_counting") {}
  Status read(double, double) noexcept override {
    if (!started_) set_allocation_counting(true);
    started_ = true;
    return Status::success();
  }
  Status write(double, double) noexcept override { return Status::success(); }

 private:
  bool started_ = false;
};

/// Stops counting after the cycle of slot `last` and keeps the count.
class CountingWindow final : public CycleObserver {
 public:
  explicit CountingWindow(long long last) : last_(last) {}
  void on_cycle(const CycleRecord& r, const model::DiagramContext&, const std::vector<LoopDevice*>&) noexcept override {
    if (r.slot == last_) {
      counted_ = allocations_counted();
      set_allocation_counting(false);
    }
  }
  [[nodiscard]] long counted() const { return counted_; }

 private:
  long long last_;
  long counted_ = -1;
};

}  // namespace saccade::hw::testing
