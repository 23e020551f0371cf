#pragma once
/// @file The interface every CAV controller implements for simulation, evaluation and the
/// SUMO co-simulation. A new controller is a class deriving from Controller plus one entry in
/// the registry (controller_registry.cc); no consumer changes.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lib/safety/tube_mpc.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

/// What the CAV observes at step k of one env (all physical units).
struct ControllerInput {
  const StepWorld* world = nullptr;  ///< the world (model(), predictions …), read-only
  int env = 0;                      ///< env index in `world`
  int k = 0;                        ///< episode step
  double t_s = 0.0;                 ///< k·τ, s
  const double* observation = nullptr;  ///< [observation_dim], SPEC §7 order
  int observation_dim = 0;
  Eigen::Vector2d x{0.0, 0.0};      ///< car-following state x(k) = [x1, x2]
  /// ā_p(0..horizon−1 | k), horizon = Controller::PredictionHorizon() (nullptr if 0).
  const double* a_p_prediction = nullptr;
  int horizon = 0;
  PhysicalState state{};            ///< positions/speeds of PV, CAV, HDV
  double T_hat = 0.0;               ///< current estimate of the HDV's time headway, s
  /// The road's speed limit at the CAV (SUMO's lane speed), m/s; NaN: none given (a certifier
  /// then uses mpc.speed_limit).
  double speed_limit = std::numeric_limits<double>::quiet_NaN();
};

/// What the controller decides at step k and what the runner records.
struct ControllerOutput {
  double u = 0.0;  ///< CAV acceleration to apply, m/s² (the world only adds the stop clamp)
  double u_rl = std::numeric_limits<double>::quiet_NaN();  ///< RL action before certification
  /// The certifier's status of this step; none for a controller that does not certify.
  std::optional<CertificationStatus> status;
  Eigen::Vector2d x_nominal0{std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN()};  ///< x̄*(0|k) (tube MPC)
  double solve_time_s = 0.0;       ///< wall time of the decision, s
  /// ā_p(0|k) of the controller's own model (tube MPC: after preview memory and standstill
  /// clipping), NaN if none; the tube monitor measures w against it.
  double a_p0_model = std::numeric_limits<double>::quiet_NaN();
  /// The certifier's newly previewed stage broke its bound (CertifyResult::preview_beyond_bound).
  bool preview_beyond_bound = false;
  std::vector<double> extra;       ///< values of Controller::ExtraColumns(), same order
};

/// The status as the trajectory and event files write it: the CertificationStatus name, or
/// "ok" for an uncertified step.
inline std::string StatusText(const std::optional<CertificationStatus>& status) {
  return status ? ToString(*status) : "ok";
}

/// Whether a step fell back from an optimal certified solve (an uncertified step never does).
inline bool IsFallback(const std::optional<CertificationStatus>& status) {
  return status && *status != CertificationStatus::kCertified;
}

/// One controller of the CAV. Controllers may keep state across steps (warm starts, the
/// last certified plan); Reset is called at the start of every episode.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Its name in the controller registry.
  virtual std::string Name() const = 0;
  /// N of the PV acceleration prediction ā_p(·|k) the controller needs (0: none).
  virtual int PredictionHorizon() const { return 0; }
  /// Names of the controller-specific trajectory columns (ControllerOutput::extra).
  virtual std::vector<std::string> ExtraColumns() const { return {}; }
  /// Forgets everything learnt about the current leader (plan, warm start, monitor): a new
  /// episode, or in the SUMO co-simulation a new CAV or a new leader (cut-in, cut-out).
  virtual void ResetMemory() {}
  /// A new episode of `env` starts in `world` (controllers that need no world: ResetMemory).
  virtual void Reset(const VecWorld& world, int env) {
    (void)world;
    (void)env;
    ResetMemory();
  }
  /// The decision at step k.
  virtual ControllerOutput Act(const ControllerInput& input) = 0;
};

}  // namespace ecodrive
