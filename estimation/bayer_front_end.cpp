// Fused single-pass Bayer front end: the SIMD pixel screen's frame kernel (exact demosaic, a
// necessary condition of eq. (8), eq. (8) exactly on the pixels it keeps and the sums of
// eq. (9)-(12), bayer_pixel_screen.hpp); the exhaustive mode decides every pixel one by one.
#include "estimation/bayer_front_end.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace saccade::estimation {

namespace {

constexpr int kR = 0;
constexpr int kG = 1;
constexpr int kB = 2;

int reflect101(int i, int n) noexcept { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }

}  // namespace

BayerHueFrontEnd::BayerHueFrontEnd(const HueThresholds& thresholds, BayerPattern pattern,
                                   int width, int height, ScreenMode mode)
    : thresholds_(thresholds),
      table_(thresholds),
      pattern_(pattern),
      mode_(mode),
      width_(width),
      height_(height) {
  if (width < 4 || width % 2 != 0 || width > kMaxWidth) {
    throw std::invalid_argument("BayerHueFrontEnd: width = " + std::to_string(width) +
                                " must be even and in [4, " + std::to_string(kMaxWidth) + "]");
  }
  if (height < 4 || height % 2 != 0) {
    throw std::invalid_argument("BayerHueFrontEnd: height = " + std::to_string(height) +
                                " must be even and >= 4");
  }
  switch (pattern) {
    case BayerPattern::kRGGB:
      colour_ = {kR, kG, kG, kB};
      break;
    case BayerPattern::kBGGR:
      colour_ = {kB, kG, kG, kR};
      break;
    case BayerPattern::kGRBG:
      colour_ = {kG, kR, kB, kG};
      break;
    case BayerPattern::kGBRG:
      colour_ = {kG, kB, kR, kG};
      break;
    default:
      throw std::invalid_argument("BayerHueFrontEnd: pattern is not a BayerPattern value");
  }

  screen_ = internal::make_screen_setup(thresholds, table_, colour_);
}

std::array<int, 3> BayerHueFrontEnd::demosaic_rgb(const cv::Mat& bayer, int x,
                                                  int y) const noexcept {
  const auto at = [&](int xx, int yy) {
    return static_cast<int>(bayer.ptr<std::uint8_t>(reflect101(yy, height_))
                                [reflect101(xx, width_)]);
  };
  std::array<int, 3> rgb{};
  const int own = colour_at(x, y);
  rgb[static_cast<std::size_t>(own)] = at(x, y);
  if (own == kG) {
    // The row's other colour from the 2 horizontal neighbours, the column's from the 2 vertical.
    rgb[static_cast<std::size_t>(colour_at(x + 1, y))] = (at(x - 1, y) + at(x + 1, y) + 1) >> 1;
    rgb[static_cast<std::size_t>(colour_at(x, y + 1))] = (at(x, y - 1) + at(x, y + 1) + 1) >> 1;
  } else {
    rgb[kG] = (at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1) + 2) >> 2;
    rgb[static_cast<std::size_t>(colour_at(x + 1, y + 1))] =
        (at(x - 1, y - 1) + at(x + 1, y - 1) + at(x - 1, y + 1) + at(x + 1, y + 1) + 2) >> 2;
  }
  return rgb;
}

bool BayerHueFrontEnd::selected(const cv::Mat& bayer, int x, int y) const noexcept {
  const std::array<int, 3> rgb = demosaic_rgb(bayer, x, y);
  return table_.accepts(rgb[0], rgb[1], rgb[2]);  // Zhao et al., eq. (8)
}

template <typename Visit>
void BayerHueFrontEnd::scan(const cv::Mat& bayer, Visit&& visit) const noexcept {
  if (mode_ == ScreenMode::kExhaustive) {
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        visit(x, y, selected(bayer, x, y));
      }
    }
    return;
  }
  struct Context {
    const HueDecisionTable* table;
    Visit* visit;
  } context{&table_, &visit};
  internal::screen_kernels().survivors(
      screen_, bayer.ptr<std::uint8_t>(0), static_cast<std::ptrdiff_t>(bayer.step[0]), width_, height_,
      [](void* c, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        const Context& ctx = *static_cast<const Context*>(c);
        (*ctx.visit)(x, y, ctx.table->accepts(r, g, b));  // Zhao et al., eq. (8)
      },
      &context);
}

FrontEndStatus BayerHueFrontEnd::process(const cv::Mat& bayer, ImageMoments& out) const noexcept {
  if (bayer.empty() || bayer.type() != CV_8UC1) {
    return FrontEndStatus::kWrongType;
  }
  if (bayer.cols != width_ || bayer.rows != height_) {
    return FrontEndStatus::kWrongSize;
  }
  if (mode_ == ScreenMode::kScreened) {
    out = internal::screen_kernels().moments(screen_, table_, bayer.ptr<std::uint8_t>(0),
                                             static_cast<std::ptrdiff_t>(bayer.step[0]), width_, height_);
    return FrontEndStatus::kOk;
  }
  ImageMoments m;
  const int last_x = width_ - 1;
  const int last_y = height_ - 1;
  scan(bayer, [&m, last_x, last_y](int x, int y, bool b) {
    const int one = b ? 1 : 0;
    m.m0 += one;      // Zhao et al., eq. (9)
    m.mx += one * x;  // Zhao et al., eq. (10)
    m.my += one * y;
    m.n_b += one & static_cast<int>(x == 0 || x == last_x || y == 0 || y == last_y);  // eq. (12)
  });
  out = m;
  return FrontEndStatus::kOk;
}

cv::Mat BayerHueFrontEnd::binary_image(const cv::Mat& bayer) const {
  if (bayer.empty() || bayer.type() != CV_8UC1) {
    throw std::invalid_argument("BayerHueFrontEnd::binary_image: frame must be CV_8UC1");
  }
  if (bayer.cols != width_ || bayer.rows != height_) {
    throw std::invalid_argument("BayerHueFrontEnd::binary_image: frame is " +
                                std::to_string(bayer.cols) + " x " + std::to_string(bayer.rows) +
                                ", expected " + std::to_string(width_) + " x " +
                                std::to_string(height_));
  }
  cv::Mat b = cv::Mat::zeros(height_, width_, CV_8UC1);
  scan(bayer, [&b](int x, int y, bool selected) {
    b.at<std::uint8_t>(y, x) = selected ? 1 : 0;
  });
  return b;
}

FrontEndStatus process_set(const BayerHueFrontEnd& front_end, const std::array<cv::Mat, 4>& frames,
                           std::array<ImageMoments, 4>& out) noexcept {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FrontEndStatus status = front_end.process(frames[i], out[i]);
    if (status != FrontEndStatus::kOk) {
      return status;
    }
  }
  return FrontEndStatus::kOk;
}

}  // namespace saccade::estimation
