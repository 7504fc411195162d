// Fast mode's float ray cast of a target row (target_row_cast) against the ray-sphere
// intersection and Lambertian shade written out here in double, ray by ray.
#include "model/scene/target_row_cast.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace saccade::model::scene {
namespace {

TEST(TargetRowCast, RaysHitAndShadeLikeTheDoubleSphereIntersection) {
  if (!target_row_cast_available()) GTEST_SKIP() << "no AVX2 and FMA on this CPU";
  // A white sphere of radius 0.1 m at (0.02, -0.01, 1) m, the camera at the origin looking
  // along +z, fx = fy = 200 px, principal point (20, 20): the sphere spans about 41 px.
  const double radius = 0.1;
  const Eigen::Vector3d p(0.02, -0.01, 1.0), light = Eigen::Vector3d(-0.3, -0.5, -1.0).normalized();
  const EllipsoidTarget sphere(Eigen::Vector3d::Constant(radius), TargetPattern::kSolid, {0.0, 0.0, 1.0});
  Eigen::Matrix3d K_inv;
  K_inv << 1.0 / 200, 0, -20.0 / 200, 0, 1.0 / 200, -20.0 / 200, 0, 0, 1;
  const TargetInstant q{K_inv / radius, -p / radius, Eigen::Vector3d::Constant(1.0 / radius), light,
                        Eigen::Vector2d(24.0, 18.0), 30.0 * 30.0, 1.0, 0.35, 0.0};
  constexpr int kWidth = 45, kSs = 3;
  const float weight = 1.0f / (kSs * kSs);
  int pixels_hit = 0, mismatched = 0;
  double worst_shade = 0.0;
  for (int row = 0; row < 41; ++row) {
    std::vector<float> layer(3 * kWidth, 0.0f), alpha(kWidth, 0.0f);
    target_row_cast(sphere, q, row, 0, kWidth, kSs, weight, layer.data(), alpha.data());
    for (int col = 0; col < kWidth; ++col) {
      int hits = 0;
      double shade_sum = 0.0;
      const double du_c = col - 24.0, dv_r = row - 18.0;
      if (du_c * du_c + dv_r * dv_r <= 900.0) {
        for (int i = 0; i < kSs; ++i) {
          for (int j = 0; j < kSs; ++j) {
            // The ray through (col + du, row + dv) meets |x - p| = radius at x = t d.
            const Eigen::Vector3d d((col + (j + 0.5) / kSs - 0.5 - 20.0) / 200.0, (row + (i + 0.5) / kSs - 0.5 - 20.0) / 200.0, 1.0);
            const double b = d.dot(p), disc = b * b - d.squaredNorm() * (p.squaredNorm() - radius * radius);
            if (disc < 0.0) continue;
            const double t = (b - std::sqrt(disc)) / d.squaredNorm();
            const Eigen::Vector3d n = (t * d - p).normalized();
            ++hits;
            shade_sum += 0.35 + 0.65 * std::max(0.0, n.dot(light));
          }
        }
      }
      pixels_hit += hits > 0;
      if (std::abs(alpha[static_cast<size_t>(col)] - weight * static_cast<float>(hits)) > 1e-6f) {
        ++mismatched;  // a ray grazing the silhouette, decided differently in float
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        worst_shade = std::max(worst_shade, std::abs(layer[static_cast<size_t>(3 * col + k)] - weight * shade_sum));
      }
    }
  }
  EXPECT_GT(pixels_hit, 1000);  // pi 20.5^2 = 1320 px
  EXPECT_LE(mismatched, 2);
  EXPECT_LT(worst_shade, 1e-5);
}

TEST(TargetRowCast, FlowerAlbedoInFloatIsTheDoubleAlbedo) {
  if (!target_row_cast_available()) GTEST_SKIP() << "no AVX2 and FMA on this CPU";
  // Points on the unit sphere, uniform (seeded), plus the poles (azimuth atan2(0, 0) = 0) and
  // the azimuth's seam (z = -0 and +0 at x < 0); the hue crosses 360 deg, so both of its
  // sectors are met.
  const EllipsoidTarget flower = EllipsoidTarget::zhao2011_flower();
  std::mt19937 rng(17);
  std::normal_distribution<float> gauss;
  std::vector<Eigen::Vector3f> points{{0, 1, 0}, {0, -1, 0}, {-1, 0, 0}, {-0.6f, 0.8f, 0}, {1, 0, 0}};
  while (points.size() < 4000) {
    const Eigen::Vector3f p(gauss(rng), gauss(rng), gauss(rng));
    if (p.norm() > 1e-3f) points.push_back(p.normalized());
  }
  double worst = 0.0;
  int above_360 = 0, below_360 = 0;
  for (size_t i = 0; i < points.size(); i += 8) {
    float x[8], y[8], z[8], rgb[3][8];
    for (size_t l = 0; l < 8; ++l) {
      const Eigen::Vector3f& p = points[std::min(i + l, points.size() - 1)];
      x[l] = p.x(), y[l] = p.y(), z[l] = p.z();
    }
    internal::flower_albedo8(x, y, z, rgb[0], rgb[1], rgb[2]);
    for (size_t l = 0; l < 8; ++l) {
      const Eigen::Vector3f expected = flower.albedo(Eigen::Vector3d(x[l], y[l], z[l]));
      for (int k = 0; k < 3; ++k) worst = std::max(worst, static_cast<double>(std::abs(rgb[k][l] - expected[k])));
      // The hue's sector: red above green means a hue below 360 deg (sector 5: B > G).
      (expected[2] > expected[1] ? below_360 : above_360)++;
    }
  }
  EXPECT_LT(worst, 2e-6);  // float rounding of the petal, hue and HSV conversion
  EXPECT_GT(above_360, 100);
  EXPECT_GT(below_360, 100);
}

}  // namespace
}  // namespace saccade::model::scene
