# GoogleTest suites mirroring the source tree: tests/<folder>/**/*_test.cpp (plus shared
# *_support.cpp helpers) become one
# executable per library folder (saccade_<folder>_tests), each test registered with ctest.
include(GoogleTest)

# The paths tests use (tests/support/test_paths.hpp): known to one object per executable only,
# so that every other test object is the same on any clone and ccache reuses it across paths.
function(saccade_test_paths target)
  target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/test_paths.cpp)
  target_compile_options(${target} PRIVATE -include ${PROJECT_SOURCE_DIR}/tests/support/test_paths.hpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  if(TARGET saccade)
    set(cli "$<TARGET_FILE:saccade>")
  else()
    set(cli "")
  endif()
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/tests/support/test_paths.cpp TARGET_DIRECTORY ${target} PROPERTY
    COMPILE_DEFINITIONS SACCADE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SACCADE_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SACCADE_TEST_CLI="${cli}")
endfunction()

function(saccade_test_suite folder)
  # *_support.cpp: shared test helpers that must exist once per executable.
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_support.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(saccade_${folder}_tests ${sources})
  target_link_libraries(saccade_${folder}_tests PRIVATE saccade::${folder} ${ARGN}
    GTest::gtest GTest::gmock GTest::gtest_main saccade_warnings)
  saccade_test_paths(saccade_${folder}_tests)
  gtest_discover_tests(saccade_${folder}_tests
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${folder})
endfunction()

saccade_test_suite(model)
saccade_test_suite(estimation)
saccade_test_suite(controllers)
saccade_test_suite(identification)
saccade_test_suite(verification)
saccade_test_suite(hw)
saccade_test_suite(systems)
saccade_test_suite(view)
# The allocation counter of the tracker's first-frame test.
target_sources(saccade_estimation_tests PRIVATE hw/allocation_counter_support.cpp)
if(TARGET saccade_view_tests)
  # The HTTP client of the endpoint tests, the allocation counter of the publishing-path test,
  # and the saccade binary the run tests start.
  target_sources(saccade_view_tests PRIVATE hw/allocation_counter_support.cpp)
  target_link_libraries(saccade_view_tests PRIVATE PkgConfig::HTTPLIB)
  if(TARGET saccade)
    add_dependencies(saccade_view_tests saccade)
  endif()
endif()

add_subdirectory(apps)
if(TARGET saccade_python)
  add_subdirectory(python)
endif()
add_subdirectory(consumer)
