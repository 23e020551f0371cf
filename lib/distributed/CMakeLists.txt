# ecodrive_distributed: the process's communicator (MPI when launched by mpirun/srun and
# built with MPI, else a single process). Only mpi_session.cc sees <mpi.h>.
add_library(ecodrive_distributed mpi_session.cc)
target_include_directories(ecodrive_distributed PUBLIC ${ECODRIVE_ROOT})
target_link_libraries(ecodrive_distributed PRIVATE ecodrive_warnings)
if(MPI_CXX_FOUND)
  target_link_libraries(ecodrive_distributed PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ecodrive_distributed PRIVATE ECODRIVE_HAVE_MPI)
endif()
