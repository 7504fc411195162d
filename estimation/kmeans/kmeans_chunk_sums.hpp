// The K-means tracker's per-pixel sums (Oike et al. 2007, eq. 1 and 7-10) over one chunk of a
// search-ellipse row, from the classification kernel's distances (kmeans_classify.hpp): each
// pixel's label (its nearest target centre if it is a target pixel, d_T < d_N, else its interior
// sector or none), the reliability term r(u) of eq. (9) of the target pixels, their position
// moments, and the feature sums and counts per label for the K-means update. A portable
// implementation and an AVX2 one chosen at run time; both give the same labels and counts, and
// sums that differ only in the order of double additions. Internal to KMeansTracker::step.
#pragma once

#include <array>

#include "estimation/kmeans/kmeans_classify.hpp"

namespace saccade::estimation::kmeans::internal {

/// Labels of the sums: 0..kMaxTargetCentres-1 a target centre, kMaxTargetCentres + k the
/// interior sector k (KMeansTrackerParams::interior_sectors > 0); -1 (no sums) otherwise.
inline constexpr int kLabels = kMaxTargetCentres + kMaxInteriorCentres;

/// The sums of one step, over all its chunks.
struct StepSums {
  double r_sum = 0.0;  ///< sum of r(u) over the target pixels (eq. 9-10)
  double sxy = 0.0;    ///< sum of dx dy over the target pixels (eq. 7), relative to the old centre
  std::array<int, kLabels> count{};                  ///< pixels per label
  std::array<std::array<double, 5>, kLabels> sum{};  ///< sum of [Y U V dx dy] per label
  /// A run of pixels of one label along the row (the portable implementation's; a row's run is
  /// added to its label's sums at the end of the run or by end_row).
  struct Run {
    int label = -1;
    int count = 0;
    std::array<double, 5> sum{};
  } run;
  /// Adds the open run to its label's sums; called at the end of every row.
  void end_row() noexcept;
};

/// The target pixels' moments along one row (relative to the old centre; dy is the row's).
struct RowMoments {
  int e = 0;         ///< target pixels
  double sx = 0.0;   ///< sum of dx
  double sxx = 0.0;  ///< sum of dx^2
};

/// The interior sectors of a chunk: k_sectors of them (0: none), sector_per_unit = k_sectors / 4.
/// A non-target pixel feeds its sector only if it is a clear one, d_n <= feed_ratio * d_t
/// (KMeansTrackerParams::interior_min_reliability; 1: every non-target pixel).
struct SectorSpec {
  int k_sectors = 0;
  double sector_per_unit = 0.0;
  float feed_ratio = 1.0f;
};

/// Accumulates chunk [x0, x0 + len) of the row at dy = y - cy0 (dx = (x0 + q) - cx0): pixel q is
/// a target pixel iff d_t[q] < d_n[q]; its label is then the nearest target centre (the lowest i
/// of the least d_ti[i][q]), else kMaxTargetCentres + its diamond-angle sector (sectors.k_sectors
/// > 0, and d_n[q] <= feed_ratio * d_t[q]) or none. raw[c][q]: Y, U, V of pixel q.
void accumulate_chunk(int len, int x0, double cx0, double dy, const float* d_t, const float* d_n,
                      const float (*d_ti)[kChunk], int n, const SectorSpec& sectors, const float (*raw)[kChunk],
                      RowMoments& row, StepSums& sums) noexcept;

/// The portable implementation of accumulate_chunk.
void accumulate_chunk_portable(int len, int x0, double cx0, double dy, const float* d_t, const float* d_n,
                               const float (*d_ti)[kChunk], int n, const SectorSpec& sectors,
                               const float (*raw)[kChunk], RowMoments& row, StepSums& sums) noexcept;

/// Whether accumulate_chunk runs its AVX2 implementation on this CPU.
bool accumulate_chunk_uses_avx2() noexcept;

}  // namespace saccade::estimation::kmeans::internal
