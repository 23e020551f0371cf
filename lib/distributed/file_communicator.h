#pragma once
/// @file A Communicator between processes of one machine (or any sharing a directory) that
/// exchange small files: `ecodrive sweep --jobs N` without MPI (local_workers.h). Every
/// message is a file written under a temporary name and renamed, so a reader never sees
/// half of one; waiting ranks poll with sleeps. Meant for rare, small exchanges (a sweep's
/// phase barriers, its attempt id, work requests), not for bulk data.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "lib/distributed/communicator.h"

namespace ecodrive::distributed {

class FileCommunicator final : public Communicator {
 public:
  /// `dir`: the group's directory, the same for every rank, new for every run of the group
  /// (created if needed).
  FileCommunicator(std::filesystem::path dir, int rank, int size);

  /// Marks the group in `dir` abandoned (a rank died): every wait of its ranks, now or later,
  /// throws std::runtime_error instead of waiting for the dead rank forever.
  static void Abandon(const std::filesystem::path& dir);

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void Barrier() override;
  std::vector<std::string> AllGather(const std::string& mine) override;
  std::string Broadcast(const std::string& value) override;
  void Send(int to, const std::string& message) override;
  bool TryReceive(int* from, std::string* message) override;
  /// Exits this process with `code` (the group's supervisor then stops the others).
  [[noreturn]] void Abort(int code) override;

 private:
  std::filesystem::path CollectivePath(long round, int rank) const;
  std::string WaitAndRead(const std::filesystem::path& p);

  std::filesystem::path dir_;
  int rank_, size_;
  long round_ = 0;                    // collectives so far (the same count on every rank)
  std::map<int, long> sent_, received_;  // messages so far to / from each rank
};

}  // namespace ecodrive::distributed
