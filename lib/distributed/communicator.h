#pragma once
/// @file The few collective operations a multi-process run needs (sharded evaluation,
/// sweeps): rank, size, barrier, all-gather and broadcast of byte strings, abort. MPI is
/// one implementation (mpi_session.h); a single process is the other, so callers never
/// branch on whether MPI is there.

#include <cstdlib>
#include <string>
#include <vector>

namespace ecodrive::distributed {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }
  /// Returns when every rank has called it (waiting ranks do not spin).
  virtual void Barrier() = 0;
  /// Every rank's `mine`, in rank order, on every rank.
  virtual std::vector<std::string> AllGather(const std::string& mine) = 0;
  /// Rank 0's `value` on every rank (the argument of the others is ignored).
  virtual std::string Broadcast(const std::string& value) = 0;
  /// Ends every rank's process with exit code `code`: an error on one rank would otherwise
  /// leave the others waiting in a collective forever.
  [[noreturn]] virtual void Abort(int code) = 0;
};

/// One process: rank 0 of 1.
class SingleProcessCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void Barrier() override {}
  std::vector<std::string> AllGather(const std::string& mine) override { return {mine}; }
  std::string Broadcast(const std::string& value) override { return value; }
  [[noreturn]] void Abort(int code) override { std::exit(code); }
};

}  // namespace ecodrive::distributed
