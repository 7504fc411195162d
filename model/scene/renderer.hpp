// Renders what a camera records during one exposure: the textured background plane and the
// targets, projected through the camera's pinhole model (with distortion), defocused by the
// thin-lens circle of confusion, motion-blurred over the exposure, then exposed on the sensor
// (shot and read noise, quantisation, Bayer mosaic or BGR).
//
// Method (per exposure [t_end - e, t_end] of one camera):
//   1. Sub-exposure instants t_s = t_end - e + (s + 1/2) e / S: S_bg for the background,
//      chosen so that the camera's rotation moves the image by at most `subsample_pixels`
//      between two instants, and S >= S_bg for the targets, chosen so that no target moves
//      more than that relative to the camera (1 <= S <= max_subsamples).
//   2. Background: for every pixel, its viewing ray meets the plane z = distance at (X, Y);
//      the texture is sampled there (bilinear, from the mip level whose texel matches the
//      pixel footprint). Without lens distortion the pixel -> texture map is a homography
//      and cv::warpPerspective does it; with distortion the cached per-pixel rays are
//      intersected and cv::remap samples. Motion blur: the exposure is cut into M segments
//      over each of which the background's image flow is nearly uniform (it differs between
//      the image centre and corners by less than background_flow_tolerance_px); each segment
//      is one sample at its mid-instant convolved with a line kernel along its centre flow and
//      with the defocus disc of the background's blur circle c(z_bg)/delta, and the segments
//      are averaged. When M would not be below S_bg, the S_bg samples are averaged instead and
//      then convolved with the disc. The result is cached per camera and per pose pair (start
//      and end of the exposure), so a still platform re-renders nothing.
//   3. Each target (an ellipsoid) is ray-cast inside its projected bounding box at each t_s,
//      only in the pixels within its projected bounding disc at t_s, with ss x ss rays per
//      pixel (ss from the target's size, lowered for large, fast targets so that
//      ss^2 S stays near 36); coverage and premultiplied radiance are averaged (motion blur
//      and anti-aliasing), convolved with the disc of its own blur circle c(z)/delta, and
//      composited over the background (layered depth of field). The target is integrated
//      over each pixel before it is defocused, so a target smaller than a pixel loses its
//      sub-pixel position within that pixel (docs/renderer.md).
//   4. render() exposes the cached background and then re-exposes only the rectangle the
//      targets touched; the sensor noise of a pixel depends only on (seed, pixel, channel),
//      so this equals exposing the composed image.
//   Lighting is Lambertian: albedo * illumination * (ambient + (1 - ambient) max(0, n . l)).
//   With Scene::light (scene_light.hpp) the background layer is scaled by the bright window and
//   the gradient, and each target's shade by the gradient at its centre at each sub-exposure.
//   With CameraOptics::filter (optical_filter.hpp) the whole composed RGB radiance is convolved
//   with the lens PSF and the OLPF and then exposed in full (fast mode's mosaic-only shortcut
//   is not taken: the OLPF mixes neighbouring pixels of different filter colours).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "model/optics/camera_intrinsics.hpp"
#include "model/optics/thin_lens.hpp"
#include "model/scene/background.hpp"
#include "model/scene/optical_filter.hpp"
#include "model/scene/plane_line_integral.hpp"
#include "model/scene/scene_light.hpp"
#include "model/scene/sensor.hpp"
#include "model/scene/target.hpp"
#include "model/scene/trajectory.hpp"

namespace saccade::model::scene {

/// One target of a scene: its shape and appearance, and where it is over time.
struct SceneTarget {
  EllipsoidTarget shape;
  std::shared_ptr<const Trajectory> trajectory;
};

struct Scene {
  std::shared_ptr<const Background> background;   ///< may be null: a black background
  std::vector<SceneTarget> targets;
  Eigen::Vector3d light_direction_W = Eigen::Vector3d(-0.3, -0.5, -1.0).normalized();  ///< towards the light
  double ambient = 0.35;
  double illumination = 1.0;
  /// A bright window and a light gradient (scene_light.hpp; world.imperfections.illumination).
  /// Off by default: the lighting above alone.
  SceneLight light;
};

/// The optics of one camera for one exposure (the lens may zoom and refocus between frames).
struct CameraOptics {
  optics::CameraIntrinsics intrinsics;
  optics::ThinLens lens;
  double pixel_pitch;  ///< delta [m]
  /// Lens PSF wider than the disc and the OLPF (optical_filter.hpp); off by default.
  OpticalFilter filter = {};
};

/// Which renderer draws a frame (config key `render.quality`).
///   kReference  the method above: the yardstick, used by the lens identification datasets and
///               the blur tests;
///   kFast       the same scene, targets, sensor and noise, drawn for closed loops
///               (docs/renderer.md, "Fast mode"): the background is the line integral of a
///               defocus-prefiltered texture along each pixel's path over the exposure
///               (plane_line_integral.hpp) instead of sub-exposure warps and image-space
///               filters; targets under 40 px are cast as in reference mode, larger ones
///               once at mid-exposure and smeared along their image motion.
enum class RenderQuality { kReference, kFast };

/// @throws std::invalid_argument for anything but "reference" or "fast".
RenderQuality render_quality_from_string(const std::string& name);

struct RenderSettings {
  RenderQuality quality = RenderQuality::kReference;
  int max_subsamples = 16;
  double subsample_pixels = 0.75;  ///< largest image motion between sub-exposure instants [px]
  bool defocus = true;
  bool motion_blur = true;
  int background_cache_entries = 4;
  /// Largest difference of the background's image flow between the image centre and its
  /// corners within one motion-blur segment (see the method above) [px]; 0 always averages
  /// the S_bg sub-exposure samples.
  double background_flow_tolerance_px = 1.0;
  /// Threads one frame's rows are split over (>= 1): fast mode's background and the sensor's
  /// exposure (row_parallel.hpp). The image is the same, bit for bit, for any count.
  int threads = 1;
};

namespace internal {
/// Motion-blur kernel (CV_32F, sums to 1): the segment from -flow/2 to flow/2 [px].
cv::Mat line_kernel(const Eigen::Vector2d& flow);
/// Full 2-D convolution of two small kernels.
cv::Mat convolve_kernels(const cv::Mat& a, const cv::Mat& b);
}  // namespace internal

/// Camera pose X_WC at time t.
using PoseAtTime = std::function<Eigen::Isometry3d(double t)>;

/// Per-camera render state that is pure caching (viewing rays, background images, scratch
/// buffers). Owned by the caller, one per camera; results never depend on what it holds.
class RenderCache {
 public:
  [[nodiscard]] long long background_hits() const { return hits_; }
  [[nodiscard]] long long background_misses() const { return misses_; }

 private:
  friend class SceneRenderer;
  struct Entry {
    std::vector<long long> key;
    cv::Mat image;
  };
  std::vector<double> ray_key_;
  cv::Mat rays_;  // CV_32FC3 unit rays (camera frame) at pixel centres
  std::vector<Entry> backgrounds_;
  size_t next_slot_ = 0;
  cv::Mat map_x_, map_y_, sample_, accum_, layer_, alpha_, blurred_, blurred_alpha_;
  cv::Mat radiance_;  // background + targets, valid inside the frame's dirty rectangle only
  cv::Mat filtered_;  // the whole radiance through CameraOptics::filter
  std::optional<PixelRays> pixel_rays_;  // fast mode
  long long hits_ = 0, misses_ = 0;
};

class SceneRenderer {
 public:
  /// @throws std::invalid_argument if scene is null or settings are out of range.
  SceneRenderer(std::shared_ptr<const Scene> scene, RenderSettings settings = {});

  [[nodiscard]] const Scene& scene() const { return *scene_; }
  [[nodiscard]] const RenderSettings& settings() const { return settings_; }

  /// Linear-RGB radiance (CV_32FC3, RGB order) of the exposure [t_end - exposure, t_end].
  void render_radiance(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end, double exposure,
                       RenderCache& cache, cv::Mat& radiance) const;

  /// The image the sensor records for that exposure (see sensor.hpp).
  void render(const CameraOptics& camera, const SensorSettings& sensor, const PoseAtTime& X_WC, double t_end,
              double exposure, std::uint64_t noise_seed, RenderCache& cache, cv::Mat& image) const;

  /// Disc kernel (CV_32F, sums to 1) of diameter `diameter_px` with anti-aliased rim; 1 x 1
  /// for diameters below one pixel.
  [[nodiscard]] static cv::Mat disc_kernel(double diameter_px);

 private:
  // Where a target lands during the exposure: its pixel rectangle (projected bounding discs
  // plus the defocus margin), blur diameter, and per sub-exposure centre and radius [px].
  struct TargetPlan {
    cv::Rect bbox;
    double blur = 0.0;
    double r_px_max = 0.0;
    std::vector<Eigen::Vector3d> discs;  // (u, v, r) per sub-exposure; r = 0: not visible
  };
  // One frame's layers: the cached background and the rectangle of cache.radiance_ in which
  // the targets were composited over it.
  struct Composed {
    const cv::Mat* background = nullptr;
    cv::Rect dirty;
  };

  // Fast mode's defocus-prefiltered textures, shared by the cameras of this renderer (keyed by
  // mip level and quantised disc diameter): a pure cache.
  struct PrefilteredTextures {
    struct Entry {
      int level;
      int diameter_key;
      long long last_use;
      std::shared_ptr<const PrefilteredPlaneTexture> texture;
    };
    std::mutex mutex;
    std::vector<Entry> entries;
    long long uses = 0;
  };

  void ensure_rays(const optics::CameraIntrinsics& K, RenderCache& cache) const;
  [[nodiscard]] int background_level(const CameraOptics& camera) const;
  [[nodiscard]] double background_blur_px(const CameraOptics& camera, const Eigen::Isometry3d& X_WC) const;
  [[nodiscard]] float background_shade() const;
  std::shared_ptr<const PrefilteredPlaneTexture> prefiltered_texture(int level, double diameter_texels) const;
  // Fast mode's background: the exposure runs from pose X_start to X_end; with a Bayer
  // `mosaic` only each pixel's filter channel is computed (plane_line_integral.hpp).
  void render_fast_background(const CameraOptics& camera, const Eigen::Isometry3d& X_start, const Eigen::Isometry3d& X_end,
                              std::optional<SensorOutput> mosaic, RenderCache& cache, cv::Mat& image) const;
  // `mosaic`: the Bayer sensor render() exposes for (fast mode; none for render_radiance).
  const cv::Mat& background_layer(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end, double exposure,
                                  std::optional<SensorOutput> mosaic,
                                  const std::vector<Eigen::Isometry3d>& poses, RenderCache& cache) const;
  // The background layer's drawing (background_layer without the cache and the light).
  void draw_background(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end, double exposure,
                       std::optional<SensorOutput> mosaic_only, const std::vector<Eigen::Isometry3d>& poses,
                       RenderCache& cache, cv::Mat& image) const;
  [[nodiscard]] TargetPlan plan_target(const SceneTarget& target, const CameraOptics& camera,
                                       const std::vector<double>& times, const std::vector<Eigen::Isometry3d>& poses) const;
  // Ray-casts the target at `times` and composites it, convolved with its defocus disc and,
  // when given, `motion_kernel` (fast mode, large targets: the line of their image motion).
  // A one-channel `radiance` is a mosaic radiance of the Bayer `mosaic` (fast mode).
  // Sub-pixel rays come from `rays` (fast mode) or the cache's per-pixel unit rays.
  void composite_target(const SceneTarget& target, const TargetPlan& plan, const CameraOptics& camera,
                        const std::vector<double>& times, const std::vector<Eigen::Isometry3d>& poses, RenderCache& cache,
                        cv::Mat& radiance, const PixelRays* rays = nullptr, const cv::Mat& motion_kernel = cv::Mat(),
                        std::optional<SensorOutput> mosaic = std::nullopt) const;
  Composed compose(const CameraOptics& camera, const PoseAtTime& X_WC, double t_end, double exposure,
                   std::optional<SensorOutput> mosaic,
                   RenderCache& cache) const;

  std::shared_ptr<const Scene> scene_;
  RenderSettings settings_;
  std::shared_ptr<PrefilteredTextures> prefiltered_ = std::make_shared<PrefilteredTextures>();
};

}  // namespace saccade::model::scene
