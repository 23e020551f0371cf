#pragma once
/// @file Convex polyhedra of the plane in H-representation, possibly unbounded.
///
/// The car-following error state of the tube MPC is two-dimensional (SPEC §2), so every
/// set operation is done exactly in 2-D: support functions, emptiness and vertices are
/// computed combinatorially from the constraint lines (no LP solver, no tolerance games
/// beyond a stated feasibility tolerance).

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace ecodrive {

/// P = {x ∈ ℝ² : A x ≤ b}, A ∈ ℝ^{m×2}. m = 0 is the whole plane. P may be unbounded
/// (e.g. X = {x1 ≥ −2, |x2| ≤ 5}) or empty. Immutable value type.
class Polyhedron2d {
 public:
  /// Absolute feasibility tolerance of membership/containment tests (in units of b).
  static constexpr double kTolerance = 1e-9;

  Polyhedron2d() = default;
  /// Rows of A that are (numerically) zero are checked (0 ≤ b_i) and dropped; the others
  /// are scaled to unit Euclidean norm so that b_i is a distance.
  /// Throws std::invalid_argument if the sizes differ or a value is not finite.
  Polyhedron2d(Eigen::MatrixX2d A, Eigen::VectorXd b);

  /// The box {lo ≤ x ≤ hi} (componentwise; ±inf bounds allowed and omitted).
  static Polyhedron2d Box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  /// Convex hull of a finite point set (at least one point) as an H-polyhedron. A hull of
  /// one point or a segment is represented exactly (with opposite half-planes).
  static Polyhedron2d ConvexHull(const std::vector<Eigen::Vector2d>& points);
  /// An explicitly empty set.
  static Polyhedron2d Empty();

  const Eigen::MatrixX2d& A() const { return A_; }
  const Eigen::VectorXd& b() const { return b_; }
  int NumConstraints() const { return static_cast<int>(b_.size()); }

  /// Support function h_P(d) = sup_{x∈P} dᵀx; +inf if unbounded in direction d,
  /// −inf if P is empty.
  double Support(const Eigen::Vector2d& d) const;
  /// A maximiser of dᵀx over P (only meaningful when Support(d) is finite).
  Eigen::Vector2d SupportPoint(const Eigen::Vector2d& d) const;

  bool IsEmpty() const;
  bool IsBounded() const;
  /// x ∈ P with tolerance: A x ≤ b + tol.
  bool Contains(const Eigen::Vector2d& x, double tol = kTolerance) const;
  /// Q ⊆ P, checked exactly by h_Q(a_i) ≤ b_i + tol for every row of P (empty Q ⊆ any P).
  bool Contains(const Polyhedron2d& Q, double tol = kTolerance) const;
  /// max_i (a_iᵀ x − b_i): ≤ 0 inside, the (unit-normal) distance outside a facet.
  double MaxViolation(const Eigen::Vector2d& x) const;

  /// Vertices in counter-clockwise order (P bounded and nonempty; else throws
  /// std::logic_error). Degenerate P gives 1 or 2 points.
  std::vector<Eigen::Vector2d> Vertices() const;

  /// The same set without redundant or duplicate constraints.
  Polyhedron2d RemoveRedundant(double tol = kTolerance) const;
  /// P ∩ Q (rows stacked; call RemoveRedundant to clean up).
  Polyhedron2d Intersect(const Polyhedron2d& Q) const;
  /// {M x : x ∈ P}: exact via the inverse for invertible M, via the vertices for a
  /// bounded P and any M (throws std::logic_error for singular M and unbounded P).
  Polyhedron2d LinearMap(const Eigen::Matrix2d& M) const;
  /// {M x : x ∈ P} for a 1×2 map: the interval [min, max] (may be infinite).
  Eigen::Vector2d Image1d(const Eigen::RowVector2d& m) const;
  /// {x : M x ∈ P} (pre-image; exact for every M).
  Polyhedron2d Preimage(const Eigen::Matrix2d& M) const;
  /// {s x : x ∈ P}, s > 0.
  Polyhedron2d Scale(double s) const;
  /// {x + t : x ∈ P}.
  Polyhedron2d Translate(const Eigen::Vector2d& t) const;

  std::string ToString() const;

 private:
  // Sup of dᵀx over the part of P on the line a_iᵀx = b_i: +inf/-inf/-value; returns
  // false if that part is empty.
  bool LineSupport(int i, const Eigen::Vector2d& d, double* value, Eigen::Vector2d* arg) const;
  // Whether some ray r of the recession cone has dᵀr > 0.
  bool UnboundedIn(const Eigen::Vector2d& d) const;

  Eigen::MatrixX2d A_ = Eigen::MatrixX2d(0, 2);
  Eigen::VectorXd b_ = Eigen::VectorXd(0);
  bool empty_flag_ = false;  // set when a zero row had b < 0 (0 ≤ b violated)
};

/// Minkowski sum P ⊕ Q = {p + q}. Exact in 2-D: the facet normals of P ⊕ Q are among
/// those of P and Q, and h_{P⊕Q} = h_P + h_Q. P may be unbounded; normals along which the
/// sum is unbounded are dropped.
Polyhedron2d MinkowskiSum(const Polyhedron2d& P, const Polyhedron2d& Q);

/// Pontryagin difference P ⊖ Q = {x : x ⊕ Q ⊆ P} = {x : a_iᵀx ≤ b_i − h_Q(a_i)}, exact for
/// any H-polyhedron P and bounded Q.
Polyhedron2d PontryaginDifference(const Polyhedron2d& P, const Polyhedron2d& Q);

}  // namespace ecodrive
