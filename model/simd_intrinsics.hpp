// <immintrin.h> for the SIMD kernels compiled with target attributes (model/cpu_features.hpp
// says which run). GCC 12's AVX-512 intrinsics start from _mm512_undefined_*() and then warn
// that it may be used uninitialised once inlined (GCC bug 105593, fixed in GCC 13); the
// warning is a diagnostic at the header's lines, so it is silenced for those lines only. Include
// this before any header that includes <immintrin.h> itself.
#pragma once

#if defined(__x86_64__)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif
