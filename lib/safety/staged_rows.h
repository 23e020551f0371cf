#pragma once
/// @file Products with the condensed QP's constraint rows by the stage recursion.
///
/// The dense G (m×n) and H_a (m×N) are the stage rows composed with the prediction
/// matrices S_i, C_i. Every product the solver needs per request (G z, H_a ā, the plan
/// S z + C ā) is the nominal recursion x̄_{i+1} = A x̄_i + B_c ū_i + B ā_i followed by one
/// 2-vector dot product per row: O(m + N) instead of O(m·n). At N = 50 the dense products
/// were 40 % of a warm-started certification.

#include <Eigen/Dense>

namespace ecodrive {

struct CondensedQp;

/// The nominal states x̄_0..x̄_N (stacked, 2(N+1)) of x̄_0, ū = z (z = [x̄_0; ū], nullptr: all
/// zero) and predictions ā (nullptr: zero).
void NominalStates(const CondensedQp& qp, const Eigen::VectorXd* z, const Eigen::VectorXd* ap, Eigen::VectorXd* xs);

/// Row values row_a_r·x̄_{s_r} + row_b_r·ū_{s_r} for the states `xs` (NominalStates) and the
/// inputs of z (nullptr: ū = 0). With xs of (z, 0) this is G z; with xs of (0, ā) it is −H_a ā.
void StagedRowValues(const CondensedQp& qp, const Eigen::VectorXd& xs, const Eigen::VectorXd* z, Eigen::VectorXd* out);

/// Whether `qp` has the stage form (BuildCondensedQp gives it; a QP assembled from a bare G,
/// as in the solver's own tests, has none).
bool HasStageForm(const CondensedQp& qp);

/// G z: through the recursion when the QP has the stage form, else densely (`xs` is scratch).
void ConstraintProduct(const CondensedQp& qp, const Eigen::VectorXd& z, Eigen::VectorXd* xs, Eigen::VectorXd* out);

/// Checks the stage form against the dense G, H_a, S and C on every unit vector; throws
/// std::logic_error on a mismatch (a wrong stage form would certify the wrong constraints).
void VerifyStagedRows(const CondensedQp& qp);

}  // namespace ecodrive
