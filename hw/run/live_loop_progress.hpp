// What a `saccade run` status line shows of the loop itself, kept by the run's CycleObserver on
// the loop thread and read by the status thread: cycles, overruns, the last nominal instant and
// the largest period error since the status line last looked. Atomics only: the loop thread
// never blocks on the status thread.
#pragma once

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <string>

#include "hw/fixed_rate_loop.hpp"
#include "hw/loop_stats.hpp"

namespace saccade::hw {

class LiveLoopProgress {
 public:
  explicit LiveLoopProgress(Nanoseconds period) : period_(period) {}

  /// Loop thread: one executed cycle. The period error is that of the wake-up against the
  /// previous executed slot's, |(w_k - w_j) - (k - j) T|, so skipped slots are not errors.
  void record(const CycleRecord& r) noexcept {
    if (previous_slot_ >= 0) {
      const long long err = period_error(r.slot, r.wake, previous_slot_, previous_wake_, period_).count();
      long long seen = max_period_error_.load();
      while (err > seen && !max_period_error_.compare_exchange_weak(seen, err)) {
      }
    }
    previous_slot_ = r.slot;
    previous_wake_ = r.wake;
    cycles_.fetch_add(1);
    if (r.overrun) overruns_.fetch_add(1);
    t_.store(r.t);
  }

  [[nodiscard]] long long cycles() const { return cycles_.load(); }
  [[nodiscard]] long long overruns() const { return overruns_.load(); }
  /// Nominal instant t_k of the last cycle [s].
  [[nodiscard]] double t() const { return t_.load(); }

  /// Status thread only: "t .. / D s | rate Hz | period error max .. ms | overruns N", the rate
  /// over the interval since the previous call and the largest period error in it (reset).
  std::string status_text(double duration) {
    const auto now = std::chrono::steady_clock::now();
    const long long cycles = cycles_.load();
    const double rate = static_cast<double>(cycles - last_cycles_) / std::chrono::duration<double>(now - last_).count();
    last_ = now;
    last_cycles_ = cycles;
    const double period_error = 1e-9 * static_cast<double>(max_period_error_.exchange(0));
    return fmt::format("  t {:6.2f}/{:.1f} s | {:7.1f} Hz | period error max {:7.3f} ms | overruns {:4d}", t(), duration,
                       rate, 1e3 * period_error, overruns());
  }

 private:
  Nanoseconds period_;
  // Loop thread.
  long long previous_slot_ = -1;
  Nanoseconds previous_wake_{0};
  // Status thread.
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  long long last_cycles_ = 0;
  // Shared.
  std::atomic<long long> cycles_{0}, overruns_{0}, max_period_error_{0};
  std::atomic<double> t_{0.0};
};

}  // namespace saccade::hw
