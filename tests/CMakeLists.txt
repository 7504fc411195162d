# GoogleTest suites mirroring the source tree: tests/<folder>/**/*_test.cpp (plus shared
# *_support.cpp helpers) become one
# executable per library folder (saccade_<folder>_tests), each test registered with ctest.
include(GoogleTest)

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
  target_compile_definitions(saccade_${folder}_tests PRIVATE
    SACCADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SACCADE_BINARY_DIR="${PROJECT_BINARY_DIR}")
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
    target_compile_definitions(saccade_view_tests PRIVATE SACCADE_CLI="$<TARGET_FILE:saccade>")
    add_dependencies(saccade_view_tests saccade)
  endif()
endif()

add_subdirectory(apps)
if(TARGET saccade_python)
  add_subdirectory(python)
endif()
add_subdirectory(consumer)
