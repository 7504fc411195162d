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
/// (one buffer; lane l reads the plane of column c + l's filter). A kernel writes m for one-piece
/// pixels and 0 for the others, the segment ends of every pixel, and bit l of general[c / 8]
/// where pixel c + l is seen and its segment crosses texture rows (the caller takes those along
/// segment_mean). The one-channel rows take a block with such a pixel along segment_mean's
/// pieces themselves, all lanes at a time, and clear its bits.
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
void plane_row_avx512(const PlaneRow& q, float* out, float* u0, float* v0, float* u1, float* v1, std::uint8_t* general);

}  // namespace saccade::model::scene::internal
