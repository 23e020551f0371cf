#include "lib/sweep/sweep_ledger.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "lib/config/config_error.h"
#include "lib/run/atomic_file.h"

namespace ecodrive {
namespace fs = std::filesystem;

SweepLedger::SweepLedger(fs::path out_dir, std::string attempt)
    : state_(out_dir / ".sweep"), out_(std::move(out_dir)), attempt_(std::move(attempt)) {}

SweepLedger::~SweepLedger() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

std::string SweepLedger::NewAttemptId() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return std::to_string(ns) + "-" + std::to_string(::getpid());
}

void SweepLedger::OpenAsCoordinator() {
  fs::create_directories(state_ / "claims");
  fs::create_directories(state_ / "done");
  fs::create_directories(state_ / "spec");
  fs::create_directories(out_ / "logs");
  const fs::path lock = state_ / "lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw std::runtime_error("sweep: cannot open '" + lock.string() + "': " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw std::runtime_error("sweep: another `ecodrive sweep` is running on '" + out_.string() + "' (" +
                             lock.string() + " is locked)");
  for (const auto& e : fs::directory_iterator(state_ / "claims"))
    if (e.path().filename() != attempt_) fs::remove_all(e.path());
  fs::create_directories(state_ / "claims" / attempt_);
}

std::string SweepLedger::Key(const SweepJob& job) {
  std::string k = job.id;
  for (char& c : k)
    if (c == '/') c = '+';
  return k;
}

fs::path SweepLedger::ClaimPath(const SweepJob& job) const { return state_ / "claims" / attempt_ / Key(job); }
fs::path SweepLedger::LogPath(const SweepJob& job) const { return out_ / "logs" / (Key(job) + ".log"); }

bool SweepLedger::IsDone(const SweepJob& job) const {
  const std::string want = job.Description();
  // A finished job, and a started training run (it would resume under the other config);
  // an unfinished evaluation or report is simply redone with the new description.
  for (const char* kind : {"spec", "done"}) {
    if (std::string(kind) == "spec" && job.kind != SweepJob::Kind::kTrain) continue;
    const fs::path p = state_ / kind / Key(job);
    if (fs::exists(p) && ReadFileBytes(p) != want)
      throw ConfigError("sweep: job '" + job.id + "' in '" + out_.string() +
                        "' was made by a different job description (the sweep file changed); remove " +
                        (out_ / job.id).string() + " and " + p.string() + " to redo it, or use another --out.\nnow:\n" +
                        want + "then:\n" + ReadFileBytes(p));
  }
  return fs::exists(state_ / "done" / Key(job));
}

bool SweepLedger::Claim(const SweepJob& job, int rank) {
  const fs::path p = ClaimPath(job);
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw std::runtime_error("sweep: cannot create claim '" + p.string() + "': " + std::strerror(errno));
  }
  const std::string who = std::to_string(rank) + " " + std::to_string(::getpid()) + "\n";
  const bool ok = ::write(fd, who.data(), who.size()) == static_cast<ssize_t>(who.size());
  ::close(fd);
  if (!ok) throw std::runtime_error("sweep: cannot write claim '" + p.string() + "'");
  const fs::path spec = state_ / "spec" / Key(job);
  if (!fs::exists(spec) || job.kind != SweepJob::Kind::kTrain) WriteFileAtomically(spec, job.Description());
  return true;
}

void SweepLedger::MarkDone(const SweepJob& job) const {
  WriteFileAtomically(state_ / "done" / Key(job), job.Description());
}

}  // namespace ecodrive
