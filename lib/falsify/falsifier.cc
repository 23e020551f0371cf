#include "lib/falsify/falsifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "lib/control/adversarial_proposal.h"
#include "lib/control/certified_controller.h"
#include "lib/control/controller_registry.h"
#include "lib/control/model_assumptions.h"
#include "lib/world/random.h"

namespace ecodrive {
namespace {

constexpr int kStartParameters = 3;  // θ_gap, θ_vc, θ_vp
constexpr int kFailuresBeforeShrink = 8;
constexpr double kSigmaMin = 0.01;

/// The objective a climb minimises.
double GapObjective(const FalsifyCandidate& c) { return c.result.gap_robustness; }
double XObjective(const FalsifyCandidate& c) {
  return c.result.certified_in_W > 0 ? -c.result.x_excursion : std::numeric_limits<double>::infinity();
}

}  // namespace

std::string FalsifyArm::Label() const {
  std::ostringstream o;
  o << controller << "/" << predictor << "/" << noise << "/d0=" << d0;
  return o.str();
}

bool FalsifyOutcome::any_collision() const { return first_collision() >= 0; }

int FalsifyOutcome::first_collision() const {
  for (std::size_t j = 0; j < candidates.size(); ++j)
    if (candidates[j].result.collision) return static_cast<int>(j);
  return -1;
}

struct Falsifier::Arm {
  ExperimentConfig config;
  std::shared_ptr<const TubeMpc> mpc;
  std::unique_ptr<Controller> controller;
  AdversarialProposal* adversarial = nullptr;  // inside `controller`, reseeded per candidate
};

Falsifier::Falsifier(const ExperimentConfig& config, const std::string& policy_path) : config_(config) {
  const FalsifyConfig& f = config.falsify;
  bounds_.decel_max = config.mpc.leader_decel_max + f.leader_decel_extra;
  bounds_.accel_max = f.leader_accel_max;
  bounds_.speed_max = f.speed_max;
  bounds_.hard_stop_speed_min = f.hard_stop_speed_min;
  bounds_.tau = config.world.dynamics.tau;
  bounds_.duration = f.duration;
  for (const auto& family : f.families) FamilyParameterCount(family);  // names checked here
  std::map<double, std::shared_ptr<const TubeMpc>> mpc_of_d0;
  for (const auto& controller : f.controllers)
    for (const auto& predictor : f.predictors)
      for (const auto& noise : f.noise)
        for (double d0 : f.standstill_distances) {
          FalsifyArm arm{controller, predictor, noise, d0};
          auto impl = std::make_unique<Arm>();
          impl->config = config;
          WorldConfig& w = impl->config.world;
          // falsify.predictors / falsify.noise hold words of these choices (checked at load).
          w.disturbance.predictor = ParseChoice<PvPredictor>(predictor).value();
          w.disturbance.pv_noise = ParseChoice<PvNoiseMode>(noise).value();
          w.dynamics.standstill_distance = d0;
          w.episode_steps = static_cast<int>(std::lround(f.duration / w.dynamics.tau));
          RequireDisturbanceWithinMpcBound(impl->config);
          auto& mpc = mpc_of_d0[d0];
          if (!mpc) mpc = std::make_shared<const TubeMpc>(impl->config.mpc, w.dynamics);
          impl->mpc = mpc;
          if (const auto kind = AdversarialProposal::KindOf(controller)) {
            // The registry's certified adversarial controller, built here to keep its proposal.
            auto proposal = std::make_unique<AdversarialProposal>(*kind, mpc->sets().U(0), mpc->sets().U(1),
                                                                  static_cast<std::uint64_t>(f.seed));
            impl->adversarial = proposal.get();
            impl->controller = std::make_unique<CertifiedController>(controller, std::move(proposal), mpc);
          } else {
            ControllerOptions options;
            options.policy_path = policy_path;
            options.tube_mpc = mpc;
            impl->controller = MakeController(controller, impl->config, options);
          }
          arms_.push_back(arm);
          impl_.push_back(std::move(impl));
        }
}

Falsifier::~Falsifier() = default;

int Falsifier::planned_candidates() const {
  return config_.falsify.random_candidates + 2 * config_.falsify.improvement_steps;
}

ExperimentConfig Falsifier::ArmConfig(int arm) const { return impl_.at(static_cast<std::size_t>(arm))->config; }

LeaderProfile Falsifier::ProfileOf(const FalsifyCandidate& c) const {
  const int n = FamilyParameterCount(c.family);
  const std::vector<double> family_theta(c.theta.begin(), c.theta.begin() + n);
  const double v0 = bounds_.speed_max * std::clamp(c.theta.at(static_cast<std::size_t>(n) + 2), 0.0, 1.0);
  return MakeFamilyProfile(c.family, family_theta, v0, bounds_, c.index);
}

FalsifyCandidate Falsifier::Evaluate(int arm, const std::string& family, std::vector<double> theta,
                                     std::uint64_t seed, const std::string& origin, int index) {
  Arm& a = *impl_.at(static_cast<std::size_t>(arm));
  FalsifyCandidate c;
  c.index = index;
  c.arm = arm;
  c.family = family;
  c.theta = std::move(theta);
  c.seed = seed;
  c.origin = origin;
  const LeaderProfile profile = ProfileOf(c);
  const std::size_t n = static_cast<std::size_t>(FamilyParameterCount(family));
  c.start = DrawSavableStart(a.config, c.theta[n], c.theta[n + 1], profile.Speed(0));
  if (a.adversarial) a.adversarial->set_seed(seed);
  c.result = RunFalsificationCase(a.config, profile, c.start, *a.controller, *a.mpc, seed);
  return c;
}

FalsifyOutcome Falsifier::Run(const std::function<void(const FalsifyCandidate&, int done)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const FalsifyConfig& f = config_.falsify;
  FalsifyOutcome out;
  out.arms = arms_;
  out.bounds = bounds_;
  const auto seed = static_cast<std::uint64_t>(f.seed);
  auto record = [&](FalsifyCandidate c) -> const FalsifyCandidate& {
    c.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.candidates.push_back(std::move(c));
    if (progress) progress(out.candidates.back(), static_cast<int>(out.candidates.size()));
    return out.candidates.back();
  };

  // Random search: families round-robin, arms in turn (every arm x family pair once in
  // each block of A·F candidates), θ uniform.
  const int A = static_cast<int>(arms_.size()), F = static_cast<int>(f.families.size());
  for (int i = 0; i < f.random_candidates; ++i) {
    const std::string& family = f.families[static_cast<std::size_t>(i % F)];
    std::mt19937_64 rng(StreamSeed(seed, static_cast<std::uint64_t>(i)));
    std::vector<double> theta(static_cast<std::size_t>(FamilyParameterCount(family) + kStartParameters));
    for (double& t : theta) t = Uniform01(rng);
    record(Evaluate((i / F) % A, family, std::move(theta), StreamSeed(seed ^ 0x5eedULL, static_cast<std::uint64_t>(i)),
                    "random", i));
  }

  // Local improvement of the worst case: Gaussian perturbations (one coordinate or all),
  // accepted when the robustness drops; the step shrinks after repeated failures.
  auto climb = [&](double (*objective)(const FalsifyCandidate&), const char* origin, int* improvements) {
    std::size_t best_at = 0;
    for (std::size_t j = 1; j < out.candidates.size(); ++j)
      if (objective(out.candidates[j]) < objective(out.candidates[best_at])) best_at = j;
    if (!std::isfinite(objective(out.candidates[best_at]))) return;
    FalsifyCandidate best = out.candidates[best_at];
    std::mt19937_64 rng(StreamSeed(seed ^ 0xc1b0ULL, static_cast<std::uint64_t>(out.candidates.size())));
    double sigma = f.improvement_sigma;
    int failures = 0;
    for (int s = 0; s < f.improvement_steps; ++s) {
      std::vector<double> theta = best.theta;
      const bool one = Uniform01(rng) < 0.5;
      const int j = UniformIndex(rng, static_cast<int>(theta.size()));
      for (int i = 0; i < static_cast<int>(theta.size()); ++i)
        if (!one || i == j) theta[static_cast<std::size_t>(i)] =
                                std::clamp(theta[static_cast<std::size_t>(i)] + sigma * StandardNormal(rng), 0.0, 1.0);
      const FalsifyCandidate& c = record(Evaluate(best.arm, best.family, std::move(theta), best.seed, origin,
                                                  static_cast<int>(out.candidates.size())));
      if (objective(c) < objective(best)) {
        best = c;
        ++*improvements;
        failures = 0;
      } else if (++failures >= kFailuresBeforeShrink) {
        sigma = std::max(kSigmaMin, 0.5 * sigma);
        failures = 0;
      }
    }
  };
  climb(GapObjective, "improve_gap", &out.improvements_gap);
  climb(XObjective, "improve_x", &out.improvements_x);

  for (std::size_t j = 0; j < out.candidates.size(); ++j) {
    const FalsifyCandidate& c = out.candidates[j];
    if (out.worst_gap < 0 || GapObjective(c) < GapObjective(out.candidates[static_cast<std::size_t>(out.worst_gap)]))
      out.worst_gap = static_cast<int>(j);
    if (std::isfinite(XObjective(c)) &&
        (out.worst_x < 0 || XObjective(c) < XObjective(out.candidates[static_cast<std::size_t>(out.worst_x)])))
      out.worst_x = static_cast<int>(j);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ecodrive
