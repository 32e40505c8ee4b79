# adam_mpi: evaluation over MPI (issue 8, docs/mpi.md). The wire format has no MPI in it;
# the farm (rank 0) and the worker loop (ranks >= 1) use Open MPI.
add_library(adam_mpi
  wire_format.cpp
  mpi_farm.cpp
  refine_restarts.cpp
)
target_include_directories(adam_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adam_mpi PUBLIC adam_optim adam_sim adam_core PRIVATE MPI::MPI_CXX)
