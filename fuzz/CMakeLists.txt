# fuzz/: libFuzzer targets, one per reader (docs/testing.md, `make fuzz`). Built only with
# -DKICKBENCH_FUZZ=ON and clang; the libraries are then compiled with
# -fsanitize=fuzzer-no-link,address,undefined (the Makefile's FUZZ_FLAGS) and each target links
# libFuzzer's main with -fsanitize=fuzzer.
set(KB_FUZZ_TARGETS
  suite robot_sidecar robot_urdf keyframe_kick pt2_parameters stats_csv step_responses
  measured_kicks joint_log ball_track effects measured_plan gate_file demonstration kmc cli)
add_custom_target(fuzz_targets)
foreach(name ${KB_FUZZ_TARGETS})
  add_executable(${name}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE kb_apps)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name}_fuzz PRIVATE KICKBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzz_targets ${name}_fuzz)
endforeach()
