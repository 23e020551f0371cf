#pragma once
/// @file One ecodrive CAV inside SUMO: turns what SUMO shows it (leader, follower, speeds)
/// into the controller's input, detects leader and follower changes and resets what they
/// invalidate, and accounts its metrics (issue 12).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/cosim/neighbour_change.h"
#include "lib/cosim/sumo_simulation.h"
#include "lib/control/controller.h"
#include "lib/loop/step_tally.h"
#include "lib/safety/tube_monitor.h"
#include "lib/world/car_following.h"
#include "lib/world/energy.h"
#include "lib/world/time_headway_estimator.h"

namespace ecodrive::cosim {

/// What SUMO shows one CAV at step k (after SUMO's step k−1 → k).
struct CavObservation {
  double t_s = 0.0;
  double v_c = 0.0;            ///< m/s
  double odometer = 0.0;       ///< distance driven, m
  Neighbour leader;            ///< "" = none within the look-ahead
  double v_p = 0.0, a_p = 0.0; ///< leader speed and last realised acceleration (if any)
  Neighbour follower;
  double v_h = 0.0;            ///< follower speed (if any)
  double speed_limit = 0.0;    ///< of the CAV's lane, m/s (the phantom leader's speed)
};

/// One reported leader or follower change.
struct CavEvent {
  std::string run, cav;
  double t_s = 0.0;
  std::string kind;            ///< cut_in, cut_out, follower_change
  std::string old_id, new_id;  ///< "" = none (free road)
  double old_gap = 0.0, new_gap = 0.0;  ///< m (free road: the look-ahead)
  double v_c = 0.0, v_new = 0.0;        ///< CAV and new neighbour speed, m/s
  double x1 = 0.0, x2 = 0.0;   ///< car-following state right after a leader change
  bool in_X = true;            ///< x ∈ X right after a leader change
  std::string reset;           ///< what was reset: plan+warm_start (leader), T_hat (follower)
  std::string status;          ///< the decision at the event step (e.g. backup_brake)
  double u = 0.0;              ///< its acceleration, m/s²
  /// Braking at u_min saves the state under the leader bound (BrakeBackupMinGap > collision gap).
  bool brake_saves = true;
  double min_gap_after = 0.0;  ///< smallest gap to the leader in the next trace_after_s, m
  int collisions_after = 0;    ///< collisions of the CAV in the next trace_after_s
};

/// One step of one CAV (kept for the traces around cut-ins).
struct CavTraceRow {
  double t_s = 0.0, gap = 0.0, v_c = 0.0, v_p = 0.0, u = 0.0, u_rl = 0.0, x1 = 0.0, x2 = 0.0;
  std::string leader, status;  ///< leader "" = free road (gap = the look-ahead)
  bool collision = false;      ///< SUMO reported a collision of the CAV at this step
};

/// One cases.csv row: one CAV in one controller run.
struct CavCase {
  std::string run, controller, cav;
  double depart_s = 0.0, end_s = 0.0;
  bool completed = false;       ///< reached the end of the road
  int steps = 0;
  double distance_m = 0.0, mean_speed = 0.0;
  int collisions = 0;           ///< SUMO collisions with this CAV driving into its leader
  int collisions_hit = 0;       ///< SUMO collisions with this CAV hit from behind
  int cut_ins = 0, cut_outs = 0, follower_changes = 0;
  int cut_ins_backup = 0;       ///< cut-ins whose step applied the brake backup
  int cut_ins_unsavable = 0;    ///< cut-ins braking at u_min could not save (brake_saves false)
  /// Transitions with the same leader from a brake-savable state (braking at u_min keeps the
  /// gap above collision_gap while the leader brakes at leader_decel_max) to one that is not:
  /// mpc.brake_savable says none for certified controllers, whatever the leader does within
  /// that bound.
  int savable_lost = 0;
  double min_gap = 0.0;         ///< to a real leader, m (NaN: none met)
  double min_ttc = 0.0;         ///< s (inf: never closing)
  /// The CAV's steps (lib/loop/step_tally.h); a transition is judged only with the same real
  /// leader (a cut-in or cut-out starts another car-following pair). Its columns: violations
  /// (exits from X), violations_certified_in_W (the tube guarantee says none), input_violations,
  /// fallbacks, backup_brakes, tube_flags, interventions_above_0.1.
  StepTally tally;
  int steps_outside_X = 0;      ///< steps with x ∉ X (includes states left by cut-ins)
  /// certified steps with |u − u_rl| > 1e-3 m/s²: the certifier changed the RL action at all
  /// (the committed `interventions` column)
  int actions_changed = 0;
  double cav_energy_J = 0.0, cav_kj_per_km = 0.0;
  double follower_energy_J = 0.0, follower_distance_m = 0.0, follower_kj_per_km = 0.0;
  double mean_T_hat = 0.0;      ///< over steps with a follower, s (NaN: never followed)
  double max_accel_error = 0.0; ///< max |realised − applied acceleration|, m/s² (ballistic exactness)
  double max_speed = 0.0;       ///< the CAV's highest speed at a step, m/s
  double speed_limit = 0.0;     ///< the highest lane speed limit it drove under, m/s
  /// time at a speed above its lane's limit (by more than kSpeedLimitTol), s
  double time_above_speed_limit_s = 0.0;

  /// Calls f(column, member) for every cases.csv column of the case, in the file's order
  /// (the CSV and the summary's totals both follow it).
  template <class Case, class F>
  static void ForEachField(Case& c, F&& f) {
    f("run", c.run), f("controller", c.controller), f("cav", c.cav), f("depart_s", c.depart_s);
    f("end_s", c.end_s), f("completed", c.completed), f("steps", c.steps), f("distance_m", c.distance_m);
    f("mean_speed_m_s", c.mean_speed), f("collisions", c.collisions), f("collisions_hit_from_behind", c.collisions_hit);
    f("cut_ins", c.cut_ins), f("cut_ins_backup", c.cut_ins_backup), f("cut_ins_unsavable", c.cut_ins_unsavable);
    f("savable_lost", c.savable_lost), f("cut_outs", c.cut_outs), f("follower_changes", c.follower_changes);
    f("min_gap_m", c.min_gap), f("min_ttc_s", c.min_ttc), f("violations", c.tally.exits_from_X);
    f("violations_certified_in_W", c.tally.violations_certified_in_W), f("steps_outside_X", c.steps_outside_X);
    f("input_violations", c.tally.input_violations), f("fallbacks", c.tally.fallbacks);
    f("backup_brakes", c.tally.fallbacks_backup_brake), f("interventions", c.actions_changed);
    f("tube_flags", c.tally.tube_flags), f("cav_energy_J", c.cav_energy_J);
    f("cav_kj_per_km", c.cav_kj_per_km), f("follower_energy_J", c.follower_energy_J);
    f("follower_distance_m", c.follower_distance_m), f("follower_kj_per_km", c.follower_kj_per_km);
    f("mean_T_hat_s", c.mean_T_hat), f("max_accel_error_m_s2", c.max_accel_error);
    f("max_speed_m_s", c.max_speed), f("speed_limit_m_s", c.speed_limit);
    f("time_above_speed_limit_s", c.time_above_speed_limit_s);
    f("interventions_above_0.1", c.tally.interventions);
  }
};

/// Everything an agent shares with the others of one run.
struct CavContext {
  const ExperimentConfig* config = nullptr;
  std::string run;                       ///< controller label
  std::string controller;                ///< factory name
  CarFollowingModel model;
  EnergyModel energy;
  std::shared_ptr<const TimeHeadwayEstimator> estimator;
  std::shared_ptr<const TubeSets> sets;  ///< for the tube monitor; null: not certified
  int observation_dim = 5;               ///< world.scenario B: 3, C: 5
};

class CavAgent {
 public:
  /// `controller` is borrowed for the agent's life (reset here).
  CavAgent(std::string id, const CavContext* context, Controller* controller, double depart_s);

  /// Accounts the transition from the previous step, reports leader/follower changes and
  /// returns the speed to command for the end of this step: max(0, v_c + u τ).
  double Step(const CavObservation& now);
  /// SUMO reported a collision of this CAV with `other` in the last step.
  void RecordCollision(const std::string& other, bool as_collider);

  /// The case row (completed: it reached the end of the road).
  CavCase Finish(double end_s, bool completed);
  std::vector<CavEvent>& events() { return events_; }
  const std::vector<CavTraceRow>& trace() const { return trace_; }
  const std::string& id() const { return id_; }
  Controller* controller() const { return controller_; }

 private:
  struct Previous {
    bool valid = false;
    CavObservation obs;
    Eigen::Vector2d x{0.0, 0.0};
    double u = 0.0, ap0 = 0.0;
    bool real_leader = false;
    StepRecord step;  ///< the decision; its transition is judged at the next step
  };
  void AccountTransition(const CavObservation& now, const Eigen::Vector2d& x_now);
  void DetectChanges(const CavObservation& now, const Eigen::Vector2d& x_now, double gap_now);
  void FillEventOutcomes();
  /// Braking at u_min keeps the gap above collision_gap while the leader brakes at
  /// mpc.leader_decel_max (BrakeBackupMinGap, exact speeds and gap).
  bool BrakeSaves(double gap, double v_c, double v_p) const;
  /// An event of this CAV at `now` with the state x_now right after the change.
  CavEvent NewEvent(const CavObservation& now, const Eigen::Vector2d& x_now, std::string kind, std::string old_id,
                    std::string new_id, double old_gap, double new_gap, double v_new, std::string reset) const;

  std::string id_;
  const CavContext* ctx_;
  Controller* controller_;
  CavCase case_;
  TimeHeadwayEstimatorState estimator_state_;
  std::unique_ptr<TubeMonitor> monitor_;
  EnergyAccount cav_account_, follower_account_;
  Previous prev_;
  std::vector<CavEvent> events_;
  std::vector<std::size_t> pending_event_steps_;  ///< events whose decision is not taken yet
  std::vector<CavTraceRow> trace_;
  std::vector<double> prediction_, observation_;
  std::vector<std::string> collided_with_;
  bool collision_now_ = false;
  double T_hat_sum_ = 0.0;
  int T_hat_n_ = 0;
  double speed_sum_ = 0.0;
};

}  // namespace ecodrive::cosim
