// A simulated camera as a FrameSource (URI `sim:cam1`): renders one camera of a
// SimulatedWorld with the scene renderer (model/scene) on its own thread, at the camera's
// frame rate paced by the injected clock, and hands out only the newest frame (the contract
// of the V4L2 grab thread: a lock-free triple buffer, older frames dropped).
//
// Pacing: activate() takes t0 = clock.now(); frame n is due at t_n = t0 + n T, T = 1 / fps in
// whole nanoseconds as the loop rounds its period (computed from n, never accumulated). The render thread waits (in wall time, polling the clock at most
// every kMaxPoll, so a FakeClock that jumps is seen) until frame `next` is due, then renders
// the NEWEST due frame n* = max{n : t_n <= now} (frames it is too slow for are skipped, as a
// live camera drops them: a gap in Frame::sequence). Frame n* shows the exposure that ends at
// t_n*: the scene at scene time world.scene_time(t_n*), the platform at the angles and rates
// the world's provider reports when the render starts (pose extrapolated over the exposure at
// those rates: model/scene/camera_render_block.hpp). Stamps: Frame::time = t_n* (the render
// instant, on the loop clock), device_time = t_n* - t0, sequence = device_frame_id = n*.
// Pixels and noise are exactly CameraRenderBlock's for the same inputs (it does the render).
// A render that throws stops the rendering; read() then returns kDeactivate naming the camera.
// The render thread lives from the first activate() to the destructor and parks between
// activations, so a restart after a safe stop reuses it and the renderer's per-thread buffers.
// The render thread lowers its own scheduling priority by kRenderNice (Linux per-thread nice):
// when the machine cannot render every camera at its frame rate, the cameras drop frames
// instead of starving the loop thread that consumes them (as real cameras would not load the
// host's CPU at all).
//
// The camera's imperfections (world.imperfections, docs/imperfections.md), as the simulation's
// boundary has them and with its blocks: exposure-start jitter, the lens PSF and OLPF (the
// render settings); a frame latency L = N T (render.latency > 0): frame n shows the exposure
// that ended L earlier, rendered from the platform's angles, rates and lens sampled N frames
// earlier (model/imperfections/frame_latency_line.hpp, stepped once per due frame; a frame the
// thread is too slow for steps the line with the state sampled now), and stamped t_n, the
// instant it is delivered, as the simulation's controller sees it; the camera's auto exposure and
// white balance (SimCamera::response: model/imperfections/camera_auto_exposure.hpp, metering each
// rendered frame for the next one's gains).
//
// Lockstep (hw/lockstep_clock.hpp): on a LockstepClock the source is a participant (the run
// registers it): the render thread waits on the clock (TimeSource::wait_until, woken when world
// time moves), and wait_ready(D) returns once the newest frame due at D is rendered, so the
// loop's read at D always finds it: no frame is dropped or stale, whatever the render costs.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "hw/camera/frame_source.hpp"
#include "hw/camera/newest_frame_buffer.hpp"
#include "hw/lockstep_clock.hpp"
#include "hw/sim/simulated_world.hpp"

namespace saccade::hw::sim {

class SimFrameSource final : public camera::FrameSource, public LockstepParticipant {
 public:
  /// Longest wall-clock sleep between two looks at the clock.
  static constexpr std::chrono::microseconds kMaxPoll{500};
  /// Nice increment of the render thread.
  static constexpr int kRenderNice = 10;

  /// @param camera  name of the camera in `world`
  /// @throws std::invalid_argument for a null world or an empty camera name.
  SimFrameSource(std::string name, std::shared_ptr<const SimulatedWorld> world, std::string camera, const TimeSource& clock);
  ~SimFrameSource() override;

  /// Due time of frame n, t0 + n T with T = 1 / fps in whole nanoseconds (the loop's rounding;
  /// valid after activate()).
  [[nodiscard]] Nanoseconds due_time(std::uint64_t n) const;
  /// The newest frame due at t: the largest n with due_time(n) <= t (0 before t0).
  [[nodiscard]] std::uint64_t newest_due(Nanoseconds t) const;
  /// Frames rendered since activate() (any thread; for tests and diagnostics).
  [[nodiscard]] std::uint64_t frames_rendered() const { return rendered_.load(); }
  /// CPU time the render thread spent rendering those frames, s (its thread CPU clock around
  /// each render; any thread). What rendering costs, whatever else the machine runs.
  [[nodiscard]] double render_cpu_seconds() const { return 1e-9 * static_cast<double>(render_cpu_ns_.load()); }
  /// Sequence number of the last frame rendered, or -1 (any thread).
  [[nodiscard]] long long last_sequence() const { return last_sequence_.load(); }
  /// The render thread's id (default-constructed before the first activate(); for tests).
  [[nodiscard]] std::thread::id render_thread_id() const { return thread_.get_id(); }
  [[nodiscard]] const std::string& camera() const { return camera_; }

  /// Lockstep: nothing to integrate (the scene is a function of time).
  void advance_to(Nanoseconds) override {}
  /// Lockstep: blocks until the newest frame due at t is rendered, or the render thread has
  /// stopped or failed. A live render thread is waited for however slow it is (bounded only
  /// by kRenderStall, for a thread that hangs), not by LockstepClock::kSettleTimeout.
  static constexpr std::chrono::seconds kRenderStall{600};
  void wait_ready(Nanoseconds t) override;

 protected:
  Status on_configure() override;
  Status on_activate() override;
  Status on_deactivate() override;
  Status on_cleanup() override;
  Status on_reset() override;
  Status on_read(camera::Frame& out) override;

 private:
  void worker();       // the thread: parks while inactive, renders while active
  void render_loop();  // one activation's frames, until deactivate or a render failure
  void park();         // stops rendering and waits until the thread is parked
  void stop_thread();  // ends the thread (destructor)
  Status fail(std::string message);

  std::shared_ptr<const SimulatedWorld> world_;
  std::string camera_;
  const TimeSource& clock_;
  const SimCamera* cam_ = nullptr;
  std::optional<model::scene::CameraRenderBlock> block_;
  camera::NewestFrameBuffer frames_;
  Nanoseconds t0_{0};
  Nanoseconds frame_period_{1};
  std::atomic<bool> running_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> rendered_{0};
  std::atomic<std::int64_t> render_cpu_ns_{0};
  std::atomic<long long> last_sequence_{-1};
  std::thread thread_;
  std::mutex control_mutex_;             // guards generation_, parked_, exit_
  std::condition_variable control_cv_;   // activation, parking, exit
  std::uint64_t generation_ = 0;         // activations so far; the thread serves each once
  bool parked_ = true;
  bool exit_ = false;
  std::mutex rendered_mutex_;
  std::condition_variable rendered_cv_;  // notified after each frame and when the thread ends
  std::string error_, render_error_;
};

}  // namespace saccade::hw::sim
