// The fused vision front end of Zhao et al. III-B steps (1)-(3) on one raw 8-bit Bayer frame:
// the bilinear demosaic of every pixel, hue-based extraction (eq. 8), moments and centroid (eq. 9-11)
// and borderline count (eq. 12) in one pass over the frame, with no full-size intermediate
// image. This plays the role of the paper's FPGA stage (2000 frames/s per board).
#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "estimation/bayer_pixel_screen.hpp"
#include "estimation/hue_decision_table.hpp"
#include "estimation/hue_segmentation.hpp"
#include "estimation/image_moments.hpp"

namespace saccade::estimation {

/// Colour filter layout, named by the 2 x 2 cell at the image origin read row by row
/// (RGGB: row 0 = R G R G ..., row 1 = G B G B ...). OpenCV names the same layouts by the
/// second row's second and third pixels: kRGGB = cv::COLOR_BayerBG2BGR, kBGGR = BayerRG,
/// kGRBG = BayerGB, kGBRG = BayerGR.
enum class BayerPattern { kRGGB, kBGGR, kGRBG, kGBRG };

/// Whether the front end skips cells by the screen (see BayerHueFrontEnd).
enum class ScreenMode {
  kScreened,    ///< eq. (8) only on pixels that pass its necessary condition (same B)
  kExhaustive,  ///< demosaic and test every pixel one by one (the exact path, the yardstick)
};

/// Outcome of one frame on the real-time path (no exceptions there).
enum class FrontEndStatus {
  kOk,          ///< features written
  kWrongType,   ///< frame is not a non-empty CV_8UC1 image
  kWrongSize,   ///< frame size differs from the size given at construction
};

/// Steps (1)-(3) of Zhao et al. III-B on raw Bayer frames.
///
/// Colour (documented in docs/zhao-vision.md): every pixel's RGB is the bilinear demosaic of
/// the Bayer frame (the own sample; the mean of the 2 horizontal or vertical neighbours of the
/// missing colour at a G site; the mean of the 4 edge or 4 diagonal neighbours at an R or B
/// site; integer means rounded half up; reflect-101 beyond the frame). In the interior this is
/// bit-identical to cv::cvtColor(..., COLOR_Bayer**2BGR). eq. (8) is decided per pixel on that
/// colour, so B(X, Y) is defined on the full W x H grid and the moments are the plain sums of
/// eq. (9)-(12) (pixel coordinate = pixel centre, X = 0 .. W-1).
///
/// kScreened (the real-time path) demosaics each row exactly in 8-bit SIMD lanes (AVX2 where
/// the CPU has it, else SSE2) and discards, with a few byte compares per pixel, every pixel
/// that fails a necessary condition of eq. (8) (internal::ScreenGroup documents it and why it is
/// necessary); the survivors are decided exactly: most in SIMD by a sufficient condition of
/// eq. (8) or its converse (internal::SureGroup), the rest by HueDecisionTable. Each step
/// decides only as eq. (8) does, so B, and with it M0, MX, MY and n_b, equal kExhaustive's on
/// every frame (tests: BayerPixelScreen.*, BayerFrontEnd.ScreenedEqualsExhaustive*,
/// Zhao2011FrontEndIdentity.*).
///
/// The object is const and holds only parameters; process() is safe to call concurrently.
class BayerHueFrontEnd {
 public:
  /// Largest supported frame width [px] (row buffers live on the stack).
  static constexpr int kMaxWidth = internal::kMaxScreenWidth;

  /// @param thresholds eq. (8) parameters
  /// @param pattern colour filter layout of the sensor
  /// @param width,height frame size [px]; even, >= 4, width <= kMaxWidth (paper: 512 x 512)
  /// @param mode kScreened (default, the real-time path) or kExhaustive
  /// @throws std::invalid_argument naming the bad field (thresholds.*, width, height)
  BayerHueFrontEnd(const HueThresholds& thresholds, BayerPattern pattern, int width = 512,
                   int height = 512, ScreenMode mode = ScreenMode::kScreened);

  /// Runs steps (1)-(3) on one frame in a single pass; writes `out` only on kOk.
  /// No allocation, no exceptions.
  FrontEndStatus process(const cv::Mat& bayer, ImageMoments& out) const noexcept;

  /// The full-resolution binary image B(X, Y) (CV_8UC1, 0 or 1) that process() measures.
  /// Allocates: for tests and inspection, not for the real-time path.
  /// @throws std::invalid_argument if the frame's type or size is wrong
  cv::Mat binary_image(const cv::Mat& bayer) const;

  /// Bilinear demosaic of pixel (x, y) (the colour eq. (8) is decided on), channels 0..255.
  /// Not range-checked: 0 <= x < width, 0 <= y < height.
  std::array<int, 3> demosaic_rgb(const cv::Mat& bayer, int x, int y) const noexcept;

  const HueThresholds& thresholds() const { return thresholds_; }
  BayerPattern pattern() const { return pattern_; }
  ScreenMode mode() const { return mode_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  /// One pass over the frame: calls visit(x, y, b) with b = B(x, y) of eq. (8) for every pixel
  /// the screen keeps (every pixel in kExhaustive mode); B = 0 everywhere else.
  template <typename Visit>
  void scan(const cv::Mat& bayer, Visit&& visit) const noexcept;
  /// eq. (8) for pixel (x, y) (any pixel; reflect-101 at the frame border).
  bool selected(const cv::Mat& bayer, int x, int y) const noexcept;
  /// 0 = R, 1 = G, 2 = B at pixel (x, y).
  int colour_at(int x, int y) const noexcept { return colour_[(y & 1) * 2 + (x & 1)]; }

  HueThresholds thresholds_;
  HueDecisionTable table_;
  BayerPattern pattern_;
  ScreenMode mode_;
  int width_;
  int height_;
  std::array<int, 4> colour_{};  // colour index of the cell sites (row-major 2 x 2)
  internal::ScreenSetup screen_;  // the necessary condition of eq. (8) the screen tests
};

/// Convenience: runs the front end on the four cameras' frames (index = camera number - 1).
/// Returns kOk only if all four frames were processed.
FrontEndStatus process_set(const BayerHueFrontEnd& front_end, const std::array<cv::Mat, 4>& frames,
                           std::array<ImageMoments, 4>& out) noexcept;

}  // namespace saccade::estimation
