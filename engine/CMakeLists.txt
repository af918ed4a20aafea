# engine/: the experiment engine: kick conditions and their one factory (condition -> trial
# specs -> kick controller), the executor, suites and their validation, the suite runner
# (staging, markers, manifest, resume), the results schema, traces and the report. Depends on
# harness, kickstack, robot_model, stats, plotting, nlohmann-json, toml++ and NLopt (the
# discrepancy workflow's fits).
kickbench_library(kb_engine PUBLIC kb_harness kb_stats kb_plotting nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus PRIVATE NLopt::nlopt)
# The version and build type live in one generated file (written only when they change), so a
# new commit recompiles that file alone: a per-file definition would change the target's flags
# and rebuild every object of kb_engine.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
target_sources(kb_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
# The MPI executor, a library of its own (engine/mpi/CMakeLists.txt).
add_subdirectory(mpi)
# The 3-D view's page (engine/view.h): HTML, CSS and script in one file, compiled in as a string
# so that view.html needs nothing beside the binary. Generated at build time (assets/embed.cmake),
# so that editing the page rebuilds one file and does not reconfigure.
set(KB_VIEWER_CC ${CMAKE_CURRENT_BINARY_DIR}/viewer_template.cc)
add_custom_command(OUTPUT ${KB_VIEWER_CC}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.html
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer_template.cc.in -DOUTPUT=${KB_VIEWER_CC}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/assets/embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer_template.cc.in
          ${CMAKE_CURRENT_SOURCE_DIR}/assets/embed.cmake
  COMMENT "Embedding engine/assets/viewer.html")
target_sources(kb_engine PRIVATE ${KB_VIEWER_CC})
