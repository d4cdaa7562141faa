// Internal: the log-det barrier of an LMI problem, its gradient and Hessian from the term
// structure (see sdp_barrier.h for the method).
//
//   phi(x) = - sum_b log det(-F_b(x)) - sum_k log(b_k - a_k' x)
//   grad_i = sum_b tr(S_b F_bi) + sum_k a_ki / s_k,           S_b = (-F_b)^-1, s_k = b_k - a_k'x
//   H_ij   = sum_b tr(S_b F_bi S_b F_bj) + sum_k a_ki a_kj / s_k^2
//
// For a structured term F += U'XV + V'X'U and an unknown x_a = X_ij the coefficient is
// D_a = U' e_i e_j' V + V' e_j e_i' U, so for two terms t, s of one block
//   tr(S D_a S D_b) = 2 [ (V_t S U_s')_jp (V_s S U_t')_qi + (V_t S V_s')_jq (U_s S U_t')_pi ]
// with b = (p, q): the four small products cost O(N^2 (k + l)) per pair of terms and each Hessian
// entry O(1), i.e. O(n^4) for a Lyapunov term P A + A'P instead of O(n^6) entry by entry.
// A symmetric unknown (i < j) sums the orientations (i, j) and (j, i).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <vector>

#include "fdi/solvers/lmi_problem.h"

namespace fdi::solvers::detail {

class BarrierModel {
 public:
  // margins[b]: F_b(x) + margins[b] I <= 0 is the constraint. phase1: append an unknown t with
  // + t I in every LMI and every inequality (not in `box` rows). box > 0: add |x_i| <= box for
  // the original unknowns (phase I). objective_cap: if finite, add c'x <= objective_cap.
  BarrierModel(const LmiProblem& p, const std::vector<double>& margins, bool phase1, double box,
               double objective_cap);

  Index num_unknowns() const { return m_; }
  // theta = sum of block sizes + number of scalar inequalities (the barrier's parameter).
  double theta() const { return theta_; }
  const Eigen::VectorXd& c() const { return c_; }
  void set_c(const Eigen::VectorXd& c) { c_ = c; }

  // Factorises -F_b(x) (and the slacks); false if x is not strictly inside.
  bool evaluate(const Eigen::VectorXd& x);
  // After a successful evaluate():
  double barrier() const;                  // phi(x)
  void gradient(Eigen::VectorXd& g);       // grad phi
  void hessian(Eigen::MatrixXd& H);        // Hessian of phi (full symmetric)
  // Third derivative along v, as a vector: out_i = D^3 phi(x)[v, v, e_i]
  //   = 2 sum_b <F_bi, S_b A_b(v) S_b A_b(v) S_b> + 2 sum_k a_ki (a_k'v)^2 / s_k^3,
  // A_b(v) = sum_i v_i F_bi (the linear part of F_b), for the second-order predictor.
  void third_derivative(const Eigen::VectorXd& v, Eigen::VectorXd& out);
  // sum_b tr(S_b (F_b0 + margin_b I)) - sum_k b_k / s_k: mu times it is the dual objective of the
  // dual estimate Z_b = mu S_b, y_k = mu / s_k (exact on the central path).
  double trace_S_F0();

 private:
  struct Term {
    Index offset, k, l;
    bool symmetric;
    Eigen::MatrixXd U, V;    // k x N, l x N
    Eigen::MatrixXd SU, SV;  // S U', S V'
    std::vector<std::pair<Index, Index>> unknowns;  // (i, j) of each unknown (i <= j if symmetric)
  };
  struct Sparse {
    Index index;
    std::vector<Eigen::Triplet<double>> nz;  // full symmetric storage
  };
  struct Block {
    Index N;
    Eigen::MatrixXd F0;  // includes the margin
    std::vector<Term> terms;
    std::vector<Sparse> sparse;
    Eigen::MatrixXd F, S;
    // Computed once so that its status is initialised (Eigen leaves it unset until compute(),
    // and moving a Block copies it: undefined behaviour the sanitizer build reports).
    Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd::Identity(1, 1)};
    double logdet = 0;
    bool S_ready = false;
  };
  static void add_linear_part(const Block& B, const Eigen::VectorXd& x, Eigen::MatrixXd& F);
  void adjoint(const Term& t, const Eigen::MatrixXd& W, double scale, Eigen::VectorXd& out) const;
  static void scatter(const Term& t, const Eigen::MatrixXd& Q, double scale, Eigen::VectorXd& out);
  void ensure_S(Block& B);

  Index m_ = 0;
  double theta_ = 0;
  Eigen::VectorXd c_;
  std::vector<Block> blocks_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> A_;  // a_k' rows
  Eigen::VectorXd b_, slack_;
};

}  // namespace fdi::solvers::detail
