# Multi-process tests: the real binary as N local worker processes (sweep --jobs N), and
# under a real `mpirun --oversubscribe -n 2` when built with MPI.
ecodrive_add_test(local_workers_tests SOURCES file_communicator_test.cc sweep_local_jobs_test.cc
  LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run ecodrive_core)
add_dependencies(local_workers_tests ecodrive)
if(MPI_CXX_FOUND)
  # A small MPI program running the work hand-out alone (work_on_demand_test.cc).
  add_executable(on_demand_probe on_demand_probe.cc)
  target_link_libraries(on_demand_probe PRIVATE ecodrive_distributed ecodrive_warnings)
  ecodrive_add_test(distributed_tests SOURCES sharded_evaluation_test.cc sweep_mpi_test.cc work_on_demand_test.cc
    LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run ecodrive_core)
  target_compile_definitions(distributed_tests PRIVATE ECODRIVE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(distributed_tests ecodrive on_demand_probe)
endif()
