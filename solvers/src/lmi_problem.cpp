#include "fdi/solvers/lmi_problem.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fdi::solvers {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A diagonal block must be symmetric: ||M - M'||_max <= 64 eps ||M||_max (a few roundoffs of
// an expression like C' V C formed in floating point; anything larger is a modelling error).
void require_symmetric(const Eigen::MatrixXd& M, const char* what) {
  const double s = M.cwiseAbs().maxCoeff();
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 64 * kEps * s)
    throw std::invalid_argument(std::string(what) +
                                ": the term on a diagonal block is not symmetric");
}

std::string dims(Index r, Index c) { return std::to_string(r) + "x" + std::to_string(c); }

}  // namespace

// ------------------------------------------------------------------------------- LinearForm
LinearForm& LinearForm::add(const Var& X, const Eigen::MatrixXd& C) {
  if (!X.valid()) throw std::invalid_argument("LinearForm::add: invalid variable");
  if (C.rows() != X.rows || C.cols() != X.cols)
    throw std::invalid_argument("LinearForm::add: coefficient is " + dims(C.rows(), C.cols()) +
                                ", variable is " + dims(X.rows, X.cols));
  if (X.kind == VarKind::symmetric) {
    Index k = X.offset;
    for (Index j = 0; j < X.rows; ++j)
      for (Index i = 0; i <= j; ++i, ++k) entries_.emplace_back(k, i == j ? C(i, i) : C(i, j) + C(j, i));
  } else {
    for (Index j = 0; j < X.cols; ++j)
      for (Index i = 0; i < X.rows; ++i) entries_.emplace_back(X.offset + i + j * X.rows, C(i, j));
  }
  return *this;
}

LinearForm& LinearForm::add(const Var& s, double a) {
  if (!s.valid()) throw std::invalid_argument("LinearForm::add: invalid variable");
  if (s.rows != s.cols) throw std::invalid_argument("LinearForm::add(X, a): X must be square or scalar");
  return add(s, Eigen::MatrixXd(a * Eigen::MatrixXd::Identity(s.rows, s.cols)));
}

// -------------------------------------------------------------------------------------- Lmi
Lmi::Lmi(std::vector<Index> block_sizes, std::string name) : sizes_(std::move(block_sizes)), name_(std::move(name)) {
  if (sizes_.empty()) throw std::invalid_argument("Lmi: block_sizes is empty");
  offsets_.assign(1, 0);
  for (Index s : sizes_) {
    if (s <= 0) throw std::invalid_argument("Lmi: block sizes must be positive");
    offsets_.push_back(offsets_.back() + s);
  }
  F0_ = Eigen::MatrixXd::Zero(size(), size());
}

void Lmi::check_block(int r, int c, Index rows, Index cols, const char* what) const {
  const int nb = static_cast<int>(sizes_.size());
  if (r < 0 || c < 0 || r >= nb || c >= nb)
    throw std::invalid_argument(std::string(what) + ": block (" + std::to_string(r) + "," +
                                std::to_string(c) + ") out of range");
  if (rows != sizes_[r] || cols != sizes_[c])
    throw std::invalid_argument(std::string(what) + ": block (" + std::to_string(r) + "," +
                                std::to_string(c) + ") is " + dims(sizes_[r], sizes_[c]) +
                                ", the term is " + dims(rows, cols));
}

void Lmi::place(int r, int c, const Eigen::MatrixXd& M, Eigen::MatrixXd& into) const {
  into.block(offsets_[r], offsets_[c], M.rows(), M.cols()) += M;
  if (r != c) into.block(offsets_[c], offsets_[r], M.cols(), M.rows()) += M.transpose();
}

void Lmi::add_structured(const Var& X, Eigen::MatrixXd U, Eigen::MatrixXd V) {
  for (Term& t : terms_)
    if (t.var.id == X.id && t.U.rows() == U.rows() && t.U == U) {
      t.V += V;  // same variable and left factor: U'X V1 + U'X V2 = U'X (V1 + V2)
      return;
    }
  terms_.push_back({X, std::move(U), std::move(V)});
}

Lmi& Lmi::add_term(int r, int c, const Eigen::MatrixXd& L, const Var& X, const Eigen::MatrixXd& R) {
  if (!X.valid()) throw std::invalid_argument("Lmi::add_term: invalid variable");
  if (L.cols() != X.rows || R.rows() != X.cols)
    throw std::invalid_argument("Lmi::add_term: L X R with L " + dims(L.rows(), L.cols()) + ", X " +
                                dims(X.rows, X.cols) + ", R " + dims(R.rows(), R.cols()));
  check_block(r, c, L.rows(), R.cols(), "Lmi::add_term");
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(X.rows, size()), V = Eigen::MatrixXd::Zero(X.cols, size());
  U.middleCols(offsets_[r], sizes_[r]) = L.transpose();
  V.middleCols(offsets_[c], sizes_[c]) = R;
  add_structured(X, std::move(U), std::move(V));
  return *this;
}

Lmi& Lmi::add_term(int r, int c, const Var& X, const Eigen::MatrixXd& R) {
  return add_term(r, c, Eigen::MatrixXd::Identity(X.rows, X.rows), X, R);
}
Lmi& Lmi::add_term(int r, int c, const Eigen::MatrixXd& L, const Var& X) {
  return add_term(r, c, L, X, Eigen::MatrixXd::Identity(X.cols, X.cols));
}
Lmi& Lmi::add_term(int r, int c, const Var& X) {
  return add_term(r, c, Eigen::MatrixXd::Identity(X.rows, X.rows), X,
                  Eigen::MatrixXd::Identity(X.cols, X.cols));
}

Lmi& Lmi::add_congruence(int r, const Var& X, const Eigen::MatrixXd& L, double alpha) {
  if (!X.valid()) throw std::invalid_argument("Lmi::add_congruence: invalid variable");
  if (X.kind == VarKind::full)
    throw std::invalid_argument("Lmi::add_congruence: L X L' of a full (non-symmetric) variable is not symmetric");
  if (L.cols() != X.rows)
    throw std::invalid_argument("Lmi::add_congruence: L is " + dims(L.rows(), L.cols()) + ", X is " +
                                dims(X.rows, X.cols));
  check_block(r, r, L.rows(), L.rows(), "Lmi::add_congruence");
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(X.rows, size());
  U.middleCols(offsets_[r], sizes_[r]) = L.transpose();
  Eigen::MatrixXd V = 0.5 * alpha * U;  // U'XV + V'XU = alpha L X L' for symmetric X
  add_structured(X, std::move(U), std::move(V));
  return *this;
}

Lmi& Lmi::add_congruence(int r, const Var& X, double alpha) {
  return add_congruence(r, X, Eigen::MatrixXd::Identity(X.rows, X.rows), alpha);
}

Lmi& Lmi::add_scalar_term(int r, int c, const Var& s, const Eigen::MatrixXd& M) {
  if (!s.valid() || s.kind != VarKind::scalar)
    throw std::invalid_argument("Lmi::add_scalar_term: the variable must be a scalar");
  check_block(r, c, M.rows(), M.cols(), "Lmi::add_scalar_term");
  Eigen::MatrixXd Mr = M;
  if (r == c) {
    require_symmetric(M, "Lmi::add_scalar_term");
    Mr = 0.5 * (M + M.transpose());
  }
  for (ScalarTerm& t : scalar_terms_)
    if (t.var.id == s.id) {
      place(r, c, Mr, t.M);
      return *this;
    }
  scalar_terms_.push_back({s, Eigen::MatrixXd::Zero(size(), size())});
  place(r, c, Mr, scalar_terms_.back().M);
  return *this;
}

Lmi& Lmi::add_constant(int r, int c, const Eigen::MatrixXd& M) {
  check_block(r, c, M.rows(), M.cols(), "Lmi::add_constant");
  if (r == c) {
    require_symmetric(M, "Lmi::add_constant");
    place(r, c, Eigen::MatrixXd(0.5 * (M + M.transpose())), F0_);
  } else {
    place(r, c, M, F0_);
  }
  return *this;
}

// ------------------------------------------------------------------------------- LmiProblem
void LmiProblem::grow(Index extra) {
  const Index old = n_;
  n_ += extra;
  c_.conservativeResize(n_);
  lower_.conservativeResize(n_);
  upper_.conservativeResize(n_);
  c_.tail(extra).setZero();
  lower_.tail(extra).setConstant(-inf);
  upper_.tail(extra).setConstant(inf);
  (void)old;
}

Var LmiProblem::add_var(VarKind kind, Index rows, Index cols, std::string name) {
  if (rows <= 0 || cols <= 0) throw std::invalid_argument("LmiProblem: variable dimensions must be positive");
  Var v;
  v.id = static_cast<int>(vars_.size());
  v.kind = kind;
  v.rows = rows;
  v.cols = cols;
  v.offset = n_;
  grow(v.size());
  vars_.push_back(v);
  names_.push_back(name.empty() ? "x" + std::to_string(v.id) : std::move(name));
  return v;
}

Var LmiProblem::add_symmetric(Index n, std::string name) { return add_var(VarKind::symmetric, n, n, std::move(name)); }
Var LmiProblem::add_matrix(Index rows, Index cols, std::string name) {
  return add_var(VarKind::full, rows, cols, std::move(name));
}
Var LmiProblem::add_scalar(std::string name) { return add_var(VarKind::scalar, 1, 1, std::move(name)); }

void LmiProblem::check_var(const Var& X, const char* who) const {
  if (!X.valid() || X.id >= static_cast<int>(vars_.size())) throw std::invalid_argument(std::string(who) + ": unknown variable");
  const Var& v = vars_[X.id];
  if (v.kind != X.kind || v.rows != X.rows || v.cols != X.cols || v.offset != X.offset)
    throw std::invalid_argument(std::string(who) + ": the variable does not belong to this problem");
}

Index LmiProblem::index(const Var& X, Index i, Index j) const {
  check_var(X, "LmiProblem::index");
  if (i < 0 || j < 0 || i >= X.rows || j >= X.cols) throw std::invalid_argument("LmiProblem::index: out of range");
  if (X.kind == VarKind::symmetric) {
    if (i > j) std::swap(i, j);
    return X.offset + j * (j + 1) / 2 + i;
  }
  return X.offset + i + j * X.rows;
}

int LmiProblem::add_lmi(const Lmi& lmi, Strictness strictness, double margin) {
  LmiConstraint k;
  k.name = lmi.name().empty() ? "LMI" + std::to_string(lmis_.size()) : lmi.name();
  k.block_sizes = lmi.block_sizes();
  k.size = lmi.size();
  k.strictness = strictness;
  k.margin = margin;
  k.F0 = lmi.constant();
  for (const auto& t : lmi.terms()) {
    check_var(t.var, "LmiProblem::add_lmi");
    k.structured.push_back({t.var.id, t.U, t.V});
  }
  for (const auto& t : lmi.scalar_terms()) {
    check_var(t.var, "LmiProblem::add_lmi");
    k.scalar.push_back({t.var.offset, t.M.sparseView()});
  }
  lmis_.push_back(std::move(k));
  return static_cast<int>(lmis_.size()) - 1;
}

int LmiProblem::add_lmi(Index size, const Eigen::MatrixXd& F0,
                        std::vector<std::pair<Index, Eigen::SparseMatrix<double>>> terms,
                        Strictness strictness, double margin, std::string name) {
  if (size <= 0 || F0.rows() != size || F0.cols() != size)
    throw std::invalid_argument("LmiProblem::add_lmi: F0 must be size x size");
  require_symmetric(F0, "LmiProblem::add_lmi (F0)");
  LmiConstraint k;
  k.name = name.empty() ? "LMI" + std::to_string(lmis_.size()) : std::move(name);
  k.block_sizes = {size};
  k.size = size;
  k.strictness = strictness;
  k.margin = margin;
  k.F0 = 0.5 * (F0 + F0.transpose());
  for (auto& [i, M] : terms) {
    if (i < 0 || i >= n_) throw std::invalid_argument("LmiProblem::add_lmi: unknown index " + std::to_string(i));
    if (M.rows() != size || M.cols() != size) throw std::invalid_argument("LmiProblem::add_lmi: a term is not size x size");
    const Eigen::MatrixXd D(M);
    require_symmetric(D, "LmiProblem::add_lmi (term)");
    k.scalar.push_back({i, std::move(M)});
  }
  lmis_.push_back(std::move(k));
  return static_cast<int>(lmis_.size()) - 1;
}

Eigen::SparseVector<double> LmiProblem::compile(const LinearForm& f, const char* who) const {
  Eigen::SparseVector<double> a(n_);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n_);
  for (const auto& [i, v] : f.entries()) {
    if (i < 0 || i >= n_) throw std::invalid_argument(std::string(who) + ": the form uses an unknown variable");
    d(i) += v;
  }
  for (Index i = 0; i < n_; ++i)
    if (d(i) != 0.0) a.insert(i) = d(i);
  return a;
}

void LmiProblem::add_inequality(const LinearForm& f, double rhs) {
  ineq_.push_back({compile(f, "LmiProblem::add_inequality"), rhs - f.constant()});
}
void LmiProblem::add_equality(const LinearForm& f, double rhs) {
  eq_.push_back({compile(f, "LmiProblem::add_equality"), rhs - f.constant()});
}

void LmiProblem::set_bounds(const Var& X, double lower, double upper) {
  check_var(X, "LmiProblem::set_bounds");
  for (Index i = X.offset; i < X.offset + X.size(); ++i) set_bounds(i, lower, upper);
}
void LmiProblem::set_bounds(Index i, double lower, double upper) {
  if (i < 0 || i >= n_) throw std::invalid_argument("LmiProblem::set_bounds: index out of range");
  if (!(lower < upper)) throw std::invalid_argument("LmiProblem::set_bounds: lower must be < upper");
  lower_(i) = lower;
  upper_(i) = upper;
}

void LmiProblem::minimize(const LinearForm& f) {
  c_ = Eigen::VectorXd(compile(f, "LmiProblem::minimize"));
  c0_ = f.constant();
  maximize_ = false;
}
void LmiProblem::maximize(const LinearForm& f) {
  c_ = -Eigen::VectorXd(compile(f, "LmiProblem::maximize"));
  c0_ = -f.constant();
  maximize_ = true;
}

double LmiProblem::objective(const Eigen::VectorXd& x) const {
  const double v = c_.dot(x) + c0_;
  return maximize_ ? -v : v;
}

Eigen::SparseMatrix<double> LmiProblem::coefficients(int b) const {
  if (b < 0 || b >= static_cast<int>(lmis_.size())) throw std::invalid_argument("LmiProblem::coefficients: no such LMI");
  const LmiConstraint& k = lmis_[b];
  const Index N = k.size;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd D(N, N);
  auto flush = [&](Index col) {
    for (Index j = 0; j < N; ++j)
      for (Index i = 0; i < N; ++i)
        if (D(i, j) != 0.0) trip.emplace_back(i + j * N, col, D(i, j));
  };
  for (const auto& t : k.structured) {
    const Var& X = vars_[t.var];
    auto uv = [&](Index i, Index j) {  // U' e_i e_j' V + transpose
      D.noalias() += t.U.row(i).transpose() * t.V.row(j);
      D.noalias() += t.V.row(j).transpose() * t.U.row(i);
    };
    if (X.kind == VarKind::symmetric) {
      Index col = X.offset;
      for (Index j = 0; j < X.rows; ++j)
        for (Index i = 0; i <= j; ++i, ++col) {
          D.setZero();
          uv(i, j);
          if (i != j) uv(j, i);
          flush(col);
        }
    } else {
      for (Index j = 0; j < X.cols; ++j)
        for (Index i = 0; i < X.rows; ++i) {
          D.setZero();
          uv(i, j);
          flush(X.offset + i + j * X.rows);
        }
    }
  }
  for (const auto& s : k.scalar)
    for (Index j = 0; j < s.M.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(s.M, j); it; ++it)
        trip.emplace_back(it.row() + it.col() * N, s.index, it.value());
  Eigen::SparseMatrix<double> G(N * N, n_);
  G.setFromTriplets(trip.begin(), trip.end());  // duplicates add
  G.prune(0.0);
  return G;
}

Eigen::MatrixXd LmiProblem::evaluate(int b, const Eigen::VectorXd& x) const {
  if (x.size() != n_) throw std::invalid_argument("LmiProblem::evaluate: x has the wrong size");
  const Index N = lmis_.at(b).size;
  Eigen::VectorXd f = coefficients(b) * x;
  return lmis_[b].F0 + Eigen::Map<Eigen::MatrixXd>(f.data(), N, N);
}

Eigen::MatrixXd LmiProblem::value(const Var& X, const Eigen::VectorXd& x) const {
  check_var(X, "LmiProblem::value");
  if (x.size() != n_) throw std::invalid_argument("LmiProblem::value: x has the wrong size");
  Eigen::MatrixXd M(X.rows, X.cols);
  for (Index j = 0; j < X.cols; ++j)
    for (Index i = 0; i < X.rows; ++i) M(i, j) = x(index(X, i, j));
  return M;
}

}  // namespace fdi::solvers
