// diagnose_kmeans_colours on a hand-made frame: a face and hair of known colours on a uniform
// background, a tracker state with known centres. The region means are the painted colours'
// YUV, the distances the hand-computed colour distances, the saturated samples counted.
#include "systems/oike2007/kmeans_colour_diagnosis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "estimation/kmeans/yuv.hpp"

namespace saccade::systems::oike2007 {
namespace {

Eigen::Vector3d yuv(int b, int g, int r) {
  const auto v = estimation::kmeans::bgr_to_yuv(static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(g),
                                                static_cast<std::uint8_t>(r));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

estimation::kmeans::Feature feature(const Eigen::Vector3d& c, double x, double y) {
  estimation::kmeans::Feature f;
  f << c, x, y;
  return f;
}

TEST(KMeansColourDiagnosis, RegionMeansDistancesAndSaturatedSamples) {
  // Head centre (50, 60), half-widths a = 20, b = 30 px. Above dv = -0.55 hair, below it face.
  const Eigen::Vector2d c(50.0, 60.0);
  const double a = 20.0, b = 30.0;
  cv::Mat frame(120, 100, CV_8UC3, cv::Scalar(30, 200, 60));
  for (int v = 0; v < frame.rows; ++v) {
    for (int u = 0; u < frame.cols; ++u) {
      const double du = (u - c.x()) / a, dv = (v - c.y()) / b;
      if (du * du + dv * dv > 1.0) continue;
      frame.at<cv::Vec3b>(v, u) = dv > -0.55 ? cv::Vec3b(150, 170, 200) : cv::Vec3b(20, 30, 40);
    }
  }
  const Eigen::Vector3d face = yuv(150, 170, 200), hair = yuv(20, 30, 40), wall = yuv(30, 200, 60);
  estimation::kmeans::KMeansTrackerState s;
  s.n_target = 2;
  s.target[0] = feature(face + Eigen::Vector3d(3.0, 4.0, 0.0), 50.0, 70.0);  // 5 levels off the face
  s.target[1] = feature(hair, 50.0, 35.0);
  s.m_non_target = 3;
  s.non_target[0] = feature(wall, 90.0, 60.0);
  s.non_target[1] = feature(Eigen::Vector3d(252.0, 128.0, 128.0), 10.0, 60.0);  // a clipped window
  s.non_target[2] = feature(wall, 50.0, 5.0);
  s.m_interior = 1;
  s.interior[0] = feature(face + Eigen::Vector3d(0.0, 0.0, 2.0), 40.0, 70.0);  // 2 levels off the face
  s.target_pixels = 1234;
  const KMeansColourRecord r = diagnose_kmeans_colours(frame, s, c, a, b, Eigen::Vector3d::Ones());
  EXPECT_GT(r.face_pixels, 500);
  EXPECT_GT(r.hair_pixels, 20);
  EXPECT_NEAR((r.face_yuv - face).norm(), 0.0, 1e-3);
  EXPECT_NEAR((r.hair_yuv - hair).norm(), 0.0, 1e-3);
  EXPECT_NEAR(r.face_to_target, 5.0, 1e-3);
  EXPECT_NEAR(r.face_to_interior, 2.0, 1e-3);
  // The nearest contour sample is the clipped window's (79.1 levels), not the wall's (105.3).
  EXPECT_NEAR(r.face_to_contour, std::min((face - wall).norm(), (face - Eigen::Vector3d(252.0, 128.0, 128.0)).norm()), 1e-3);
  EXPECT_LT((face - Eigen::Vector3d(252.0, 128.0, 128.0)).norm(), (face - wall).norm());
  EXPECT_NEAR(r.hair_to_target, 0.0, 1e-3);
  EXPECT_EQ(r.saturated_samples, 1);
  EXPECT_EQ(r.contour_samples, 3);
  EXPECT_EQ(r.interior_centres, 1);
  EXPECT_EQ(r.target_pixels, 1234);
  EXPECT_NEAR(r.head_area_px, std::numbers::pi * a * b, 1e-9);
  ASSERT_EQ(r.n_target, 2);
  EXPECT_NEAR(r.target_position[0].x(), 0.0, 1e-12);   // (50 - 50) / 20
  EXPECT_NEAR(r.target_position[0].y(), 1.0 / 3.0, 1e-12);  // (70 - 60) / 30
  EXPECT_NEAR(r.target_position[1].y(), -25.0 / 30.0, 1e-12);
}

}  // namespace
}  // namespace saccade::systems::oike2007
