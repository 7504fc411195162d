// Where a wall-clock `saccade run` puts its loop's time base so that every cycle reads frames
// that have just arrived: `camera_set.align_s` (docs/fixed-rate-loop.md, "Frame alignment").
//
// A camera delivers frame n at s + n T (s: a frame's stamp, T: its frame period); the loop
// reads at D_k = t0 + k T_loop. With T_loop = T the frame a read finds is
//   age = (D_k - s) mod T,  plus one whole period when the newest frame is not there yet.
// t0 is otherwise the instant the loop happens to start, so the age is an accident of start-up:
// a loop whose reads fall just before the frames arrive (a render, a transfer, a driver's
// hand-over) reads each frame one period late, every cycle (measured on the Oike run against
// simulated devices: frames 38 ms old at 30 Hz, and the trackers lose the doll). Aligning puts
// every read `align` after the cameras' frames are stamped,
//   t0 = s* + align + m T,   m the smallest whole number with t0 >= earliest,
// where s* is the latest-phase camera's stamp, so each camera's frame is at least `align` old
// at the read and at most `align` plus the cameras' phase spread: align must cover the time a
// frame takes from its stamp to the reader (render, transfer) and stay below T.
//
// The phases are taken once, from the first frame set the camera set read at activation. Real
// free-running cameras drift against the host clock (tens of ppm: about 1 ms per minute at
// 20 ppm), so over a long run their frames slide across the read; only a hardware trigger
// (or re-aligning) holds the phase. Simulated cameras are paced on the loop's clock and keep it.
// On a lockstep clock frames are due exactly at the loop's instants (the simulation's sampling),
// and a run does not align.
#pragma once

#include <optional>
#include <span>

#include "hw/clock.hpp"
#include "hw/run/run_clock.hpp"

namespace saccade::hw {

class FixedRateLoop;
namespace camera {
class CameraSetDevice;
}

/// The first time t0 >= earliest with t0 = s* + align + m T (m whole), for cameras whose last
/// frames were stamped `stamps` and whose frame period is `period`. s* is the latest phase:
/// each stamp's offset from stamps[0] taken into (-T/2, T/2], the largest. Pure; exact in ns.
/// @throws std::invalid_argument for no stamps, period <= 0 or align outside [0, period).
[[nodiscard]] Nanoseconds frame_aligned_start(std::span<const Nanoseconds> stamps, Nanoseconds period, Nanoseconds align,
                                              Nanoseconds earliest);

/// frame_aligned_start over the frames `cameras` read when it was activated (their
/// Frame::time), for a loop of period `loop_period`. @throws std::invalid_argument naming the
/// camera for one whose frame rate is not the loop's (to 0.1 %: the alignment is periodic only
/// at the loop's rate), or before the set has read a frame.
[[nodiscard]] Nanoseconds frame_aligned_start(const camera::CameraSetDevice& cameras, Nanoseconds loop_period,
                                              Nanoseconds align, Nanoseconds earliest);

/// Where a run's loop starts, and whether on its cameras' frames.
struct LoopStart {
  Nanoseconds t0{0};     ///< slot 0's deadline (the run's scene epoch)
  bool aligned = false;  ///< true: t0 is frame_aligned_start of the cameras' frames
};

/// A run's loop start, after its devices are active: with `align_s` on the wall clock, the
/// first frame-aligned start at or after now, set on `loop` (start_next_run_at); otherwise now
/// (the loop starts when it runs; lockstep: frames are due at the loop's instants). A recovery's
/// restart keeps the loop's base while the restarted cameras take a new phase (their
/// activation's): only the first part of such a run is aligned.
/// @throws std::invalid_argument as frame_aligned_start (a camera off the loop's rate).
LoopStart start_on_frames(FixedRateLoop& loop, const camera::CameraSetDevice& cameras, std::optional<double> align_s,
                          RunClock run_clock, const Clock& clock);

}  // namespace saccade::hw
