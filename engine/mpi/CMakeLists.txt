# engine/mpi/: the MPI executor (mpi_executor.h), its own library so that nothing else
# includes mpi.h: built from mpi_executor.cc when CMake finds MPI, from mpi_stub.cc (which
# refuses --mpi) otherwise. Depends on engine and, when found, MPI::MPI_CXX.
if(MPI_CXX_FOUND)
  add_library(kb_engine_mpi STATIC mpi_executor.cc)
  target_link_libraries(kb_engine_mpi PUBLIC kb_engine PRIVATE MPI::MPI_CXX)
else()
  add_library(kb_engine_mpi STATIC mpi_stub.cc)
  target_link_libraries(kb_engine_mpi PUBLIC kb_engine)
endif()
target_include_directories(kb_engine_mpi PUBLIC ${PROJECT_SOURCE_DIR})
