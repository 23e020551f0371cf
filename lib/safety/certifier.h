#pragma once
/// @file Batch certification of the E actions of the vectorised environment.

#include <iosfwd>
#include <memory>
#include <vector>

#include "lib/safety/thread_pool.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {

/// Counts of what the certifier did (summed over envs after each batch, so they do not
/// depend on the thread count either).
struct CertifierStats {
  long calls = 0;
  long certified = 0, fallback_shifted = 0, fallback_linear = 0, infeasible = 0, invalid = 0, backup_brake = 0;
  long fast_path = 0, ipopt = 0;
  void Add(const CertifyResult& r);
};

/// Certifies E requests per call on a persistent thread pool with one TubeMpcWorkspace
/// per thread. Each env has its own TubeMpcState (last certified plan, warm start), and the
/// result for env e depends only on request e and state e: results are bitwise identical
/// for every thread count and scheduling.
class Certifier {
 public:
  /// @param threads worker threads (mpc.threads); clamped to [1, num_envs]
  Certifier(std::shared_ptr<const TubeMpc> mpc, int num_envs, int threads);

  const TubeMpc& mpc() const { return *mpc_; }
  int num_envs() const { return static_cast<int>(states_.size()); }
  int threads() const { return pool_.size(); }

  /// results[e] = certification of requests[e] with env e's state (requests.size() must
  /// equal num_envs(); throws std::invalid_argument otherwise).
  void CertifyBatch(const std::vector<CertifyRequest>& requests, std::vector<CertifyResult>* results);
  /// One env on the calling thread.
  CertifyResult Certify(int env, const CertifyRequest& request);

  /// Episode start of env e (forget its plan and warm start).
  void ResetEnv(int env) { states_.at(env).Reset(); }
  void ResetAll();
  const TubeMpcState& state(int env) const { return states_.at(env); }
  TubeMpcState& state(int env) { return states_.at(env); }
  const CertifierStats& stats() const { return stats_; }

  /// Every env's state and the counters, exactly (for resuming training).
  void Save(std::ostream& os) const;
  /// Throws std::runtime_error if the stream is bad or was saved with another env count.
  void Load(std::istream& is);

 private:
  std::shared_ptr<const TubeMpc> mpc_;
  std::vector<TubeMpcState> states_;
  std::vector<TubeMpcWorkspace> workspaces_;
  ThreadPool pool_;
  CertifierStats stats_;
};

}  // namespace ecodrive
