// Whether this test binary is instrumented (AddressSanitizer: the CI's sanitizer stage,
// scripts/test.sh). An instrumented build runs several times slower, so a test whose assertions
// are about keeping up with the wall clock (a 30 Hz loop against renderers on two cores) cannot
// hold there; such a test skips itself, saying why, and runs in the Release suite. The compilers
// tell it (__SANITIZE_ADDRESS__, clang's __has_feature), so no build flag is needed.
#pragma once

namespace saccade::test_support {

#if defined(__SANITIZE_ADDRESS__)
#define SACCADE_TEST_INSTRUMENTED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SACCADE_TEST_INSTRUMENTED 1
#endif
#endif

#if defined(SACCADE_TEST_INSTRUMENTED)
inline constexpr bool kInstrumentedBuild = true;
#else
inline constexpr bool kInstrumentedBuild = false;
#endif

}  // namespace saccade::test_support
