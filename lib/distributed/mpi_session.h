#pragma once
/// @file MPI for the `ecodrive` process: initialised only when a launcher started the
/// process (mpirun / mpiexec / srun set their rank variables), so a plain `ecodrive ...`
/// never touches MPI and runs as one process, also in builds without MPI.

#include "lib/distributed/communicator.h"

namespace ecodrive::distributed {

/// True when the environment shows an MPI launcher (OpenMPI's OMPI_COMM_WORLD_SIZE, PMIx's
/// PMIX_RANK, PMI's PMI_SIZE as set by MPICH and `srun --mpi=pmi2`).
bool LaunchedByMpiLauncher();

/// Owns MPI for the process's lifetime (one per process, in main): MPI_Init_thread
/// (funneled: only the main thread communicates) when launched by a launcher and built with
/// MPI, MPI_Finalize at destruction. Without a launcher, or built without MPI, the process
/// communicator is a SingleProcessCommunicator.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

/// The communicator of every rank of this process's job (rank 0 of 1 when MPI is not
/// active). Valid for the whole process.
Communicator& ProcessCommunicator();

/// Whether this build has MPI support compiled in.
bool BuiltWithMpi();

}  // namespace ecodrive::distributed
