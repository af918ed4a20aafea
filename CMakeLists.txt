# kickbench: a Bullet-backed Monte Carlo evaluation harness for NAO kick motions.
# One library target per folder; the allowed dependencies of each are declared in that
# folder's CMakeLists.txt (see docs/architecture.md).
cmake_minimum_required(VERSION 3.25)
project(kickbench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

# Third-party packages, all from Debian (scripts/install_deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # Boost.Math is header-only
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)   # double precision
find_package(urdfdom REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)           # derivative-free fits (engine/discrepancy)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# Optional: the MPI executor (engine/mpi/, `--mpi`; docs/mpi.md) when OpenMPI is installed.
set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only, no MPI-2 C++ bindings
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  message(STATUS "MPI ${MPI_CXX_VERSION} found: kickbench --mpi is built; mpiexec ${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "MPI not found: kickbench --mpi refuses (install libopenmpi-dev openmpi-bin)")
endif()

# Where the binaries find the robot description and other data at run time unless told
# otherwise (--robot, KICKBENCH_DATA_DIR). The project never reads ../shared at run time.
set(KICKBENCH_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# Code version and build type, written into every result file's context block.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE KICKBENCH_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT KICKBENCH_GIT_VERSION)
  set(KICKBENCH_GIT_VERSION "unknown")
endif()

# kickbench_library(NAME PUBLIC deps... PRIVATE deps...): the library of the calling folder,
# built from every .cc in it (an interface library while the folder has none yet).
function(kickbench_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC})
  endif()
endfunction()

add_subdirectory(text)
add_subdirectory(stats)
add_subdirectory(plotting)
add_subdirectory(robot_model)
add_subdirectory(kickstack)
add_subdirectory(harness)
add_subdirectory(engine)
add_subdirectory(apps)
add_subdirectory(battery)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)

# libFuzzer targets of every reader (fuzz/; `make fuzz` builds them with clang in build-fuzz).
option(KICKBENCH_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang and -fsanitize=fuzzer-no-link)" OFF)
if(KICKBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
