// The image sensor: turns the scene radiance over one exposure into the 8-bit image the camera
// records. Radiance is relative: an albedo-1 surface under full light gives `white_level_dn`
// at the reference exposure. Photo-electrons e = radiance * white electrons * exposure /
// reference exposure; shot noise (Poisson, as a Gaussian of variance e) plus Gaussian read
// noise (e scaled by the channel gain when one is set); DN = 255 e / full well, optionally gamma-encoded, rounded and clipped to 0..255.
// Output is a Bayer mosaic (Zhao et al.'s 512 x 512 heads, RGGB by default) or 3-channel BGR
// (Oike et al.'s colour video cameras).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>

namespace saccade::model::scene {

enum class SensorOutput { kBayerRggb, kBayerBggr, kBayerGrbg, kBayerGbrg, kBgr };

/// @throws std::invalid_argument for anything but "bayer_rggb", "bayer_bggr", "bayer_grbg",
/// "bayer_gbrg" or "bgr".
SensorOutput sensor_output_from_string(const std::string& name);

/// Channel (0 = R, 1 = G, 2 = B) of the filter over pixel (row, col) of a Bayer pattern (1 for kBgr).
[[nodiscard]] int bayer_channel(SensorOutput pattern, int row, int col);

struct SensorSettings {
  int width = 512;
  int height = 512;
  SensorOutput output = SensorOutput::kBayerRggb;
  double white_level_dn = 220.0;       ///< DN of albedo 1 under full light at the reference exposure
  double reference_exposure = 0.002;   ///< s
  double full_well_electrons = 10000;  ///< electrons at 255 DN
  double read_noise_electrons = 12.0;
  double gamma = 1.0;                  ///< 1: linear (machine-vision heads); 2.2: video cameras
  bool noise = true;
  /// Gain per colour channel (R, G, B) of the collected signal: a camera's auto exposure (an
  /// equivalent exposure: the same factor on every channel) times its white balance
  /// (model/imperfections/camera_auto_exposure.hpp). It scales the photo-electrons like a
  /// longer exposure would, without changing the exposure interval (motion blur, timing).
  /// All 1 (the default): no gain, the same DN bit for bit.
  std::array<float, 3> channel_gain{1.0f, 1.0f, 1.0f};
  [[nodiscard]] bool has_channel_gain() const { return channel_gain != std::array<float, 3>{1.0f, 1.0f, 1.0f}; }
};

/// Converts linear-RGB radiance (CV_32FC3, RGB order) into the recorded 8-bit image. For a Bayer
/// sensor the radiance may instead be a mosaic radiance (CV_32FC1: each pixel's filter channel,
/// as the fast renderer draws it), with the same result as the RGB image it was taken from.
/// `out` becomes CV_8UC1 (Bayer) or CV_8UC3 (BGR). Deterministic for a given seed.
///
/// Noise: the standard normal deviate of value i (i = pixel index, times 3 plus the channel
/// for BGR) is the quantile Phi^-1((j + 1/2) / 65536) of a 16-bit j taken from
/// splitmix64(seed, i / 4): a pure function of (seed, pixel, channel), so any part of an
/// image can be exposed separately with the same result, and fast enough for 500 frames/s.
/// The deviates are quantised to 1/65536 in probability (tails cut at 4.17 sigma).
void expose(const SensorSettings& sensor, const cv::Mat& radiance_rgb, double exposure, std::uint64_t seed, cv::Mat& out);

/// expose() restricted to `roi`: reads radiance_rgb(roi) (a full-size image) and writes
/// out(roi); `out` must already have the sensor's size and type. Equal to the same pixels
/// of expose().
void expose_region(const SensorSettings& sensor, const cv::Mat& radiance_rgb, cv::Rect roi, double exposure,
                   std::uint64_t seed, cv::Mat& out);

namespace internal {
/// Tests only: false makes expose() take its AVX2 kernels where the CPU also has AVX-512
/// (default true), so that both are checked against the formula on an AVX-512 machine. Every
/// path gives the same bits.
void set_sensor_avx512(bool enabled);
}  // namespace internal

}  // namespace saccade::model::scene
