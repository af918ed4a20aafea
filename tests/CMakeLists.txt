# tests/: GoogleTest, one executable per folder it mirrors.
include(GoogleTest)
# Every test executable and the binary the CLI tests run (what ctest needs; `make sanitize`
# builds this and no benchmarks).
add_custom_target(all_tests)
function(kickbench_test_folder folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  set(target ${folder}_tests)
  add_executable(${target} ${srcs})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    KICKBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    KICKBENCH_BINARY="$<TARGET_FILE:kickbench>")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  add_dependencies(all_tests ${target})
endfunction()

kickbench_test_folder(text kb_text)
kickbench_test_folder(stats kb_stats)
kickbench_test_folder(plotting kb_plotting)
kickbench_test_folder(robot_model kb_robot_model)
kickbench_test_folder(kickstack kb_kickstack)
kickbench_test_folder(harness kb_harness)
kickbench_test_folder(engine kb_engine)
kickbench_test_folder(battery kb_battery)
# libpng: the view test decodes Chromium's screenshots (tests/apps/view_cli_test.cc).
find_package(PNG REQUIRED)
kickbench_test_folder(apps kb_harness kb_stats nlohmann_json::nlohmann_json PNG::PNG)

# The command-line tests run the real binary; the MPI ones (mpi_cli_test.cc) with mpirun when
# the build has MPI, and skip otherwise.
if(TARGET apps_tests)
  add_dependencies(apps_tests kickbench)
  add_dependencies(all_tests kickbench)
  if(MPI_CXX_FOUND)
    target_compile_definitions(apps_tests PRIVATE KICKBENCH_HAVE_MPI=1 KICKBENCH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  else()
    target_compile_definitions(apps_tests PRIVATE KICKBENCH_HAVE_MPI=0 KICKBENCH_MPIEXEC="")
  endif()
endif()
