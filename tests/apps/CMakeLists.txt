# End-to-end tests of the `saccade` command line (exit codes and error messages).
file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(sources AND TARGET saccade)
  add_executable(saccade_apps_tests ${sources})
  # saccade::identification writes the rendered hand-eye dataset the CLI test runs on.
  target_link_libraries(saccade_apps_tests PRIVATE GTest::gtest GTest::gtest_main saccade_warnings saccade::identification)
  saccade_test_paths(saccade_apps_tests)
  add_dependencies(saccade_apps_tests saccade)
  gtest_discover_tests(saccade_apps_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS apps)
endif()
