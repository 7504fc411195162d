// One image row of fast mode's background line integral (plane_line_integral.hpp), as the
// SIMD kernels see it: what integrate_plane hands its AVX2 and AVX-512 rows, and the constants
// of the segment cut they share with its portable loops. Internal to plane_line_integral.cpp
// and plane_row_avx512.cpp.
#pragma once

#include <cstdint>

namespace saccade::model::scene::internal {

/// A piece of a segment is taken along its middle row while it crosses fewer texture rows than
/// this: a slanted piece and its middle row differ in where they cross a horizontal edge by at
/// most one row, under a defocus disc of about a texel (docs/renderer.md, "Fast mode").
inline constexpr float kMaxPieceRows = 2.0f;
/// At most 8 pieces (a pixel sweeping more than 16 texture rows in one exposure takes each
/// piece along its middle row), like the reference's 8 sub-exposures of the shipped configs.
inline constexpr int kMaxPieces = 8;
/// The row buffers' padding: whole blocks of the widest kernel (16 floats, AVX-512).
inline constexpr int kRowBlock = 16;

/// The row for a SIMD kernel: the same segment ends, one-piece test, indices and weights as the
/// portable loop in integrate_plane, and the prefix-sum loads as gathers from the three planes
/// (one buffer; lane l reads the plane of column c + l's filter) or, for the RGBA table, as
/// 32-byte loads a pixel. A kernel writes every pixel of the row: a seen pixel whose segment
/// crosses texture rows is taken along segment_mean's pieces in the kernel (the one-channel rows
/// all lanes of its block at a time, the RGBA row that pixel's four channels at a time), an
/// unseen pixel is 0.
struct PlaneRow {
  const float* h0;  // row-major 3 x 3 maps pixel ray -> homogeneous texture point
  const float* h1;
  const float* x;  // ray (x, y, 1) of each pixel
  const float* y;
  int n;                      // pixels computed: a multiple of kRowBlock (the buffers are padded)
  int width;                  // pixels of the image row (<= n; the RGBA row writes only these)
  const float* base;          // planes() data
  std::int32_t offset[2];     // plane start (floats) of even and odd columns' channels
  std::int32_t stride;        // floats from one padded row to the next
  std::int32_t floats;        // floats in base (the one-channel rows' window loads stay below)
  float cols, rows, limit, shade, min_w, max_piece_rows;
  std::int32_t last_i, last_j;
};

/// Whether plane_row_avx512 can run on this CPU (model::cpu_has_avx512).
bool plane_row_avx512_available();

/// The one-channel (Bayer mosaic) row 16 pixels at a time with AVX-512: the AVX2 row's arithmetic
/// on twice the lanes (its reciprocal estimate has 14 bits where AVX2's has 12, both refined by
/// one Newton step, so the two agree to float rounding, not bit for bit).
/// @throws std::logic_error where plane_row_avx512_available() is false.
void plane_row_avx512(const PlaneRow& q, float* out);

}  // namespace saccade::model::scene::internal
