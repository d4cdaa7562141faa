#include "fdi/arr/interval_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/arr/interval_matrix.h"

namespace fdi::arr {
namespace {

bool finite(const Interval& x) { return x.valid() && std::isfinite(x.lo) && std::isfinite(x.hi); }

// The interval solve of one relation on sub-boxes (interval_bound.h).
class Encloser {
 public:
  Encloser(const RelationSet& set, Index j, const IntervalBoundOptions& opt)
      : set_(set), rel_(set.relations().at(static_cast<std::size_t>(j))), opt_(opt) {
    n_ = static_cast<Index>(rel_.equations.size());
    nu_ = set.unknowns();
    nc_ = set.terms() + set.fault_terms();
  }

  // Chooses the square system's columns at the nominal point; false (with why) if it cannot.
  bool prepare(const std::vector<Interval>& full_box, bool& rank_sampled, std::string& why) {
    evaluate_interval(set_.model(), full_box, mm_);
    set_.stack(mm_, M_);
    std::vector<Index> nonzero;
    for (Index c = 0; c < nu_; ++c) {
      bool zero = true;
      for (int e : rel_.equations) zero = zero && M_(e, c).lo == 0.0 && M_(e, c).hi == 0.0;
      if (!zero) nonzero.push_back(c);
    }
    Matrix M0;
    set_.stack(set_.model().parameters().nominal(), M0);
    Matrix X(n_, static_cast<Index>(nonzero.size()));
    for (Index i = 0; i < n_; ++i) {
      const Index e = rel_.equations[static_cast<std::size_t>(i)];
      const double nr = M0.row(e).norm();
      for (std::size_t c = 0; c < nonzero.size(); ++c) X(i, static_cast<Index>(c)) = M0(e, nonzero[c]) / (nr > 0 ? nr : 1.0);
    }
    Eigen::ColPivHouseholderQR<Matrix> qr(X);
    if (X.cols() < n_ - 1 || qr.rank() < n_ - 1) {
      why = "the unknown block has rank below |S| - 1 at the nominal point";
      return false;
    }
    std::vector<bool> used(nonzero.size(), false);
    for (Index c = 0; c < n_ - 1; ++c) {
      const Index k = qr.colsPermutation().indices()(c);
      cols_.push_back(nonzero[static_cast<std::size_t>(k)]);
      used[static_cast<std::size_t>(k)] = true;
    }
    for (std::size_t c = 0; c < nonzero.size(); ++c)
      if (!used[c]) dropped_.push_back(nonzero[c]);
    rank_sampled = !dropped_.empty();
    return true;
  }

  // The enclosure on one sub-box; false (with why) when the interval system is not proven regular.
  bool solve(const std::vector<Interval>& box, SubBoxEnclosure& out, std::string& why) {
    ++solves;
    evaluate_interval(set_.model(), box, mm_);
    set_.stack(mm_, M_);
    const Index piv = nu_ + rel_.pivot;
    auto row = [&](Index i) { return static_cast<Index>(rel_.equations[static_cast<std::size_t>(i)]); };
    std::vector<Interval> G(static_cast<std::size_t>(n_ * n_));  // G(c, i), row-major
    auto g = [&](Index c, Index i) -> Interval& { return G[static_cast<std::size_t>(c * n_ + i)]; };
    Matrix Gm(n_, n_);
    for (Index i = 0; i < n_; ++i) {
      for (Index c = 0; c < n_; ++c) {
        g(c, i) = M_(row(i), c < n_ - 1 ? cols_[static_cast<std::size_t>(c)] : piv);
        if (!finite(g(c, i))) {
          why = "a model entry is not enclosed (undefined or unbounded) on the sub-box";
          return false;
        }
        Gm(c, i) = g(c, i).mid();
      }
    }
    Eigen::FullPivLU<Matrix> lu(Gm);
    if (!lu.isInvertible()) {
      why = "the midpoint system is singular";
      return false;
    }
    const Matrix R = lu.inverse();
    Vector e = Vector::Zero(n_);
    e(n_ - 1) = 1.0;
    Vector xt = R * e;
    xt += R * (e - Gm * xt);
    // C = I - R [G], q = R (e - [G] xt), outward rounded.
    std::vector<Interval> C(static_cast<std::size_t>(n_ * n_)), q(static_cast<std::size_t>(n_)), res(static_cast<std::size_t>(n_));
    for (Index l = 0; l < n_; ++l) {
      Interval s = e(l);
      for (Index k = 0; k < n_; ++k) s -= g(l, k) * xt(k);
      res[static_cast<std::size_t>(l)] = s;
    }
    for (Index i = 0; i < n_; ++i) {
      Interval qi = 0.0;
      for (Index l = 0; l < n_; ++l) qi += Interval(R(i, l)) * res[static_cast<std::size_t>(l)];
      q[static_cast<std::size_t>(i)] = qi;
      for (Index k = 0; k < n_; ++k) {
        Interval c = i == k ? 1.0 : 0.0;
        for (Index l = 0; l < n_; ++l) c -= Interval(R(i, l)) * g(l, k);
        C[static_cast<std::size_t>(i * n_ + k)] = c;
      }
    }
    // Contraction in the weighted max-norm ||x||_v = max_i |x_i| / v_i, v > 0 near the Perron
    // vector of |C| (power steps): ||C||_v = max_i (|C| v)_i / v_i approaches the spectral radius
    // of |C| (the plain inf-norm can exceed 1 when the uncertainty sits in one badly scaled
    // equation, e.g. L_e di/dt in mH). Any v > 0 gives a valid norm, so the bound is sound.
    Matrix absC(n_, n_);
    for (Index i = 0; i < n_; ++i)
      for (Index k = 0; k < n_; ++k) absC(i, k) = C[static_cast<std::size_t>(i * n_ + k)].mag();
    Vector v = Vector::Ones(n_);
    for (int it = 0; it < 30; ++it) {
      Vector w = absC * v;
      const double top = w.maxCoeff();
      if (!(top > 0)) break;
      v = (w / top).cwiseMax(1e-3);
    }
    // Every quantity of the proof must be finite: std::max drops a NaN (an overflowed entry of
    // I - R[G] would otherwise read as beta = 0, "proven regular").
    if (!absC.allFinite() || !v.allFinite() || !(v.minCoeff() > 0)) {
      why = "the interval system is not proven regular (I - R[G] not finite on the sub-box)";
      return false;
    }
    double beta = 0.0, qnorm = 0.0;
    for (Index i = 0; i < n_; ++i) {
      double s = 0.0;
      for (Index k = 0; k < n_; ++k) s = round_up(s + round_up(absC(i, k) * v(k)));
      const double qi = round_up(q[static_cast<std::size_t>(i)].mag() / v(i));
      if (!std::isfinite(s) || !std::isfinite(qi)) {
        why = "the interval system is not proven regular (not finite on the sub-box)";
        return false;
      }
      beta = std::max(beta, round_up(s / v(i)));
      qnorm = std::max(qnorm, qi);
    }
    if (!(beta < 1.0)) {
      why = "the interval system is not proven regular (||I - R[G]||_v >= 1)";
      return false;
    }
    const double rho = round_up(qnorm / round_down(1.0 - beta));
    std::vector<Interval> X(static_cast<std::size_t>(n_));
    for (Index i = 0; i < n_; ++i) X[static_cast<std::size_t>(i)] = Interval(xt(i)) + Interval(-round_up(rho * v(i)), round_up(rho * v(i)));
    for (int it = 0; it < opt_.krawczyk_steps; ++it)
      for (Index i = 0; i < n_; ++i) {
        Interval k = Interval(xt(i)) + q[static_cast<std::size_t>(i)];
        for (Index l = 0; l < n_; ++l) k += C[static_cast<std::size_t>(i * n_ + l)] * (X[static_cast<std::size_t>(l)] - xt(l));
        const Interval x = intersect(X[static_cast<std::size_t>(i)], k);
        if (!x.valid()) {
          why = "the Krawczyk step is empty (no solution)";
          return false;
        }
        X[static_cast<std::size_t>(i)] = x;
      }
    auto coef = [&](Index col) {
      Interval s = 0.0;
      for (Index i = 0; i < n_; ++i) s += X[static_cast<std::size_t>(i)] * M_(row(i), col);
      return s;
    };
    for (Index k : dropped_)
      if (!coef(k).contains(0.0)) {
        why = "an unknown column outside the square system is not annihilated on the sub-box";
        return false;
      }
    out.box = box;
    out.known.resize(static_cast<std::size_t>(set_.terms()));
    out.faults.resize(static_cast<std::size_t>(set_.fault_terms()));
    for (Index m = 0; m < nc_; ++m) {
      const Interval c = m == rel_.pivot ? Interval(1.0) : coef(nu_ + m);
      if (!finite(c)) {
        why = "a coefficient is not enclosed on the sub-box";
        return false;
      }
      if (m < set_.terms()) out.known[static_cast<std::size_t>(m)] = c;
      else out.faults[static_cast<std::size_t>(m - set_.terms())] = c;
    }
    return true;
  }

  int solves = 0;

 private:
  const RelationSet& set_;
  const Relation& rel_;
  IntervalBoundOptions opt_;
  Index n_ = 0, nu_ = 0, nc_ = 0;
  std::vector<Index> cols_, dropped_;
  IntervalModelMatrices mm_;
  IntervalMatrix M_;
};

}  // namespace

RelationEnclosure enclose_relation(const RelationSet& set, Index j, const IntervalBoundOptions& options) {
  if (j < 0 || j >= static_cast<Index>(set.relations().size())) throw std::invalid_argument("enclose_relation: no relation " + std::to_string(j));
  if (options.max_depth < 1 || options.krawczyk_steps < 0) throw std::invalid_argument("IntervalBoundOptions: max_depth >= 1, krawczyk_steps >= 0");
  const ParameterSet& ps = set.model().parameters();
  const Index np = static_cast<Index>(ps.num_uncertain());
  const Vector p0 = ps.nominal(), lo = ps.lower(), hi = ps.upper();
  RelationEnclosure out;

  // Parameters that enter the relation: its coefficients change along their axis (at a quarter,
  // the middle or an end), at the nominal point.
  Matrix c0, f0, c1, f1;
  std::vector<char> degenerate;  // per relation, at the last point (only relation j matters here)
  set.coefficients(p0, c0, f0);
  const double cscale = c0.row(j).cwiseAbs().maxCoeff();
  for (Index k = 0; k < np; ++k) {
    bool enters = false;
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
      Vector p = p0;
      p(k) = lo(k) + t * (hi(k) - lo(k));
      set.coefficients(p, c1, f1, &degenerate);
      enters = enters || degenerate[static_cast<std::size_t>(j)] ||
               (c1.row(j) - c0.row(j)).cwiseAbs().maxCoeff() > options.term_tolerance * cscale;
    }
    if (enters && hi(k) > lo(k)) out.parameters.push_back(static_cast<int>(k));
  }
  const int q = static_cast<int>(out.parameters.size());
  const int budget = options.boxes > 0 ? options.boxes : (q == 0 ? 1 : std::min(4 << std::min(q, 8), 1024));

  std::vector<Interval> full(static_cast<std::size_t>(np));
  for (Index k = 0; k < np; ++k) full[static_cast<std::size_t>(k)] = Interval(lo(k), hi(k));
  Encloser enc(set, j, options);
  if (!enc.prepare(full, out.rank_sampled, out.message)) return out;

  // Score of a sub-box: sum_m width([c_m]) / s_m; failed boxes first.
  Vector s(set.terms());
  for (Index m = 0; m < set.terms(); ++m) s(m) = std::max(std::abs(c0(j, m)), options.term_tolerance * cscale);
  struct Node {
    SubBoxEnclosure e;
    bool ok = false;
    double score = 0.0;
    std::string why;
  };
  auto make = [&](const std::vector<Interval>& box) {
    Node nd;
    nd.e.box = box;
    nd.ok = enc.solve(box, nd.e, nd.why);
    nd.score = std::numeric_limits<double>::infinity();
    if (nd.ok) {
      nd.score = 0.0;
      for (Index m = 0; m < set.terms(); ++m) nd.score += nd.e.known[static_cast<std::size_t>(m)].width() / s(m);
    }
    return nd;
  };
  std::vector<Node> nodes;
  nodes.push_back(make(full));
  const double min_rel = std::ldexp(1.0, -options.max_depth);
  const int cap = std::max(budget, options.max_boxes);
  while (q > 0 && static_cast<int>(nodes.size()) < cap) {
    std::size_t b = 0;
    for (std::size_t i = 1; i < nodes.size(); ++i)
      if (nodes[i].score > nodes[b].score) b = i;
    if (!(nodes[b].score > 0)) break;
    // Beyond the budget only the sub-boxes whose solve failed are cut.
    if (static_cast<int>(nodes.size()) >= budget && nodes[b].ok) break;
    // Widest entering parameter, relative to the box.
    int dim = -1;
    double wmax = 0.0;
    for (int k : out.parameters) {
      const double w = nodes[b].e.box[static_cast<std::size_t>(k)].width() / (hi(k) - lo(k));
      if (w > wmax) {
        wmax = w;
        dim = k;
      }
    }
    if (dim < 0 || wmax < min_rel) break;
    std::vector<Interval> left = nodes[b].e.box, right = left;
    const Interval x = left[static_cast<std::size_t>(dim)];
    const double mid = x.mid();
    left[static_cast<std::size_t>(dim)] = Interval(x.lo, mid);
    right[static_cast<std::size_t>(dim)] = Interval(mid, x.hi);
    nodes[b] = make(left);
    nodes.push_back(make(right));
  }
  out.solves = enc.solves;
  for (const Node& nd : nodes)
    if (!nd.ok) {
      out.message = nd.why + " (after " + std::to_string(nodes.size()) + " sub-boxes)";
      return out;
    }
  if (out.rank_sampled) {
    // The dropped columns rest on rank X(p) = |S| - 1: the SVD rank rule at every midpoint.
    for (const Node& nd : nodes) {
      Vector p(np);
      for (Index k = 0; k < np; ++k) p(k) = nd.e.box[static_cast<std::size_t>(k)].mid();
      set.coefficients(p, c1, f1, &degenerate);
      if (degenerate[static_cast<std::size_t>(j)]) {
        out.message = "the relation degenerates inside the box (the rank of its unknown block or its pivot coefficient changes)";
        return out;
      }
    }
  }
  for (Node& nd : nodes) out.boxes.push_back(std::move(nd.e));
  out.available = true;
  return out;
}

}  // namespace fdi::arr
