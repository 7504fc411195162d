// Tests of the fast renderer's background (plane_line_integral) against closed forms: a still
// pixel samples the texture bilinearly, a moving pixel records the line integral of a smooth
// texture along its segment (analytic integral of a sinusoid), and the plane is black outside
// its extent (a segment half outside sees half the radiance).
#include "model/scene/plane_line_integral.hpp"
#include "model/scene/plane_row.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <utility>
#include <vector>

namespace saccade::model::scene {
namespace {

// Rays (u, v, 1) for pixel (u, v): fx = fy = 1, principal point 0.
optics::CameraIntrinsics unit_camera(int width, int height) { return optics::CameraIntrinsics(1, 1, 0, 0, width, height); }

// Texture point (a u + b, a v + d) for pixel (u, v).
Eigen::Matrix3d affine_map(double a, double b, double d) {
  Eigen::Matrix3d M;
  M << a, 0, b, 0, a, d, 0, 0, 1;
  return M;
}

cv::Vec3f bilinear(const cv::Mat& t, double x, double y) {
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const double fx = x - i, fy = y - j;
  cv::Vec3f out;
  for (int k = 0; k < 3; ++k) {
    out[k] = static_cast<float>((1 - fy) * ((1 - fx) * t.at<cv::Vec3f>(j, i)[k] + fx * t.at<cv::Vec3f>(j, i + 1)[k]) +
                                fy * ((1 - fx) * t.at<cv::Vec3f>(j + 1, i)[k] + fx * t.at<cv::Vec3f>(j + 1, i + 1)[k]));
  }
  return out;
}

TEST(PlaneLineIntegral, StillPixelSamplesTheTextureBilinearly) {
  cv::Mat texture(9, 11, CV_32FC3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int j = 0; j < texture.rows; ++j) {
    for (int i = 0; i < texture.cols; ++i) texture.at<cv::Vec3f>(j, i) = cv::Vec3f(unit(rng), unit(rng), unit(rng));
  }
  const PrefilteredPlaneTexture prefix(texture, 0.0);
  const PixelRays rays(unit_camera(6, 5));
  const Eigen::Matrix3d M = affine_map(1.37, 1.2, 0.9);
  cv::Mat radiance;
  integrate_plane(prefix, M, M, rays, 2.0f, radiance);
  for (int v = 0; v < 5; ++v) {
    for (int u = 0; u < 6; ++u) {
      const cv::Vec3f expected = bilinear(texture, 1.37 * u + 1.2, 1.37 * v + 0.9);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(radiance.at<cv::Vec3f>(v, u)[k], 2.0f * expected[k], 2e-5) << u << "," << v;
    }
  }
}

TEST(PlaneLineIntegral, MovingPixelRecordsTheLineIntegralOfASmoothTexture) {
  // T(u, v) = 0.5 + 0.4 sin(alpha u + beta v), slow enough that bilinear and box reconstructions
  // differ from T by < 1e-3. The mean along (u0, v0) + s (du, dv), s in [0, 1], is
  // 0.5 + 0.4 (cos(phi0) - cos(phi1)) / (phi1 - phi0) with phi = alpha u + beta v.
  const double alpha = 0.05, beta = 0.03;
  cv::Mat texture(200, 300, CV_32FC3);
  for (int j = 0; j < texture.rows; ++j) {
    for (int i = 0; i < texture.cols; ++i) {
      const float t = static_cast<float>(0.5 + 0.4 * std::sin(alpha * i + beta * j));
      texture.at<cv::Vec3f>(j, i) = cv::Vec3f(t, t, t);
    }
  }
  const PrefilteredPlaneTexture prefix(texture, 0.0);
  const PixelRays rays(unit_camera(3, 3));
  // Pixel (u, v) -> (2u + 100, 2v + 80) at the start, shifted by (du, dv) at the end: a pan with
  // a tilt across several rows, and a pure tilt.
  for (const auto& [du, dv] : {std::pair{24.0, 3.5}, std::pair{0.0, 12.0}, std::pair{-30.0, -0.4}}) {
    cv::Mat radiance;
    integrate_plane(prefix, affine_map(2.0, 100.0, 80.0), affine_map(2.0, 100.0 + du, 80.0 + dv), rays, 1.0f, radiance);
    for (int v = 0; v < 3; ++v) {
      for (int u = 0; u < 3; ++u) {
        const double phi0 = alpha * (2 * u + 100) + beta * (2 * v + 80);
        const double phi1 = phi0 + alpha * du + beta * dv;
        const double expected = 0.5 + 0.4 * (std::cos(phi0) - std::cos(phi1)) / (phi1 - phi0);
        EXPECT_NEAR(radiance.at<cv::Vec3f>(v, u)[0], expected, 2e-3) << du << "," << dv;
      }
    }
  }
}

TEST(PlaneLineIntegral, PlaneIsBlackOutsideItsExtent) {
  // A uniform texture of 0.8; texel i covers [i - 1/2, i + 1/2], so the texture spans
  // u in [-0.5, 9.5]. A segment from u = -4.5 to 3.5 lies half outside: mean 0.4.
  const cv::Mat texture(10, 10, CV_32FC3, cv::Scalar::all(0.8));
  const PrefilteredPlaneTexture prefix(texture, 0.0);
  const PixelRays rays(unit_camera(1, 1));
  cv::Mat radiance;
  integrate_plane(prefix, affine_map(1.0, -4.5, 5.0), affine_map(1.0, 3.5, 5.0), rays, 1.0f, radiance);
  EXPECT_NEAR(radiance.at<cv::Vec3f>(0, 0)[1], 0.4, 1e-6);
  // Far outside, and a ray that misses the plane (w <= 0): black.
  integrate_plane(prefix, affine_map(1.0, 500.0, 5.0), affine_map(1.0, 500.0, 5.0), rays, 1.0f, radiance);
  EXPECT_EQ(radiance.at<cv::Vec3f>(0, 0)[1], 0.0f);
  Eigen::Matrix3d behind = affine_map(1.0, 3.0, 5.0);
  behind.row(2).setZero();
  integrate_plane(prefix, behind, behind, rays, 1.0f, radiance);
  EXPECT_EQ(radiance.at<cv::Vec3f>(0, 0)[1], 0.0f);
}

TEST(PlaneLineIntegral, PixelRaysOfADistortedCameraAreItsUndistortedPoints) {
  const optics::CameraIntrinsics K(300, 310, 20, 15, 40, 30, optics::Distortion{-0.2, 0.05, 0.001, -0.002, 0.0});
  const PixelRays rays(K);
  ASSERT_FALSE(rays.affine());
  EXPECT_TRUE(rays.made_from(K));
  EXPECT_FALSE(rays.made_from(optics::CameraIntrinsics(300, 310, 20, 15, 40, 30)));
  // Projecting the ray (x, y, 1) of pixel (7, 22) gives the pixel back.
  const cv::Vec2f xy = rays.xy().at<cv::Vec2f>(22, 7);
  const auto uv = K.project(Eigen::Vector3d(xy[0], xy[1], 1.0));
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 7.0, 1e-4);
  EXPECT_NEAR(uv->y(), 22.0, 1e-4);
}


TEST(PlaneLineIntegral, MosaicImageIsEachPixelsChannelOfTheColourImage) {
  // The Bayer path (AVX2 where the CPU has it) against the colour path, on a panning
  // perspective map over a random texture with segments within and across texture rows.
  cv::Mat texture(120, 160, CV_32FC3);
  cv::randu(texture, 0.0, 1.0);
  const PrefilteredPlaneTexture prefix(texture, 2.5);
  const PixelRays rays(optics::CameraIntrinsics(60, 60, 20.5, 15.5, 43, 31));  // odd width: a padded row
  Eigen::Matrix3d A;
  A << 50, 0, 80, 0, 50, 60, 0, 0, 1;  // ray (x, y, 1) -> texture point (50 x + 80, 50 y + 60)
  const Eigen::Matrix3d start = A * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d end = A * Eigen::AngleAxisd(-0.08, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()).toRotationMatrix();
  cv::Mat colour, mosaic;
  integrate_plane(prefix, start, end, rays, 0.8f, colour);
  integrate_plane(prefix, start, end, rays, 0.8f, mosaic, SensorOutput::kBayerGbrg);
  ASSERT_EQ(mosaic.type(), CV_32FC1);
  double worst = 0.0;
  for (int v = 0; v < 31; ++v) {
    for (int u = 0; u < 43; ++u) {
      const float expected = colour.at<cv::Vec3f>(v, u)[bayer_channel(SensorOutput::kBayerGbrg, v, u)];
      worst = std::max(worst, static_cast<double>(std::abs(mosaic.at<float>(v, u) - expected)));
    }
  }
  EXPECT_LT(worst, 1e-4);  // float rounding of the homography and prefix sums
  EXPECT_GT(cv::norm(colour, cv::NORM_INF), 0.1);
}


TEST(PlaneLineIntegral, VectorAndPortablePathsAgree) {
  // The AVX2 rows (where the CPU has them) against the portable loops, colour and mosaic, on a
  // pan with a tilt so that some segments cross texture rows.
  cv::Mat texture(150, 170, CV_32FC3);
  cv::randu(texture, 0.0, 1.0);
  const PrefilteredPlaneTexture prefix(texture, 1.7);
  const PixelRays rays(optics::CameraIntrinsics(70, 70, 25.5, 20.5, 51, 41));
  Eigen::Matrix3d A;
  A << 60, 0, 85, 0, 60, 75, 0, 0, 1;
  const Eigen::Matrix3d start = A * Eigen::AngleAxisd(-0.04, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d end = A * Eigen::AngleAxisd(0.07, Eigen::Vector3d(0.8, 1.0, 0.0).normalized()).toRotationMatrix();
  for (const auto mosaic : {std::optional<SensorOutput>(), std::optional<SensorOutput>(SensorOutput::kBayerRggb)}) {
    cv::Mat vector, avx2, portable;
    integrate_plane(prefix, start, end, rays, 0.9f, vector, mosaic);
    internal::set_plane_avx512(false);
    integrate_plane(prefix, start, end, rays, 0.9f, avx2, mosaic);
    internal::set_plane_avx512(true);
    internal::set_plane_simd(false);
    integrate_plane(prefix, start, end, rays, 0.9f, portable, mosaic);
    internal::set_plane_simd(true);
    EXPECT_LT(cv::norm(vector, portable, cv::NORM_INF), 1e-4);
    EXPECT_LT(cv::norm(avx2, portable, cv::NORM_INF), 1e-4);
    EXPECT_GT(cv::norm(portable, cv::NORM_INF), 0.1);
  }
}

TEST(PlaneLineIntegral, SixteenLaneMosaicRowAgreesWithTheEightLaneRow) {
  // The AVX-512 row (one-channel rows, where the CPU has it) against the AVX2 row on a still
  // camera (one-piece segments), a pan (one-piece), a fast tilt (every segment crosses texture
  // rows: the pieces path) and a rolled camera, still and panning (blocks whose pixels read two
  // texture rows: the windows' straddling case), at a width of whole 16-pixel blocks and one
  // with a tail of 3.
  if (!internal::plane_row_avx512_available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  cv::Mat texture(150, 170, CV_32FC3);
  cv::randu(texture, 0.0, 1.0);
  const PrefilteredPlaneTexture prefix(texture, 1.7);
  Eigen::Matrix3d A;
  A << 60, 0, 85, 0, 60, 75, 0, 0, 1;
  const Eigen::Matrix3d still = A;
  const Eigen::Matrix3d pan = A * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d tilt = A * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d roll = A * Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d roll_pan = roll * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const std::vector<std::pair<Eigen::Matrix3d, Eigen::Matrix3d>> exposures{
      {still, still}, {still, pan}, {still, tilt}, {roll, roll}, {roll, roll_pan}};
  for (const int width : {48, 51}) {
    const PixelRays rays(optics::CameraIntrinsics(70, 70, 0.5 * (width - 1), 20.5, width, 41));
    for (const auto& [start, end] : exposures) {
      cv::Mat sixteen, eight;
      integrate_plane(prefix, start, end, rays, 0.9f, sixteen, SensorOutput::kBayerGrbg);
      internal::set_plane_avx512(false);
      integrate_plane(prefix, start, end, rays, 0.9f, eight, SensorOutput::kBayerGrbg);
      internal::set_plane_avx512(true);
      EXPECT_LT(cv::norm(sixteen, eight, cv::NORM_INF), 1e-4) << "width " << width;  // float rounding
      EXPECT_GT(cv::norm(eight, cv::NORM_INF), 0.1);
    }
  }
}

TEST(PlaneLineIntegral, RowsSplitOverThreadsGiveTheSameImage) {
  // render.threads: the rows cut into parts on a worker pool give the image of one thread, bit
  // for bit, on both paths (AVX2 and portable), colour and mosaic, pinhole and distorted rays,
  // an image width of whole 8-pixel blocks (written in place) and one with a tail.
  cv::Mat texture(150, 170, CV_32FC3);
  cv::randu(texture, 0.0, 1.0);
  const PrefilteredPlaneTexture prefix(texture, 1.7);
  Eigen::Matrix3d A;
  A << 60, 0, 85, 0, 60, 75, 0, 0, 1;
  const Eigen::Matrix3d start = A * Eigen::AngleAxisd(-0.04, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d end = A * Eigen::AngleAxisd(0.07, Eigen::Vector3d(0.8, 1.0, 0.0).normalized()).toRotationMatrix();
  const optics::CameraIntrinsics distorted(70, 70, 23.5, 20.5, 48, 41, {-0.2, 0.05, 0.001, -0.002, 0.0});
  for (const optics::CameraIntrinsics& K : {optics::CameraIntrinsics(70, 70, 25.5, 20.5, 51, 41),
                                            optics::CameraIntrinsics(70, 70, 23.5, 20.5, 48, 41), distorted}) {
    const PixelRays rays(K);
    for (const int level : {2, 1, 0}) {  // AVX-512 where the CPU has it, AVX2, portable
      const bool simd = level > 0;
      internal::set_plane_simd(simd);
      internal::set_plane_avx512(level == 2);
      for (const auto mosaic : {std::optional<SensorOutput>(), std::optional<SensorOutput>(SensorOutput::kBayerGbrg)}) {
        cv::Mat one, split;
        integrate_plane(prefix, start, end, rays, 0.9f, one, mosaic, 1);
        integrate_plane(prefix, start, end, rays, 0.9f, split, mosaic, 3);
        EXPECT_EQ(cv::norm(one, split, cv::NORM_INF), 0.0) << "level " << level << " width " << K.width();
        EXPECT_GT(cv::norm(one, cv::NORM_INF), 0.1);
      }
    }
    internal::set_plane_simd(true);
    internal::set_plane_avx512(true);
  }
}

}  // namespace
}  // namespace saccade::model::scene
