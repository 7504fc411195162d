// The simulated camera as a block: at each frame instant it renders what one camera of a
// pan-tilt head records during the exposure that ends at that instant (model/scene/renderer),
// from the platform angles and angular velocities sampled at that instant. It plays the camera
// device in simulation, so a system's diagram swaps only this block for a hardware camera.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "model/block.hpp"
#include "model/optics/camera_head.hpp"
#include "model/scene/renderer.hpp"
#include "model/scene/sensor.hpp"

namespace saccade::model::scene {

/// Parameters of one simulated camera.
struct CameraRenderSettings {
  int camera_number = 1;        ///< the paper's number in the CameraHead, 1..I
  double frame_period = 0.002;  ///< T [s] (Zhao et al.: 500 Hz)
  double offset = 0.0;          ///< first frame instant [s]
  double exposure = 0.002;      ///< e [s], 0 <= e; the exposure of frame k is [t_k - e, t_k]
  double pixel_pitch = optics::kZhao2011PixelPitch;  ///< delta [m] (lens blur in pixels)
  SensorSettings sensor;        ///< size must equal the camera's intrinsics size
  /// Adds the inputs `focal_length` and `focus_distance` (a zoom/focus camera such as Oike et
  /// al.'s FV-PTZ cameras, modelled as a CameraHead with one camera and zero offsets).
  bool zoom_focus_inputs = false;
  /// Noise stream (>= 0): separates the noise of cameras that share a camera number, e.g. two
  /// one-camera heads (Oike et al.'s left and right FV-PTZ units). 0 for a single head.
  int noise_stream = 0;
  /// Camera timing (world.imperfections.camera_timing; zero and empty: the ideal camera). The
  /// frame delivered at t_k is the one whose exposure ended at t_k - latency + exposure_offset(k)
  /// (exposure start jitter, model/imperfections/exposure_jitter.hpp), and the block's inputs
  /// must then be the unit's state at t_k - latency (model/imperfections/frame_latency_line.hpp
  /// delays them): the pose is extrapolated from that instant.
  double latency = 0.0;                           ///< L [s], >= 0
  std::function<double(long long)> exposure_offset;  ///< j_k [s] of frame k, |j_k| <= 0.1 s
  /// Adds the input `gains` (R, G, B): the sensor's channel gains of this frame
  /// (SensorSettings::channel_gain), from the camera's auto exposure and white balance
  /// (model/imperfections/camera_auto_exposure.hpp). Off: the sensor's own gains (1).
  bool gains_input = false;
  /// The lens PSF and the OLPF of this camera (optical_filter.hpp); off by default.
  OpticalFilter optical_filter;
};

/// Renders camera `camera_number`'s frame at t_k = offset + k T.
///
/// Camera pose over the exposure: the platform angles are extrapolated at the sampled constant
/// angular velocity, q(t) = q(t_k) + qdot(t_k) (t - t_k) for t in [t_k - e, t_k], and
/// X_WC(t) = head.X_WC(camera_number, q_pan(t), q_tilt(t)). This is exact for a platform
/// that turns at constant speed during the exposure and first-order otherwise (the error is
/// 0.5 qddot e^2: at 100 rad/s^2 and e = 2 ms, 0.2 mrad = 0.24 px at fx = 1200 px). With the
/// camera timing of the settings, t_k becomes t_k - latency (the inputs' instant) and the
/// exposure is [t_k - latency + j_k - e, t_k - latency + j_k], extrapolated from that instant.
///
/// Zoom/focus inputs (when enabled): focal length f' [m] and focus distance a' [m] replace
/// the lens's f and a (the f-number F is kept, as on a lens with a constant-aperture zoom);
/// the intrinsics scale with the focal length (CameraIntrinsics::scaled_focal_length(f'/f):
/// fx' = fx f'/f, fy' = fy f'/f, principal point and distortion unchanged).
///
/// Noise: the sensor noise seed of frame k is
/// splitmix64(noise_stream << 48 ^ camera_number << 32 ^ k), so a run is deterministic and each
/// camera (of each head, through noise_stream) and frame has its own noise.
///
/// | port           | dir | size | unit  |                                           |
/// |----------------|-----|------|-------|-------------------------------------------|
/// | angles         | in  | 2    | rad   | pan, tilt at t_k                          |
/// | rates          | in  | 2    | rad/s | d(pan)/dt, d(tilt)/dt at t_k              |
/// | focal_length   | in  | 1    | m     | only with zoom_focus_inputs               |
/// | focus_distance | in  | 1    | m     | only with zoom_focus_inputs               |
/// | gains          | in  | 3    | 1     | R, G, B sensor gains, only with gains_input (finite, > 0) |
/// | frame          | out | HxW  | frame | CV_8UC1 (Bayer) or CV_8UC3 (BGR) per sensor |
///
/// The output depends on the inputs at the same instant (direct feedthrough); a loop through
/// a plant without feedthrough (motor angles) is therefore not algebraic.
class CameraRenderBlock final : public Block {
 public:
  /// @throws std::invalid_argument naming the field: null renderer or head, unknown camera
  ///         number, period <= 0, offset < 0, exposure < 0 or > 1 s, pixel pitch <= 0,
  ///         noise_stream outside 0..65535, or a
  ///         sensor size that differs from the camera's intrinsics
  CameraRenderBlock(std::shared_ptr<const SceneRenderer> renderer, std::shared_ptr<const optics::CameraHead> head,
                    CameraRenderSettings settings);

  [[nodiscard]] std::optional<Period> period() const override { return Period{settings_.frame_period, settings_.offset}; }
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;
  /// render.threads: one instant's cameras render side by side on that many threads (the
  /// block's cache has its own mutex; the renderer's shared state is thread-safe).
  [[nodiscard]] int concurrent_outputs() const override { return renderer_->settings().threads; }

  [[nodiscard]] const CameraRenderSettings& settings() const { return settings_; }
  /// The head (camera model and kinematics) this block renders through.
  [[nodiscard]] const std::shared_ptr<const optics::CameraHead>& head() const { return head_; }
  /// The optics of the frame for zoom input f' and focus input a' (or the head's lens).
  [[nodiscard]] CameraOptics optics_for(std::optional<double> focal_length, std::optional<double> focus_distance) const;
  /// The noise seed of frame k (see the class comment).
  [[nodiscard]] std::uint64_t noise_seed(long long k) const;
  /// Background-cache statistics (diagnostics only).
  [[nodiscard]] long long background_hits() const;

  static constexpr int kAnglesInput = 0;
  static constexpr int kRatesInput = 1;
  static constexpr int kFocalLengthInput = 2;
  static constexpr int kFocusDistanceInput = 3;
  static constexpr int kFrameOutput = 0;
  /// Index of the `gains` input (with gains_input): after the zoom/focus inputs if any.
  [[nodiscard]] int gains_input_index() const { return settings_.zoom_focus_inputs ? 4 : 2; }

 private:
  std::shared_ptr<const SceneRenderer> renderer_;
  std::shared_ptr<const optics::CameraHead> head_;
  CameraRenderSettings settings_;
  // Pure cache (viewing rays, background images per pose, scratch buffers): what it holds
  // changes how fast a frame is rendered, never the frame itself (RenderCache's contract,
  // tested by SceneRenderer.BackgroundCacheHitsOnARepeatedPoseAndChangesNothing), so the
  // block stays stateless in the sense of model/block.hpp. The mutex makes one block object
  // safe to share between diagrams evaluated on different threads.
  mutable RenderCache cache_;
  mutable std::mutex cache_mutex_;
};

}  // namespace saccade::model::scene
