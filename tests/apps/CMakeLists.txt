# End-to-end tests of the `saccade` command line (exit codes and error messages).
file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(sources AND TARGET saccade)
  add_executable(saccade_apps_tests ${sources})
  # saccade::identification writes the rendered hand-eye dataset the CLI test runs on.
  target_link_libraries(saccade_apps_tests PRIVATE GTest::gtest GTest::gtest_main saccade_warnings saccade::identification)
  target_compile_definitions(saccade_apps_tests PRIVATE
    SACCADE_CLI="$<TARGET_FILE:saccade>"
    SACCADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(saccade_apps_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(saccade_apps_tests saccade)
  gtest_discover_tests(saccade_apps_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS apps)
endif()
