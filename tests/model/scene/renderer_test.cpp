// Tests of the scene renderer against closed forms: the defocus blur disc of a point source
// (thin-lens circle of confusion), the motion-blur streak of a moving point, the pursuing
// camera of Oike et al. Fig. 1 (target sharp, background blurred), and the background cache.
#include "model/scene/renderer.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "model/optics/camera_head.hpp"

namespace saccade::model::scene {
namespace {

// Intensity-weighted moments of a single-channel image (any depth).
struct Moments {
  double total = 0, u = 0, v = 0, var_u = 0, var_v = 0;
  [[nodiscard]] double radial() const { return var_u + var_v; }
};

Moments moments(const cv::Mat& image) {
  cv::Mat f;
  image.convertTo(f, CV_64F);
  Moments m;
  for (int r = 0; r < f.rows; ++r) {
    for (int c = 0; c < f.cols; ++c) {
      const double w = f.at<double>(r, c);
      m.total += w;
      m.u += w * c;
      m.v += w * r;
    }
  }
  m.u /= m.total;
  m.v /= m.total;
  for (int r = 0; r < f.rows; ++r) {
    for (int c = 0; c < f.cols; ++c) {
      const double w = f.at<double>(r, c);
      m.var_u += w * (c - m.u) * (c - m.u);
      m.var_v += w * (r - m.v) * (r - m.v);
    }
  }
  m.var_u /= m.total;
  m.var_v /= m.total;
  return m;
}

CameraOptics zhao_camera(int number) {
  const optics::CameraHead head = optics::zhao2011_camera_head();
  return CameraOptics{head.camera(number).intrinsics, head.camera(number).lens, optics::kZhao2011PixelPitch};
}

PoseAtTime still_pose() {
  return [](double) { return Eigen::Isometry3d::Identity(); };
}

// A white emissive sphere of projected radius rho_px at p (point source).
std::shared_ptr<Scene> point_scene(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double radius, double emission) {
  auto scene = std::make_shared<Scene>();
  scene->targets.push_back(SceneTarget{EllipsoidTarget(Eigen::Vector3d::Constant(radius), TargetPattern::kSolid,
                                                       Eigen::Vector3d(0, 0, 1), emission),
                                       std::make_shared<LinearTrajectory>(p, v)});
  return scene;
}

SensorSettings quiet_sensor(int size, SensorOutput output) {
  SensorSettings s;
  s.width = s.height = size;
  s.output = output;
  s.noise = false;
  return s;
}

TEST(SceneRenderer, PointSourceBlurDiscMatchesTheCircleOfConfusion) {
  // Camera 4 of the Zhao head (f = 12 mm, F = 6, a = 870 mm, fx = 1200 px, delta = 10 um),
  // at three depths inside its focus distance, where c(z)/delta = D b |1/a - 1/z| / delta
  // is 9.37, 6.94 and 5.32 px.
  //
  // Independent measurement: the radial second moment of the recorded image about its
  // centroid. For a uniform disc of diameter d, <r^2> = (1/(pi R^2)) int_0^R r^2 2 pi r dr =
  // R^2/2 = d^2/8. Variances add under convolution, so the image of the source (a disc of
  // projected radius rho, <r^2> = rho^2/2) blurred by the disc and integrated over a pixel
  // (a unit box, <r^2> = 2 * 1/12) has <r^2> = d^2/8 + rho^2/2 + 1/6; hence
  // d = sqrt(8 (<r^2> - rho^2/2 - 1/6)).
  const CameraOptics cam = zhao_camera(4);
  const double fx = cam.intrinsics.fx();
  const SensorSettings sensor = quiet_sensor(512, SensorOutput::kBayerRggb);
  for (const double z : {0.20, 0.25, 0.30}) {
    const double d_model = cam.lens.circle_of_confusion(z) / cam.pixel_pitch;
    const double rho = 0.3;  // projected source radius [px]
    // Emission chosen so the disc's plateau is about 0.8 of white (no clipping): the flux
    // pi rho^2 E spreads over pi d^2 / 4.
    const double emission = 0.8 * (d_model * d_model / 4.0) / (rho * rho);
    // The source images at the centre of pixel (258, 253): the renderer integrates the
    // target over each pixel before it defocuses it (docs/renderer.md), so a source smaller
    // than a pixel keeps its sub-pixel position only when it sits on a pixel centre.
    const double x = 2.5 * z / fx, y = -2.5 * z / fx;
    const SceneRenderer renderer(point_scene(Eigen::Vector3d(x, y, z), Eigen::Vector3d::Zero(), rho * z / fx, emission));
    RenderCache cache;
    cv::Mat image;
    renderer.render(cam, sensor, still_pose(), 1.0, 0.002, 7, cache, image);
    double peak = 0;
    cv::minMaxLoc(image, nullptr, &peak);
    ASSERT_LT(peak, 255.0) << "the source saturates at z = " << z;
    const Moments m = moments(image);
    const double d_measured = std::sqrt(8.0 * (m.radial() - rho * rho / 2.0 - 1.0 / 6.0));
    EXPECT_NEAR(d_measured, d_model, 0.10 * d_model) << "z = " << z;
    // The disc is centred on the projection of the source: (255.5 + fx x/z, 255.5 + fx y/z).
    EXPECT_NEAR(m.u, 258.0, 0.05);
    EXPECT_NEAR(m.v, 253.0, 0.05);
  }
  // In focus (z = a) a source inside one pixel stays in that pixel: <r^2> = 0 (< 0.05).
  const SceneRenderer focused(point_scene(Eigen::Vector3d(0.5 * 0.87 / fx, 0.5 * 0.87 / fx, 0.87), Eigen::Vector3d::Zero(),
                                          0.3 * 0.87 / fx, 3.0));
  RenderCache cache;
  cv::Mat radiance;
  focused.render_radiance(cam, still_pose(), 1.0, 0.002, cache, radiance);
  cv::Mat grey;
  cv::extractChannel(radiance, grey, 1);
  EXPECT_LT(moments(grey).radial(), 0.05);
}

TEST(SceneRenderer, MovingPointLeavesAStreakOfTheImageDisplacement) {
  // Camera 4 at its focus distance (no defocus). A point moving at v_x = 4.35 m/s during a
  // 2 ms exposure moves fx v e / z = 1200 * 4.35 * 0.002 / 0.87 = 12.0 px in the image.
  // A uniform streak of length L has variance L^2/12 along it; with the pixel box (1/12) and
  // the source disc (rho^2/4 per axis): L = sqrt(12 (var_u - 1/12 - rho^2/4)). The point
  // moves along the centre row 256 (y = 0.5 z / fx) and is at column 256 at mid-exposure, so
  // across the motion it stays inside one row of pixels.
  const CameraOptics cam = zhao_camera(4);
  const double fx = cam.intrinsics.fx(), z = 0.87, v = 4.35, e = 0.002, t_end = 0.5, rho = 0.3;
  RenderSettings settings;
  settings.max_subsamples = 64;  // sub-exposure spacing well below a pixel
  const double x_mid = 0.5 * z / fx;
  const Eigen::Vector3d start(x_mid - v * (t_end - 0.5 * e), 0.5 * z / fx, z);
  const SceneRenderer renderer(point_scene(start, Eigen::Vector3d(v, 0, 0), rho * z / fx, 40.0), settings);
  RenderCache cache;
  cv::Mat radiance, grey;
  renderer.render_radiance(cam, still_pose(), t_end, e, cache, radiance);
  cv::extractChannel(radiance, grey, 1);
  const Moments m = moments(grey);
  const double L = std::sqrt(12.0 * (m.var_u - 1.0 / 12.0 - rho * rho / 4.0));
  EXPECT_NEAR(L, fx * v * e / z, 0.05 * 12.0);
  EXPECT_NEAR(m.u, 256.0, 0.1);
  EXPECT_NEAR(m.v, 256.0, 0.05);
  EXPECT_LT(m.var_v, 0.05);
  // Without motion blur the same exposure is a spot again.
  settings.motion_blur = false;
  const SceneRenderer sharp(point_scene(start, Eigen::Vector3d(v, 0, 0), rho * z / fx, 40.0), settings);
  sharp.render_radiance(cam, still_pose(), t_end, e, cache, radiance);
  cv::extractChannel(radiance, grey, 1);
  EXPECT_LT(moments(grey).var_u, 0.05);
}

// Mean squared Sobel x gradient of the green channel inside `mask`.
double gradient_energy(const cv::Mat& radiance, const cv::Mat& mask) {
  cv::Mat grey, gx;
  cv::extractChannel(radiance, grey, 1);
  cv::Sobel(grey, gx, CV_32F, 1, 0);
  return cv::mean(gx.mul(gx), mask)[0];
}

TEST(SceneRenderer, PursuingCameraKeepsTheTargetSharpAndBlursTheBackground) {
  // Oike et al. Fig. 1: a camera that pans with the target sees it still and the background
  // moving. Camera 2 (f = 6 mm, fx = 600 px, a = 0.4 m); a 20 mm checker-patterned sphere (squares of 7.5 px) at
  // 0.4 m moving at 4 m/s along x: 600 * 4 * 0.002 / 0.4 = 12 px of motion per 2 ms exposure.
  // The pursuing camera pans at psi(t) = atan(x(t)/z), which keeps the target on the optical
  // axis and sweeps the background (1.5 m) by about the same 12 px.
  // Sharpness along the motion is the energy of the x gradient (edges parallel to the motion
  // are not blurred by it). A box blur of L px spreads an edge's x gradient over L px,
  // dividing its squared sum by about L / 2 (Sobel already spreads it over ~2 px): about 1/6
  // for L = 12, so "blurred" is asserted as < 0.4 of the sharp energy, "sharp" as > 0.8.
  const CameraOptics cam = zhao_camera(2);
  const double z = 0.4, v = 4.0, e = 0.002, t_end = 0.2;
  auto make_scene = [&](double speed) {
    auto scene = std::make_shared<Scene>();
    BackgroundSettings bg;
    bg.distance = 1.5;
    scene->background = std::make_shared<Background>(bg);
    scene->targets.push_back(SceneTarget{EllipsoidTarget(Eigen::Vector3d(0.02, 0.02, 0.02), TargetPattern::kChecker),
                                         std::make_shared<LinearTrajectory>(
                                             Eigen::Vector3d(-speed * (t_end - 0.5 * e), 0.0, z), Eigen::Vector3d(speed, 0, 0))});
    return std::shared_ptr<const Scene>(scene);
  };
  const PoseAtTime pursuit = [&](double t) {
    const double x = v * (t - (t_end - 0.5 * e));
    return Eigen::Isometry3d(Eigen::AngleAxisd(std::atan2(x, z), Eigen::Vector3d::UnitY()));
  };
  cv::Mat still_ref, still_cam, pursuing;
  RenderCache c1, c2, c3;
  SceneRenderer(make_scene(0.0)).render_radiance(cam, still_pose(), t_end, e, c1, still_ref);
  SceneRenderer(make_scene(v)).render_radiance(cam, still_pose(), t_end, e, c2, still_cam);
  SceneRenderer(make_scene(v)).render_radiance(cam, pursuit, t_end, e, c3, pursuing);

  // Target: inner disc of radius 0.6 * (600 * 0.02 / 0.4 = 30 px) around the image centre.
  cv::Mat target_mask = cv::Mat::zeros(512, 512, CV_8U), background_mask = cv::Mat::zeros(512, 512, CV_8U);
  cv::circle(target_mask, cv::Point(256, 256), 18, cv::Scalar(255), cv::FILLED);
  background_mask(cv::Rect(20, 20, 180, 180)).setTo(255);
  const double target_sharp = gradient_energy(still_ref, target_mask);
  const double bg_sharp = gradient_energy(still_ref, background_mask);
  ASSERT_GT(target_sharp, 0.0);
  ASSERT_GT(bg_sharp, 0.0);
  EXPECT_GT(gradient_energy(pursuing, target_mask), 0.8 * target_sharp);
  EXPECT_LT(gradient_energy(pursuing, background_mask), 0.4 * bg_sharp);
  EXPECT_LT(gradient_energy(still_cam, target_mask), 0.4 * target_sharp);
  EXPECT_NEAR(gradient_energy(still_cam, background_mask), bg_sharp, 1e-6 * bg_sharp);
}

TEST(SceneRenderer, BackgroundCacheHitsOnARepeatedPoseAndChangesNothing) {
  const CameraOptics cam = zhao_camera(2);
  auto scene = std::make_shared<Scene>();
  scene->background = std::make_shared<Background>(BackgroundSettings{});
  scene->targets.push_back(SceneTarget{EllipsoidTarget::zhao2011_flower(),
                                       std::make_shared<CircleTrajectory>(Eigen::Vector3d(0, 0, 0.35), 0.03, 5.0)});
  const SceneRenderer renderer(scene);
  const SensorSettings sensor;  // noise on: the seed fixes it
  RenderCache cache, fresh;
  cv::Mat first, second, uncached;
  renderer.render(cam, sensor, still_pose(), 0.1, 0.002, 11, cache, first);
  EXPECT_EQ(cache.background_misses(), 1);
  EXPECT_EQ(cache.background_hits(), 0);
  renderer.render(cam, sensor, still_pose(), 0.1, 0.002, 11, cache, second);
  EXPECT_EQ(cache.background_hits(), 1);
  EXPECT_EQ(cv::norm(first, second, cv::NORM_INF), 0.0);
  // A cache that has never seen the pose gives the same image bit for bit.
  renderer.render(cam, sensor, still_pose(), 0.1, 0.002, 11, fresh, uncached);
  EXPECT_EQ(cv::norm(first, uncached, cv::NORM_INF), 0.0);
  // A moving camera (pan at 1 rad/s) is a new pose pair: a miss, and a different image.
  const PoseAtTime panning = [](double t) { return Eigen::Isometry3d(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY())); };
  cv::Mat moving;
  renderer.render(cam, sensor, panning, 0.1, 0.002, 11, cache, moving);
  EXPECT_EQ(cache.background_misses(), 2);
  EXPECT_GT(cv::norm(first, moving, cv::NORM_INF), 0.0);
  // Going back to the still pose hits the entry kept from the first frame.
  renderer.render(cam, sensor, still_pose(), 0.1, 0.002, 11, cache, second);
  EXPECT_EQ(cache.background_hits(), 2);
  EXPECT_EQ(cv::norm(first, second, cv::NORM_INF), 0.0);
}

TEST(SceneRenderer, FastBackgroundMotionBlurAgreesWithSubExposureAveraging) {
  // Panning at 2 rad/s for 2 ms moves camera 2's image by 600 * 0.004 = 2.4 px, nearly
  // uniformly (the corners move up to 0.6 px more): the line-kernel path (tolerance 1 px)
  // and averaging 5 sub-exposure warps (tolerance 0) must differ by less than a quarter of
  // what the motion blur changes (the mean absolute difference from the still image at
  // mid-exposure).
  const CameraOptics cam = zhao_camera(2);
  auto scene = std::make_shared<Scene>();
  scene->background = std::make_shared<Background>(BackgroundSettings{});
  const PoseAtTime panning = [](double t) { return Eigen::Isometry3d(Eigen::AngleAxisd(2.0 * t, Eigen::Vector3d::UnitY())); };
  RenderSettings fast, averaged;
  averaged.background_flow_tolerance_px = 0.0;
  RenderCache c1, c2, c3;
  cv::Mat a, b, still;
  SceneRenderer(scene, fast).render_radiance(cam, panning, 0.1, 0.002, c1, a);
  SceneRenderer(scene, averaged).render_radiance(cam, panning, 0.1, 0.002, c2, b);
  SceneRenderer(scene, averaged).render_radiance(cam, [&](double) { return panning(0.099); }, 0.1, 0.002, c3, still);
  const double mean = cv::mean(b)[1];
  const cv::Rect inner(8, 8, 496, 496);  // the border handling of the two paths differs
  const double diff = cv::mean(cv::abs(a(inner) - b(inner)))[1];
  const double motion = cv::mean(cv::abs(still(inner) - b(inner)))[1];
  EXPECT_GT(motion, 1e-3 * mean);
  EXPECT_LT(diff, 0.25 * motion) << "fast path " << diff << ", motion blur itself " << motion;
}

TEST(SceneRenderer, FrameIsTheSameForAnyThreadCount) {
  // render.threads splits a frame's rows (fast background, exposure) over a worker pool: the
  // frames of 1, 2 and 5 threads are equal bit for bit, both modes, Bayer and BGR, noise on,
  // panning (a new background every frame) with the flower in view.
  const CameraOptics cam = zhao_camera(2);
  auto scene = std::make_shared<Scene>();
  scene->background = std::make_shared<Background>(BackgroundSettings{});
  scene->targets.push_back(SceneTarget{EllipsoidTarget::zhao2011_flower(),
                                       std::make_shared<CircleTrajectory>(Eigen::Vector3d(0, 0, 0.35), 0.03, 5.0)});
  const PoseAtTime panning = [](double t) { return Eigen::Isometry3d(Eigen::AngleAxisd(2.0 * t, Eigen::Vector3d::UnitY())); };
  for (const RenderQuality quality : {RenderQuality::kFast, RenderQuality::kReference}) {
    for (const SensorOutput output : {SensorOutput::kBayerRggb, SensorOutput::kBgr}) {
      SensorSettings sensor;
      sensor.output = output;
      cv::Mat one;
      for (const int threads : {1, 2, 5}) {
        RenderSettings settings;
        settings.quality = quality;
        settings.threads = threads;
        RenderCache cache;
        cv::Mat image;
        SceneRenderer(scene, settings).render(cam, sensor, panning, 0.1, 0.002, 7, cache, image);
        if (threads == 1) {
          one = image;
          EXPECT_GT(cv::norm(image, cv::NORM_INF), 100.0);
        } else {
          EXPECT_EQ(cv::norm(one, image, cv::NORM_INF), 0.0) << "threads " << threads;
        }
      }
    }
  }
  RenderSettings none;
  none.threads = 0;
  EXPECT_THROW(SceneRenderer(scene, none), std::invalid_argument);
}

TEST(SceneRenderer, DiscKernelHasTheDiscsSecondMoment) {
  // The kernel is the disc integrated over each pixel: <r^2> = d^2/8 + 1/6, sum 1.
  const cv::Mat k = SceneRenderer::disc_kernel(9.0);
  EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-6);
  const Moments m = moments(k);
  EXPECT_NEAR(m.radial(), 81.0 / 8.0 + 1.0 / 6.0, 0.05 * 81.0 / 8.0);
  EXPECT_EQ(SceneRenderer::disc_kernel(0.7).total(), 1u);
}

TEST(SceneRenderer, RejectsBadSettings) {
  RenderSettings s;
  s.max_subsamples = 0;
  EXPECT_THROW(SceneRenderer(std::make_shared<Scene>(), s), std::invalid_argument);
  EXPECT_THROW(SceneRenderer(nullptr), std::invalid_argument);
  const SceneRenderer renderer(std::make_shared<Scene>());
  RenderCache cache;
  cv::Mat image;
  EXPECT_THROW(renderer.render(zhao_camera(1), quiet_sensor(256, SensorOutput::kBgr), still_pose(), 0.0, 0.002, 1, cache, image),
               std::invalid_argument);
}

}  // namespace
}  // namespace saccade::model::scene
