// The fast renderer's background (render.quality: fast): the textured plane's radiance over an
// exposure as a line integral along the plane's image map, in one pass over the pixels.
//
// Under a camera motion the plane z = D maps to the image through a homography at every instant
// (the ray (x, y, 1) of a pixel, rotated into W, meets the plane at a texture point that is a
// projective function of (x, y)). Over one exposure a pixel therefore sweeps a curve in the
// texture from its texture point at the exposure's start to that at its end; for the small
// rotations of one exposure the curve is the straight segment between them. The pixel records
// the mean of the (defocused) texture along that segment. Two things make this one pass cheap:
//   - the plane is at one depth, so every pixel of a camera sees it through the same defocus
//     disc: the texture is convolved with that disc once per camera and mip level
//     (PrefilteredPlaneTexture), not the image once per frame;
//   - the texture is stored as row-wise prefix sums, so the mean along a segment of any length
//     in the texture's row direction is a difference of two interpolated prefix sums. A segment
//     that also moves across rows is cut into pieces that cross fewer than two rows each,
//     and each piece is taken along its middle row.
// The texture between texel centres is the box reconstruction for the prefix sums; a segment
// shorter than one texel is widened to one texel, whose box mean is the linear interpolation,
// so a still camera samples the texture bilinearly, as the reference renderer does.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <memory>
#include <mutex>
#include <optional>

#include "model/optics/camera_intrinsics.hpp"
#include "model/scene/background.hpp"
#include "model/scene/sensor.hpp"

namespace saccade::model::scene {

/// The viewing rays of a camera's pixels, (x, y, 1) in the camera frame, as the fast renderer
/// uses them. This is the fast path's one use of the camera model: a pinhole camera's rays are
/// the affine map K^-1 (u, v, 1); a camera with distortion has a per-pixel table of undistorted
/// normalised coordinates (CameraIntrinsics::undistort).
class PixelRays {
 public:
  explicit PixelRays(const optics::CameraIntrinsics& K);

  [[nodiscard]] bool affine() const { return affine_; }
  /// K^-1 (pinhole cameras).
  [[nodiscard]] const Eigen::Matrix3d& K_inv() const { return K_inv_; }
  /// Undistorted (x, y) of each pixel (cameras with distortion), CV_32FC2.
  [[nodiscard]] const cv::Mat& xy() const { return xy_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// Whether these rays were made from intrinsics equal to K.
  [[nodiscard]] bool made_from(const optics::CameraIntrinsics& K) const;

 private:
  bool affine_;
  Eigen::Matrix3d K_inv_;
  cv::Mat xy_;
  int width_, height_;
  std::array<double, 9> key_;
};

/// One mip level of the background texture convolved with one defocus disc, as row-wise prefix
/// sums: entry i of padded row j + 1 is the sum of texels 0..i-1 of texture row j (cols + 1
/// entries a row); padded rows 0 and rows + 1 are zero (the plane is black outside its extent).
/// Two layouts, each made on first use: RGBA (colour images) and one plane per channel (Bayer
/// images need one channel a pixel: half the memory traffic). Safe to share between threads.
class PrefilteredPlaneTexture {
 public:
  /// @param texture_rgb       CV_32FC3 mip level
  /// @param disc_diameter     defocus disc diameter in texels of this level (<= 1: none)
  PrefilteredPlaneTexture(const cv::Mat& texture_rgb, double disc_diameter);

  [[nodiscard]] int cols() const { return filtered_.cols; }
  [[nodiscard]] int rows() const { return filtered_.rows; }
  /// RGBA layout: padded row j in 0..rows + 1, 4 (cols + 1) floats.
  [[nodiscard]] const cv::Mat& rgba() const;
  /// Planar layout: channel k's (rows + 2) x (cols + 1) floats, rows (rows + 2) k .. of one
  /// buffer (planes()), so that one gather index reaches any channel.
  [[nodiscard]] cv::Mat plane(int k) const;
  /// The three planes one above the other: 3 (rows + 2) x (cols + 1) floats.
  [[nodiscard]] const cv::Mat& planes() const;

 private:
  cv::Mat filtered_;  // CV_32FC3, the texture convolved with the disc
  mutable std::once_flag rgba_once_, planes_once_;
  mutable cv::Mat rgba_;     // CV_32FC4
  mutable cv::Mat planes_;  // CV_32FC1, the three planes one above the other
};

/// The 3 x 3 map from a camera-frame ray (x, y, 1) to homogeneous texture coordinates
/// (u w, v w, w) of mip level `texture` (texel centres at integers) for camera pose X_WC; w > 0
/// where the ray meets the plane in front of the camera.
[[nodiscard]] Eigen::Matrix3d plane_texture_map(const BackgroundSettings& plane, const cv::Size& texture_size,
                                                const Eigen::Isometry3d& X_WC);

/// Linear-RGB radiance (CV_32FC3, rays' size) = shade x the mean of the prefiltered texture along
/// each pixel's segment from its texture point under map_start to that under map_end (equal
/// maps: a still exposure). Pixels whose ray misses the plane at either end get 0. With a Bayer
/// `mosaic`, only the channel of each pixel's filter is computed and `radiance` is CV_32FC1
/// (a mosaic radiance, which expose() takes for a sensor of that mosaic). On CPUs with AVX2 and
/// FMA the rows are computed 8 pixels at a time, a one-channel row 16 at a time where the CPU
/// also has AVX-512 (chosen at run time; the same arithmetic up to rounding, fused
/// multiply-adds). `threads` > 1 splits the rows over that many threads (parallel_rows), with
/// the same result.
void integrate_plane(const PrefilteredPlaneTexture& texture, const Eigen::Matrix3d& map_start,
                     const Eigen::Matrix3d& map_end, const PixelRays& rays, float shade, cv::Mat& radiance,
                     std::optional<SensorOutput> mosaic = std::nullopt, int threads = 1);

namespace internal {
/// Tests only: false makes integrate_plane take its portable loops on any CPU (default true), so
/// that both paths are checked against each other on a machine with AVX2.
void set_plane_simd(bool enabled);
/// Tests and benchmarks: false makes a one-channel (Bayer) row take the AVX2 kernel where the
/// CPU also has AVX-512 (default true: the 16-lane kernel, plane_row.hpp).
void set_plane_avx512(bool enabled);
}  // namespace internal

}  // namespace saccade::model::scene
