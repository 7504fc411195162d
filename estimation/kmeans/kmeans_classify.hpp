// The K-means tracker's per-pixel classification kernel (Oike et al. 2007, eq. 3-4), on one chunk
// of a search-ellipse row in the tracker's pre-scaled float feature space: the distance of every
// pixel to each target centre and to the nearest non-target centre. Two implementations with the
// same results: a portable one (the compiler vectorises its pixel loops) and an AVX2 one chosen at
// run time, which keeps each 8-pixel vector in registers across the centres and skips, per
// vector, the non-target centres that a lower bound shows cannot be the nearest (see
// classify_chunk). Internal to KMeansTracker::step; declared here so a test can hold the two to
// each other and to the exhaustive loop.
#pragma once

#include "estimation/kmeans/kmeans_state.hpp"

namespace saccade::estimation::kmeans::internal {

/// Pixels per chunk of the step's per-pixel loop.
inline constexpr int kChunk = 128;
/// Non-target centres tried first on every pixel of a chunk (the nearest by position).
inline constexpr int kFirstCentres = 4;
/// Most non-target centres (contour samples and interior centres) of one step.
inline constexpr int kMaxAllNonTargetCentres = kMaxNonTargetCentres + kMaxInteriorCentres;

/// One set of cluster centres in the scaled feature space, structure of arrays.
struct CentreArrays {
  const float* y;
  const float* u;
  const float* v;
  const float* px;
  const float* py;
};

/// Storage of up to K centres for CentreArrays (aligned, so the distance loops vectorise).
template <int K>
struct ScaledCentres {
  alignas(32) float y[K];
  alignas(32) float u[K];
  alignas(32) float v[K];
  alignas(32) float px[K];
  alignas(32) float py[K];
  [[nodiscard]] CentreArrays arrays() const noexcept { return {y, u, v, px, py}; }
};

/// Scratch of the portable classify_chunk: the pixels still undecided after the first centres.
struct ChunkScratch {
  alignas(32) float y[kChunk];
  alignas(32) float u[kChunk];
  alignas(32) float v[kChunk];
  alignas(32) float x[kChunk];
  alignas(32) float d_t[kChunk];
  alignas(32) float d_n[kChunk];
  alignas(32) int index[kChunk];
};

/// Oike et al., eq. (3)-(4) on one chunk of len pixels (scaled colour ky, ku, kv, position fx,
/// row position fy_pos; the arrays hold finite values up to len rounded up to 8, the lanes past
/// len are never read back): d_ti[i][q] the distance of pixel q to target centre i (eq. 3's
/// terms), d_t[q] their minimum, and d_n[q] the distance to the nearest of the m_all non-target
/// centres (eq. 4) wherever decided * d_t[q] < d_n[q] (with decided <= 1: every target pixel,
/// and the non-target pixels that are not clearly so); elsewhere d_n[q] is some non-target
/// distance <= decided * d_t[q], which decides the pixel (a clear non-target pixel) as the true
/// minimum would. decided = 1 is the plain classification of eq. (3)-(4). `order` lists the non-target centres, its first `first` entries (the nearest by
/// position) tried on every pixel. Every distance is the float expression
///   ((((dY^2 + dU^2) + dV^2) + dx^2) + dy^2)
/// of the scaled differences, without FMA, and a minimum does not depend on the order it is
/// taken in: d_t, d_ti, and d_n where it is exact, are bit-identical to the exhaustive loop's over
/// all centres, whichever implementation runs (classify_chunk_portable or the AVX2 one).
void classify_chunk(int len, const float* ky, const float* ku, const float* kv, const float* fx, float fy_pos,
                    const CentreArrays& tc, int n, const CentreArrays& nc, const int* order, int m_all, int first, float decided,
                    float* d_t, float* d_n, float (*d_ti)[kChunk], ChunkScratch& scratch) noexcept;

/// The portable implementation of classify_chunk: after the first centres, the pixels still
/// undecided are compacted into scratch and only they meet the other centres.
void classify_chunk_portable(int len, const float* ky, const float* ku, const float* kv, const float* fx,
                             float fy_pos, const CentreArrays& tc, int n, const CentreArrays& nc, const int* order,
                             int m_all, int first, float decided, float* d_t, float* d_n, float (*d_ti)[kChunk],
                             ChunkScratch& scratch) noexcept;

/// Whether classify_chunk runs its AVX2 implementation on this CPU.
bool classify_chunk_uses_avx2() noexcept;

}  // namespace saccade::estimation::kmeans::internal
