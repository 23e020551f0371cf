#include "lib/loop/closed_loop_step.h"

#include <chrono>

#include "lib/control/constraint_check.h"

namespace ecodrive {
namespace {
double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The decision half of a record (the transition's verdicts come after the world step).
StepRecord Decision(double u_L, double u_s, std::optional<CertificationStatus> status, bool preview_beyond_bound,
                    double certify_ms) {
  return StepRecord{u_L, u_s, status, preview_beyond_bound, certify_ms};  // StepRecord's first five members
}
}  // namespace

ControllerInput ObserveLane(const StepWorld& world, int lane, int horizon, double* observation, double* prediction) {
  ControllerInput in;
  in.world = &world;
  in.env = lane;
  in.k = world.EpisodeStep(lane);
  in.t_s = world.model().tau * in.k;
  world.Observation(lane, observation);
  in.observation = observation;
  in.observation_dim = world.observation_dim();
  in.x = world.CarFollowingState(lane);
  if (horizon > 0) {
    world.PredictLeaderAcceleration(lane, horizon, prediction);
    in.a_p_prediction = prediction;
    in.horizon = horizon;
  }
  in.state = world.State(lane);
  in.T_hat = world.EstimatedTimeHeadway(lane);
  return in;
}

StepRecord DecisionOf(const ControllerOutput& out) {
  return Decision(out.u_rl, out.u, out.status, out.preview_beyond_bound, out.status ? 1e3 * out.solve_time_s : 0.0);
}

ClosedLoopStep::ClosedLoopStep(const ExperimentConfig& config, int lanes, bool certify)
    : ClosedLoopStep(config.mpc, lanes) {
  guard_ = KeepUpGuard(config.controllers.policy_keep_up, config.mpc.u_max);
  if (certify) certification_ = std::make_unique<CertificationStage>(config, lanes);
}

ClosedLoopStep::ClosedLoopStep(const MpcConfig& constraints, int lanes)
    : mpc_(constraints),
      guard_(KeepUpGuardConfig(), constraints.u_max),
      guarded_(static_cast<std::size_t>(lanes), 0.0),
      certified_(static_cast<std::size_t>(lanes)),
      u_s_(static_cast<std::size_t>(lanes), 0.0),
      records_(static_cast<std::size_t>(lanes)),
      inputs_(static_cast<std::size_t>(lanes)),
      outputs_(static_cast<std::size_t>(lanes)),
      observations_(static_cast<std::size_t>(lanes)),
      predictions_(static_cast<std::size_t>(lanes)),
      active_(static_cast<std::size_t>(lanes), 0) {
  batch_.info.reserve(static_cast<std::size_t>(lanes));
  batch_.finished.reserve(static_cast<std::size_t>(lanes));
}

ClosedLoopStep::~ClosedLoopStep() = default;

void ClosedLoopStep::Step(StepWorld& world, const double* u_L, const std::uint8_t* active, InactiveLanes inactive,
                          StepTally* tallies) {
  const int E = static_cast<int>(u_s_.size());
  if (guard_.enabled()) {
    for (int e = 0; e < E; ++e) {
      const auto i = static_cast<std::size_t>(e);
      guarded_[i] = u_L[e];
      if (!active[e]) continue;
      const PhysicalState p = world.State(e);
      guarded_[i] = guard_.Apply(u_L[e], p.s_p - p.s_c, p.v_c, p.v_p);
    }
    u_L = guarded_.data();
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (certification_) certification_->Certify(world, u_L, active, certified_.data());
  for (int e = 0; e < E; ++e) {
    const auto i = static_cast<std::size_t>(e);
    u_s_[i] = 0.0;  // an inactive lane: stepped with 0 or held, as `inactive` says
    if (!active[e]) continue;
    if (certification_) {
      const CertifiedAction& c = certified_[i];
      u_s_[i] = c.u_safe;
      records_[i] = Decision(u_L[e], c.u_safe, static_cast<CertificationStatus>(c.status), c.preview_beyond_bound,
                             c.solve_ms);
    } else {
      u_s_[i] = u_L[e];
      records_[i] = Decision(u_L[e], u_L[e], std::nullopt, false, 0.0);
    }
  }
  certify_seconds_ = SecondsSince(t0);
  Advance(world, active, inactive, tallies);
}

void ClosedLoopStep::Step(StepWorld& world, Controller* const* controllers, InactiveLanes inactive,
                          StepTally* tallies) {
  const int E = static_cast<int>(u_s_.size());
  for (int e = 0; e < E; ++e) {
    const auto i = static_cast<std::size_t>(e);
    u_s_[i] = 0.0;
    active_[i] = controllers[e] != nullptr;
    if (!active_[i]) continue;
    Controller& controller = *controllers[e];
    const int horizon = controller.PredictionHorizon();
    observations_[i].resize(static_cast<std::size_t>(world.observation_dim()));
    predictions_[i].resize(static_cast<std::size_t>(horizon));
    inputs_[i] = ObserveLane(world, e, horizon, observations_[i].data(), predictions_[i].data());
    const auto t0 = std::chrono::steady_clock::now();
    outputs_[i] = controller.Act(inputs_[i]);
    const double elapsed = SecondsSince(t0);
    if (outputs_[i].solve_time_s <= 0.0) outputs_[i].solve_time_s = elapsed;
    records_[i] = DecisionOf(outputs_[i]);
    u_s_[i] = outputs_[i].u;
  }
  certify_seconds_ = 0.0;
  Advance(world, active_.data(), inactive, tallies);
}

void ClosedLoopStep::Advance(StepWorld& world, const std::uint8_t* active, InactiveLanes inactive,
                             StepTally* tallies) {
  world.Step(u_s_.data(), &batch_, inactive == InactiveLanes::kHold ? active : nullptr);
  for (std::size_t e = 0; e < u_s_.size(); ++e) {
    if (!active[e]) continue;
    const StepInfo& info = batch_.info[e];
    StepRecord& r = records_[e];
    r.x_in_X = InStateSet(mpc_, info.x_before);
    r.x_next_in_X = InStateSet(mpc_, info.x_after);
    r.u_applied_in_U = InInputSet(mpc_, info.u_applied);
    if (certification_) r.w_in_W = !certification_->Monitor(static_cast<int>(e), info);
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
