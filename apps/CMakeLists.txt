# apps/: the `kickbench` command line. May depend on everything. The commands are a library
# (kb_apps: every .cc but main.cc) so the command-line fuzz target (fuzz/) runs the same code.
file(GLOB KB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM KB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(kb_apps STATIC ${KB_APP_SOURCES})
target_include_directories(kb_apps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kb_apps PUBLIC kb_engine kb_engine_mpi kb_harness kb_kickstack kb_robot_model kb_stats
  kb_plotting CLI11::CLI11 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus TBB::tbb)
add_executable(kickbench ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
target_link_libraries(kickbench PRIVATE kb_apps)
# The binary lives at build/kickbench, the path the docs and checks use.
set_target_properties(kickbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
