# ecodrive_distributed: the process's communicator (MPI when launched by mpirun/srun and
# built with MPI, else a single process), files between local worker processes
# (sweep --jobs N), and work handed out on demand over either. Only
# mpi_session.cc sees <mpi.h>.
add_library(ecodrive_distributed mpi_session.cc work_on_demand.cc file_communicator.cc local_workers.cc)
target_include_directories(ecodrive_distributed PUBLIC ${ECODRIVE_INCLUDES})
find_package(Threads REQUIRED)
target_link_libraries(ecodrive_distributed PUBLIC Threads::Threads PRIVATE ecodrive_warnings)
if(MPI_CXX_FOUND)
  target_link_libraries(ecodrive_distributed PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ecodrive_distributed PRIVATE ECODRIVE_HAVE_MPI)
endif()
