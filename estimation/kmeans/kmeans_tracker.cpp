// K-means tracker step and initialisation (the per-pixel kernels are in kmeans_classify.cpp,
// eq. 3-4, and kmeans_chunk_sums.cpp, the sums of eq. 1 and 7-10). The per-pixel loop works in a pre-scaled float feature
// space (so eq. 3-4 become plain squared distances), with positions relative to the search
// ellipse's centre to keep float precision; all buffers are fixed-size arrays on the stack.
#include "estimation/kmeans/kmeans_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "estimation/kmeans/kmeans_chunk_sums.hpp"
#include "estimation/kmeans/kmeans_classify.hpp"
#include "estimation/kmeans/search_ellipse.hpp"
#include "estimation/kmeans/yuv.hpp"

namespace saccade::estimation::kmeans {
namespace internal {
namespace {

struct Scaling {
  float sy, su, sv;  // sqrt of the colour weights
  float sp;          // position_scale / rho, per px
};

double geometric_mean_semi_axis(const Eigen::Matrix2d& covariance, double j) {
  const double det = covariance.determinant();
  return std::sqrt(j * std::sqrt(det));  // sqrt(a b), a b = J sqrt(det Sigma)
}

bool valid_covariance(const Eigen::Matrix2d& s) {
  return s.allFinite() && s(0, 0) > 0.0 && s(1, 1) > 0.0 && s.determinant() > 0.0;
}

Feature read_feature(const cv::Mat& frame, const Eigen::Vector2d& p) {
  const int x = std::clamp(static_cast<int>(std::lround(p.x())), 0, frame.cols - 1);
  const int y = std::clamp(static_cast<int>(std::lround(p.y())), 0, frame.rows - 1);
  const std::uint8_t* px = frame.ptr<std::uint8_t>(y) + 3 * x;
  const auto k = bgr_to_yuv(px[0], px[1], px[2]);
  Feature f;
  f << k[0], k[1], k[2], p.x(), p.y();
  return f;
}

bool frame_ok(const cv::Mat& frame) {
  return !frame.empty() && frame.type() == CV_8UC3 && frame.dims == 2;
}

}  // namespace

/// The chunk's colours: raw[c][q] = Y, U, V of pixel q (bgr_to_yuv, unclipped floats), and the
/// scaled feature ky, ku, kv = sqrt(w) * (Y, U, V), fx = sp * (x0 + q - cx0). The same float
/// expressions as bgr_to_yuv, lane by lane (no FMA in either build), so bit-identical to it.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void convert_chunk(const std::uint8_t* px, int len, int x0, double cx0, float sy, float su, float sv, float sp,
                   float (*__restrict raw)[kChunk], float* __restrict ky, float* __restrict ku, float* __restrict kv,
                   float* __restrict fx) noexcept {
  // Bytes to floats in one contiguous loop (B, G, R interleaved), then the colour loop reads
  // them with stride 3.
  alignas(32) float bgr[3 * kChunk];
  for (int q = 0; q < 3 * len; ++q) {
    bgr[q] = px[q];
  }
  for (int q = 0; q < len; ++q) {
    const float bf = bgr[3 * q];
    const float gf = bgr[3 * q + 1];
    const float rf = bgr[3 * q + 2];
    const float y = 0.299f * rf + 0.587f * gf + 0.114f * bf;
    const float u = -0.147108f * rf - 0.288804f * gf + 0.435912f * bf + 128.0f;
    const float v = 0.614777f * rf - 0.514799f * gf - 0.099978f * bf + 128.0f;
    raw[0][q] = y;
    raw[1][q] = u;
    raw[2][q] = v;
    ky[q] = sy * y;
    ku[q] = su * u;
    kv[q] = sv * v;
  }
  for (int q = 0; q < len; ++q) {
    fx[q] = sp * static_cast<float>(x0 + q - cx0);
  }
}

/// order[0..first) := the `first` non-target centres nearest (scaled position) to (x, y), the
/// others after them; m_all <= kMaxAllNonTargetCentres.
void order_centres(const CentreArrays& nc, int m_all, float x, float y, int first, int* order) noexcept {
  float best_d[kFirstCentres];
  int best_j[kFirstCentres];
  const int keep = std::min({first, m_all, kFirstCentres});
  int kept = 0;
  for (int j = 0; j < m_all; ++j) {
    const float dx = nc.px[j] - x;
    const float dy = nc.py[j] - y;
    const float d = dx * dx + dy * dy;
    int pos = kept < keep ? kept++ : keep;
    while (pos > 0 && best_d[pos - 1] > d) {
      if (pos < keep) {
        best_d[pos] = best_d[pos - 1];
        best_j[pos] = best_j[pos - 1];
      }
      --pos;
    }
    if (pos < keep) {
      best_d[pos] = d;
      best_j[pos] = j;
    }
  }
  int k = 0;
  for (int i = 0; i < kept; ++i) {
    order[k++] = best_j[i];
  }
  for (int j = 0; j < m_all; ++j) {
    bool taken = false;
    for (int i = 0; i < kept; ++i) {
      taken = taken || best_j[i] == j;
    }
    if (!taken) {
      order[k++] = j;
    }
  }
}

}  // namespace internal

KMeansTracker::KMeansTracker(const KMeansTrackerParams& params) : params_(params) {
  if (params.non_target_centres < 1 || params.non_target_centres > kMaxNonTargetCentres) {
    throw std::invalid_argument("KMeansTrackerParams.non_target_centres must be in 1.." +
                                std::to_string(kMaxNonTargetCentres));
  }
  if (!(std::isfinite(params.contour_sample_spacing_px) && params.contour_sample_spacing_px >= 0.0)) {
    throw std::invalid_argument("KMeansTrackerParams.contour_sample_spacing_px must be finite and >= 0");
  }
  if (params.max_non_target_centres < params.non_target_centres ||
      params.max_non_target_centres > kMaxNonTargetCentres) {
    throw std::invalid_argument("KMeansTrackerParams.max_non_target_centres must be in non_target_centres.." +
                                std::to_string(kMaxNonTargetCentres));
  }
  if (params.interior_sectors < 0 || params.interior_sectors > kMaxInteriorCentres) {
    throw std::invalid_argument("KMeansTrackerParams.interior_sectors must be in 0.." +
                                std::to_string(kMaxInteriorCentres));
  }
  if (!(params.interior_min_reliability >= 0.5 && params.interior_min_reliability < 1.0)) {
    throw std::invalid_argument("KMeansTrackerParams.interior_min_reliability must be in [0.5, 1)");
  }
  if (params.interior_min_pixels < 1) {
    throw std::invalid_argument("KMeansTrackerParams.interior_min_pixels must be >= 1");
  }
  j_ = mahalanobis_radius_sq(params.mass_percent);  // throws naming mass_percent
  if (!params.colour_weights.allFinite() || (params.colour_weights.array() < 0.0).any() ||
      params.colour_weights.sum() <= 0.0) {
    throw std::invalid_argument(
        "KMeansTrackerParams.colour_weights must be finite, >= 0 and not all zero");
  }
  if (!(std::isfinite(params.position_scale) && params.position_scale >= 0.0)) {
    throw std::invalid_argument("KMeansTrackerParams.position_scale must be finite and >= 0");
  }
  if (params.min_target_pixels < 1) {
    throw std::invalid_argument("KMeansTrackerParams.min_target_pixels must be >= 1");
  }
  if (!(std::isfinite(params.min_semi_axis_px) && params.min_semi_axis_px > 0.0)) {
    throw std::invalid_argument("KMeansTrackerParams.min_semi_axis_px must be > 0");
  }
  if (params.box_kmeans_iterations < 1) {
    throw std::invalid_argument("KMeansTrackerParams.box_kmeans_iterations must be >= 1");
  }
}

double KMeansTracker::contour_length(const SearchEllipse& ellipse) const noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(ellipse.covariance,
                                                           Eigen::EigenvaluesOnly);
  const double a = std::sqrt(j_ * std::max(eig.eigenvalues()[1], 0.0));
  const double b = std::sqrt(j_ * std::max(eig.eigenvalues()[0], 0.0));
  return std::numbers::pi * (3.0 * (a + b) - std::sqrt((3.0 * a + b) * (a + 3.0 * b)));
}

int KMeansTracker::contour_samples(const SearchEllipse& ellipse) const noexcept {
  if (params_.contour_sample_spacing_px <= 0.0) {
    return params_.non_target_centres;
  }
  const double wanted = std::ceil(contour_length(ellipse) / params_.contour_sample_spacing_px);
  if (!std::isfinite(wanted)) {
    return params_.max_non_target_centres;
  }
  return static_cast<int>(std::clamp(wanted, static_cast<double>(params_.non_target_centres),
                                     static_cast<double>(params_.max_non_target_centres)));
}

KMeansTrackerState KMeansTracker::initialise(const cv::Mat& frame,
                                             std::span<const Eigen::Vector2d> target_points,
                                             const Eigen::Vector2d& background_point) const {
  if (!internal::frame_ok(frame)) {
    throw std::invalid_argument("KMeansTracker::initialise: frame must be a non-empty CV_8UC3 image");
  }
  if (target_points.empty() || target_points.size() > static_cast<std::size_t>(kMaxTargetCentres)) {
    throw std::invalid_argument("KMeansTracker::initialise: target_points must hold 1.." +
                                std::to_string(kMaxTargetCentres) + " points");
  }
  const auto inside = [&](const Eigen::Vector2d& p) {
    return p.allFinite() && p.x() >= -0.5 && p.y() >= -0.5 && p.x() < frame.cols - 0.5 &&
           p.y() < frame.rows - 0.5;
  };
  KMeansTrackerState s;
  s.n_target = static_cast<int>(target_points.size());
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < s.n_target; ++i) {
    const Eigen::Vector2d& p = target_points[static_cast<std::size_t>(i)];
    if (!inside(p)) {
      throw std::invalid_argument("KMeansTracker::initialise: target point " + std::to_string(i) +
                                  " lies outside the frame");
    }
    s.target[static_cast<std::size_t>(i)] = internal::read_feature(frame, p);
    centroid += p;
  }
  centroid /= s.n_target;
  if (!background_point.allFinite()) {
    throw std::invalid_argument("KMeansTracker::initialise: background_point is not finite");
  }
  const double radius_sq = (background_point - centroid).squaredNorm();
  if (!(radius_sq > 0.0)) {
    throw std::invalid_argument(
        "KMeansTracker::initialise: background_point coincides with the target centroid");
  }
  // Oike et al., Sec. 3.1: the initial ellipse is the circle of radius ||c - b||, i.e. the
  // contour (y-c)^T Sigma^-1 (y-c) = J passes through b.
  s.ellipse.centre = centroid;
  s.ellipse.covariance = (radius_sq / j_) * Eigen::Matrix2d::Identity();
  return s;
}

KMeansTrackerState KMeansTracker::initialise_from_box(const cv::Mat& frame, const cv::Rect& box,
                                                      int n_target) const {
  if (!internal::frame_ok(frame)) {
    throw std::invalid_argument(
        "KMeansTracker::initialise_from_box: frame must be a non-empty CV_8UC3 image");
  }
  if (n_target < 1 || n_target > kMaxTargetCentres) {
    throw std::invalid_argument("KMeansTracker::initialise_from_box: n_target must be in 1.." +
                                std::to_string(kMaxTargetCentres));
  }
  if (box.width < 2 || box.height < 2 || box.x < 0 || box.y < 0 ||
      box.x + box.width > frame.cols || box.y + box.height > frame.rows) {
    throw std::invalid_argument(
        "KMeansTracker::initialise_from_box: box must be at least 2 x 2 and inside the frame");
  }
  KMeansTrackerState s;
  s.n_target = n_target;
  const double hw = 0.5 * box.width;
  const double hh = 0.5 * box.height;
  s.ellipse.centre = Eigen::Vector2d(box.x + hw - 0.5, box.y + hh - 0.5);
  // Ellipse through the box corners: semi-axes sqrt(2) * half-width, sqrt(2) * half-height.
  s.ellipse.covariance << 2.0 * hw * hw / j_, 0.0, 0.0, 2.0 * hh * hh / j_;

  const double rho = internal::geometric_mean_semi_axis(s.ellipse.covariance, j_);
  const Eigen::Vector3d cw = params_.colour_weights.cwiseSqrt();
  const double sp = params_.position_scale / rho;
  Eigen::Matrix<double, 5, 1> scale;
  scale << cw.x(), cw.y(), cw.z(), sp, sp;

  // Samples: pixels of the ellipse inscribed in the box (mostly target), visited in place in
  // row-major order: no sample array, so the first frame's initialisation (inside a fixed-rate
  // loop's step) does not allocate.
  const auto for_each_sample = [&](auto&& visit) {
    for (int y = box.y; y < box.y + box.height; ++y) {
      for (int x = box.x; x < box.x + box.width; ++x) {
        const double dx = (x - s.ellipse.centre.x()) / hw;
        const double dy = (y - s.ellipse.centre.y()) / hh;
        if (dx * dx + dy * dy <= 1.0) visit(internal::read_feature(frame, Eigen::Vector2d(x, y)));
      }
    }
  };
  const auto dist = [&](const Feature& a, const Feature& b) {
    return (a - b).cwiseProduct(scale).squaredNorm();
  };
  // Farthest-point seeding from the box-centre pixel: deterministic, and it puts one seed on
  // each distinct colour of a multi-coloured target. A sample's distance to the nearest seed
  // is recomputed over the seeds so far (the minimum is exact, so this is the running minimum).
  std::array<Feature, kMaxTargetCentres> centres;
  int num_centres = 0;
  centres[static_cast<std::size_t>(num_centres++)] = internal::read_feature(frame, s.ellipse.centre);
  while (num_centres < n_target) {
    Feature best = centres[0];
    double best_d = -1.0;
    for_each_sample([&](const Feature& f) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < num_centres; ++i) nearest = std::min(nearest, dist(f, centres[static_cast<std::size_t>(i)]));
      if (nearest > best_d) {
        best_d = nearest;
        best = f;
      }
    });
    centres[static_cast<std::size_t>(num_centres++)] = best;
  }
  std::array<Feature, kMaxTargetCentres> sums;
  std::array<int, kMaxTargetCentres> counts;
  for (int it = 0; it < params_.box_kmeans_iterations; ++it) {
    std::fill(sums.begin(), sums.end(), Feature::Zero());
    std::fill(counts.begin(), counts.end(), 0);
    for_each_sample([&](const Feature& f) {
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < static_cast<std::size_t>(num_centres); ++i) {
        const double d = dist(f, centres[i]);
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      sums[best] += f;
      ++counts[best];
    });
    for (std::size_t i = 0; i < static_cast<std::size_t>(num_centres); ++i) {
      if (counts[i] > 0) {
        centres[i] = sums[i] / counts[i];
      }
    }
  }
  for (int i = 0; i < n_target; ++i) {
    s.target[static_cast<std::size_t>(i)] = centres[static_cast<std::size_t>(i)];
  }
  return s;
}

KMeansStepResult KMeansTracker::step(const cv::Mat& frame,
                                     const KMeansTrackerState& state) const noexcept {
  KMeansStepResult result{state, TrackStatus::kOk};
  KMeansTrackerState& out = result.state;
  const int n = state.n_target;
  if (!internal::frame_ok(frame) || n < 1 || n > kMaxTargetCentres ||
      !internal::valid_covariance(state.ellipse.covariance) || !state.ellipse.centre.allFinite() ||
      state.m_interior < 0 || state.m_interior > kMaxInteriorCentres) {
    result.status = TrackStatus::kBadFrame;
    return result;
  }
  const int m = contour_samples(state.ellipse);
  // Interior centres carried from the last frame (none when the extension is off).
  const int m_int = params_.interior_sectors > 0 ? state.m_interior : 0;
  const int m_all = m + m_int;
  const SearchEllipse& ellipse = state.ellipse;
  const double cx0 = ellipse.centre.x();
  const double cy0 = ellipse.centre.y();
  const double rho = internal::geometric_mean_semi_axis(ellipse.covariance, j_);
  const internal::Scaling sc{static_cast<float>(std::sqrt(params_.colour_weights.x())),
                             static_cast<float>(std::sqrt(params_.colour_weights.y())),
                             static_cast<float>(std::sqrt(params_.colour_weights.z())),
                             static_cast<float>(params_.position_scale / rho)};

  // Non-target centres on the search contour, colours from this frame.
  out.m_non_target = m;
  internal::ScaledCentres<internal::kMaxAllNonTargetCentres> nc;
  const Eigen::Matrix2d l = (j_ * ellipse.covariance).llt().matrixL();
  for (int j = 0; j < m; ++j) {
    const double theta = 2.0 * std::numbers::pi * j / m;
    const Eigen::Vector2d p = ellipse.centre + l * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    const Feature f = internal::read_feature(frame, p);
    out.non_target[static_cast<std::size_t>(j)] = f;
    nc.y[j] = sc.sy * static_cast<float>(f[0]);
    nc.u[j] = sc.su * static_cast<float>(f[1]);
    nc.v[j] = sc.sv * static_cast<float>(f[2]);
    nc.px[j] = sc.sp * static_cast<float>(f[3] - cx0);
    nc.py[j] = sc.sp * static_cast<float>(f[4] - cy0);
  }
  for (int j = 0; j < m_int; ++j) {
    const Feature& f = state.interior[static_cast<std::size_t>(j)];
    nc.y[m + j] = sc.sy * static_cast<float>(f[0]);
    nc.u[m + j] = sc.su * static_cast<float>(f[1]);
    nc.v[m + j] = sc.sv * static_cast<float>(f[2]);
    nc.px[m + j] = sc.sp * static_cast<float>(f[3] - cx0);
    nc.py[m + j] = sc.sp * static_cast<float>(f[4] - cy0);
  }
  internal::ScaledCentres<kMaxTargetCentres> tc;
  for (int i = 0; i < n; ++i) {
    const Feature& f = state.target[static_cast<std::size_t>(i)];
    tc.y[i] = sc.sy * static_cast<float>(f[0]);
    tc.u[i] = sc.su * static_cast<float>(f[1]);
    tc.v[i] = sc.sv * static_cast<float>(f[2]);
    tc.px[i] = sc.sp * static_cast<float>(f[3] - cx0);
    tc.py[i] = sc.sp * static_cast<float>(f[4] - cy0);
  }

  // Accumulators: target-pixel moments relative to the old centre, per-label feature sums
  // (target cluster i, or kMaxTargetCentres + interior sector k: see kmeans_chunk_sums.hpp).
  int e = 0;
  int c_pixels = 0;
  double sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0;
  internal::StepSums sums;
  // Interior extension: the clear non-target pixels, d_T / (d_N + d_T) >= c, i.e.
  // d_N <= (1 - c) / c d_T, are summed per sector (diamond angle in [0, 4)).
  const double c_min = params_.interior_min_reliability;
  const internal::SectorSpec sectors{params_.interior_sectors, params_.interior_sectors / 4.0,
                                     params_.interior_sectors > 0 ? static_cast<float>((1.0 - c_min) / c_min) : 1.0f};
  const EllipseRaster raster(ellipse, j_, frame.cols, frame.rows);
  // Pixels are processed in chunks of one row's span, structure-of-arrays, with the centre loop
  // outside and the pixel loop inside: the inner loops are element-wise (no reduction) and
  // vectorise across pixels.
  constexpr int kChunk = internal::kChunk;
  const internal::CentreArrays tc_arrays = tc.arrays();
  const internal::CentreArrays nc_arrays = nc.arrays();
  constexpr int kOrderSlots = 8;
  int order[kOrderSlots][internal::kMaxAllNonTargetCentres];
  bool order_ready[kOrderSlots] = {};
  internal::ChunkScratch scratch;
  // Zeroed once: classify_chunk reads whole vectors of 8 lanes, past len in a chunk's last one.
  alignas(32) float ky[kChunk] = {};
  alignas(32) float ku[kChunk] = {};
  alignas(32) float kv[kChunk] = {};
  alignas(32) float fx[kChunk] = {};
  alignas(32) float raw[3][kChunk];  // unscaled Y, U, V for the cluster means
  alignas(32) float d_t[kChunk];
  alignas(32) float d_n[kChunk];
  alignas(32) float d_ti[kMaxTargetCentres][kChunk];  // distance to each target centre
  for (int y = raster.row_begin(); y <= raster.row_end(); ++y) {
    int xb = 0;
    int xe = -1;
    if (!raster.row_span(y, xb, xe)) {
      continue;
    }
    const std::uint8_t* row = frame.ptr<std::uint8_t>(y);
    // The next row's span (about this one's) is fetched while this row is classified: the rows
    // of the ellipse are short runs 3 * 640 bytes apart, which the hardware prefetcher does not
    // follow in time (the frame's loads were a quarter of convert_chunk's time).
    if (y + 1 < frame.rows) {
      const std::uint8_t* next = frame.ptr<std::uint8_t>(y + 1);
      const int lo = 3 * std::max(xb - 4, 0);
      const int hi = 3 * std::min(xe + 4, frame.cols - 1) + 2;
      for (int b = lo; b <= hi; b += 64) {
        __builtin_prefetch(next + b);
      }
      __builtin_prefetch(next + hi);
    }
    const float fy_pos = sc.sp * static_cast<float>(y - cy0);
    const double dy = y - cy0;
    // Per-row partial sums keep the double accumulation cheap and accurate.
    internal::RowMoments row_m;
    for (int x0 = xb; x0 <= xe; x0 += kChunk) {
      const int len = std::min(kChunk, xe - x0 + 1);
      const std::uint8_t* px = row + 3 * x0;
      internal::convert_chunk(px, len, x0, cx0, sc.sy, sc.su, sc.sv, sc.sp, raw, ky, ku, kv, fx);
      // Oike et al., eq. (3)-(4): nearest target and non-target centre (see classify_chunk).
      // The order only decides how soon background pixels stop (never a result): refreshed
      // every 4th row per chunk slot, as the nearest centres change slowly down the ellipse.
      const int slot = std::min((x0 - xb) / kChunk, kOrderSlots - 1);
      if ((y - raster.row_begin()) % 4 == 0 || !order_ready[slot]) {
        internal::order_centres(nc_arrays, m_all, fx[len / 2], fy_pos, internal::kFirstCentres, order[slot]);
        order_ready[slot] = true;
      }
      internal::classify_chunk(len, ky, ku, kv, fx, fy_pos, tc_arrays, n, nc_arrays, order[slot], m_all,
                               internal::kFirstCentres, sectors.feed_ratio, d_t, d_n, d_ti, scratch);
      // Labels, r(u) of eq. (9), target moments and per-label sums (see accumulate_chunk).
      internal::accumulate_chunk(len, x0, cx0, dy, d_t, d_n, d_ti, n, sectors, raw, row_m, sums);
    }
    sums.end_row();
    c_pixels += xe - xb + 1;
    e += row_m.e;
    sx += row_m.sx;
    sxx += row_m.sxx;
    sy += row_m.e * dy;
    syy += row_m.e * dy * dy;
  }

  out.target_pixels = e;
  out.ellipse_pixels = c_pixels;
  if (sectors.k_sectors > 0) {
    out.m_interior = 0;
    for (int k = 0; k < sectors.k_sectors; ++k) {
      const auto l = static_cast<std::size_t>(kMaxTargetCentres + k);
      const int cnt = sums.count[l];
      if (cnt >= params_.interior_min_pixels) {
        Feature f = Eigen::Map<const Eigen::Matrix<double, 5, 1>>(sums.sum[l].data()) / cnt;
        f[3] += cx0;
        f[4] += cy0;
        out.interior[static_cast<std::size_t>(out.m_interior++)] = f;
      }
    }
  }
  if (e < params_.min_target_pixels) {
    out.reliability = 0.0;
    result.status = TrackStatus::kLost;
    return result;
  }
  // Oike et al., eq. (10): R = (1/e) sum over the C ellipse pixels of r(u).
  out.reliability = sums.r_sum / e;
  // Oike et al., eq. (8) and (7).
  const double mx = sx / e;
  const double my = sy / e;
  Eigen::Matrix2d cov;
  cov(0, 0) = sxx / e - mx * mx;
  cov(1, 1) = syy / e - my * my;
  cov(0, 1) = cov(1, 0) = sums.sxy / e - mx * my;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const double min_var = params_.min_semi_axis_px * params_.min_semi_axis_px / j_;
  const Eigen::Vector2d lambda = eig.eigenvalues().cwiseMax(min_var);
  out.ellipse.covariance = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  out.ellipse.centre = Eigen::Vector2d(cx0 + mx, cy0 + my);
  // K-means step on the target centres.
  for (int i = 0; i < n; ++i) {
    const auto l = static_cast<std::size_t>(i);
    const int cnt = sums.count[l];
    if (cnt > 0) {
      Feature f = Eigen::Map<const Eigen::Matrix<double, 5, 1>>(sums.sum[l].data()) / cnt;
      f[3] += cx0;
      f[4] += cy0;
      out.target[static_cast<std::size_t>(i)] = f;
    }
  }
  return result;
}

}  // namespace saccade::estimation::kmeans
