// The paths a test reads from or runs: the repository (configs/, test data), the build folder
// and the `saccade` binary under test. Every test source sees this header first (CMake passes
// it with -include, tests/CMakeLists.txt), and the paths themselves are compiled into one small
// object per test executable (test_paths.cpp). Before, each path was a -D definition on every
// test object's command line, so a clone at another path (CI's fresh clone) missed ccache for
// every test object; now only test_paths.cpp differs between clones.
#pragma once

namespace saccade::test_support {

/// The repository's root, e.g. "/work/saccade" (no trailing '/').
[[nodiscard]] const char* source_dir();
/// The build folder the tests were built in.
[[nodiscard]] const char* binary_dir();
/// The `saccade` binary under test; "" in an executable that does not run it.
[[nodiscard]] const char* cli_path();

}  // namespace saccade::test_support

#define SACCADE_SOURCE_DIR (::saccade::test_support::source_dir())
#define SACCADE_BINARY_DIR (::saccade::test_support::binary_dir())
#define SACCADE_CLI (::saccade::test_support::cli_path())
