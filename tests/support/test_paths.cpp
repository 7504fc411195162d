// The paths of test_paths.hpp, from definitions CMake gives this file alone (tests/CMakeLists.txt).
#include "tests/support/test_paths.hpp"

namespace saccade::test_support {

const char* source_dir() { return SACCADE_TEST_SOURCE_DIR; }
const char* binary_dir() { return SACCADE_TEST_BINARY_DIR; }
const char* cli_path() { return SACCADE_TEST_CLI; }

}  // namespace saccade::test_support
