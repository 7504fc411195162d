// What the CPU the process runs on can execute, asked once: the one place the SIMD kernels
// (renderer, sensor, Zhao front end, K-means tracker) decide at run time whether to take their
// AVX2 path. Debian builds for generic x86-64, so a kernel compiled for AVX2 (a target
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

}  // namespace saccade::model
