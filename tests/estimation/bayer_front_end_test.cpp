// The fused front end (eq. 8-12 on raw Bayer frames): hand-made frames with hand-computed
// answers (uniform colours, a red band on the left border, Bayer layouts), rejection of
// background colours, bad input, and agreement with OpenCV's full-resolution chain
// (cv::cvtColor demosaic + eq. (8) per pixel + cv::moments) on a synthetic noisy frame.
#include "estimation/bayer_front_end.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace saccade::estimation {
namespace {

using Rgb = cv::Vec3b;  // (R, G, B) here, not OpenCV's BGR

// Mosaics an RGB image: pixel (x, y) keeps the channel the layout puts there.
cv::Mat mosaic(const cv::Mat& rgb, BayerPattern pattern) {
  // Colour (0 R, 1 G, 2 B) of the sites (0,0), (1,0), (0,1), (1,1).
  int c[4] = {0, 1, 1, 2};
  switch (pattern) {
    case BayerPattern::kRGGB: c[0] = 0; c[1] = 1; c[2] = 1; c[3] = 2; break;
    case BayerPattern::kBGGR: c[0] = 2; c[1] = 1; c[2] = 1; c[3] = 0; break;
    case BayerPattern::kGRBG: c[0] = 1; c[1] = 0; c[2] = 2; c[3] = 1; break;
    case BayerPattern::kGBRG: c[0] = 1; c[1] = 2; c[2] = 0; c[3] = 1; break;
  }
  cv::Mat out(rgb.rows, rgb.cols, CV_8UC1);
  for (int y = 0; y < rgb.rows; ++y) {
    for (int x = 0; x < rgb.cols; ++x) {
      out.at<std::uint8_t>(y, x) = rgb.at<Rgb>(y, x)[c[(y % 2) * 2 + x % 2]];
    }
  }
  return out;
}

cv::Mat uniform(int w, int h, Rgb colour) { return cv::Mat(h, w, CV_8UC3, cv::Scalar(colour[0], colour[1], colour[2])); }

const Rgb kRed{200, 30, 40};
const Rgb kGreen{40, 160, 60};

TEST(BayerFrontEnd, UniformRedFrameIsAllSelected) {
  const BayerHueFrontEnd fe(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, 16, 16);
  ImageMoments m;
  ASSERT_EQ(fe.process(mosaic(uniform(16, 16, kRed), BayerPattern::kRGGB), m), FrontEndStatus::kOk);
  EXPECT_EQ(m.m0, 256);
  EXPECT_EQ(m.mx, 16 * 120);  // 16 rows x (0 + 1 + ... + 15)
  EXPECT_EQ(m.my, 16 * 120);
  EXPECT_EQ(m.n_b, 60);       // 4 x 16 - 4 corners
  EXPECT_DOUBLE_EQ(m.centroid().x(), 7.5);
}

TEST(BayerFrontEnd, RedOnBothSidesOfHueZeroIsSelected) {
  const BayerHueFrontEnd fe(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, 8, 8);
  ImageMoments above;
  ImageMoments below;
  // Standard hue 3.5 deg and 354.7 deg.
  ASSERT_EQ(fe.process(mosaic(uniform(8, 8, Rgb{200, 40, 30}), BayerPattern::kRGGB), above),
            FrontEndStatus::kOk);
  ASSERT_EQ(fe.process(mosaic(uniform(8, 8, Rgb{200, 30, 45}), BayerPattern::kRGGB), below),
            FrontEndStatus::kOk);
  EXPECT_EQ(above.m0, 64);
  EXPECT_EQ(below.m0, 64);
}

TEST(BayerFrontEnd, GreenBlueYellowBackgroundIsRejected) {
  cv::Mat rgb(32, 32, CV_8UC3);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      const int band = ((x / 5) + (y / 7)) % 3;
      rgb.at<Rgb>(y, x) = band == 0 ? kGreen : (band == 1 ? Rgb{40, 70, 170} : Rgb{210, 205, 40});
    }
  }
  const BayerHueFrontEnd fe(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, 32, 32);
  const cv::Mat b = fe.binary_image(mosaic(rgb, BayerPattern::kRGGB));
  // No pixel is selected where its 3 x 3 neighbourhood has one colour (the demosaic returns
  // that colour). At the hard band edges the demosaic mixes samples of two colours, and a few of
  // those mixtures (yellow R over blue B: orange) do pass eq. (8); the exhaustive evaluation
  // selects the same ones.
  int inside_bands = 0;
  for (int y = 1; y < 31; ++y) {
    for (int x = 1; x < 31; ++x) {
      bool one_colour = true;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          one_colour = one_colour && rgb.at<Rgb>(y + dy, x + dx) == rgb.at<Rgb>(y, x);
        }
      }
      if (one_colour) {
        ++inside_bands;
        EXPECT_EQ(b.at<std::uint8_t>(y, x), 0) << x << ", " << y;
      }
    }
  }
  EXPECT_GT(inside_bands, 300);
  const BayerHueFrontEnd exhaustive(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, 32, 32,
                                    ScreenMode::kExhaustive);
  EXPECT_EQ(cv::countNonZero(b != exhaustive.binary_image(mosaic(rgb, BayerPattern::kRGGB))), 0);
  EXPECT_LT(cv::countNonZero(b), 20);
}

TEST(BayerFrontEnd, RedBandOnLeftBorder) {
  // Red in columns 0..5, green elsewhere, RGGB. By hand (bilinear demosaic): column 5 gives
  // (120, 30, 40) in even rows and (120, 63, 40) in odd rows, both selected (Zhao hue 53.3 and
  // 77.25); column 6 gives (40, 128, 50) and (40, 160, 50), rejected. So B = 1 on X = 0..5.
  cv::Mat rgb = uniform(16, 16, kGreen);
  rgb(cv::Rect(0, 0, 6, 16)).setTo(cv::Scalar(kRed[0], kRed[1], kRed[2]));
  const BayerHueFrontEnd fe(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, 16, 16);
  const cv::Mat bayer = mosaic(rgb, BayerPattern::kRGGB);
  ImageMoments m;
  ASSERT_EQ(fe.process(bayer, m), FrontEndStatus::kOk);
  EXPECT_EQ(m.m0, 96);
  EXPECT_EQ(m.mx, 16 * 15);   // 16 rows x (0 + ... + 5)
  EXPECT_EQ(m.my, 6 * 120);   // 6 columns x (0 + ... + 15)
  EXPECT_EQ(m.n_b, 16 + 2 * 5);  // column X = 0, plus X = 1..5 on rows Y = 0 and Y = 15
  EXPECT_DOUBLE_EQ(m.centroid().x(), 2.5);
  EXPECT_DOUBLE_EQ(m.centroid().y(), 7.5);
  const cv::Mat b = fe.binary_image(bayer);
  EXPECT_EQ(cv::countNonZero(b.colRange(0, 6)), 96);
  EXPECT_EQ(cv::countNonZero(b.colRange(6, 16)), 0);
}

TEST(BayerFrontEnd, PatternIsAParameter) {
  const cv::Mat rgb = uniform(8, 8, kRed);
  for (const BayerPattern p : {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG,
                               BayerPattern::kGBRG}) {
    const BayerHueFrontEnd fe(zhao2011_red_flower_thresholds(), p, 8, 8);
    ImageMoments m;
    ASSERT_EQ(fe.process(mosaic(rgb, p), m), FrontEndStatus::kOk);
    EXPECT_EQ(m.m0, 64) << static_cast<int>(p);
  }
  // Declaring RGGB for a BGGR sensor swaps R and B: the red becomes blue and is rejected.
  const BayerHueFrontEnd wrong(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, 8, 8);
  ImageMoments m;
  ASSERT_EQ(wrong.process(mosaic(rgb, BayerPattern::kBGGR), m), FrontEndStatus::kOk);
  EXPECT_EQ(m.m0, 0);
}

TEST(BayerFrontEnd, BadInput) {
  const BayerHueFrontEnd fe(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB);
  ImageMoments m;
  m.m0 = 7;
  EXPECT_EQ(fe.process(cv::Mat::zeros(512, 512, CV_8UC3), m), FrontEndStatus::kWrongType);
  EXPECT_EQ(fe.process(cv::Mat(), m), FrontEndStatus::kWrongType);
  EXPECT_EQ(fe.process(cv::Mat::zeros(256, 512, CV_8UC1), m), FrontEndStatus::kWrongSize);
  EXPECT_EQ(m.m0, 7);  // untouched
  EXPECT_THROW(fe.binary_image(cv::Mat::zeros(4, 4, CV_8UC1)), std::invalid_argument);
  const auto message = [](int w, int h) {
    try {
      BayerHueFrontEnd(zhao2011_red_flower_thresholds(), BayerPattern::kRGGB, w, h);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(511, 512).find("width"), std::string::npos);
  EXPECT_NE(message(512, 2).find("height"), std::string::npos);
  HueThresholds t = zhao2011_red_flower_thresholds();
  t.saturation_min = 2.0;
  EXPECT_THROW(BayerHueFrontEnd(t, BayerPattern::kRGGB), std::invalid_argument);
}

// A noisy red disc on a striped green / blue / yellow / grey background, RGGB, 512 x 512;
// blur_sigma > 0 blurs the scene as a lens would before it is sampled (hard edges otherwise).
cv::Mat synthetic_frame(double cx, double cy, double radius, double blur_sigma,
                        std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 3.0);
  const Rgb background[4] = {kGreen, Rgb{40, 70, 170}, Rgb{210, 205, 40}, Rgb{120, 120, 120}};
  cv::Mat scene(512, 512, CV_32FC3);
  for (int y = 0; y < 512; ++y) {
    for (int x = 0; x < 512; ++x) {
      const double r = std::hypot(x - cx, y - cy);
      const double a = std::clamp(radius + 0.5 - r, 0.0, 1.0);  // antialiased edge
      const Rgb bg = background[((x + 2 * y) / 23) % 4];
      for (int c = 0; c < 3; ++c) {
        scene.at<cv::Vec3f>(y, x)[c] = static_cast<float>(a * kRed[c] + (1.0 - a) * bg[c]);
      }
    }
  }
  if (blur_sigma > 0.0) {
    cv::GaussianBlur(scene, scene, cv::Size(0, 0), blur_sigma);
  }
  cv::Mat rgb(512, 512, CV_8UC3);
  for (int y = 0; y < 512; ++y) {
    for (int x = 0; x < 512; ++x) {
      for (int c = 0; c < 3; ++c) {
        const double v = scene.at<cv::Vec3f>(y, x)[c] + noise(rng);
        rgb.at<Rgb>(y, x)[c] = cv::saturate_cast<std::uint8_t>(std::lround(v));
      }
    }
  }
  return mosaic(rgb, BayerPattern::kRGGB);
}

// OpenCV's demosaic (RGGB is OpenCV's "BayerBG") and eq. (8) per pixel: the reference B.
cv::Mat opencv_reference_mask(const cv::Mat& bayer, const HueThresholds& t) {
  cv::Mat bgr;
  cv::cvtColor(bayer, bgr, cv::COLOR_BayerBG2BGR);
  cv::Mat mask = cv::Mat::zeros(bayer.rows, bayer.cols, CV_8UC1);
  for (int y = 0; y < bayer.rows; ++y) {
    for (int x = 0; x < bayer.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      mask.at<std::uint8_t>(y, x) = is_target_rgb(p[2], p[1], p[0], t) ? 1 : 0;
    }
  }
  return mask;
}

int interior_differences(const cv::Mat& a, const cv::Mat& b) {
  const cv::Rect interior(1, 1, a.cols - 2, a.rows - 2);
  cv::Mat diff;
  cv::compare(a(interior), b(interior), diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}

TEST(BayerFrontEnd, AgreesWithOpenCvFullResolutionReference) {
  const HueThresholds t = zhao2011_red_flower_thresholds();
  const cv::Mat bayer = synthetic_frame(203.37, 311.81, 14.0, 1.0, 20110501u);
  const cv::Mat mask = opencv_reference_mask(bayer, t);
  const cv::Moments ref = cv::moments(mask, true);
  ASSERT_GT(ref.m00, 500.0);  // the disc (area ~616 px) was found by the reference
  for (const ScreenMode mode : {ScreenMode::kScreened, ScreenMode::kExhaustive}) {
    const BayerHueFrontEnd fe(t, BayerPattern::kRGGB, 512, 512, mode);
    ImageMoments m;
    ASSERT_EQ(fe.process(bayer, m), FrontEndStatus::kOk);
    EXPECT_LT(std::abs(m.centroid().x() - ref.m10 / ref.m00), 0.1);
    EXPECT_LT(std::abs(m.centroid().y() - ref.m01 / ref.m00), 0.1);
    // Away from the frame border the demosaic is OpenCV's, so B agrees pixel by pixel.
    EXPECT_EQ(interior_differences(fe.binary_image(bayer), mask), 0);
  }
}

TEST(BayerFrontEnd, ExhaustiveModeMatchesOpenCvOnHardEdges) {
  // Unblurred stripes: the demosaic fringes at yellow / blue edges pass eq. (8) (orange).
  const HueThresholds t = zhao2011_red_flower_thresholds();
  const cv::Mat bayer = synthetic_frame(203.37, 311.81, 14.0, 0.0, 7u);
  const cv::Mat mask = opencv_reference_mask(bayer, t);
  const BayerHueFrontEnd exhaustive(t, BayerPattern::kRGGB, 512, 512, ScreenMode::kExhaustive);
  const cv::Mat all = exhaustive.binary_image(bayer);
  EXPECT_EQ(interior_differences(all, mask), 0);
  // The fringes are there (outside the disc), and the screened mode keeps every one of them:
  // its screen only discards pixels eq. (8) rejects.
  cv::Mat disc = cv::Mat::zeros(512, 512, CV_8UC1);
  cv::circle(disc, cv::Point(203, 312), 16, cv::Scalar(1), cv::FILLED);
  EXPECT_GT(cv::countNonZero(all) - cv::countNonZero(all & disc), 50);
  const BayerHueFrontEnd screened(t, BayerPattern::kRGGB, 512, 512, ScreenMode::kScreened);
  EXPECT_EQ(interior_differences(screened.binary_image(bayer), all), 0);
  EXPECT_EQ(cv::countNonZero(screened.binary_image(bayer) != all), 0);
}

// Random colour fields: blocks of random colours (every hue, saturation and value), some
// pixels replaced by random bytes (hard, noisy edges everywhere), for several threshold sets
// and all four layouts; the screened front end's B equals the exhaustive one's pixel by pixel.
TEST(BayerFrontEnd, ScreenedEqualsExhaustiveOnRandomFrames) {
  const std::vector<HueThresholds> thresholds{
      zhao2011_red_flower_thresholds(), HueThresholds{120.0, 20.0, 0.25, 40.0, 0.0},
      HueThresholds{60.0, 10.0, 0.5, 100.0, 0.0}, HueThresholds{300.0, 45.0, 0.1, 10.0, 0.0},
      HueThresholds{200.0, 180.0, 0.0, 0.0, 0.0}};
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> percent(0, 99);
  int selected_total = 0;
  for (const BayerPattern pattern : {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG, BayerPattern::kGBRG}) {
    cv::Mat rgb(128, 160, CV_8UC3);
    for (int by = 0; by < rgb.rows; by += 4) {
      for (int bx = 0; bx < rgb.cols; bx += 4) {
        rgb(cv::Rect(bx, by, 4, 4)).setTo(cv::Scalar(byte(rng), byte(rng), byte(rng)));
      }
    }
    cv::Mat bayer = mosaic(rgb, pattern);
    for (int y = 0; y < bayer.rows; ++y) {
      for (int x = 0; x < bayer.cols; ++x) {
        if (percent(rng) < 10) {
          bayer.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(byte(rng));
        }
      }
    }
    for (const HueThresholds& t : thresholds) {
      const BayerHueFrontEnd exhaustive(t, pattern, bayer.cols, bayer.rows, ScreenMode::kExhaustive);
      const BayerHueFrontEnd screened(t, pattern, bayer.cols, bayer.rows, ScreenMode::kScreened);
      const cv::Mat a = exhaustive.binary_image(bayer);
      EXPECT_EQ(cv::countNonZero(screened.binary_image(bayer) != a), 0)
          << "pattern " << static_cast<int>(pattern) << " hue " << t.hue_center_deg;
      ImageMoments ma, mb;
      ASSERT_EQ(exhaustive.process(bayer, ma), FrontEndStatus::kOk);
      ASSERT_EQ(screened.process(bayer, mb), FrontEndStatus::kOk);
      EXPECT_EQ(ma, mb);
      selected_total += cv::countNonZero(a);
    }
  }
  EXPECT_GT(selected_total, 1000);  // the frames do contain selected pixels
}

}  // namespace
}  // namespace saccade::estimation
