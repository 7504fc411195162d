// Tests of the sensor model: noise-free DN against the documented formula
// DN = round(255 clip(radiance * white_level/255 * exposure/reference, 0, 1)^(1/gamma)),
// the Bayer channel layout, BGR order, and the shot + read noise level.
#include "model/scene/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace saccade::model::scene {
namespace {

cv::Mat flat(int rows, int cols, float r, float g, float b) { return cv::Mat(rows, cols, CV_32FC3, cv::Scalar(r, g, b)); }

TEST(Sensor, NoiseFreeDnFollowsTheFormula) {
  SensorSettings s;
  s.width = 8;
  s.height = 6;
  s.noise = false;
  s.output = SensorOutput::kBgr;
  cv::Mat out;
  // Radiance 0.5 at the reference exposure: 0.5 * 220 = 110 DN.
  expose(s, flat(6, 8, 0.5f, 0.5f, 0.5f), 0.002, 1, out);
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.at<cv::Vec3b>(3, 4), cv::Vec3b(110, 110, 110));
  // Half the exposure: 55 DN.
  expose(s, flat(6, 8, 0.5f, 0.5f, 0.5f), 0.001, 1, out);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0)[0], 55);
  // Radiance 2 saturates at 255; negative radiance clips to 0.
  expose(s, flat(6, 8, 2.0f, -1.0f, 0.3f), 0.002, 1, out);
  // BGR order from RGB radiance: B = 0.3 * 220 = 66, G = 0, R = 255.
  EXPECT_EQ(out.at<cv::Vec3b>(5, 7), cv::Vec3b(66, 0, 255));
  // Gamma 2.2: 255 (110/255)^(1/2.2) = 255 * 0.682376 = 174.006 -> 174.
  s.gamma = 2.2;
  expose(s, flat(6, 8, 0.5f, 0.5f, 0.5f), 0.002, 1, out);
  EXPECT_EQ(out.at<cv::Vec3b>(2, 2)[1], 174);
}

TEST(Sensor, BayerRggbLayout) {
  SensorSettings s;
  s.width = 4;
  s.height = 4;
  s.noise = false;
  cv::Mat out;
  // R 0.1 -> 22 DN, G 0.5 -> 110 DN, B 0.9 -> 198 DN.
  expose(s, flat(4, 4, 0.1f, 0.5f, 0.9f), 0.002, 1, out);
  ASSERT_EQ(out.type(), CV_8UC1);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const int expected = (r % 2 == 0 && c % 2 == 0) ? 22 : (r % 2 == 1 && c % 2 == 1) ? 198 : 110;
      EXPECT_EQ(out.at<std::uint8_t>(r, c), expected) << r << "," << c;
    }
  }
  // BGGR swaps R and B.
  s.output = SensorOutput::kBayerBggr;
  expose(s, flat(4, 4, 0.1f, 0.5f, 0.9f), 0.002, 1, out);
  EXPECT_EQ(out.at<std::uint8_t>(0, 0), 198);
  EXPECT_EQ(out.at<std::uint8_t>(1, 1), 22);
  EXPECT_EQ(sensor_output_from_string("bayer_rggb"), SensorOutput::kBayerRggb);
  EXPECT_THROW((void)sensor_output_from_string("rggb"), std::invalid_argument);
}

TEST(Sensor, NoiseIsDeterministicAndHasTheShotPlusReadLevel) {
  SensorSettings s;
  s.width = 256;
  s.height = 256;
  cv::Mat a, b, c;
  const cv::Mat rad = flat(256, 256, 0.5f, 0.5f, 0.5f);
  expose(s, rad, 0.002, 42, a);
  expose(s, rad, 0.002, 42, b);
  expose(s, rad, 0.002, 43, c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  // e = 0.5 * 220/255 * 10000 = 4313.7 electrons; sigma_e = sqrt(4313.7 + 12^2) = 66.77;
  // sigma_DN = 66.77 * 255 / 10000 = 1.7025; with rounding sqrt(1.7025^2 + 1/12) = 1.7268.
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_NEAR(mean[0], 110.0, 0.05);
  EXPECT_NEAR(stddev[0], 1.7268, 0.03 * 1.7268);
}

TEST(Sensor, ExposingARegionEqualsExposingTheWholeImage) {
  // render() exposes the background and then only the rectangle the targets touched; the
  // noise of a pixel depends only on (seed, pixel, channel), so the result is the same.
  for (const SensorOutput output : {SensorOutput::kBayerRggb, SensorOutput::kBgr}) {
    SensorSettings s;
    s.width = 64;
    s.height = 48;
    s.output = output;
    s.gamma = output == SensorOutput::kBgr ? 2.2 : 1.0;
    cv::Mat a(48, 64, CV_32FC3), b = flat(48, 64, 0.2f, 0.3f, 0.4f);
    cv::randu(a, 0.0, 1.0);
    const cv::Rect roi(13, 7, 21, 30);
    cv::Mat whole, parts;
    expose(s, a, 0.002, 99, whole);
    a(roi).copyTo(b(roi));
    expose(s, b, 0.002, 99, parts);
    EXPECT_GT(cv::norm(whole, parts, cv::NORM_INF), 0.0);  // outside the region they differ
    expose_region(s, a, roi, 0.002, 99, parts);
    EXPECT_EQ(cv::norm(whole(roi), parts(roi), cv::NORM_INF), 0.0);
  }
}


// The noise as sensor.hpp documents it, written out here value by value in scalar code: the
// deviate of value i is Phi^-1((j + 1/2) / 65536), j the 16-bit field i % 4 of
// splitmix64(splitmix64(seed) ^ (i / 4) * 0xd1b54a32d192ed03). The quantile is found by bisection
// (the sensor uses Newton's method), so this checks the vectorised hashing, table lookups and
// arithmetic of whichever path this CPU runs.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

float normal_quantile(int j) {
  const double p = (j + 0.5) / 65536.0;
  double lo = -6.0, hi = 6.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return static_cast<float>(0.5 * (lo + hi));
}

// The normalised noisy value v = clamp((e + sqrt(e + read^2) deviate) / full well, 0, 1) of
// value index i, radiance `value`, exposure and seed (seed != 0), as sensor.hpp documents it.
float documented_value(const SensorSettings& s, double exposure, std::uint64_t seed, std::uint64_t i, float value) {
  const std::uint64_t bits = mix(mix(seed) ^ ((i / 4) * 0xd1b54a32d192ed03ULL));
  const float deviate = normal_quantile(static_cast<int>((bits >> (16 * (i % 4))) & 0xffff));
  const float white_e = static_cast<float>(s.white_level_dn / 255.0 * s.full_well_electrons * exposure / s.reference_exposure);
  const float read2 = static_cast<float>(s.read_noise_electrons * s.read_noise_electrons);
  const float v_per_e = static_cast<float>(1.0 / s.full_well_electrons);
  const float e = std::max(0.0f, value) * white_e;
  return std::clamp((e + std::sqrt(e + read2) * deviate) * v_per_e, 0.0f, 1.0f);
}

TEST(Sensor, NoisyDnEqualsTheDocumentedFormulaValueByValue) {
  SensorSettings s;
  s.width = 37;  // odd: groups of four straddle rows
  s.height = 9;
  s.output = SensorOutput::kBayerGrbg;
  cv::Mat radiance(s.height, s.width, CV_32FC3);
  cv::randu(radiance, -0.1, 1.3);
  const std::uint64_t seed = 12345;
  for (const bool avx512 : {true, false}) {  // each vector path (AVX-512 where the CPU has it, AVX2)
    internal::set_sensor_avx512(avx512);
    cv::Mat out;
    expose(s, radiance, 0.0015, seed, out);
    internal::set_sensor_avx512(true);
    for (int r = 0; r < s.height; ++r) {
      for (int c = 0; c < s.width; ++c) {
        const std::uint64_t i = static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(s.width) + static_cast<std::uint64_t>(c);
        const float v = documented_value(s, 0.0015, seed, i, radiance.at<cv::Vec3f>(r, c)[bayer_channel(s.output, r, c)]);
        ASSERT_EQ(out.at<std::uint8_t>(r, c), static_cast<std::uint8_t>(255.0f * v + 0.5f)) << r << "," << c << " avx512 " << avx512;
      }
    }
  }
}

TEST(Sensor, NoisyGammaBgrDnEqualsTheDocumentedFormulaValueByValue) {
  // The colour sensor's path (RGB -> BGR reorder, gamma table looked up by the vector path):
  // value i = (row, column, channel in BGR order) of the whole image, its DN the gamma of the
  // noisy value quantised to 16 bits, lround(255 (round(65535 v) / 65535)^(1/gamma)).
  SensorSettings s;
  s.width = 37;  // 111 values a row: whole 8-value vectors and a tail
  s.height = 7;
  s.output = SensorOutput::kBgr;
  s.gamma = 2.2;
  cv::Mat radiance(s.height, s.width, CV_32FC3);
  cv::randu(radiance, -0.1, 1.3);
  const std::uint64_t seed = 777;
  for (const bool avx512 : {true, false}) {  // each vector path (AVX-512 where the CPU has it, AVX2)
    internal::set_sensor_avx512(avx512);
    cv::Mat out;
    expose(s, radiance, 0.0015, seed, out);
    internal::set_sensor_avx512(true);
    ASSERT_EQ(out.type(), CV_8UC3);
    for (int r = 0; r < s.height; ++r) {
      for (int c = 0; c < s.width; ++c) {
        for (int k = 0; k < 3; ++k) {  // k: B, G, R
          const std::uint64_t i = (static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(s.width) + static_cast<std::uint64_t>(c)) * 3 +
                                  static_cast<std::uint64_t>(k);
          const float v = documented_value(s, 0.0015, seed, i, radiance.at<cv::Vec3f>(r, c)[2 - k]);
          const int index = static_cast<int>(65535.0f * v + 0.5f);
          const auto dn = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(index / 65535.0, 1.0 / s.gamma)));
          ASSERT_EQ(out.at<cv::Vec3b>(r, c)[k], dn) << r << "," << c << "," << k << " avx512 " << avx512;
        }
      }
    }
  }
}

TEST(Sensor, MosaicRadianceExposesLikeTheRgbImageItWasTakenFrom) {
  // The fast renderer hands a Bayer sensor one channel a pixel (its filter's).
  SensorSettings s;
  s.width = 40;
  s.height = 30;
  s.output = SensorOutput::kBayerBggr;
  cv::Mat rgb(s.height, s.width, CV_32FC3), mosaic(s.height, s.width, CV_32FC1);
  cv::randu(rgb, 0.0, 1.0);
  for (int r = 0; r < s.height; ++r) {
    for (int c = 0; c < s.width; ++c) mosaic.at<float>(r, c) = rgb.at<cv::Vec3f>(r, c)[bayer_channel(s.output, r, c)];
  }
  cv::Mat a, b;
  expose(s, rgb, 0.002, 7, a);
  expose(s, mosaic, 0.002, 7, b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  s.output = SensorOutput::kBgr;  // a colour sensor needs all three channels
  EXPECT_ANY_THROW(expose(s, mosaic, 0.002, 7, b));
}

}  // namespace
}  // namespace saccade::model::scene
