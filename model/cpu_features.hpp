// What the CPU the process runs on can execute, asked once: the one place the SIMD kernels
// (renderer, sensor, Zhao front end, K-means tracker) decide at run time whether to take their
// AVX2 (or AVX-512) path. Debian builds for generic x86-64, so a kernel compiled for AVX2 (a target
// attribute or clone) may only run where the CPU reports it.
#pragma once

namespace saccade::model {

/// Whether the CPU executes AVX2 (false off x86-64).
[[nodiscard]] inline bool cpu_has_avx2() noexcept {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
#else
  return false;
#endif
}

/// Whether the CPU executes AVX2 and FMA (the kernels whose arithmetic uses fused multiply-adds).
[[nodiscard]] inline bool cpu_has_avx2_fma() noexcept {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool has = cpu_has_avx2() && __builtin_cpu_supports("fma") != 0;
  return has;
#else
  return false;
#endif
}

/// Whether the CPU executes AVX-512 F, DQ, BW and VL (x86-64-v4, every AVX-512 CPU since
/// Skylake-SP): the 16-lane kernels (the renderer's mosaic rows, the sensor). It implies AVX2
/// and FMA.
[[nodiscard]] inline bool cpu_has_avx512() noexcept {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool has = cpu_has_avx2_fma() && __builtin_cpu_supports("avx512f") != 0 &&
                          __builtin_cpu_supports("avx512dq") != 0 && __builtin_cpu_supports("avx512bw") != 0 &&
                          __builtin_cpu_supports("avx512vl") != 0;
  return has;
#else
  return false;
#endif
}

}  // namespace saccade::model
