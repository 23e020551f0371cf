#include "lib/distributed/file_communicator.h"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

namespace ecodrive::distributed {
namespace fs = std::filesystem;
namespace {

// Collectives are rare (a sweep's phases); point-to-point messages use kPollInterval.
constexpr std::chrono::milliseconds kCollectivePoll{5};
constexpr const char* kAbandoned = "abandoned";

void WriteWhole(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("file communicator: cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

bool ReadIfThere(const fs::path& p, std::string* text) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

}  // namespace

FileCommunicator::FileCommunicator(fs::path dir, int rank, int size)
    : dir_(std::move(dir)), rank_(rank), size_(size) {
  if (size < 1 || rank < 0 || rank >= size)
    throw std::invalid_argument("file communicator: rank " + std::to_string(rank) + " of " + std::to_string(size));
  fs::create_directories(dir_);
}

void FileCommunicator::Abandon(const fs::path& dir) { WriteWhole(dir / kAbandoned, ""); }

fs::path FileCommunicator::CollectivePath(long round, int rank) const {
  return dir_ / ("c" + std::to_string(round) + "." + std::to_string(rank));
}

std::string FileCommunicator::WaitAndRead(const fs::path& p) {
  std::string text;
  while (!ReadIfThere(p, &text)) {
    if (fs::exists(dir_ / kAbandoned))
      throw std::runtime_error("file communicator: the group was abandoned (another worker failed) while waiting for " +
                               p.string());
    std::this_thread::sleep_for(kCollectivePoll);
  }
  return text;
}

void FileCommunicator::Barrier() { AllGather(std::string()); }

std::vector<std::string> FileCommunicator::AllGather(const std::string& mine) {
  const long round = ++round_;
  WriteWhole(CollectivePath(round, rank_), mine);
  std::vector<std::string> all;
  for (int r = 0; r < size_; ++r) all.push_back(r == rank_ ? mine : WaitAndRead(CollectivePath(round, r)));
  return all;
}

std::string FileCommunicator::Broadcast(const std::string& value) {
  const long round = ++round_;
  if (rank_ == 0) {
    WriteWhole(CollectivePath(round, 0), value);
    return value;
  }
  return WaitAndRead(CollectivePath(round, 0));
}

void FileCommunicator::Send(int to, const std::string& message) {
  if (to < 0 || to >= size_ || to == rank_) throw std::invalid_argument("file communicator: no rank " + std::to_string(to) + " to send to");
  const long n = sent_[to]++;
  WriteWhole(dir_ / ("m" + std::to_string(rank_) + "-" + std::to_string(to) + "." + std::to_string(n)), message);
}

bool FileCommunicator::TryReceive(int* from, std::string* message) {
  for (int r = 0; r < size_; ++r) {
    if (r == rank_) continue;
    const fs::path p = dir_ / ("m" + std::to_string(r) + "-" + std::to_string(rank_) + "." + std::to_string(received_[r]));
    if (!ReadIfThere(p, message)) continue;
    ++received_[r];
    fs::remove(p);
    if (from) *from = r;
    return true;
  }
  return false;
}

void FileCommunicator::Abort(int code) {
  std::cout.flush();
  std::cerr.flush();
  ::_exit(code);
}

}  // namespace ecodrive::distributed
