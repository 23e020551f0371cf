# Multi-process tests: the real binary under a real `mpirun --oversubscribe -n 2`.
if(MPI_CXX_FOUND)
  ecodrive_add_test(distributed_tests SOURCES sharded_evaluation_test.cc sweep_mpi_test.cc LIBS ecodrive_experiment ecodrive_core)
  target_compile_definitions(distributed_tests PRIVATE ECODRIVE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(distributed_tests ecodrive)
endif()
