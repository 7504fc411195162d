// The front end's pixel screen (bayer_pixel_screen.hpp) is conservative: its necessary
// condition holds for every 8-bit colour eq. (8) accepts (all 2^24 colours, several threshold
// sets), and its SIMD demosaic equals the scalar reference demosaic (BayerHueFrontEnd::
// demosaic_rgb) at every pixel of random frames, for all four Bayer layouts and both
// instruction sets. Together: the screened front end equals the exhaustive one on any frame.
#include "estimation/bayer_pixel_screen.hpp"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/bayer_front_end.hpp"

namespace saccade::estimation {
namespace {

std::vector<HueThresholds> threshold_sets() {
  return {
      zhao2011_red_flower_thresholds(),                   // red, window across hue 0
      HueThresholds{120.0, 20.0, 0.25, 40.0, 0.0},        // green, one sector boundary inside
      HueThresholds{60.0, 10.0, 0.5, 100.0, 0.0},         // yellow: max channel R or G (two groups)
      HueThresholds{300.0, 45.0, 0.1, 10.0, 0.0},         // magenta, wide: three sectors
      HueThresholds{200.0, 180.0, 0.0, 0.0, 0.0},         // everything saturated at all
      HueThresholds{240.0, 1.0, 0.9, 200.0, 0.0},         // narrow blue, high S and V
      HueThresholds{210.0, 130.0, 0.2, 30.0, 0.0},        // wide: R's converse on, G's hues in
  };
}

// The same pass over the cube checks the sufficient condition (SureGroup): it holds only for
// colours eq. (8) accepts, and its converse only for colours eq. (8) rejects.
TEST(BayerPixelScreen, PassesEveryColourEq8Accepts) {
  const std::array<int, 4> rggb{0, 1, 1, 2};
  for (const HueThresholds& t : threshold_sets()) {
    const HueDecisionTable table(t);
    const internal::ScreenSetup setup = internal::make_screen_setup(t, table, rggb);
    long accepted = 0;
    long missed = 0;
    long passed = 0;
    long sure = 0;
    long sure_wrong = 0;
    long rejected = 0;
    long reject_wrong = 0;
    for (int r = 0; r < 256; ++r) {
      for (int g = 0; g < 256; ++g) {
        for (int b = 0; b < 256; ++b) {
          const bool pass = internal::screen_passes(setup, r, g, b);
          const bool accept = table.accepts(r, g, b);
          const bool is_sure = internal::sure_accepts(setup, r, g, b);
          passed += pass ? 1 : 0;
          accepted += accept ? 1 : 0;
          missed += accept && !pass ? 1 : 0;
          sure += is_sure ? 1 : 0;
          sure_wrong += is_sure && !accept ? 1 : 0;
          const bool is_rejected = internal::sure_rejects(setup, r, g, b);
          rejected += is_rejected ? 1 : 0;
          reject_wrong += is_rejected && accept ? 1 : 0;
        }
      }
    }
    EXPECT_EQ(missed, 0) << "hue centre " << t.hue_center_deg;
    EXPECT_EQ(sure_wrong, 0) << "hue centre " << t.hue_center_deg;
    EXPECT_EQ(reject_wrong, 0) << "hue centre " << t.hue_center_deg;
    if (t.hue_center_deg == zhao2011_red_flower_thresholds().hue_center_deg) {
      // Zhao's sufficient condition (next test), counted by hand: R >= 77, m = min(G, B) <=
      // floor(R / 2), the other of G, B within floor((R - m) / 4) of m (so R is the largest).
      long expected = 0;
      for (int rr = 77; rr < 256; ++rr) {
        for (int m = 0; m <= rr / 2; ++m) {
          const int spread = (rr - m) / 4;  // the other channel is m + 0 .. m + spread
          expected += 2 * spread + 1;  // G = m or B = m (both: once)
        }
      }
      EXPECT_EQ(sure, expected);
    }
    EXPECT_GT(accepted, 0) << "hue centre " << t.hue_center_deg;
    if (t.hue_center_deg == zhao2011_red_flower_thresholds().hue_center_deg) {
      // Zhao's screen (R >= 77, R - G >= 17, R - B >= 18, see the next test) passes
      // sum over R = 77..255 of (R - 16) (R - 17) colours: 27 % of the cube, not all of it.
      long expected = 0;
      for (long r = 77; r <= 255; ++r) {
        expected += (r - 16) * (r - 17);
      }
      EXPECT_EQ(passed, expected);
    }
  }
}

TEST(BayerPixelScreen, ZhaoScreenIsTheHandDerivedCondition) {
  // Zhao's window in standard hue is (-15.1, 18.7) deg: sectors 5 and 0, R largest in both.
  // v_min = 77 (V > 76); d0 = d_min(77) = 24 (24 / 77 = 0.312 > 0.3, 23 / 77 = 0.299).
  // Sector 0 (rising, fb = 18.7 / 60): R - G >= (1 - 0.3117) 24 = 16.52 -> 17, R - B >= 24.
  // Sector 5 (falling, fa = 44.9 / 60): R - B >= 0.7483 * 24 = 17.96 -> 18, R - G >= 24.
  // Group R: k_G = min(17, 24) = 17, k_B = min(24, 18) = 18.
  const HueThresholds t = zhao2011_red_flower_thresholds();
  const internal::ScreenSetup s = internal::make_screen_setup(t, HueDecisionTable(t), {0, 1, 1, 2});
  ASSERT_EQ(s.group_count, 1);
  EXPECT_EQ(s.groups[0].channel, 0);
  EXPECT_EQ(s.groups[0].v_min, 77);
  EXPECT_EQ(s.groups[0].other[0], 1);
  EXPECT_EQ(s.groups[0].k[0], 17);
  EXPECT_EQ(s.groups[0].other[1], 2);
  EXPECT_EQ(s.groups[0].k[1], 18);
}

TEST(BayerPixelScreen, ZhaoSureAcceptIsTheHandDerivedCondition) {
  // Window (-15.1, 18.7) deg around R's primary hue 0: t = (G - B) / d in (-0.2517, 0.3117),
  // 2^-2 = 0.25 lies inside on both sides (2^-1 does not): shift_up = shift_down = 2. thetaS =
  // 0.3 < 1 - 2^-1: shift_s = 1 (m <= R / 2 gives S >= 0.5). No other channel's primary (120,
  // 240 deg) is in the window.
  const HueThresholds t = zhao2011_red_flower_thresholds();
  const internal::ScreenSetup s = internal::make_screen_setup(t, HueDecisionTable(t), {0, 1, 1, 2});
  ASSERT_TRUE(s.sure[0].enabled);
  EXPECT_EQ(s.sure[0].v_min, 77);
  EXPECT_EQ(s.sure[0].shift_s, 1);
  EXPECT_EQ(s.sure[0].shift_up, 2);
  EXPECT_EQ(s.sure[0].shift_down, 2);
  // Converse: 60 * 2^-1 = 30 deg is beyond 18.7 and -30 beyond -15.1; 2^-2 (15 deg) is not
  // beyond 18.7. So reject_up = reject_down = 1.
  EXPECT_EQ(s.sure[0].reject_up, 1);
  EXPECT_EQ(s.sure[0].reject_down, 1);
  EXPECT_TRUE(internal::sure_rejects(s, 200, 120, 30));   // G - B = 90 > floor(170 / 2)
  EXPECT_FALSE(internal::sure_rejects(s, 200, 100, 30));  // 70 <= 85: the table decides
  EXPECT_FALSE(s.sure[1].enabled);
  EXPECT_FALSE(s.sure[2].enabled);
  EXPECT_TRUE(internal::sure_accepts(s, 200, 30, 40));   // d = 170, |G - B| = 10 <= 42
  EXPECT_FALSE(internal::sure_accepts(s, 200, 80, 30));  // |G - B| = 50 > floor(170 / 4) = 42
  EXPECT_FALSE(internal::sure_accepts(s, 76, 10, 10));   // V
  EXPECT_FALSE(internal::sure_accepts(s, 100, 51, 51));  // m = 51 > 50
}

// Runs one kernel set over a frame and returns the survivors' colours (R, G, B per pixel; -1
// where the pixel did not survive).
std::vector<std::array<int, 3>> kernel_colours(const internal::ScreenKernels& k, const internal::ScreenSetup& setup,
                                               const cv::Mat& bayer) {
  struct Out {
    std::vector<std::array<int, 3>> colours;
    int width;
  } out{std::vector<std::array<int, 3>>(bayer.total(), std::array<int, 3>{-1, -1, -1}), bayer.cols};
  k.survivors(
      setup, bayer.ptr<std::uint8_t>(0), static_cast<std::ptrdiff_t>(bayer.step[0]), bayer.cols, bayer.rows,
      [](void* c, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        Out& o = *static_cast<Out*>(c);
        o.colours[static_cast<std::size_t>(y * o.width + x)] = {r, g, b};
      },
      &out);
  return out.colours;
}

TEST(BayerPixelScreen, KernelDemosaicIsExact) {
  // A screen that keeps every pixel whose largest channel is >= 1, on frames of random bytes
  // in [1, 255] (every 4-sample rounding case occurs many times): every pixel survives, with
  // the reference demosaic's colour. Width 100 is not a multiple of the lane count (tail lanes).
  internal::ScreenSetup keep_all;
  for (int c = 0; c < 3; ++c) {
    keep_all.groups[static_cast<std::size_t>(c)] = internal::ScreenGroup{c, 1, {(c + 1) % 3, (c + 2) % 3}, {0, 0}};
  }
  keep_all.group_count = 3;
  keep_all.group_mask = 7;
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(1, 255);
  std::vector<const internal::ScreenKernels*> kernels{&internal::sse2_screen_kernels(), &internal::screen_kernels()};
  for (const BayerPattern pattern : {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG, BayerPattern::kGBRG}) {
    for (const cv::Size size : {cv::Size(512, 64), cv::Size(100, 6)}) {
      cv::Mat bayer(size, CV_8UC1);
      for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x) {
          bayer.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(byte(rng));
        }
      }
      const BayerHueFrontEnd reference(zhao2011_red_flower_thresholds(), pattern, size.width, size.height);
      static const std::array<std::array<int, 4>, 4> kColours{{{0, 1, 1, 2}, {2, 1, 1, 0}, {1, 0, 2, 1}, {1, 2, 0, 1}}};
      keep_all.colour = kColours[static_cast<std::size_t>(pattern)];
      for (const internal::ScreenKernels* k : kernels) {
        const std::vector<std::array<int, 3>> got = kernel_colours(*k, keep_all, bayer);
        int wrong = 0;
        for (int y = 0; y < size.height; ++y) {
          for (int x = 0; x < size.width; ++x) {
            wrong += got[static_cast<std::size_t>(y * size.width + x)] != reference.demosaic_rgb(bayer, x, y) ? 1 : 0;
          }
        }
        EXPECT_EQ(wrong, 0) << k->isa << " pattern " << static_cast<int>(pattern) << " width " << size.width;
      }
    }
  }
}

}  // namespace
}  // namespace saccade::estimation

namespace saccade::estimation {
namespace {

// Both kernel sets (the SSE2 baseline and the one this CPU runs) give the exact path's M0, MX,
// MY and n_b (ScreenMode::kExhaustive: eq. (8) decided at every pixel) on frames made to reach
// every branch of the kernels: 4 x 4 blocks of random colours, half of them reddish (R largest:
// the sufficient condition, its converse and the table all decide some pixels), 10 % of the
// pixels replaced by random bytes, red borders (n_b on the selected-without-table path), for all
// layouts, all threshold sets and a width that is not a multiple of the lanes.
TEST(BayerPixelScreen, BothKernelSetsEqualTheExactPath) {
  static const std::array<std::array<int, 4>, 4> kColours{{{0, 1, 1, 2}, {2, 1, 1, 0}, {1, 0, 2, 1}, {1, 2, 0, 1}}};
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> percent(0, 99);
  std::vector<const internal::ScreenKernels*> kernels{&internal::sse2_screen_kernels(), &internal::screen_kernels()};
  long sure_pixels = 0;
  long rejected_pixels = 0;
  long selected = 0;
  for (const BayerPattern pattern : {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG, BayerPattern::kGBRG}) {
    for (const cv::Size size : {cv::Size(160, 96), cv::Size(100, 36)}) {
      // Colours in (R, G, B); mosaicked by the layout's site colours.
      cv::Mat rgb(size, CV_8UC3);
      for (int by = 0; by < size.height; by += 4) {
        for (int bx = 0; bx < size.width; bx += 4) {
          cv::Vec3b c(static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                      static_cast<std::uint8_t>(byte(rng)));
          if (percent(rng) < 50) {
            const int r = 60 + byte(rng) % 196;
            c = cv::Vec3b(static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(byte(rng) % (r + 1)),
                          static_cast<std::uint8_t>(byte(rng) % (r + 1)));
          }
          const bool border = bx == 0 || by == 0 || bx + 4 >= size.width || by + 4 >= size.height;
          if (border && percent(rng) < 70) {
            c = cv::Vec3b(200, 30, 40);
          }
          rgb(cv::Rect(bx, by, std::min(4, size.width - bx), std::min(4, size.height - by))).setTo(cv::Scalar(c[0], c[1], c[2]));
        }
      }
      const std::array<int, 4>& colour = kColours[static_cast<std::size_t>(pattern)];
      cv::Mat bayer(size, CV_8UC1);
      for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x) {
          bayer.at<std::uint8_t>(y, x) = percent(rng) < 10 ? static_cast<std::uint8_t>(byte(rng))
                                                           : rgb.at<cv::Vec3b>(y, x)[colour[static_cast<std::size_t>((y % 2) * 2 + x % 2)]];
        }
      }
      for (const HueThresholds& t : threshold_sets()) {
        const HueDecisionTable table(t);
        const internal::ScreenSetup setup = internal::make_screen_setup(t, table, colour);
        const BayerHueFrontEnd exact(t, pattern, size.width, size.height, ScreenMode::kExhaustive);
        ImageMoments expected;
        ASSERT_EQ(exact.process(bayer, expected), FrontEndStatus::kOk);
        selected += expected.m0;
        for (const internal::ScreenKernels* k : kernels) {
          const ImageMoments got = k->moments(setup, table, bayer.ptr<std::uint8_t>(0),
                                              static_cast<std::ptrdiff_t>(bayer.step[0]), size.width, size.height);
          EXPECT_EQ(got, expected) << k->isa << " pattern " << static_cast<int>(pattern) << " width " << size.width
                                   << " hue " << t.hue_center_deg;
        }
        for (int y = 0; y < size.height; ++y) {
          for (int x = 0; x < size.width; ++x) {
            const std::array<int, 3> c = exact.demosaic_rgb(bayer, x, y);
            sure_pixels += internal::sure_accepts(setup, c[0], c[1], c[2]) ? 1 : 0;
            rejected_pixels += internal::screen_passes(setup, c[0], c[1], c[2]) &&
                                       internal::sure_rejects(setup, c[0], c[1], c[2])
                                   ? 1
                                   : 0;
          }
        }
      }
    }
  }
  EXPECT_GT(selected, 1000);
  EXPECT_GT(sure_pixels, 1000);     // the selected-without-table path is taken
  EXPECT_GT(rejected_pixels, 100);  // and the converse's
}

}  // namespace
}  // namespace saccade::estimation
