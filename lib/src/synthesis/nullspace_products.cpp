#include "fdi/synthesis/nullspace_products.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <stdexcept>

#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/staircase.h"
#include "fdi/analysis/system_pencil.h"
#include "fdi/core/tolerance.h"

namespace fdi {

NullspaceProducts left_nullspace_products(const StateSpace& g, Index m1, const NullspaceProductsOptions& opt) {
  const Index n = g.order(), p = g.num_outputs(), m = g.num_inputs();
  if (m1 < 0 || m1 > m) throw std::invalid_argument("left_nullspace_products: m1 outside [0, inputs]");
  const Index m2 = m - m1;
  NullspaceProducts r;
  const Matrix B1 = g.B().leftCols(m1), D1 = g.D().leftCols(m1);
  // The tolerance rule of left_nullspace (on G1 alone).
  const double scale = tol::scale_of(g.A(), g.E(), B1, g.C(), D1);
  r.tol = opt.tol > 0 ? opt.tol : tol::rank(n + p, n + m1, scale);

  Matrix A = g.A(), E = g.is_descriptor() ? g.E() : Matrix(Matrix::Identity(n, n)), B = g.B(), C = g.C();
  Index nu = 0;
  if (n > 0 && m1 > 0) {
    bool e_ok = true;
    if (g.is_descriptor()) e_ok = Eigen::ColPivHouseholderQR<Matrix>(g.E()).rank() == n;
    if (e_ok) {
      StaircaseOptions so;
      so.tol = r.tol;
      StateSpace g1 = g.is_descriptor() ? StateSpace(g.A(), g.E(), B1, g.C(), D1, g.ts())
                                        : StateSpace(g.A(), B1, g.C(), D1, g.ts());
      const Staircase c = controllability_staircase(g1, so);
      nu = n - c.reduced_order;
      A = c.system.A();
      if (g.is_descriptor()) E = c.system.E();
      B = c.Q * g.B();
      C = c.system.C();
      B.leftCols(m1) = c.system.B();  // exactly the staircase's (zero on the uncontrolled rows)
    }
  }
  const Index nc = n - nu;
  const Matrix Acc = A.bottomRightCorner(nc, nc), Ecc = E.bottomRightCorner(nc, nc);
  const Matrix Auu = A.topLeftCorner(nu, nu), Euu = E.topLeftCorner(nu, nu);
  const Matrix Acu = A.bottomLeftCorner(nc, nu), Ecu = E.bottomLeftCorner(nc, nu);
  const Matrix Cc = C.rightCols(nc), Cu = C.leftCols(nu);
  const Matrix B1c = B.bottomLeftCorner(nc, m1);
  const Matrix B2c = B.bottomRightCorner(nc, m2), B2u = B.topRightCorner(nu, m2);
  const Matrix D2 = g.D().rightCols(m2);

  const StateSpace gc = g.is_descriptor() ? StateSpace(Acc, Ecc, B1c, Cc, D1, g.ts()) : StateSpace(Acc, B1c, Cc, D1, g.ts());
  PencilOptions po;
  po.tol = r.tol;
  const LeftStructure ls = left_structure(gc, po);
  r.degrees = ls.left_indices;
  const Index nl = ls.Al.rows(), q = ls.Cl.rows();
  r.rows = q;
  r.basis_order = nl;
  r.uncontrolled = nu;

  // [Bv; Dv] for v = [x_u; w] (header).
  Matrix K = Matrix::Zero(nc, nu);
  if (nu > 0 && g.is_descriptor()) K = Euu.transpose().partialPivLu().solve(Ecu.transpose()).transpose();
  Matrix V(nc + p, nu + m2);
  V.topLeftCorner(nc, nu) = Acu - K * Auu;
  V.topRightCorner(nc, m2) = B2c - K * B2u;
  V.bottomLeftCorner(p, nu) = Cu;
  V.bottomRightCorner(p, m2) = D2;
  const Matrix QlV = ls.Ql * V, QcV = ls.Qc * V;

  const Index nr = nl + nu;
  Matrix Ar = Matrix::Zero(nr, nr), Er = Matrix::Zero(nr, nr), Br = Matrix::Zero(nr, p + m2), Cr(q, nr), Dr(q, p + m2);
  Ar.topLeftCorner(nl, nl) = ls.Al;
  Ar.topRightCorner(nl, nu) = QlV.leftCols(nu);
  Ar.bottomRightCorner(nu, nu) = Auu;
  Er.topLeftCorner(nl, nl) = ls.El;
  Er.bottomRightCorner(nu, nu) = Euu;
  Br.topLeftCorner(nl, p) = ls.Ql.rightCols(p);
  Br.topRightCorner(nl, m2) = QlV.rightCols(m2);
  Br.bottomRightCorner(nu, m2) = B2u;
  Cr << ls.Cl, QcV.leftCols(nu);
  Dr << ls.Qc.rightCols(p), QcV.rightCols(m2);
  const bool standard = !g.is_descriptor() && (nl == 0 || ls.El.isIdentity(0.0));
  StateSpace s = standard ? StateSpace(Ar, Br, Cr, Dr, g.ts()) : StateSpace(Ar, Er, Br, Cr, Dr, g.ts());
  Signals in = g.outputs();
  for (Index j = m1; j < m; ++j) in.push_back(g.inputs()[static_cast<std::size_t>(j)]);
  s.set_inputs(std::move(in));
  s.set_outputs(numbered_signals("n", q, "r"));
  if (nu > 0 && opt.minimal_if_uncontrolled) {
    StaircaseOptions so;
    so.tol = r.tol;
    s = minimal_realization(s, so).system;
  } else {
    s.set_states(numbered_signals("z", nr, "x"));
  }
  r.stacked = std::move(s);
  return r;
}

}  // namespace fdi
