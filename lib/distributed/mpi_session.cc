#include "lib/distributed/mpi_session.h"

#include <chrono>
#include <climits>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifdef ECODRIVE_HAVE_MPI
#include <mpi.h>
#endif

namespace ecodrive::distributed {
namespace {

SingleProcessCommunicator& SingleProcess() {
  static SingleProcessCommunicator single;
  return single;
}

Communicator* g_active = nullptr;  // the MPI communicator while a session is initialised

#ifdef ECODRIVE_HAVE_MPI
void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed (code " + std::to_string(rc) + ")");
}

class MpiCommunicator final : public Communicator {
 public:
  static constexpr int kMessageTag = 17;  // point-to-point messages (collectives do not match tags)

  MpiCommunicator() {
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  /// Waits without spinning: a rank that finished its share sleeps between polls, so on a
  /// machine with as many cores as ranks (or fewer: --oversubscribe) it leaves its core to
  /// the ranks still working, which a busy-polling MPI_Barrier would not.
  void Barrier() override {
    MPI_Request request;
    Check(MPI_Ibarrier(MPI_COMM_WORLD, &request), "MPI_Ibarrier");
    for (int done = 0;;) {
      Check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  std::vector<std::string> AllGather(const std::string& mine) override {
    if (mine.size() > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI: message over 2 GiB");
    const int n = static_cast<int>(mine.size());
    std::vector<int> sizes(static_cast<std::size_t>(size_));
    Check(MPI_Allgather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
    std::vector<int> offsets(sizes.size());
    long long total = 0;
    for (std::size_t r = 0; r < sizes.size(); ++r) {
      offsets[r] = static_cast<int>(total);
      total += sizes[r];
      if (total > INT_MAX) throw std::runtime_error("MPI: gathered data over 2 GiB");
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    Check(MPI_Allgatherv(mine.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR,
                         MPI_COMM_WORLD),
          "MPI_Allgatherv");
    std::vector<std::string> out;
    for (std::size_t r = 0; r < sizes.size(); ++r)
      out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
    return out;
  }

  std::string Broadcast(const std::string& value) override {
    if (value.size() > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI: message over 2 GiB");
    int n = static_cast<int>(value.size());
    Check(MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string out = rank_ == 0 ? value : std::string(static_cast<std::size_t>(n), '\0');
    Check(MPI_Bcast(out.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return out;
  }

  void Send(int to, const std::string& message) override {
    if (message.size() > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI: message over 2 GiB");
    Check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, to, kMessageTag, MPI_COMM_WORLD),
          "MPI_Send");
  }

  bool TryReceive(int* from, std::string* message) override {
    int arrived = 0;
    MPI_Status status;
    Check(MPI_Iprobe(MPI_ANY_SOURCE, kMessageTag, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
    if (!arrived) return false;
    int n = 0;
    Check(MPI_Get_count(&status, MPI_CHAR, &n), "MPI_Get_count");
    message->assign(static_cast<std::size_t>(n), '\0');
    Check(MPI_Recv(message->data(), n, MPI_CHAR, status.MPI_SOURCE, kMessageTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (from) *from = status.MPI_SOURCE;
    return true;
  }

  [[noreturn]] void Abort(int code) override {
    std::cout.flush();
    std::cerr.flush();
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);  // MPI_Abort does not return; this satisfies [[noreturn]]
  }

 private:
  int rank_ = 0, size_ = 1;
};

MpiCommunicator* g_mpi = nullptr;
#endif

}  // namespace

bool LaunchedByMpiLauncher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

bool BuiltWithMpi() {
#ifdef ECODRIVE_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiSession::MpiSession(int* argc, char*** argv) {
#ifdef ECODRIVE_HAVE_MPI
  if (g_active == nullptr && LaunchedByMpiLauncher()) {
    int provided = 0;
    Check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    // Errors come back as codes (turned into exceptions) rather than aborting inside MPI.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    g_mpi = new MpiCommunicator();
    g_active = g_mpi;
  }
#else
  (void)argc;
  (void)argv;
  if (LaunchedByMpiLauncher())
    std::cerr << "ecodrive: started by an MPI launcher, but built without MPI: every rank runs as a single process\n";
#endif
}

MpiSession::~MpiSession() {
#ifdef ECODRIVE_HAVE_MPI
  if (g_mpi != nullptr) {
    g_active = nullptr;
    delete g_mpi;
    g_mpi = nullptr;
    MPI_Finalize();
  }
#endif
}

Communicator& ProcessCommunicator() { return g_active != nullptr ? *g_active : SingleProcess(); }

}  // namespace ecodrive::distributed
