# apps/: the `kickbench` command line. May depend on everything.
file(GLOB KB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(kickbench ${KB_APP_SOURCES})
target_link_libraries(kickbench PRIVATE kb_engine kb_engine_mpi kb_harness kb_kickstack kb_robot_model kb_stats
  kb_plotting CLI11::CLI11 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus TBB::tbb)
target_compile_definitions(kickbench PRIVATE KICKBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# The binary lives at build/kickbench, the path the docs and checks use.
set_target_properties(kickbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
