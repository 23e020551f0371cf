#pragma once
/// @file The search (S-TaLiRo/Breach-style falsification): random candidates over every arm
/// (controller × predictor × noise mode × d0) and profile family, then a local improvement
/// (perturbation hill-climbing on the robustness) of the worst case found, for each claim:
/// the gap (collision-freedom with the invariant's margin) and X on certified steps with w ∈ W.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/falsify/falsification_case.h"
#include "lib/falsify/leader_families.h"

namespace ecodrive {

/// One formulation the search runs: a controller in a world.
struct FalsifyArm {
  std::string controller, predictor, noise;
  double d0 = 0.0;
  std::string Label() const;  ///< e.g. "rmpc/constant_speed/measurement_optimistic/d0=3"
};

/// One case tried.
struct FalsifyCandidate {
  int index = 0;
  int arm = 0;
  std::string family;
  /// The family's θ followed by the start state's (θ_gap, θ_vc), all in [0, 1].
  std::vector<double> theta;
  std::uint64_t seed = 0;       ///< world (noise, preview) and adversarial_random stream
  std::string origin;           ///< "random", "improve_gap", "improve_x"
  StartState start;
  CaseRobustness result;
  double elapsed_s = 0.0;       ///< wall time from the start of the search to the end of this case
};

/// What the search did.
struct FalsifyOutcome {
  std::vector<FalsifyArm> arms;
  std::vector<FalsifyCandidate> candidates;
  LeaderBounds bounds;
  int worst_gap = -1;           ///< index of the smallest gap_robustness
  int worst_x = -1;             ///< index of the largest x_excursion (−1: no certified step in W)
  int improvements_gap = 0, improvements_x = 0;  ///< accepted hill-climbing steps
  double seconds = 0.0;         ///< wall time of the search
  bool any_collision() const;
  /// Index of the first candidate with a collision (−1: none).
  int first_collision() const;
};

class Falsifier {
 public:
  /// Builds the arms from config.falsify and a controller per arm (rmpc_rl loads
  /// `policy_path`); throws ConfigError / std::invalid_argument on a bad config (e.g.
  /// rmpc_rl without a policy) before any case runs.
  Falsifier(const ExperimentConfig& config, const std::string& policy_path = "");
  ~Falsifier();

  const std::vector<FalsifyArm>& arms() const { return arms_; }
  const LeaderBounds& bounds() const { return bounds_; }
  /// random_candidates + 2·improvement_steps (the second climb is skipped, and the total
  /// smaller, when no certified step had w ∈ W).
  int planned_candidates() const;

  /// Runs the search; `progress(done)` after every case.
  FalsifyOutcome Run(const std::function<void(const FalsifyCandidate&, int done)>& progress = nullptr);

  /// The leader profile and world config (arm applied) of a candidate, e.g. to replay it.
  LeaderProfile ProfileOf(const FalsifyCandidate& c) const;
  ExperimentConfig ArmConfig(int arm) const;

 private:
  struct Arm;
  FalsifyCandidate Evaluate(int arm, const std::string& family, std::vector<double> theta, std::uint64_t seed,
                            const std::string& origin, int index);

  ExperimentConfig config_;
  LeaderBounds bounds_;
  std::vector<FalsifyArm> arms_;
  std::vector<std::unique_ptr<Arm>> impl_;
};

}  // namespace ecodrive
