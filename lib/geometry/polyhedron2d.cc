#include "lib/geometry/polyhedron2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ecodrive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Rows with a smaller norm are treated as 0ᵀx ≤ b.
constexpr double kZeroRow = 1e-13;
// |a_jᵀ p| below this: line i is parallel to line j.
constexpr double kParallel = 1e-12;

Eigen::Vector2d Perp(const Eigen::Vector2d& a) { return {-a.y(), a.x()}; }

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain; returns the hull counter-clockwise without collinear points.
std::vector<Eigen::Vector2d> HullPoints(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  double scale = 1.0;
  for (const auto& q : p) scale = std::max(scale, q.cwiseAbs().maxCoeff());
  const double eps_len = 1e-12 * scale;
  // Drop near-duplicates so that the hull of a point cluster is one point.
  std::vector<Eigen::Vector2d> u;
  for (const auto& q : p) {
    bool dup = false;
    for (const auto& r : u) dup = dup || (q - r).norm() <= eps_len;
    if (!dup) u.push_back(q);
  }
  if (u.size() <= 2) return u;
  const double eps_area = 1e-12 * scale * scale;
  std::vector<Eigen::Vector2d> h(2 * u.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    while (k >= 2 && Cross(h[k - 2], h[k - 1], u[i]) <= eps_area) --k;
    h[k++] = u[i];
  }
  for (std::size_t i = u.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(h[k - 2], h[k - 1], u[i]) <= eps_area) --k;
    h[k++] = u[i];
  }
  h.resize(k - 1);
  return h;
}

// Half-planes (normal, offset) as a polyhedron.
Polyhedron2d FromRows(const std::vector<std::pair<Eigen::Vector2d, double>>& rows) {
  Eigen::MatrixX2d A(rows.size(), 2);
  Eigen::VectorXd b(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    A.row(i) = rows[i].first.transpose();
    b(i) = rows[i].second;
  }
  return Polyhedron2d(A, b);
}

}  // namespace

Polyhedron2d::Polyhedron2d(Eigen::MatrixX2d A, Eigen::VectorXd b) {
  if (A.rows() != b.size()) throw std::invalid_argument("Polyhedron2d: A and b sizes differ");
  if (!A.allFinite() || !b.allFinite()) throw std::invalid_argument("Polyhedron2d: non-finite data");
  std::vector<int> keep;
  for (int i = 0; i < A.rows(); ++i) {
    const double n = A.row(i).norm();
    if (n < kZeroRow) {
      if (b(i) < -kTolerance) empty_flag_ = true;
      continue;
    }
    keep.push_back(i);
  }
  A_.resize(static_cast<int>(keep.size()), 2);
  b_.resize(static_cast<int>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const double n = A.row(keep[k]).norm();
    A_.row(k) = A.row(keep[k]) / n;
    b_(k) = b(keep[k]) / n;
  }
}

Polyhedron2d Polyhedron2d::Box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  std::vector<std::pair<Eigen::Vector2d, double>> rows;
  for (int d = 0; d < 2; ++d) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e(d) = 1.0;
    if (std::isfinite(hi(d))) rows.push_back({e, hi(d)});
    if (std::isfinite(lo(d))) rows.push_back({-e, -lo(d)});
  }
  return FromRows(rows);
}

Polyhedron2d Polyhedron2d::Empty() {
  Eigen::MatrixX2d A(2, 2);
  A << 1, 0, -1, 0;
  return Polyhedron2d(A, Eigen::Vector2d(-1.0, -1.0));
}

Polyhedron2d Polyhedron2d::ConvexHull(const std::vector<Eigen::Vector2d>& points) {
  if (points.empty()) throw std::invalid_argument("Polyhedron2d::ConvexHull: no points");
  const std::vector<Eigen::Vector2d> h = HullPoints(points);
  if (h.size() == 1) return Box(h[0], h[0]);
  std::vector<std::pair<Eigen::Vector2d, double>> rows;
  if (h.size() == 2) {
    const Eigen::Vector2d t = (h[1] - h[0]).normalized();
    const Eigen::Vector2d n = Perp(t);
    rows = {{n, n.dot(h[0])}, {-n, -n.dot(h[0])}, {t, t.dot(h[1])}, {-t, -t.dot(h[0])}};
  } else {
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Eigen::Vector2d e = h[(i + 1) % h.size()] - h[i];
      const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward (CCW)
      rows.push_back({n, n.dot(h[i])});
    }
  }
  return FromRows(rows);
}

bool Polyhedron2d::LineSupport(int i, const Eigen::Vector2d& d, double* value,
                               Eigen::Vector2d* arg) const {
  const Eigen::Vector2d a = A_.row(i).transpose();
  const Eigen::Vector2d x0 = a * b_(i);
  const Eigen::Vector2d p = Perp(a);
  double lo = -kInf, hi = kInf;
  for (int j = 0; j < NumConstraints(); ++j) {
    if (j == i) continue;
    const Eigen::Vector2d aj = A_.row(j).transpose();
    const double c = aj.dot(p);
    const double r = b_(j) - aj.dot(x0);
    if (std::abs(c) < kParallel) {
      if (r < -kTolerance) return false;
    } else if (c > 0) {
      hi = std::min(hi, r / c);
    } else {
      lo = std::max(lo, r / c);
    }
  }
  if (lo > hi + kTolerance) return false;
  if (lo > hi) lo = hi = 0.5 * (lo + hi);
  const double dp = d.dot(p);
  double t;
  if (dp > 0) {
    t = hi;
  } else if (dp < 0) {
    t = lo;
  } else {
    t = std::isfinite(lo) ? lo : (std::isfinite(hi) ? hi : 0.0);
  }
  if (!std::isfinite(t)) {
    *value = kInf;
    *arg = x0;
    return true;
  }
  *arg = x0 + t * p;
  *value = d.dot(*arg);
  return true;
}

bool Polyhedron2d::UnboundedIn(const Eigen::Vector2d& d) const {
  if (d.norm() == 0.0) return false;
  std::vector<Eigen::Vector2d> candidates{d.normalized()};
  for (int i = 0; i < NumConstraints(); ++i) {
    const Eigen::Vector2d p = Perp(A_.row(i).transpose());
    candidates.push_back(p);
    candidates.push_back(-p);
  }
  for (const auto& r : candidates) {
    if (d.dot(r) <= 1e-12 * d.norm()) continue;
    if (NumConstraints() == 0 || (A_ * r).maxCoeff() <= 1e-12) return true;
  }
  return false;
}

double Polyhedron2d::Support(const Eigen::Vector2d& d) const {
  if (IsEmpty()) return -kInf;
  if (d.norm() == 0.0) return 0.0;
  if (UnboundedIn(d)) return kInf;
  double best = -kInf;
  for (int i = 0; i < NumConstraints(); ++i) {
    double v;
    Eigen::Vector2d x;
    if (LineSupport(i, d, &v, &x)) best = std::max(best, v);
  }
  return best;
}

Eigen::Vector2d Polyhedron2d::SupportPoint(const Eigen::Vector2d& d) const {
  double best = -kInf;
  Eigen::Vector2d arg = Eigen::Vector2d::Zero();
  for (int i = 0; i < NumConstraints(); ++i) {
    double v;
    Eigen::Vector2d x;
    if (LineSupport(i, d, &v, &x) && v > best) {
      best = v;
      arg = x;
    }
  }
  return arg;
}

bool Polyhedron2d::IsEmpty() const {
  if (empty_flag_) return true;
  if (NumConstraints() == 0) return false;
  for (int i = 0; i < NumConstraints(); ++i) {
    double v;
    Eigen::Vector2d x;
    if (LineSupport(i, Eigen::Vector2d::Zero(), &v, &x)) return false;
  }
  return true;
}

bool Polyhedron2d::IsBounded() const {
  if (IsEmpty()) return true;
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0),
                                  Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)}) {
    if (!std::isfinite(Support(d))) return false;
  }
  return true;
}

bool Polyhedron2d::Contains(const Eigen::Vector2d& x, double tol) const {
  if (empty_flag_) return false;
  return NumConstraints() == 0 || MaxViolation(x) <= tol;
}

double Polyhedron2d::MaxViolation(const Eigen::Vector2d& x) const {
  if (NumConstraints() == 0) return -kInf;
  return (A_ * x - b_).maxCoeff();
}

bool Polyhedron2d::Contains(const Polyhedron2d& Q, double tol) const {
  if (Q.IsEmpty()) return true;
  if (empty_flag_) return false;
  for (int i = 0; i < NumConstraints(); ++i) {
    if (!(Q.Support(A_.row(i).transpose()) <= b_(i) + tol)) return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> Polyhedron2d::Vertices() const {
  if (IsEmpty() || !IsBounded()) {
    throw std::logic_error("Polyhedron2d::Vertices: set is empty or unbounded");
  }
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < NumConstraints(); ++i) {
    const Eigen::Vector2d p = Perp(A_.row(i).transpose());
    double v;
    Eigen::Vector2d x;
    if (LineSupport(i, p, &v, &x)) pts.push_back(x);
    if (LineSupport(i, -p, &v, &x)) pts.push_back(x);
  }
  return HullPoints(pts);
}

Polyhedron2d Polyhedron2d::RemoveRedundant(double tol) const {
  if (IsEmpty()) return Empty();
  std::vector<int> keep;
  // Duplicates first (same unit normal): keep the tightest.
  for (int i = 0; i < NumConstraints(); ++i) {
    bool merged = false;
    for (int& k : keep) {
      if ((A_.row(k) - A_.row(i)).norm() < 1e-12) {
        if (b_(i) < b_(k)) k = i;
        merged = true;
        break;
      }
    }
    if (!merged) keep.push_back(i);
  }
  // Then drop one row at a time while the rest already imply it.
  for (std::size_t idx = 0; idx < keep.size();) {
    std::vector<int> others;
    for (std::size_t j = 0; j < keep.size(); ++j)
      if (j != idx) others.push_back(keep[j]);
    Eigen::MatrixX2d Ao(others.size(), 2);
    Eigen::VectorXd bo(others.size());
    for (std::size_t j = 0; j < others.size(); ++j) {
      Ao.row(j) = A_.row(others[j]);
      bo(j) = b_(others[j]);
    }
    const Polyhedron2d rest(Ao, bo);
    if (rest.Support(A_.row(keep[idx]).transpose()) <= b_(keep[idx]) + tol) {
      keep.erase(keep.begin() + idx);
    } else {
      ++idx;
    }
  }
  Eigen::MatrixX2d A(keep.size(), 2);
  Eigen::VectorXd b(keep.size());
  for (std::size_t j = 0; j < keep.size(); ++j) {
    A.row(j) = A_.row(keep[j]);
    b(j) = b_(keep[j]);
  }
  return Polyhedron2d(A, b);
}

Polyhedron2d Polyhedron2d::Intersect(const Polyhedron2d& Q) const {
  if (empty_flag_ || Q.empty_flag_) return Empty();
  Eigen::MatrixX2d A(NumConstraints() + Q.NumConstraints(), 2);
  Eigen::VectorXd b(A.rows());
  A << A_, Q.A_;
  b << b_, Q.b_;
  return Polyhedron2d(A, b);
}

Polyhedron2d Polyhedron2d::LinearMap(const Eigen::Matrix2d& M) const {
  if (IsEmpty()) return Empty();
  if (std::abs(M.determinant()) > 1e-12 * std::max(1.0, M.cwiseAbs().maxCoeff())) {
    return Polyhedron2d(A_ * M.inverse(), b_);
  }
  if (!IsBounded()) throw std::logic_error("Polyhedron2d::LinearMap: singular map of an unbounded set");
  std::vector<Eigen::Vector2d> v = Vertices();
  for (auto& p : v) p = M * p;
  return ConvexHull(v);
}

Eigen::Vector2d Polyhedron2d::Image1d(const Eigen::RowVector2d& m) const {
  return {-Support(-m.transpose()), Support(m.transpose())};
}

Polyhedron2d Polyhedron2d::Preimage(const Eigen::Matrix2d& M) const {
  Polyhedron2d out(A_ * M, b_);
  out.empty_flag_ = out.empty_flag_ || empty_flag_;
  return out;
}

Polyhedron2d Polyhedron2d::Scale(double s) const {
  if (!(s > 0)) throw std::invalid_argument("Polyhedron2d::Scale: factor must be > 0");
  Polyhedron2d out = *this;
  out.b_ *= s;
  return out;
}

Polyhedron2d Polyhedron2d::Translate(const Eigen::Vector2d& t) const {
  Polyhedron2d out = *this;
  out.b_ += A_ * t;
  return out;
}

std::string Polyhedron2d::ToString() const {
  std::ostringstream s;
  s << "{";
  for (int i = 0; i < NumConstraints(); ++i) {
    s << (i ? "; " : "") << A_(i, 0) << " x1 + " << A_(i, 1) << " x2 <= " << b_(i);
  }
  if (empty_flag_) s << (NumConstraints() ? "; " : "") << "empty";
  s << "}";
  return s.str();
}

Polyhedron2d MinkowskiSum(const Polyhedron2d& P, const Polyhedron2d& Q) {
  if (P.IsEmpty() || Q.IsEmpty()) return Polyhedron2d::Empty();
  std::vector<Eigen::Vector2d> normals;
  for (int i = 0; i < P.NumConstraints(); ++i) normals.push_back(P.A().row(i).transpose());
  for (int i = 0; i < Q.NumConstraints(); ++i) normals.push_back(Q.A().row(i).transpose());
  std::vector<std::pair<Eigen::Vector2d, double>> rows;
  for (const auto& n : normals) {
    const double h = P.Support(n) + Q.Support(n);
    if (std::isfinite(h)) rows.push_back({n, h});
  }
  return FromRows(rows).RemoveRedundant();
}

Polyhedron2d PontryaginDifference(const Polyhedron2d& P, const Polyhedron2d& Q) {
  if (Q.IsEmpty()) return Polyhedron2d();
  Eigen::VectorXd b = P.b();
  for (int i = 0; i < P.NumConstraints(); ++i) {
    const double h = Q.Support(P.A().row(i).transpose());
    if (!std::isfinite(h)) return Polyhedron2d::Empty();
    b(i) -= h;
  }
  return Polyhedron2d(P.A(), b);
}

}  // namespace ecodrive
