#include "lib/loop/closed_loop_step.h"

#include <chrono>

#include "lib/control/constraint_check.h"

namespace ecodrive {

ClosedLoopStep::ClosedLoopStep(const ExperimentConfig& config, int lanes, bool certify)
    : mpc_(config.mpc),
      certification_(certify ? std::make_unique<CertificationStage>(config, lanes) : nullptr),
      certified_(static_cast<std::size_t>(lanes)),
      u_s_(static_cast<std::size_t>(lanes), 0.0),
      records_(static_cast<std::size_t>(lanes)) {
  batch_.info.reserve(static_cast<std::size_t>(lanes));
  batch_.finished.reserve(static_cast<std::size_t>(lanes));
}

ClosedLoopStep::~ClosedLoopStep() = default;

void ClosedLoopStep::Step(VecWorld& world, const double* u_L, const std::uint8_t* active, InactiveLanes inactive,
                          StepTally* tallies) {
  const int E = static_cast<int>(u_s_.size());
  const auto t0 = std::chrono::steady_clock::now();
  if (certification_) certification_->Certify(world, u_L, active, certified_.data());
  for (int e = 0; e < E; ++e) {
    if (!active[e]) u_s_[e] = 0.0;  // stepped with 0 or held, as `inactive` says
    else u_s_[e] = certification_ ? certified_[e].u_safe : u_L[e];
  }
  certify_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  world.Step(u_s_.data(), &batch_, inactive == InactiveLanes::kHold ? active : nullptr);
  for (int e = 0; e < E; ++e) {
    if (!active[e]) continue;
    const StepInfo& info = batch_.info[static_cast<std::size_t>(e)];
    StepRecord& r = records_[static_cast<std::size_t>(e)];
    r = StepRecord{};
    r.u_L = u_L[e];
    r.u_s = u_s_[e];
    r.x_in_X = InStateSet(mpc_, info.x_before);
    r.x_next_in_X = InStateSet(mpc_, info.x_after);
    r.u_applied_in_U = InInputSet(mpc_, info.u_applied);
    if (certification_) {
      const CertifiedAction& c = certified_[static_cast<std::size_t>(e)];
      r.status = static_cast<CertificationStatus>(c.status);
      r.preview_beyond_bound = c.preview_beyond_bound;
      r.certify_ms = c.solve_ms;
      r.w_in_W = !certification_->Monitor(e, info);
    }
    if (tallies) tallies[e].Add(r);
  }
}

void ClosedLoopStep::ResetLane(int lane) {
  if (certification_) certification_->ResetEnv(lane);
}

void ClosedLoopStep::Save(std::ostream& out) const {
  if (certification_) certification_->Save(out);
}

void ClosedLoopStep::Load(std::istream& in) {
  if (certification_) certification_->Load(in);
}

}  // namespace ecodrive
