// The loop start aligned on the cameras' frames; see frame_alignment.hpp.
#include "hw/run/frame_alignment.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hw/camera/camera_set_device.hpp"
#include "hw/fixed_rate_loop.hpp"

namespace saccade::hw {

namespace {
// x mod m in [0, m) for m > 0 (C++'s % keeps the dividend's sign).
std::int64_t positive_mod(std::int64_t x, std::int64_t m) {
  const std::int64_t r = x % m;
  return r < 0 ? r + m : r;
}
}  // namespace

Nanoseconds frame_aligned_start(std::span<const Nanoseconds> stamps, Nanoseconds period, Nanoseconds align,
                                Nanoseconds earliest) {
  if (stamps.empty()) throw std::invalid_argument("frame alignment: no frame stamps");
  if (period.count() <= 0) throw std::invalid_argument("frame alignment: the frame period must be > 0");
  if (align.count() < 0 || align >= period) {
    throw std::invalid_argument(fmt::format("frame alignment: align {} s must be in [0, the frame period {} s)",
                                            to_seconds(align), to_seconds(period)));
  }
  const std::int64_t T = period.count();
  // Each camera's phase relative to the first, in (-T/2, T/2]: cameras started together lie
  // close to each other, and the latest of them is the one whose frames arrive last.
  std::int64_t latest = 0;
  for (const Nanoseconds s : stamps) {
    std::int64_t d = positive_mod((s - stamps[0]).count(), T);
    if (2 * d > T) d -= T;
    latest = std::max(latest, d);
  }
  const std::int64_t phase = stamps[0].count() + latest + align.count();
  // The smallest phase + m T >= earliest.
  const std::int64_t behind = earliest.count() - phase;
  const std::int64_t m = behind <= 0 ? -((-behind) / T) : (behind + T - 1) / T;
  return Nanoseconds{phase + m * T};
}

Nanoseconds frame_aligned_start(const camera::CameraSetDevice& cameras, Nanoseconds loop_period, Nanoseconds align,
                                Nanoseconds earliest) {
  const camera::FrameSet& set = cameras.frame_set();
  if (set.cycles() == 0) throw std::invalid_argument("frame alignment: the camera set has read no frames (activate it first)");
  std::vector<Nanoseconds> stamps;
  const double rate = 1.0 / to_seconds(loop_period);
  for (int i = 0; i < set.size(); ++i) {
    const double fps = set.source(i).settings().fps;
    if (!(std::abs(fps - rate) <= 1e-3 * rate)) {
      throw std::invalid_argument(fmt::format("camera_set.align_s: camera '{}' runs at {:.6g} frames/s, the loop at {:.6g} Hz; "
                                              "frames can be aligned only at the loop's rate",
                                              set.source(i).name(), fps, rate));
    }
    stamps.push_back(set.frame(i).time);
  }
  return frame_aligned_start(stamps, loop_period, align, earliest);
}

LoopStart start_on_frames(FixedRateLoop& loop, const camera::CameraSetDevice& cameras, std::optional<double> align_s,
                          RunClock run_clock, const Clock& clock) {
  const Nanoseconds now = clock.now();
  if (!align_s || run_clock != RunClock::kWall) return {now, false};
  const Nanoseconds t0 = frame_aligned_start(cameras, loop.period(), from_seconds(*align_s), now);
  loop.start_next_run_at(t0);
  return {t0, true};
}

}  // namespace saccade::hw
