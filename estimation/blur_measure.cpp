// Blur measurements in images; see blur_measure.hpp.
#include "estimation/blur_measure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace saccade::estimation {

namespace {

void check_image(const cv::Mat& image, const char* what) {
  if (image.empty()) throw std::invalid_argument(std::string(what) + ": empty image");
  if (image.channels() != 1) throw std::invalid_argument(std::string(what) + ": needs a one-channel image");
  if (image.depth() != CV_8U && image.depth() != CV_32F) throw std::invalid_argument(std::string(what) + ": needs CV_8U or CV_32F");
}

double value_at(const cv::Mat& image, int x, int y) {
  return image.depth() == CV_8U ? static_cast<double>(image.at<std::uint8_t>(y, x)) : static_cast<double>(image.at<float>(y, x));
}

// Calls visit(x, y, r, value) for every pixel whose centre lies within [r_min, r_max] of c.
template <class Visit>
void for_each_in_ring(const cv::Mat& image, const Eigen::Vector2d& c, double r_min, double r_max, Visit&& visit) {
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - r_max))), x1 = std::min(image.cols - 1, static_cast<int>(std::ceil(c.x() + r_max)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - r_max))), y1 = std::min(image.rows - 1, static_cast<int>(std::ceil(c.y() + r_max)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double r = std::hypot(x - c.x(), y - c.y());
      if (r >= r_min && r <= r_max) visit(x, y, r, value_at(image, x, y));
    }
  }
}

// The q-quantile (0 <= q <= 1) of v, by partial sort.
double quantile(std::vector<double>& v, double q) {
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size()))));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

}  // namespace

BlobIntensityMoments blob_intensity_moments(const cv::Mat& image, const Eigen::Vector2d& centre, double radius) {
  check_image(image, "blob_intensity_moments");
  if (!(radius > 0.0) || !centre.allFinite()) throw std::invalid_argument("blob_intensity_moments: radius must be > 0 and the centre finite");
  BlobIntensityMoments m;
  double ring = 0.0;
  long long n = 0;
  for_each_in_ring(image, centre, radius, radius + 4.0, [&](int, int, double, double v) {
    ring += v;
    ++n;
  });
  m.background = n > 0 ? ring / static_cast<double>(n) : 0.0;
  double s0 = 0.0, su = 0.0, sv = 0.0, suu = 0.0, svv = 0.0;
  for_each_in_ring(image, centre, 0.0, radius, [&](int x, int y, double, double v) {
    const double w = v - m.background;
    s0 += w;
    su += w * x;
    sv += w * y;
    suu += w * x * x;
    svv += w * y * y;
  });
  if (!(s0 > 0.0)) throw std::invalid_argument("blob_intensity_moments: no flux above the background");
  m.flux = s0;
  m.centroid = {su / s0, sv / s0};
  m.variance = 0.5 * ((suu / s0 - m.centroid.x() * m.centroid.x()) + (svv / s0 - m.centroid.y() * m.centroid.y()));
  return m;
}

double blur_diameter_from_variances(double variance_blurred, double variance_sharp, double kernel_variance_px2) {
  return 4.0 * std::sqrt(std::max(0.0, variance_blurred - variance_sharp - kernel_variance_px2));
}

EdgeSpread measure_edge_spread(const cv::Mat& image, const Eigen::Vector2d& centre, double radius, const EdgeSpreadParams& p) {
  check_image(image, "measure_edge_spread");
  const double w = p.half_width_px;
  if (!(w > 0.0) || p.sectors < 4 || !(p.bin_px > 0.0) || !(p.min_contrast >= 0.0) || !(p.sharp_variance_px2 >= 0.0) ||
      !(p.max_outside_spread >= 0.0)) {
    throw std::invalid_argument(
        "measure_edge_spread: half_width_px, bin_px > 0, sectors >= 4, min_contrast, sharp_variance_px2, max_outside_spread >= 0");
  }
  if (!(radius > w) || !centre.allFinite()) throw std::invalid_argument("measure_edge_spread: radius must exceed half_width_px");
  const double r0 = radius - w, r1 = radius + w;
  const auto sector_of = [&](int x, int y) {
    const double a = std::atan2(y - centre.y(), x - centre.x()) + std::numbers::pi;  // [0, 2 pi]
    return std::min(p.sectors - 1, static_cast<int>(a / (2.0 * std::numbers::pi) * p.sectors));
  };
  std::vector<std::vector<double>> inside(static_cast<size_t>(p.sectors)), outside(static_cast<size_t>(p.sectors));
  for_each_in_ring(image, centre, r0, r1, [&](int x, int y, double r, double v) {
    if (r <= radius - 0.5 * w) inside[static_cast<size_t>(sector_of(x, y))].push_back(v);
    else if (r >= radius + 0.5 * w) outside[static_cast<size_t>(sector_of(x, y))].push_back(v);
  });
  std::vector<double> lo(static_cast<size_t>(p.sectors)), hi(lo.size());
  std::vector<bool> use(lo.size(), false);
  EdgeSpread out;
  for (size_t s = 0; s < lo.size(); ++s) {
    if (inside[s].empty() || outside[s].empty()) continue;
    hi[s] = quantile(inside[s], 0.5);
    lo[s] = quantile(outside[s], 0.5);
    const double contrast = std::abs(hi[s] - lo[s]);
    const double spread = quantile(outside[s], 0.75) - quantile(outside[s], 0.25);
    use[s] = contrast >= std::max(p.min_contrast, 1e-12) && spread <= p.max_outside_spread * contrast;
    if (use[s]) ++out.sectors_used;
  }
  if (out.sectors_used * 4 < p.sectors) {
    throw std::invalid_argument("measure_edge_spread: fewer than a quarter of the sectors have contrast and a uniform outside");
  }
  const int bins = static_cast<int>(std::ceil((r1 - r0) / p.bin_px));
  std::vector<double> sum(static_cast<size_t>(bins), 0.0), count(sum.size(), 0.0);
  for_each_in_ring(image, centre, r0, r1, [&](int x, int y, double r, double v) {
    const auto s = static_cast<size_t>(sector_of(x, y));
    if (!use[s]) return;
    const auto b = static_cast<size_t>(std::min(bins - 1, static_cast<int>((r - r0) / p.bin_px)));
    sum[b] += (v - lo[s]) / (hi[s] - lo[s]);
    count[b] += 1.0;
  });
  out.radius_px.resize(sum.size());
  out.esf.assign(sum.size(), std::nan(""));
  for (size_t b = 0; b < sum.size(); ++b) {
    out.radius_px[b] = r0 + (static_cast<double>(b) + 0.5) * p.bin_px;
    if (count[b] > 0.0) out.esf[b] = sum[b] / count[b];
  }
  // Empty bins (small rims): linear interpolation between the nearest filled ones.
  std::vector<double> f = out.esf;
  for (size_t b = 0; b < f.size(); ++b) {
    if (!std::isnan(f[b])) continue;
    size_t l = b, r = b;
    while (l > 0 && std::isnan(out.esf[l])) --l;
    while (r + 1 < f.size() && std::isnan(out.esf[r])) ++r;
    const bool hl = !std::isnan(out.esf[l]), hr = !std::isnan(out.esf[r]);
    if (hl && hr) f[b] = out.esf[l] + (out.esf[r] - out.esf[l]) * static_cast<double>(b - l) / static_cast<double>(r - l);
    else f[b] = hl ? out.esf[l] : (hr ? out.esf[r] : 0.5);
  }
  // F runs from 1 (inside) to 0 (outside): the LSF -dF/dr is the density of the edge position,
  // F its survival function on [r0, r1].
  double m1 = 0.0, m2 = 0.0;
  for (size_t b = 0; b < f.size(); ++b) {
    const double x = out.radius_px[b] - r0;
    m1 += f[b] * p.bin_px;
    m2 += 2.0 * x * f[b] * p.bin_px;
  }
  out.rim_radius_px = r0 + m1;
  out.lsf_variance_px2 = m2 - m1 * m1;
  out.blur_diameter_px = 4.0 * std::sqrt(std::max(0.0, out.lsf_variance_px2 - p.sharp_variance_px2));
  return out;
}

}  // namespace saccade::estimation
