#include "lib/cosim/cav_agent.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/control/constraint_check.h"
#include "lib/loop/closed_loop_step.h"
#include "lib/safety/brake_backup.h"
#include "lib/world/observation.h"
#include "lib/world/vehicle.h"

namespace ecodrive::cosim {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSpeedLimitTol = 1e-6;    // m/s: rounding of the speed SUMO applies
// m/s²: the certifier changed the RL action at all. Only the committed `interventions` column
// of cases.csv counts by it (its values are fixed by issue 22's bitwise references); the
// intervention of every output, kInterventionThreshold, is `interventions_above_0.1`.
constexpr double kActionChangedTol = 1e-3;
}  // namespace

CavAgent::CavAgent(std::string id, const CavContext* context, Controller* controller, double depart_s)
    : id_(std::move(id)), ctx_(context), controller_(controller) {
  controller_->ResetMemory();
  ctx_->estimator->Reset(&estimator_state_);
  if (ctx_->sets) monitor_ = std::make_unique<TubeMonitor>(*ctx_->sets);
  case_.run = ctx_->run;
  case_.controller = ctx_->controller;
  case_.cav = id_;
  case_.depart_s = depart_s;
  case_.min_gap = kNaN;
  case_.min_ttc = std::numeric_limits<double>::infinity();
  prediction_.assign(static_cast<std::size_t>(std::max(1, controller_->PredictionHorizon())), 0.0);
  observation_.assign(static_cast<std::size_t>(ctx_->observation_dim), 0.0);
}

void CavAgent::RecordCollision(const std::string& other, bool as_collider) {
  collision_now_ = true;
  const std::string key = (as_collider ? "c:" : "v:") + other;
  if (std::find(collided_with_.begin(), collided_with_.end(), key) != collided_with_.end()) return;
  collided_with_.push_back(key);  // one collision per partner (SUMO repeats it while they overlap)
  ++(as_collider ? case_.collisions : case_.collisions_hit);
}

bool CavAgent::BrakeSaves(double gap, double v_c, double v_p) const {
  const MpcConfig& mpc = ctx_->config->mpc;
  return BrakeBackupMinGap(gap, v_c, v_p, mpc.u_min, mpc.leader_decel_max, ctx_->model.tau) >
         ctx_->config->world.dynamics.collision_gap;
}

void CavAgent::AccountTransition(const CavObservation& now, const Eigen::Vector2d& x_now) {
  const double tau = ctx_->model.tau;
  const CavObservation& p = prev_.obs;
  const double a_real = (now.v_c - p.v_c) / tau;
  cav_account_.Add(ctx_->energy.Power(p.v_c, a_real), tau, now.odometer - p.odometer);
  case_.max_accel_error = std::max(case_.max_accel_error, std::abs(a_real - prev_.u));
  if (!p.follower.id.empty() && p.follower.id == now.follower.id) {
    const double a_h = (now.v_h - p.v_h) / tau;
    follower_account_.Add(ctx_->energy.Power(p.v_h, a_h), tau, tau * p.v_h + 0.5 * tau * tau * a_h);
    ctx_->estimator->Update(&estimator_state_, p.v_h, p.follower.gap, p.v_c, now.v_h);
  }
  const bool same_real_leader = prev_.real_leader && p.leader.id == now.leader.id;
  if (same_real_leader && BrakeSaves(p.leader.gap, p.v_c, p.v_p) && !BrakeSaves(now.leader.gap, now.v_c, now.v_p))
    ++case_.savable_lost;
  // The step of the last decision ends here: a transition of the car-following pair only if
  // the leader stayed the same real vehicle (a cut-in or cut-out starts another pair).
  StepRecord& step = prev_.step;
  step.judged = same_real_leader;
  if (same_real_leader) {
    const MpcConfig& mpc = ctx_->config->mpc;
    step.x_in_X = InStateSet(mpc, prev_.x);
    step.x_next_in_X = InStateSet(mpc, x_now);
    if (monitor_) step.w_in_W = monitor_->Record(prev_.x, prev_.u, prev_.ap0, x_now).inside;
  }
  case_.tally.Add(step);
}

CavEvent CavAgent::NewEvent(const CavObservation& now, const Eigen::Vector2d& x_now, std::string kind,
                            std::string old_id, std::string new_id, double old_gap, double new_gap, double v_new,
                            std::string reset) const {
  CavEvent e;
  e.run = ctx_->run;
  e.cav = id_;
  e.t_s = now.t_s;
  e.kind = std::move(kind);
  e.old_id = std::move(old_id);
  e.new_id = std::move(new_id);
  e.old_gap = old_gap;
  e.new_gap = new_gap;
  e.v_c = now.v_c;
  e.v_new = v_new;
  e.x1 = x_now(0);
  e.x2 = x_now(1);
  e.in_X = InStateSet(ctx_->config->mpc, x_now);
  e.reset = std::move(reset);
  return e;
}

void CavAgent::DetectChanges(const CavObservation& now, const Eigen::Vector2d& x_now, double gap_now) {
  const CosimConfig& c = ctx_->config->cosim;
  const double tau = ctx_->model.tau;
  const CavObservation& p = prev_.obs;
  const double old_gap = p.leader.id.empty() ? c.lookahead_m : p.leader.gap;
  const LeaderChange lc = ClassifyLeaderChange(p.leader.id, old_gap, now.leader.id, gap_now, c.lookahead_m,
                                               (now.v_c - now.v_p) * tau, c.event_margin_m);
  if (lc != LeaderChange::kNone) controller_->ResetMemory();  // the plan and warm start were for another leader
  if (lc == LeaderChange::kCutIn || lc == LeaderChange::kCutOut) {
    CavEvent e = NewEvent(now, x_now, ToString(lc), p.leader.id, now.leader.id, old_gap, gap_now,
                          now.leader.id.empty() ? now.speed_limit : now.v_p, "plan+warm_start");
    e.brake_saves = BrakeSaves(gap_now, now.v_c, e.v_new);
    if (lc == LeaderChange::kCutIn) {
      ++case_.cut_ins;
      if (!e.brake_saves) ++case_.cut_ins_unsavable;
    } else {
      ++case_.cut_outs;
    }
    pending_event_steps_.push_back(events_.size());
    events_.push_back(std::move(e));
  }
  if (p.follower.id != now.follower.id) {
    ctx_->estimator->Reset(&estimator_state_);  // T̂ was fitted to another driver
    const double old_f = p.follower.id.empty() ? c.lookahead_m : p.follower.gap;
    const double new_f = now.follower.id.empty() ? c.lookahead_m : now.follower.gap;
    const LeaderChange fc = ClassifyLeaderChange(p.follower.id, old_f, now.follower.id, new_f, c.lookahead_m,
                                                 (now.v_h - now.v_c) * tau, c.event_margin_m);
    if (fc == LeaderChange::kCutIn || fc == LeaderChange::kCutOut) {
      CavEvent e = NewEvent(now, x_now, "follower_change", p.follower.id, now.follower.id, old_f, new_f,
                            now.follower.id.empty() ? now.v_c : now.v_h, "T_hat");
      ++case_.follower_changes;
      pending_event_steps_.push_back(events_.size());
      events_.push_back(std::move(e));
    }
  }
}

double CavAgent::Step(const CavObservation& now) {
  const ExperimentConfig& cfg = *ctx_->config;
  const CarFollowingModel& m = ctx_->model;
  const double tau = m.tau, lookahead = cfg.cosim.lookahead_m;
  // Free road: a phantom leader driving at the speed limit, at the equilibrium gap
  // d0 + h max(v_c, v_lim) (x1 = h (max(v_c, v_lim) − v_c) ≥ 0), so every controller settles
  // at the speed limit instead of closing a gap that is not there, or at the lookahead.
  const bool real_leader = !now.leader.id.empty();
  const double free_gap = cfg.cosim.free_road_leader == FreeRoadLeader::kLookahead
                              ? lookahead
                              : m.standstill_distance + m.headway * std::max(now.v_c, now.speed_limit);
  const double gap = real_leader ? now.leader.gap : free_gap;
  const double v_p = real_leader ? now.v_p : now.speed_limit;
  const double a_p = real_leader ? now.a_p : 0.0;
  const bool real_follower = !now.follower.id.empty();
  const double gap_ch = real_follower ? now.follower.gap : lookahead;
  const double v_h = real_follower ? now.v_h : now.v_c;
  const Eigen::Vector2d x(gap - m.headway * now.v_c - m.standstill_distance, v_p - now.v_c);

  if (prev_.valid) {
    AccountTransition(now, x);
    DetectChanges(now, x, gap);
  }

  WriteFollowingObservation(ctx_->observation_dim, gap, gap_ch, v_p, now.v_c, v_h, observation_.data());
  // No preview in SUMO: ā_p(i|k) = 0 (constant speed) or the last realised a_p (held).
  std::fill(prediction_.begin(), prediction_.end(), cfg.cosim.predictor == CosimPredictor::kConstantAccel ? a_p : 0.0);
  ControllerInput in;
  in.k = case_.steps;
  in.t_s = now.t_s;
  in.observation = observation_.data();
  in.observation_dim = ctx_->observation_dim;
  in.x = x;
  in.horizon = controller_->PredictionHorizon();
  in.a_p_prediction = in.horizon > 0 ? prediction_.data() : nullptr;
  in.state = {now.odometer + gap, v_p, now.odometer, now.v_c, now.odometer - gap_ch, v_h};
  in.T_hat = estimator_state_.estimate;
  if (cfg.mpc.respect_speed_limit) in.speed_limit = now.speed_limit;
  ControllerOutput out = controller_->Act(in);
  const double u = EffectiveAcceleration(now.v_c, out.u, tau);  // the stop clamp of the world

  // Metrics of the decision at this step.
  ++case_.steps;
  speed_sum_ += now.v_c;
  case_.max_speed = std::max(case_.max_speed, now.v_c);
  case_.speed_limit = std::max(case_.speed_limit, now.speed_limit);
  if (now.v_c > now.speed_limit + kSpeedLimitTol) case_.time_above_speed_limit_s += tau;
  if (real_follower) {
    T_hat_sum_ += estimator_state_.estimate;
    ++T_hat_n_;
  }
  const bool backup_brake = out.status == CertificationStatus::kBackupBrake;
  if (out.status && std::isfinite(out.u_rl) && std::abs(out.u - out.u_rl) > kActionChangedTol) ++case_.actions_changed;
  if (real_leader) {
    case_.min_gap = std::isnan(case_.min_gap) ? gap : std::min(case_.min_gap, gap);
    if (gap <= 0.0) case_.min_ttc = 0.0;
    else if (now.v_c - v_p > 1e-9) case_.min_ttc = std::min(case_.min_ttc, gap / (now.v_c - v_p));
    if (!InStateSet(cfg.mpc, x)) ++case_.steps_outside_X;
  }
  for (std::size_t i : pending_event_steps_) {
    events_[i].status = StatusText(out.status);
    events_[i].u = u;
    if (events_[i].kind == "cut_in" && backup_brake) ++case_.cut_ins_backup;
  }
  pending_event_steps_.clear();
  CavTraceRow row;
  row.t_s = now.t_s;
  row.gap = gap;
  row.v_c = now.v_c;
  row.v_p = v_p;
  row.u = u;
  row.u_rl = out.u_rl;
  row.x1 = x(0);
  row.x2 = x(1);
  row.leader = now.leader.id;
  row.status = StatusText(out.status);
  row.collision = collision_now_;
  collision_now_ = false;
  trace_.push_back(std::move(row));

  prev_.valid = true;
  prev_.obs = now;
  prev_.x = x;
  prev_.u = u;
  prev_.ap0 = std::isfinite(out.a_p0_model) ? out.a_p0_model : prediction_[0];
  prev_.real_leader = real_leader;
  prev_.step = DecisionOf(out);
  prev_.step.u_applied_in_U = InInputSet(cfg.mpc, u);
  prev_.step.judged = false;  // until the next step shows the transition
  return std::max(0.0, now.v_c + u * tau);
}

void CavAgent::FillEventOutcomes() {
  const double after = ctx_->config->cosim.trace_after_s;
  for (auto& e : events_) {
    e.min_gap_after = kNaN;
    for (const auto& r : trace_) {
      if (r.t_s < e.t_s || r.t_s > e.t_s + after) continue;
      if (!r.leader.empty()) e.min_gap_after = std::isnan(e.min_gap_after) ? r.gap : std::min(e.min_gap_after, r.gap);
      if (r.collision) ++e.collisions_after;
    }
  }
}

CavCase CavAgent::Finish(double end_s, bool completed) {
  FillEventOutcomes();
  if (prev_.valid) case_.tally.Add(prev_.step);  // the last decision: its transition is not seen
  prev_.valid = false;
  case_.end_s = end_s;
  case_.completed = completed;
  case_.distance_m = cav_account_.distance_m;
  case_.mean_speed = case_.steps > 0 ? speed_sum_ / case_.steps : kNaN;
  case_.cav_energy_J = cav_account_.energy_J;
  case_.cav_kj_per_km = cav_account_.KjPerKm();
  case_.follower_energy_J = follower_account_.energy_J;
  case_.follower_distance_m = follower_account_.distance_m;
  case_.follower_kj_per_km = follower_account_.KjPerKm();
  case_.mean_T_hat = T_hat_n_ > 0 ? T_hat_sum_ / T_hat_n_ : kNaN;
  return case_;
}

}  // namespace ecodrive::cosim
