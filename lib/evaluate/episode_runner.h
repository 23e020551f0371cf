#pragma once
/// @file Drives one env of a VecWorld through one episode with a Controller, one row per step.

#include <optional>
#include <string>
#include <vector>

#include "lib/control/controller.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

/// One step k of a recorded episode: the state at k, the decision at k and what the
/// transition k → k+1 produced.
struct TrajectoryRow {
  int k = 0;
  double t_s = 0.0;
  double s_p = 0, v_p = 0, a_p = 0;            ///< PV at k; a_p(k) of the profile
  double s_c = 0, v_c = 0, u_c = 0;            ///< CAV at k; u_c = realised acceleration (stop clamp)
  double s_h = 0, v_h = 0, a_h = 0;            ///< HDV at k; a_h = realised acceleration
  double x1 = 0, x2 = 0;                       ///< car-following state x(k)
  double T_hat = 0, T_true = 0;                ///< T̂(k) the controller saw, the HDV's T, s
  double P_c_W = 0, P_h_W = 0;                 ///< motor power at k, W
  double reward = 0, r_c = 0, r_h = 0, r_t = 0, r_s = 0;  ///< of the transition
  double gap_pc = 0, gap_ch = 0;               ///< gaps after the step, m
  bool collision = false;                      ///< PV–CAV gap ≤ collision_gap after the step
  double u_cmd = 0;                            ///< the controller's u (before the stop clamp)
  double u_rl = 0;                             ///< ControllerOutput::u_rl
  std::optional<CertificationStatus> status;   ///< ControllerOutput::status
  bool preview_beyond_bound = false;           ///< ControllerOutput::preview_beyond_bound
  double x_nom1 = 0, x_nom2 = 0;               ///< ControllerOutput::x_nominal0
  double solve_time_s = 0;
  std::vector<double> extra;                   ///< ControllerOutput::extra
};

/// A recorded episode.
struct EpisodeTrace {
  std::string controller;
  std::vector<std::string> extra_columns;  ///< Controller::ExtraColumns()
  std::vector<TrajectoryRow> rows;
  EpisodeSummary summary;
};

/// How RunEpisode starts.
struct EpisodeRunOptions {
  bool reset = true;          ///< reset the env first with `reset_options` (false: continue)
  EnvResetOptions reset_options;
  MpcConfig constraints;      ///< X and U the step's records judge (the run's mpc config)
};

/// Runs env `env` of `world` until its episode ends (time limit or terminal collision),
/// asking `controller` for the acceleration at every step. Other envs of the world are
/// stepped with u = 0 (use a world with num_envs = 1, e.g. one per thread). The world
/// should be built with auto_reset; the returned summary is the world's EpisodeSummary.
EpisodeTrace RunEpisode(VecWorld& world, int env, Controller& controller,
                        const EpisodeRunOptions& options = EpisodeRunOptions());

/// The column names of WriteTrajectoryCsv (the extra columns are appended).
std::vector<std::string> TrajectoryColumns();

/// Writes the trace as CSV: TrajectoryColumns() + extra columns, one row per step.
void WriteTrajectoryCsv(const EpisodeTrace& trace, std::ostream& out);
/// Same, to a file (throws std::runtime_error when it cannot be written).
void WriteTrajectoryCsv(const EpisodeTrace& trace, const std::string& path);

/// A few human-readable lines: kJ/km per vehicle, holistic, min gaps, collisions, T, T̂.
std::string FormatEpisodeSummary(const EpisodeSummary& summary);

}  // namespace ecodrive
