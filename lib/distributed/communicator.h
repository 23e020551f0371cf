#pragma once
/// @file The few operations a multi-process run needs (sharded evaluation, sweeps): rank,
/// size, barrier, all-gather and broadcast of byte strings, point-to-point messages (work
/// handed out on demand), abort. MPI is one implementation (mpi_session.h); a single process
/// is the other, so callers never branch on whether MPI is there.

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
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
  /// Sends `message` to rank `to` (another rank). Messages from one rank to another arrive
  /// in the order sent.
  virtual void Send(int to, const std::string& message) = 0;
  /// A message some other rank sent to this one, if one has arrived (`from` = its rank);
  /// false at once otherwise.
  virtual bool TryReceive(int* from, std::string* message) = 0;
  /// Waits for the next message from any rank, sleeping between polls (so a waiting rank
  /// leaves its core to the ranks at work, which a busy-polling MPI_Recv would not).
  std::string Receive(int* from) {
    std::string message;
    while (!TryReceive(from, &message)) std::this_thread::sleep_for(kPollInterval);
    return message;
  }
  /// How long Receive and a polling caller sleep between polls: short against a work item
  /// (a rank keeps a few in hand: work_on_demand.h), rare enough (2000/s) that polling costs
  /// well under 1 % of a core.
  static constexpr std::chrono::microseconds kPollInterval{500};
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
  void Send(int, const std::string&) override { throw std::logic_error("Communicator::Send: a single process has no other rank"); }
  bool TryReceive(int*, std::string*) override { return false; }
  [[noreturn]] void Abort(int code) override { std::exit(code); }
};

}  // namespace ecodrive::distributed
