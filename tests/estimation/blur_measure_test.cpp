// Tests of the image blur measurements (estimation/blur_measure.hpp) against hand calculations
// and against the renderer's thin-lens blur disc: a ball rendered with the lens focused away
// from it has the blur c(z) / delta of ThinLens::circle_of_confusion, the truth both methods
// must recover.
#include "estimation/blur_measure.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "model/optics/camera_head.hpp"
#include "model/scene/background.hpp"
#include "model/scene/renderer.hpp"

namespace saccade::estimation {
namespace {

using model::scene::CameraOptics;
using model::scene::SceneRenderer;

TEST(BlobIntensityMoments, HandComputedTwoPixels) {
  // Two pixels of 10 and 30 DN at (10, 10) and (12, 10) on a zero background: flux 40,
  // centroid u = (10*10 + 30*12) / 40 = 11.5, v = 10; var_u = (10*1.5^2 + 30*0.5^2)/40 = 0.75,
  // var_v = 0: variance = 0.375.
  cv::Mat image(30, 30, CV_8UC1, cv::Scalar(0));
  image.at<std::uint8_t>(10, 10) = 10;
  image.at<std::uint8_t>(10, 12) = 30;
  const BlobIntensityMoments m = blob_intensity_moments(image, {11.0, 10.0}, 5.0);
  EXPECT_DOUBLE_EQ(m.flux, 40.0);
  EXPECT_DOUBLE_EQ(m.centroid.x(), 11.5);
  EXPECT_DOUBLE_EQ(m.centroid.y(), 10.0);
  EXPECT_NEAR(m.variance, 0.375, 1e-12);
  EXPECT_DOUBLE_EQ(m.background, 0.0);
}

TEST(BlobIntensityMoments, SubtractsTheRingsMean) {
  // A 5 DN pedestal everywhere and the same two pixels on top: the ring [5, 9] px is all 5 DN,
  // so the moments are those of the two pixels.
  cv::Mat image(40, 40, CV_8UC1, cv::Scalar(5));
  image.at<std::uint8_t>(20, 20) = 15;
  image.at<std::uint8_t>(20, 22) = 35;
  const BlobIntensityMoments m = blob_intensity_moments(image, {21.0, 20.0}, 5.0);
  EXPECT_DOUBLE_EQ(m.background, 5.0);
  EXPECT_NEAR(m.flux, 40.0, 1e-9);
  EXPECT_NEAR(m.variance, 0.375, 1e-12);
}

TEST(BlurDiameterFromVariances, IsFourRootsOfTheDifference) {
  // A uniform disc of diameter 8 has per-axis variance 8^2 / 16 = 4.
  EXPECT_DOUBLE_EQ(blur_diameter_from_variances(6.5, 2.5), 8.0);
  EXPECT_DOUBLE_EQ(blur_diameter_from_variances(2.0, 2.5), 0.0);
  EXPECT_DOUBLE_EQ(blur_diameter_from_variances(6.5 + 1.0 / 12.0, 2.5, 1.0 / 12.0), 8.0);
}

TEST(EdgeSpread, HandMadeRampHasTheUniformDistributionsVariance) {
  // A radial ramp falling linearly from 200 to 0 DN over [R - 2, R + 2] (R = 20): F is the
  // survival function of a uniform edge position on 4 px, mean R, variance 4^2 / 12 = 1.333;
  // with var_0 = 0 the "blur" is 4 sqrt(1.333) = 4.62 px. Binning at 0.25 px and the pixel
  // grid leave a few per cent.
  cv::Mat image(80, 80, CV_32FC1);
  const Eigen::Vector2d c(40.3, 39.6);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const double r = std::hypot(x - c.x(), y - c.y());
      image.at<float>(y, x) = static_cast<float>(200.0 * std::clamp((22.0 - r) / 4.0, 0.0, 1.0));
    }
  }
  EdgeSpreadParams p;
  p.sharp_variance_px2 = 0.0;
  const EdgeSpread e = measure_edge_spread(image, c, 20.0, p);
  EXPECT_EQ(e.sectors_used, 16);
  EXPECT_NEAR(e.rim_radius_px, 20.0, 0.05);
  EXPECT_NEAR(e.lsf_variance_px2, 16.0 / 12.0, 0.03);
  EXPECT_NEAR(e.blur_diameter_px, 4.0 * std::sqrt(16.0 / 12.0), 0.05);
}

TEST(EdgeSpread, RejectsAnImageWithoutContrastAndBadParameters) {
  const cv::Mat flat(60, 60, CV_8UC1, cv::Scalar(100));
  EXPECT_THROW((void)measure_edge_spread(flat, {30, 30}, 15.0), std::invalid_argument);
  EXPECT_THROW((void)measure_edge_spread(flat, {30, 30}, 5.0), std::invalid_argument);  // radius <= half width
  EXPECT_THROW((void)measure_edge_spread(cv::Mat(), {30, 30}, 15.0), std::invalid_argument);
  EXPECT_THROW((void)blob_intensity_moments(flat, {30, 30}, 0.0), std::invalid_argument);
}

// A uniformly bright (emissive) ball of radius `r` at depth z on the optical axis of Oike et
// al.'s camera class: f = 12 mm, F = 2, 7.4 um pixels, 640 x 480 BGR, focused at `a`.
struct BallView {
  cv::Mat grey;
  Eigen::Vector2d centre;
  double radius_px = 0.0;
  double blur_px = 0.0;  ///< the truth: ThinLens::circle_of_confusion(z) / delta
};

BallView render_ball(double z, double a, bool defocus, bool textured_background) {
  const double f = 0.012, pitch = 7.4e-6, r = 0.06;
  const model::optics::ThinLens lens(f, 2.0, a);
  const model::optics::CameraIntrinsics K(f / pitch, f / pitch, 319.5, 239.5, 640, 480);
  auto scene = std::make_shared<model::scene::Scene>();
  if (textured_background) {
    model::scene::BackgroundSettings bg;
    bg.distance = 9.0;  // configs/oike2007/zoom_focus.yaml's background
    bg.width = 14.0;
    bg.height = 10.0;
    bg.texel = 0.008;
    bg.min_patch = 0.1;
    bg.max_patch = 0.8;
    bg.patches = 1500;
    bg.excluded_hue_deg = 50.0;
    bg.excluded_half_width_deg = 30.0;
    bg.seed = 5;
    scene->background = std::make_shared<const model::scene::Background>(bg);
  }
  scene->targets.push_back({model::scene::EllipsoidTarget(Eigen::Vector3d::Constant(r), model::scene::TargetPattern::kSolid,
                                                          Eigen::Vector3d(50, 0.9, 0.9), 0.6),
                            std::make_shared<model::scene::LinearTrajectory>(Eigen::Vector3d(0.002, -0.001, z), Eigen::Vector3d::Zero())});
  scene->ambient = 0.0;
  scene->illumination = 0.0;  // emission only: a uniformly bright disc (no shading)
  model::scene::RenderSettings settings;
  settings.defocus = defocus;
  const SceneRenderer renderer(scene, settings);
  model::scene::RenderCache cache;
  cv::Mat radiance;
  renderer.render_radiance(CameraOptics{K, lens, pitch}, [](double) { return Eigen::Isometry3d::Identity(); }, 1.0, 0.001,
                           cache, radiance);
  BallView v;
  cv::cvtColor(radiance, v.grey, cv::COLOR_RGB2GRAY);
  v.grey *= 255.0;
  v.centre = {319.5 + K.fx() * 0.002 / z, 239.5 - K.fy() * 0.001 / z};
  v.radius_px = K.fx() * r / std::sqrt(z * z - r * r);  // the sphere's projected outline
  v.blur_px = lens.circle_of_confusion(z) / pitch;
  return v;
}

TEST(EdgeSpread, RecoversTheRenderersThinLensBlurOfABall) {
  // The ball (48.6 px radius) at 2 m over the textured background, the lens focused at 8 m
  // (Oike et al. 6.3's defocused first frame): c / delta = D b |1/a - 1/z| / delta = 3.65 px;
  // focused at 3 m: 1.62 px; at 1.2 m: 3.25 px. The truth is ThinLens::circle_of_confusion.
  for (const auto& [z, a] : {std::pair{2.0, 8.0}, std::pair{2.0, 3.0}, std::pair{2.0, 1.2}}) {
    const BallView v = render_ball(z, a, true, true);
    const EdgeSpread e = measure_edge_spread(v.grey, v.centre, v.radius_px);
    EXPECT_NEAR(e.blur_diameter_px, v.blur_px, 0.1 * v.blur_px + 0.3) << "z = " << z << ", a = " << a;
    EXPECT_NEAR(e.rim_radius_px, v.radius_px, 0.3) << "z = " << z << ", a = " << a;
  }
  // In focus: no blur beyond the sharp rim's var_0 (0.3 px of slack).
  const BallView sharp = render_ball(2.0, 2.0, true, true);
  EXPECT_LT(measure_edge_spread(sharp.grey, sharp.centre, sharp.radius_px).blur_diameter_px, 0.6);
}

TEST(BlobIntensityMoments, VarianceDifferenceRecoversTheRenderersBlurDisc) {
  // Method 1 on a black background: the same ball with and without the lens blur; the
  // renderer's kernel adds its unit box (1/12 px^2).
  for (const double a : {8.0, 3.0}) {
    const BallView blurred = render_ball(2.0, a, true, false);
    const BallView sharp = render_ball(2.0, a, false, false);
    const double window = blurred.radius_px + 2.0 * blurred.blur_px + 6.0;
    const double d = blur_diameter_from_variances(blob_intensity_moments(blurred.grey, blurred.centre, window).variance,
                                                  blob_intensity_moments(sharp.grey, sharp.centre, window).variance,
                                                  kRendererKernelVariancePx2);
    EXPECT_NEAR(d, blurred.blur_px, 0.1 * blurred.blur_px + 0.3) << "a = " << a;
  }
}

}  // namespace
}  // namespace saccade::estimation
