// Tests of the vision block (Zhao et al. III-B steps (1)-(3) with one frame of latency) on
// frames whose features are known by construction (uniform red: every pixel selected; black:
// none).
#include "estimation/zhao_vision_block.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>


namespace saccade::estimation {
namespace {

constexpr int kSize = 16;

// RGGB frame of one colour: R sites r, G sites g, B sites b (uniform, so every demosaiced pixel
// has exactly (r, g, b)).
cv::Mat uniform_bayer(int r, int g, int b) {
  cv::Mat m(kSize, kSize, CV_8UC1);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((y % 2 == 0) ? (x % 2 == 0 ? r : g) : (x % 2 == 0 ? g : b));
    }
  }
  return m;
}

ZhaoVisionParams small_params() {
  ZhaoVisionParams p;
  p.width = kSize;
  p.height = kSize;
  return p;
}

struct VisionHarness {
  std::array<model::PortValue, 5> in;
  std::array<const model::PortValue*, 5> ptrs{};
  std::array<model::PortValue, 7> out;
  explicit VisionHarness(const ZhaoVisionBlock& b) {
    for (size_t i = 0; i < 5; ++i) ptrs[i] = &in[i];
    for (int o = 0; o < b.num_outputs(); ++o) out[static_cast<size_t>(o)].vector.resize(b.output_ports()[static_cast<size_t>(o)].size);
  }
  void instant(const ZhaoVisionBlock& b, model::BlockState& x, const std::array<cv::Mat, 4>& frames, Eigen::Vector2d angles) {
    for (size_t i = 0; i < 4; ++i) in[i].frame = frames[i];
    in[4].vector = angles;
    const model::InputPorts u(std::span<const model::PortValue* const>(ptrs.data(), ptrs.size()));
    model::OutputPorts y(out);
    b.output(0.0, x, u, y);
    Eigen::VectorXd next = x.xd;
    b.update(0.0, x, u, next);
    x.xd = next;
  }
  const Eigen::VectorXd& port(int i) const { return out[static_cast<size_t>(i)].vector; }
};

TEST(ZhaoVisionBlock, Topology) {
  const ZhaoVisionBlock b(ZhaoVisionParams{});
  ASSERT_EQ(b.num_inputs(), 5);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(b.input_ports()[static_cast<size_t>(i)].name, "frame_" + std::to_string(i + 1));
    EXPECT_EQ(b.input_ports()[static_cast<size_t>(i)].kind, model::PortKind::kFrame);
    EXPECT_EQ(b.input_ports()[static_cast<size_t>(i)].frame, (model::FrameFormat{512, 512, CV_8UC1}));
  }
  EXPECT_EQ(b.input_ports()[4].name, "angles");
  ASSERT_EQ(b.num_outputs(), 7);
  EXPECT_EQ(b.output_ports()[0].name, "centroids");
  EXPECT_EQ(b.output_ports()[0].size, 8);
  EXPECT_EQ(b.output_ports()[0].unit, "px");
  EXPECT_EQ(b.output_ports()[3].name, "pair");
  EXPECT_EQ(b.output_ports()[5].name, "frame_angles");
  EXPECT_EQ(b.output_ports()[5].unit, "rad");
  EXPECT_EQ(b.period()->T, 0.002);
  for (int i = 0; i < 5; ++i) {
    for (int o = 0; o < 7; ++o) EXPECT_FALSE(b.direct_feedthrough(i, o));
  }
}

TEST(ZhaoVisionBlock, OneFrameOfLatencyAndKnownFeatures) {
  const ZhaoVisionBlock b(small_params());
  model::BlockState x = b.initial_state();
  VisionHarness h(b);
  const cv::Mat red = uniform_bayer(200, 20, 20), black = uniform_bayer(0, 0, 0);
  // Frame k = 0: cameras 1 and 3 red, 2 and 4 black, angles (0.1, -0.2).
  h.instant(b, x, {red, black, red, black}, {0.1, -0.2});
  EXPECT_EQ(h.port(ZhaoVisionBlock::kFrameValid)[0], 0.0);  // nothing processed yet
  EXPECT_EQ(h.port(ZhaoVisionBlock::kMass).sum(), 0.0);
  // Frame k = 1: all black. Outputs now show frame 0.
  h.instant(b, x, {black, black, black, black}, {0.5, 0.5});
  EXPECT_EQ(h.port(ZhaoVisionBlock::kFrameValid)[0], 1.0);
  EXPECT_EQ(h.port(ZhaoVisionBlock::kMass), Eigen::Vector4d(256, 0, 256, 0));
  EXPECT_EQ(h.port(ZhaoVisionBlock::kBorder), Eigen::Vector4d(60, 0, 60, 0));  // 4 * 15 border pixels
  EXPECT_DOUBLE_EQ(h.port(ZhaoVisionBlock::kCentroids)[0], 7.5);
  EXPECT_DOUBLE_EQ(h.port(ZhaoVisionBlock::kCentroids)[1], 7.5);
  EXPECT_TRUE(std::isnan(h.port(ZhaoVisionBlock::kCentroids)[2]));
  EXPECT_EQ(h.port(ZhaoVisionBlock::kFrameAngles), Eigen::Vector2d(0.1, -0.2));
  // Both observing cameras touch the border: N_b is empty, tracking halts (status 1).
  EXPECT_EQ(h.port(ZhaoVisionBlock::kStatus)[0], 1.0);
  EXPECT_EQ(h.port(ZhaoVisionBlock::kPair), Eigen::Vector2d(0, 0));
  // Frame k = 2: outputs show frame 1 (all black).
  h.instant(b, x, {black, black, black, black}, {0.0, 0.0});
  EXPECT_EQ(h.port(ZhaoVisionBlock::kMass).sum(), 0.0);
  EXPECT_EQ(h.port(ZhaoVisionBlock::kFrameAngles), Eigen::Vector2d(0.5, 0.5));
}

// The tracking window (not in the paper): a camera that saw the object in frame k-1 is measured
// over the window around that centroid, so a red speck far from the object drops out of the
// moments. Reference: the whole-frame front end on the same frame without the speck.
TEST(ZhaoVisionBlock, TrackingWindowDropsASpeckFarFromTheObject) {
  constexpr int kBig = 32;
  const auto paint = [](bool speck) {
    cv::Mat m(kBig, kBig, CV_8UC1, cv::Scalar(0));
    const auto red_cell = [&m](int x0, int y0, int cells) {  // RGGB cells of (200, 20, 20)
      for (int y = y0; y < y0 + 2 * cells; ++y)
        for (int x = x0; x < x0 + 2 * cells; ++x)
          m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((y % 2 == 0) ? (x % 2 == 0 ? 200 : 20) : (x % 2 == 0 ? 20 : 20));
    };
    red_cell(12, 12, 2);           // the object: 4 x 4 pixels at (12..15, 12..15)
    if (speck) red_cell(28, 2, 1);  // a speck 15 px away
    return m;
  };
  ZhaoVisionParams p;
  p.width = p.height = kBig;
  p.window = 16;
  const ZhaoVisionBlock b(p);
  model::BlockState x = b.initial_state();
  VisionHarness h(b);
  const cv::Mat black(kBig, kBig, CV_8UC1, cv::Scalar(0)), with = paint(true);
  ImageMoments clean, whole;
  ASSERT_EQ(b.front_end().process(paint(false), clean), FrontEndStatus::kOk);
  ASSERT_EQ(b.front_end().process(with, whole), FrontEndStatus::kOk);
  ASSERT_GT(whole.m0, clean.m0);  // the speck is selected
  h.instant(b, x, {with, black, black, black}, {0.0, 0.0});  // frame 0: nothing seen before, whole frame
  h.instant(b, x, {with, black, black, black}, {0.0, 0.0});  // frame 1: the window; outputs frame 0
  EXPECT_EQ(h.port(ZhaoVisionBlock::kMass)[0], static_cast<double>(whole.m0));
  h.instant(b, x, {black, black, black, black}, {0.0, 0.0});  // outputs frame 1
  EXPECT_EQ(h.port(ZhaoVisionBlock::kMass)[0], static_cast<double>(clean.m0));
  EXPECT_DOUBLE_EQ(h.port(ZhaoVisionBlock::kCentroids)[0], static_cast<double>(clean.mx) / clean.m0);
  EXPECT_DOUBLE_EQ(h.port(ZhaoVisionBlock::kCentroids)[1], static_cast<double>(clean.my) / clean.m0);
  EXPECT_EQ(h.port(ZhaoVisionBlock::kBorder)[0], 0.0);  // the window lies inside the frame
  ZhaoVisionParams bad = p;
  bad.window = 15;
  EXPECT_THROW(ZhaoVisionBlock{bad}, std::invalid_argument);
}

TEST(ZhaoVisionBlock, RejectsBadParameters) {
  auto p = small_params();
  p.period = -1.0;
  EXPECT_THROW(ZhaoVisionBlock{p}, std::invalid_argument);
  p = small_params();
  p.width = 7;
  EXPECT_THROW(ZhaoVisionBlock{p}, std::invalid_argument);
}

}  // namespace
}  // namespace saccade::estimation
