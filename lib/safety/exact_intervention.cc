#include "lib/safety/exact_intervention.h"

#include <cmath>
#include <utility>

#include "lib/safety/staged_rows.h"

namespace ecodrive {
namespace {

// a z = ū₀ − K x̄₀: the applied input minus K x.
double AppliedMinusKx(const CondensedQp& qp, const Eigen::VectorXd& z) { return z(2) - qp.K.dot(z.head<2>()); }

}  // namespace

ExactInterventionResult MakeInterventionExact(const CondensedQp& qp, QpInstance* inst, double target,
                                              const std::vector<int>& guess, const DualActiveSetOptions& options,
                                              DualActiveSetWorkspace* ws, Eigen::VectorXd* z) {
  ExactInterventionResult out;
  const double r_l = qp.objective.r_l;
  if (!qp.objective.min_intervention || !(r_l > 0.0)) return out;
  const double u1 = AppliedMinusKx(qp, *z);
  if (std::abs(u1 - target) <= kExactInterventionTolerance) return out;

  // The same QP pulled towards u_L + dS: f − dμa, μ = 2R_l S, a = [−K, 1, 0…].
  const double d = target > u1 ? 1.0 : -1.0;
  const double mu = 2.0 * r_l * kExactInterventionPull;
  Eigen::VectorXd f_weighted = inst->f;
  inst->f.head<2>() += d * mu * qp.K.transpose();
  inst->f(2) -= d * mu;
  DualActiveSetResult second;
  SolveDualActiveSet(qp, *inst, guess, options, ws, &second);
  out.iterations = second.iterations;
  if (!second.solved && !guess.empty()) {
    SolveDualActiveSet(qp, *inst, {}, options, ws, &second);
    out.iterations += second.iterations;
  }
  std::swap(inst->f, f_weighted);  // exactly the weighted f again
  if (!second.solved) {
    out.step = ExactInterventionStep::kSecondNotSolved;
    return out;
  }
  const Eigen::VectorXd& z2 = second.z;
  const double u2 = AppliedMinusKx(qp, z2);
  if (d * (u2 - target) >= 0.0) {
    // u_L between u₁ and u₂: θ u₁ + (1 − θ) u₂ = u_L.
    const double theta = (u2 - target) / (u2 - u1);
    Eigen::VectorXd zc = z2 + theta * (*z - z2);
    Eigen::VectorXd xs, gz;
    ConstraintProduct(qp, zc, &xs, &gz);
    if ((inst->h - gz).minCoeff() >= 0.0) {
      *z = std::move(zc);
      out.step = ExactInterventionStep::kCombined;
      return out;
    }
    out.step = ExactInterventionStep::kCombinationRejected;
  } else {
    out.step = ExactInterventionStep::kClosest;
  }
  if (std::abs(u2 - target) < std::abs(u1 - target)) *z = z2;
  return out;
}

}  // namespace ecodrive
