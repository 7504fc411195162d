# Google Benchmark programs: bench/*_bench.cpp each become one executable.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE saccade::systems benchmark::benchmark saccade_warnings)
endforeach()
# kmeans_tracker_bench checks its centres against a fixture in the source tree.
target_compile_definitions(kmeans_tracker_bench PRIVATE SACCADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
