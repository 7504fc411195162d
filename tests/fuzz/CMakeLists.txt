# libFuzzer targets (docs/fuzzing.md): one executable per parser of outside bytes, built only
# with -DSACCADE_FUZZ=ON in a clang build folder of its own (scripts/fuzz.sh). Each links the
# library that owns its parser; `saccade_fuzzers` builds them all and nothing else.
add_custom_target(saccade_fuzzers)

function(saccade_fuzzer name)
  add_executable(${name} ${name}.cpp fuzz_support.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} saccade_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SACCADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(saccade_fuzzers ${name})
endfunction()

saccade_fuzzer(fuzz_experiment_config saccade::systems)
saccade_fuzzer(fuzz_run_config saccade::systems)
saccade_fuzzer(fuzz_verify_config saccade::verification)
saccade_fuzzer(fuzz_motor_log saccade::identification)
saccade_fuzzer(fuzz_ptu_log saccade::identification)
saccade_fuzzer(fuzz_lens_dataset saccade::identification)
saccade_fuzzer(fuzz_pan_tilt_angles saccade::identification)
saccade_fuzzer(fuzz_calibration_yaml saccade::identification)
saccade_fuzzer(fuzz_run_log saccade::hw)
saccade_fuzzer(fuzz_ptu_reply saccade::hw)
saccade_fuzzer(fuzz_dynamixel_status saccade::hw)
saccade_fuzzer(fuzz_visca_reply saccade::hw)
saccade_fuzzer(fuzz_camera_uri saccade::hw)
saccade_fuzzer(fuzz_pan_tilt_uri saccade::hw)
