#include "lib/safety/certifier.h"

#include <algorithm>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "lib/core/binary_io.h"

namespace ecodrive {

void CertifierStats::Add(const CertifyResult& r) {
  ++calls;
  switch (r.status) {
    case CertificationStatus::kCertified: ++certified; break;
    case CertificationStatus::kFallbackShiftedPlan: ++fallback_shifted; break;
    case CertificationStatus::kFallbackLinearFeedback: ++fallback_linear; break;
    case CertificationStatus::kInfeasible: ++infeasible; break;
    case CertificationStatus::kInvalidInput: ++invalid; break;
    case CertificationStatus::kBackupBrake: ++backup_brake; break;
  }
  fast_path += r.fast_path ? 1 : 0;
  ipopt += r.ipopt_used ? 1 : 0;
}

Certifier::Certifier(std::shared_ptr<const TubeMpc> mpc, int num_envs, int threads)
    : mpc_(std::move(mpc)),
      states_(std::max(0, num_envs)),
      workspaces_(std::clamp(threads, 1, std::max(1, num_envs))),
      pool_(std::clamp(threads, 1, std::max(1, num_envs))) {
  if (!mpc_) throw std::invalid_argument("Certifier: null TubeMpc");
  if (num_envs < 1) throw std::invalid_argument("Certifier: num_envs must be >= 1");
}

void Certifier::CertifyBatch(const std::vector<CertifyRequest>& requests,
                             std::vector<CertifyResult>* results) {
  if (static_cast<int>(requests.size()) != num_envs()) {
    throw std::invalid_argument("Certifier::CertifyBatch: " + std::to_string(requests.size()) +
                                " requests for " + std::to_string(num_envs()) + " envs");
  }
  results->resize(requests.size());
  pool_.Run(num_envs(), [&](int e, int worker) {
    (*results)[e] = mpc_->Certify(requests[e], states_[e], workspaces_[worker]);
  });
  for (const auto& r : *results) stats_.Add(r);
}

CertifyResult Certifier::Certify(int env, const CertifyRequest& request) {
  CertifyResult r = mpc_->Certify(request, states_.at(env), workspaces_[0]);
  stats_.Add(r);
  return r;
}

void Certifier::ResetAll() {
  for (auto& s : states_) s.Reset();
}

namespace {
constexpr std::uint64_t kCertifierMagic = 0x45434f4345525432ULL;  // "ECOCERT2" (brake backup, preview memory)
}

void Certifier::Save(std::ostream& os) const {
  namespace io = binary_io;
  io::Write(os, kCertifierMagic);
  io::Write<std::int32_t>(os, num_envs());
  for (long v : {stats_.calls, stats_.certified, stats_.fallback_shifted, stats_.fallback_linear,
                 stats_.infeasible, stats_.invalid, stats_.backup_brake, stats_.fast_path, stats_.ipopt})
    io::Write<std::int64_t>(os, v);
  for (const auto& s : states_) s.Save(os);
}

void Certifier::Load(std::istream& is) {
  namespace io = binary_io;
  constexpr const char* kWhat = "Certifier::Load";
  if (io::Read<std::uint64_t>(is, kWhat) != kCertifierMagic) throw std::runtime_error("Certifier::Load: bad magic");
  const auto e = io::Read<std::int32_t>(is, kWhat);
  if (e != num_envs()) {
    throw std::runtime_error("Certifier::Load: saved with " + std::to_string(e) + " envs, have " +
                             std::to_string(num_envs()));
  }
  CertifierStats st;
  for (long* v : {&st.calls, &st.certified, &st.fallback_shifted, &st.fallback_linear, &st.infeasible,
                  &st.invalid, &st.backup_brake, &st.fast_path, &st.ipopt})
    *v = io::Read<std::int64_t>(is, kWhat);
  std::vector<TubeMpcState> states(num_envs());
  for (auto& s : states) s.Load(is);
  states_.swap(states);
  stats_ = st;
}

}  // namespace ecodrive
