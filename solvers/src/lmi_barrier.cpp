#include "lmi_barrier.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fdi::solvers::detail {

BarrierModel::BarrierModel(const LmiProblem& p, const std::vector<double>& margins, bool phase1,
                           double box, double objective_cap) {
  const Index n = p.num_scalars();
  m_ = n + (phase1 ? 1 : 0);
  c_ = Eigen::VectorXd::Zero(m_);
  c_.head(n) = p.c();
  const auto& lmis = p.lmis();
  if (margins.size() != lmis.size()) throw std::invalid_argument("BarrierModel: one margin per LMI");
  for (std::size_t b = 0; b < lmis.size(); ++b) {
    const LmiConstraint& k = lmis[b];
    Block B;
    B.N = k.size;
    B.F0 = k.F0 + margins[b] * Eigen::MatrixXd::Identity(k.size, k.size);
    for (const auto& t : k.structured) {
      const Var& X = p.variables()[t.var];
      Term T{X.offset, X.rows, X.cols, X.kind == VarKind::symmetric, t.U, t.V, {}, {}, {}};
      if (T.symmetric) {
        for (Index j = 0; j < X.rows; ++j)
          for (Index i = 0; i <= j; ++i) T.unknowns.emplace_back(i, j);
      } else {
        for (Index j = 0; j < X.cols; ++j)
          for (Index i = 0; i < X.rows; ++i) T.unknowns.emplace_back(i, j);
      }
      B.terms.push_back(std::move(T));
    }
    for (const auto& s : k.scalar) {
      Sparse S{s.index, {}};
      for (Index j = 0; j < s.M.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(s.M, j); it; ++it)
          S.nz.emplace_back(it.row(), it.col(), it.value());
      B.sparse.push_back(std::move(S));
    }
    if (phase1) {
      Sparse S{n, {}};
      for (Index i = 0; i < k.size; ++i) S.nz.emplace_back(i, i, 1.0);
      B.sparse.push_back(std::move(S));
    }
    theta_ += static_cast<double>(k.size);
    blocks_.push_back(std::move(B));
  }
  // Scalar inequalities a'x <= b as rows.
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> rhs;
  auto row = [&](const Eigen::SparseVector<double>& a, double bk, bool with_t) {
    const Index r = static_cast<Index>(rhs.size());
    for (Eigen::SparseVector<double>::InnerIterator it(a); it; ++it) trip.emplace_back(r, it.index(), it.value());
    if (with_t) trip.emplace_back(r, n, 1.0);
    rhs.push_back(bk);
  };
  for (const auto& q : p.inequalities()) row(q.a, q.b, phase1);
  for (Index i = 0; i < n; ++i) {
    Eigen::SparseVector<double> e(n);
    if (std::isfinite(p.lower()(i))) {
      e.coeffRef(i) = -1.0;
      row(e, -p.lower()(i), phase1);
    }
    if (std::isfinite(p.upper()(i))) {
      e.coeffRef(i) = 1.0;
      row(e, p.upper()(i), phase1);
    }
    if (box > 0) {
      e.coeffRef(i) = 1.0;
      row(e, box, false);
      e.coeffRef(i) = -1.0;
      row(e, box, false);
    }
  }
  if (std::isfinite(objective_cap)) row(p.c().sparseView(), objective_cap - p.c0(), false);
  A_.resize(static_cast<Index>(rhs.size()), m_);
  A_.setFromTriplets(trip.begin(), trip.end());
  b_ = Eigen::Map<Eigen::VectorXd>(rhs.data(), static_cast<Index>(rhs.size()));
  theta_ += static_cast<double>(rhs.size());
}

// F += A_b(x) = sum_i x_i F_bi, the linear part of block B at x.
void BarrierModel::add_linear_part(const Block& B, const Eigen::VectorXd& x, Eigen::MatrixXd& F) {
  for (const Term& t : B.terms) {
    Eigen::MatrixXd X(t.k, t.l);
    for (std::size_t a = 0; a < t.unknowns.size(); ++a) {
      const auto [i, j] = t.unknowns[a];
      X(i, j) = x(t.offset + static_cast<Index>(a));
      if (t.symmetric) X(j, i) = X(i, j);
    }
    const Eigen::MatrixXd T = t.U.transpose() * (X * t.V);
    F += T + T.transpose();
  }
  for (const Sparse& s : B.sparse)
    for (const auto& e : s.nz) F(e.row(), e.col()) += x(s.index) * e.value();
}

bool BarrierModel::evaluate(const Eigen::VectorXd& x) {
  for (Block& B : blocks_) {
    B.F = B.F0;
    add_linear_part(B, x, B.F);
    B.llt.compute(-B.F);
    if (B.llt.info() != Eigen::Success) return false;
    const auto d = B.llt.matrixLLT().diagonal();
    if (!(d.minCoeff() > 0.0)) return false;
    B.logdet = 2.0 * d.array().log().sum();
    if (!std::isfinite(B.logdet)) return false;
    B.S_ready = false;
  }
  slack_ = b_ - A_ * x;
  if (slack_.size() > 0 && !(slack_.minCoeff() > 0.0)) return false;
  return true;
}

double BarrierModel::barrier() const {
  double f = 0.0;
  for (const Block& B : blocks_) f -= B.logdet;
  if (slack_.size() > 0) f -= slack_.array().log().sum();
  return f;
}

void BarrierModel::ensure_S(Block& B) {
  if (B.S_ready) return;
  B.S = B.llt.solve(Eigen::MatrixXd::Identity(B.N, B.N));
  B.S = 0.5 * (B.S + B.S.transpose()).eval();
  for (Term& t : B.terms) {
    t.SU.noalias() = B.S * t.U.transpose();
    t.SV.noalias() = B.S * t.V.transpose();
  }
  B.S_ready = true;
}

// out += scale * (<W, D_a>)_a over the unknowns of term t; <W, D_a> = 2 (U W V')_ij (+ (j,i)).
void BarrierModel::adjoint(const Term& t, const Eigen::MatrixXd& W, double scale, Eigen::VectorXd& out) const {
  scatter(t, t.U * (W * t.V.transpose()), scale, out);
}

// out += scale * 2 (Q_ij (+ Q_ji)) over the unknowns (i, j) of term t, for Q = U W V' (k x l).
void BarrierModel::scatter(const Term& t, const Eigen::MatrixXd& Q, double scale, Eigen::VectorXd& out) {
  for (std::size_t a = 0; a < t.unknowns.size(); ++a) {
    const auto [i, j] = t.unknowns[a];
    double v = Q(i, j);
    if (t.symmetric && i != j) v += Q(j, i);
    out(t.offset + static_cast<Index>(a)) += 2.0 * scale * v;
  }
}

void BarrierModel::gradient(Eigen::VectorXd& g) {
  g = Eigen::VectorXd::Zero(m_);
  for (Block& B : blocks_) {
    ensure_S(B);
    for (const Term& t : B.terms) scatter(t, t.U * t.SV, 1.0, g);  // <S, D_a>, with S V' cached
    for (const Sparse& s : B.sparse)
      for (const auto& e : s.nz) g(s.index) += B.S(e.row(), e.col()) * e.value();
  }
  if (slack_.size() > 0) g += A_.transpose() * slack_.cwiseInverse();
}

void BarrierModel::third_derivative(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  out = Eigen::VectorXd::Zero(m_);
  for (Block& B : blocks_) {
    ensure_S(B);
    // A(v): the linear part of F_b at v.
    Eigen::MatrixXd Av = Eigen::MatrixXd::Zero(B.N, B.N);
    add_linear_part(B, v, Av);
    const Eigen::MatrixXd SA = B.S * Av;
    Eigen::MatrixXd M = SA * SA * B.S;  // S A S A S
    M = 0.5 * (M + M.transpose()).eval();
    // <F_i, M> over the coefficients: <D_a, M> = 2 (U M V')_ij (+ (j, i)), via adjoint().
    for (const Term& t : B.terms) adjoint(t, M, 1.0, out);
    for (const Sparse& sp : B.sparse) {
      double w = 0.0;
      for (const auto& e : sp.nz) w += M(e.row(), e.col()) * e.value();
      out(sp.index) += w;
    }
  }
  out *= 2.0;
  if (A_.rows() > 0) {
    const Eigen::VectorXd av = A_ * v;
    const Eigen::VectorXd w = 2.0 * av.cwiseAbs2().cwiseQuotient(slack_.cwiseAbs2().cwiseProduct(slack_));
    out += A_.transpose() * w;
  }
}

double BarrierModel::trace_S_F0() {
  double v = 0.0;
  for (Block& B : blocks_) {
    ensure_S(B);
    v += B.S.cwiseProduct(B.F0).sum();
  }
  if (slack_.size() > 0) v -= b_.cwiseQuotient(slack_).sum();
  return v;
}

void BarrierModel::hessian(Eigen::MatrixXd& H) {
  // Hh collects each unordered pair of terms once (diagonal pairs halved); H = Hh + Hh'.
  Eigen::MatrixXd& Hh = H;
  Hh = Eigen::MatrixXd::Zero(m_, m_);
  for (Block& B : blocks_) {
    ensure_S(B);
    const std::size_t nt = B.terms.size();
    for (std::size_t ti = 0; ti < nt; ++ti) {
      const Term& t = B.terms[ti];
      for (std::size_t si = ti; si < nt; ++si) {
        const Term& s = B.terms[si];
        const double w = (si == ti ? 0.5 : 1.0) * 2.0;
        const Eigen::MatrixXd A1 = t.V * s.SU;  // l_t x k_s
        const Eigen::MatrixXd A2 = s.V * t.SU;  // l_s x k_t
        const Eigen::MatrixXd B1 = t.V * s.SV;  // l_t x l_s
        const Eigen::MatrixXd B2 = s.U * t.SU;  // k_s x k_t
        Eigen::MatrixXd Lm(s.k, 4), Rm(s.l, 4), G(s.k, s.l);
        for (std::size_t a = 0; a < t.unknowns.size(); ++a) {
          const auto [i, j] = t.unknowns[a];
          Lm.col(0) = A1.row(j).transpose();
          Rm.col(0) = A2.col(i);
          Lm.col(1) = B2.col(i);
          Rm.col(1) = B1.row(j).transpose();
          int r = 2;
          if (t.symmetric && i != j) {
            Lm.col(2) = A1.row(i).transpose();
            Rm.col(2) = A2.col(j);
            Lm.col(3) = B2.col(j);
            Rm.col(3) = B1.row(i).transpose();
            r = 4;
          }
          G.noalias() = Lm.leftCols(r) * Rm.leftCols(r).transpose();
          double* col = Hh.col(t.offset + static_cast<Index>(a)).data() + s.offset;
          if (s.symmetric) {
            Index b = 0;
            for (Index q = 0; q < s.l; ++q) {
              for (Index p = 0; p < q; ++p, ++b) col[b] += w * (G(p, q) + G(q, p));
              col[b++] += w * G(q, q);
            }
          } else {
            for (Index q = 0; q < s.l; ++q)
              for (Index p = 0; p < s.k; ++p) col[p + q * s.k] += w * G(p, q);
          }
        }
      }
    }
    // Scalar (sparse) terms: W_i = S M_i S, then <W_i, D_b> for every other coefficient.
    Eigen::MatrixXd W(B.N, B.N);
    for (const Sparse& si : B.sparse) {
      W.setZero();
      for (const auto& e : si.nz) W.noalias() += e.value() * B.S.col(e.row()) * B.S.row(e.col());
      for (const Sparse& sj : B.sparse) {
        double v = 0.0;
        for (const auto& e : sj.nz) v += W(e.row(), e.col()) * e.value();
        Hh(sj.index, si.index) += 0.5 * v;
      }
      Eigen::VectorXd h = Eigen::VectorXd::Zero(m_);
      for (const Term& t : B.terms) adjoint(t, W, 1.0, h);
      Hh.col(si.index) += h;
    }
  }
  if (A_.rows() > 0) {
    const Eigen::VectorXd d = slack_.cwiseInverse();
    for (Index r = 0; r < A_.outerSize(); ++r)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator p(A_, r); p; ++p)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator q(A_, r); q; ++q)
          Hh(p.col(), q.col()) += 0.5 * p.value() * q.value() * d(r) * d(r);
  }
  // H = Hh + Hh' in place, by tiles of 64 x 64: the mirror entry Hh(j, i) lies a column stride
  // away, so the untiled loop took a cache miss per entry once m^2 doubles exceed the cache
  // (m = 1141 at BRL n = 40: 10 MB). Each sum is the same as before (bit for bit).
  constexpr Index tile = 64;
  for (Index j0 = 0; j0 < m_; j0 += tile) {
    const Index j1 = std::min(j0 + tile, m_);
    for (Index i0 = j0; i0 < m_; i0 += tile) {
      const Index i1 = std::min(i0 + tile, m_);
      for (Index j = j0; j < j1; ++j)
        for (Index i = std::max(i0, j + 1); i < i1; ++i) Hh(i, j) = Hh(j, i) = Hh(i, j) + Hh(j, i);
    }
  }
  Hh.diagonal() *= 2.0;
}

}  // namespace fdi::solvers::detail
