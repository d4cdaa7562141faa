#include "fdi/arr/parity_space.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "fdi/core/tolerance.h"

namespace fdi::arr {
namespace {

Matrix toeplitz(const Matrix& C, const Matrix& A, const Matrix& B, const Matrix& D, Index s) {
  const Index p = C.rows(), m = B.cols();
  Matrix T = Matrix::Zero((s + 1) * p, (s + 1) * m);
  Matrix CAk = C;  // C A^(i-j-1)
  for (Index i = 0; i <= s; ++i) T.block(i * p, i * m, p, m) = D;
  for (Index d = 1; d <= s; ++d) {
    const Matrix blk = CAk * B;
    for (Index j = 0; j + d <= s; ++j) T.block((j + d) * p, j * m, p, m) = blk;
    CAk = CAk * A;
  }
  return T;
}

Matrix cols_of(const Matrix& M, const std::vector<Index>& c) {
  Matrix out(M.rows(), static_cast<Index>(c.size()));
  for (std::size_t k = 0; k < c.size(); ++k) out.col(static_cast<Index>(k)) = M.col(c[k]);
  return out;
}

// Orthonormal basis (rows) of the left nullspace of M.
Matrix left_null(const Matrix& M, double rank_tolerance) {
  if (M.cols() == 0) return Matrix::Identity(M.rows(), M.rows());
  Eigen::JacobiSVD<Matrix> svd(M, Eigen::ComputeFullU);
  const Vector& sv = svd.singularValues();
  const double t = tol::resolve(rank_tolerance, tol::rank(M.rows(), M.cols(), sv.size() ? sv(0) : 0.0));
  Index r = 0;
  for (Index i = 0; i < sv.size(); ++i) r += sv(i) > t;
  return svd.matrixU().rightCols(M.rows() - r).transpose();
}

struct Stack {
  Matrix O, Tu, Td, Tf;
  std::vector<Index> fault_inputs;
};

Stack stack(const StateSpace& sys, Index s) {
  if (!sys.is_discrete()) throw std::invalid_argument("parity_space: the system must be discrete-time");
  if (s < 0) throw std::invalid_argument("parity_space: order s must be >= 0");
  Stack st;
  const Index p = sys.num_outputs(), n = sys.order();
  st.O.resize((s + 1) * p, n);
  Matrix CAk = sys.C();
  for (Index i = 0; i <= s; ++i) {
    st.O.middleRows(i * p, p) = CAk;
    CAk = CAk * sys.A();
  }
  auto part = [&](const char* group) {
    const auto idx = sys.input_indices(group);
    return toeplitz(sys.C(), sys.A(), cols_of(sys.B(), idx), cols_of(sys.D(), idx), s);
  };
  st.Tu = part("u");
  st.Td = part("d");
  st.Tf = part("f");
  st.fault_inputs = sys.input_indices("f");
  return st;
}

// Columns of Tf that belong to fault j (one per time shift).
std::vector<Index> fault_block(Index j, Index nf, Index s) {
  std::vector<Index> c;
  for (Index t = 0; t <= s; ++t) c.push_back(t * nf + j);
  return c;
}

std::vector<int> signature_of(const Matrix& W, const Matrix& Tf, Index nf, Index s, double zero_tol) {
  std::vector<int> sig(static_cast<std::size_t>(nf), 0);
  if (W.rows() == 0) return sig;
  const Matrix R = W * Tf;
  const double scale = std::max(Tf.norm(), 1.0);
  for (Index j = 0; j < nf; ++j) sig[static_cast<std::size_t>(j)] = cols_of(R, fault_block(j, nf, s)).norm() > zero_tol * scale;
  return sig;
}

Matrix hstack(const Matrix& a, const Matrix& b) {
  Matrix m(a.rows(), a.cols() + b.cols());
  m << a, b;
  return m;
}

}  // namespace

ParitySpace parity_space(const StateSpace& sys, Index s, const std::vector<std::string>& decouple,
                         const ParityOptions& options) {
  Stack st = stack(sys, s);
  ParitySpace ps;
  ps.order = s;
  for (Index c : st.fault_inputs) ps.faults.push_back(sys.inputs()[static_cast<std::size_t>(c)].name);
  const Index nf = static_cast<Index>(ps.faults.size());
  Matrix unknown = hstack(st.O, st.Td);
  for (const auto& name : decouple) {
    const auto it = std::find(ps.faults.begin(), ps.faults.end(), name);
    if (it == ps.faults.end()) throw std::invalid_argument("parity_space: no fault named " + name);
    unknown = hstack(unknown, cols_of(st.Tf, fault_block(it - ps.faults.begin(), nf, s)));
  }
  ps.W = left_null(unknown, options.rank_tolerance);
  ps.signature = signature_of(ps.W, st.Tf, nf, s, options.zero_tolerance);
  ps.O = std::move(st.O);
  ps.Tu = std::move(st.Tu);
  ps.Td = std::move(st.Td);
  ps.Tf = std::move(st.Tf);
  return ps;
}

ParitySignatures parity_signatures(const StateSpace& sys, Index max_order, const ParityOptions& options) {
  ParitySignatures out;
  std::map<std::vector<int>, Index, std::greater<>> found;  // signature -> least order
  for (Index s = 0; s <= max_order; ++s) {
    const Stack st = stack(sys, s);
    const Index nf = static_cast<Index>(st.fault_inputs.size());
    if (nf > 20) throw std::invalid_argument("parity_signatures: more than 20 faults");
    if (out.faults.empty())
      for (Index c : st.fault_inputs) out.faults.push_back(sys.inputs()[static_cast<std::size_t>(c)].name);
    const Matrix base = hstack(st.O, st.Td);
    for (std::uint32_t mask = 0; mask < (1u << nf); ++mask) {
      std::vector<Index> cols;
      for (Index j = 0; j < nf; ++j)
        if (mask >> j & 1u) {
          const auto b = fault_block(j, nf, s);
          cols.insert(cols.end(), b.begin(), b.end());
        }
      const Matrix W = left_null(hstack(base, cols_of(st.Tf, cols)), options.rank_tolerance);
      const auto sig = signature_of(W, st.Tf, nf, s, options.zero_tolerance);
      if (std::none_of(sig.begin(), sig.end(), [](int v) { return v != 0; })) continue;
      found.emplace(sig, s);  // keeps the first (least) order
    }
  }
  for (const auto& [sig, s] : found) {
    out.signatures.push_back(sig);
    out.least_order.push_back(s);
  }
  return out;
}

}  // namespace fdi::arr
