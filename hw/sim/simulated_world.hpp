// The simulated world that `sim:` cameras render: the scene (targets on their trajectories,
// the background) evaluated at clock time, and the cameras, each on a camera head whose
// platform angles come from a PanTiltAngleProvider (e.g. a devsim servo's motion model).
// Shared by every simulated camera of a run (and their render threads): immutable after
// construction except the epoch, which is atomic; the providers are thread-safe by contract.
//
// Time: the scene's trajectories are evaluated at scene time s = max(t - epoch, 0) [s] for a
// clock time t [ns] (the TimeSource the cameras stamp frames with, i.e. the loop's clock): the
// scene stands at its start until the epoch. A run builds its world with the epoch kNotStarted
// and sets it when its loop starts, so whatever the cameras render while the drivers and the
// cameras start up shows the scene at s = 0, and its trajectories start with the loop. (Built
// with the epoch at the build instant, the Oike run's cameras rendered the pendulum swinging
// during start-up; the camera set's first frame, read by cycle 0 when a camera had no newer
// one, showed the doll up to 10 px from where the next frame, after the epoch was reset, put it
// back, and the trackers started on that jump: docs/oike-hardware-run.md.)
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hw/clock.hpp"
#include "hw/sim/lens_state_provider.hpp"
#include "hw/sim/pan_tilt_angle_provider.hpp"
#include "model/imperfections/camera_auto_exposure.hpp"
#include "model/optics/camera_head.hpp"
#include "model/scene/camera_render_block.hpp"
#include "model/scene/renderer.hpp"

namespace saccade::hw::sim {

/// One simulated camera: camera `render.camera_number` of `head`, whose platform is `platform`.
/// `render` carries the frame period (1 / fps), exposure, sensor, pixel pitch and noise stream
/// exactly as for model::scene::CameraRenderBlock (its `offset` is unused: frames are paced
/// from the source's activation), and the camera's side of world.imperfections as the
/// simulation's render block takes it: the camera timing (`latency`, `exposure_offset`), the
/// lens PSF and OLPF (`optical_filter`) and, with `response`, the `gains` input.
struct SimCamera {
  std::string name;  ///< e.g. "cam1" (Zhao et al.), "left" (Oike et al.)
  std::shared_ptr<const model::optics::CameraHead> head;
  model::scene::CameraRenderSettings render;
  std::shared_ptr<const PanTiltAngleProvider> platform;
  /// The camera's zoom lens (a simulated zoom-focus unit), or null for the head's fixed lens.
  /// With a lens, `render.zoom_focus_inputs` must be set: frames render at its focal length
  /// and in-focus distance at the render instant.
  std::shared_ptr<const LensStateProvider> lens = nullptr;
  /// The camera's own auto exposure and white balance (world.imperfections.auto_exposure,
  /// .white_balance), or none. With it `render.gains_input` must be set: the source meters
  /// every frame it renders and sets the gains of the next one
  /// (model/imperfections/camera_auto_exposure.hpp, the block the simulation uses).
  std::optional<model::imperfections::CameraAutoExposureParams> response = std::nullopt;
};

class SimulatedWorld {
 public:
  /// @throws std::invalid_argument naming the camera for a null renderer/head/platform, an
  /// empty or repeated name, or settings CameraRenderBlock rejects.
  SimulatedWorld(std::shared_ptr<const model::scene::SceneRenderer> renderer, std::vector<SimCamera> cameras,
                 Nanoseconds epoch = Nanoseconds{0});

  /// The camera named `name`, or nullptr.
  [[nodiscard]] const SimCamera* find(std::string_view name) const;
  [[nodiscard]] const std::vector<SimCamera>& cameras() const { return cameras_; }
  /// Comma-separated camera names (for error messages).
  [[nodiscard]] std::string camera_names() const;
  [[nodiscard]] const std::shared_ptr<const model::scene::SceneRenderer>& renderer() const { return renderer_; }

  /// An epoch no clock reaches: the scene stands at s = 0 until set_epoch().
  static constexpr Nanoseconds kNotStarted = Nanoseconds::max();
  /// Scene time of clock time t: max(t - epoch, 0) in s.
  [[nodiscard]] double scene_time(Nanoseconds t) const {
    const Nanoseconds epoch{epoch_.load()};
    return t <= epoch ? 0.0 : to_seconds(t - epoch);
  }
  [[nodiscard]] Nanoseconds epoch() const { return Nanoseconds{epoch_.load()}; }
  /// Moves the scene's time origin (any thread).
  void set_epoch(Nanoseconds epoch) const { epoch_.store(epoch.count()); }

  /// Ground truth for judging a run against this world: the pixel where the centre of scene
  /// target `target` at scene time `s` projects in `camera`'s image, with the camera's
  /// platform at its true angles now (camera.platform); nullopt if the centre is behind the
  /// camera or there is no such target. Any thread; no allocation.
  [[nodiscard]] std::optional<Eigen::Vector2d> true_target_pixel(const SimCamera& camera, double s, size_t target = 0) const;

 private:
  std::shared_ptr<const model::scene::SceneRenderer> renderer_;
  std::vector<SimCamera> cameras_;
  mutable std::atomic<long long> epoch_;
};

}  // namespace saccade::hw::sim
