#include "fdi/nullspace/simple_basis.h"

#include "bases.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/staircase.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"

namespace fdi {

std::vector<Complex> chain_poles(const PoleSpec& spec, Index eta, bool discrete) {
  const double fallback = spec.sdeg != 0.0 ? spec.sdeg : (discrete ? 0.5 : -1.0);
  // Expand the list into slots: a complex pole written once gets its conjugate next to it.
  std::vector<Complex> slots;
  for (std::size_t i = 0; i < spec.poles.size(); ++i) {
    const Complex z = spec.poles[i];
    if (z.imag() == 0.0) {
      slots.push_back(z);
    } else {
      slots.push_back(Complex(z.real(), std::abs(z.imag())));
      slots.push_back(Complex(z.real(), -std::abs(z.imag())));
      if (i + 1 < spec.poles.size() && spec.poles[i + 1] == std::conj(z)) ++i;
    }
  }
  std::vector<Complex> out;
  for (Index k = 0; k < eta; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    if (s < slots.size()) {
      const bool first_of_pair = slots[s].imag() > 0;
      if (first_of_pair && k + 1 == eta)
        out.push_back(Complex(slots[s].real(), 0.0));
      else
        out.push_back(slots[s]);
    } else {
      out.push_back(Complex(fallback, 0.0));
    }
  }
  return out;
}

namespace {

// Coefficients a_0..a_{eta-1} of prod (lambda - p_k) = lambda^eta + a_{eta-1} lambda^{eta-1} + ...
Vector monic_coefficients(const std::vector<Complex>& p) {
  std::vector<Complex> c{Complex(1.0)};  // highest power first
  for (const Complex& z : p) {
    std::vector<Complex> d(c.size() + 1, Complex(0.0));
    for (std::size_t i = 0; i < c.size(); ++i) {
      d[i] += c[i];
      d[i + 1] -= z * c[i];
    }
    c = std::move(d);
  }
  const Index eta = static_cast<Index>(p.size());
  Vector a(eta);
  for (Index k = 0; k < eta; ++k) a(k) = c[static_cast<std::size_t>(eta - k)].real();  // a_k
  return a;
}

}  // namespace

namespace {

// The rank tolerance both methods use on the standard realization (E = I) of the basis.
double simple_basis_tolerance(const StateSpace& b, double tol_in) {
  const double scale = std::max(tol::scale_of(b.A(), b.C()), 1.0);
  return tol_in > 0 ? tol_in : tol::rank(b.order() + b.num_outputs(), b.order(), scale);
}

}  // namespace

namespace detail {

SimpleBasis simple_basis_chains(const StateSpace& b, const PoleSpec& spec, double tol_in) {
  SimpleBasis r;
  r.method = SimpleBasisMethod::chains;
  const Index n = b.order(), p = b.num_outputs();
  if (n == 0) {  // a constant basis: every row has degree 0
    r.basis = b;
    r.basis.set_outputs(numbered_signals("n", p, "r"));
    r.degrees.assign(static_cast<std::size_t>(p), 0);
    r.offsets.assign(static_cast<std::size_t>(p), 0);
    r.orders = r.degrees;
    r.status = Status::solved;
    return r;
  }
  const Matrix& A = b.A();
  const double scale = std::max(tol::scale_of(A, b.C()), 1.0);
  const double tol = tol_in > 0 ? tol_in : tol::rank(n + p, n, scale);

  // Output basis: an orthogonal row compression of C (rows beyond its rank are degree 0).
  Matrix U = Matrix::Identity(p, p);  // C = U S V'
  if (b.C().size() > 0) U = Eigen::JacobiSVD<Matrix>(b.C(), Eigen::ComputeFullU).matrixU();
  Matrix M = U.transpose();        // output transformation accumulated: rows of the new basis
  Matrix Ct = M * b.C();
  // Crate selection with pivoting: at level k, among the active outputs, repeatedly take the
  // row c_i A^k with the largest component orthogonal to the rows selected so far.
  std::vector<Index> eta(static_cast<std::size_t>(p), 0);
  std::vector<bool> active(static_cast<std::size_t>(p), false);
  for (Index i = 0; i < p; ++i) active[static_cast<std::size_t>(i)] = Ct.row(i).norm() > tol;
  Matrix sel(0, n), orth(0, n);  // selected rows and an orthonormal basis of their span
  std::vector<std::pair<Index, Index>> who;  // (output, level) of each selected row
  Matrix level_rows = Ct;                    // c_i A^k for the current level
  for (Index k = 0; sel.rows() < n; ++k) {
    std::vector<Index> cand;
    for (Index i = 0; i < p; ++i)
      if (active[static_cast<std::size_t>(i)]) cand.push_back(i);
    if (cand.empty()) break;
    // Relative test against the size of this level's rows (they grow like ||A||^k).
    const double thr = (tol / scale) * std::max(level_rows.norm(), std::numeric_limits<double>::min());
    bool any = false;
    while (!cand.empty()) {
      double best = -1;
      std::size_t bi = 0;
      Vector best_res;
      for (std::size_t c = 0; c < cand.size(); ++c) {
        Vector v = level_rows.row(cand[c]).transpose();
        if (orth.rows() > 0) {
          v -= orth.transpose() * (orth * v);
          v -= orth.transpose() * (orth * v);  // reorthogonalize
        }
        const double nv = v.norm();
        if (nv > best) {
          best = nv;
          bi = c;
          best_res = v;
        }
      }
      if (!(best > thr)) break;
      const Index i = cand[bi];
      sel.conservativeResize(sel.rows() + 1, n);
      sel.row(sel.rows() - 1) = level_rows.row(i);
      orth.conservativeResize(orth.rows() + 1, n);
      orth.row(orth.rows() - 1) = (best_res / best).transpose();
      who.emplace_back(i, k);
      cand.erase(cand.begin() + static_cast<std::ptrdiff_t>(bi));
      any = true;
    }
    for (Index i : cand) {  // dependent at this level: index k
      active[static_cast<std::size_t>(i)] = false;
      eta[static_cast<std::size_t>(i)] = k;
    }
    for (Index i = 0; i < p; ++i)
      if (active[static_cast<std::size_t>(i)]) eta[static_cast<std::size_t>(i)] = k + 1;
    if (!any) break;
    level_rows = level_rows * A;
  }
  if (sel.rows() != n) {
    r.status = Status::failed;
    r.message = "the basis realization is not observable";
    return r;
  }
  // q_i = O_sel^-1 e_(last row of output i).
  Eigen::PartialPivLU<Matrix> lu(sel);
  std::vector<Index> order;  // outputs with eta > 0, in the order of their chains
  for (Index i = 0; i < p; ++i)
    if (eta[static_cast<std::size_t>(i)] > 0) order.push_back(i);
  Matrix T(n, n);
  std::vector<Index> offset, last_col;
  Index col = 0;
  for (Index i : order) {
    Index pos = -1;
    for (std::size_t s = 0; s < who.size(); ++s)
      if (who[s].first == i && who[s].second == eta[static_cast<std::size_t>(i)] - 1) pos = static_cast<Index>(s);
    Vector e = Vector::Zero(n);
    e(pos) = 1.0;
    Vector q = lu.solve(e);
    offset.push_back(col);
    for (Index k = 0; k < eta[static_cast<std::size_t>(i)]; ++k) {
      T.col(col++) = q;
      q = A * q;
    }
    last_col.push_back(col - 1);
  }
  Eigen::PartialPivLU<Matrix> tlu(T);
  {
    Eigen::JacobiSVD<Matrix> ts(T);
    const Vector& s = ts.singularValues();
    r.condition = s.size() ? s(0) / s(s.size() - 1) : 1.0;
  }
  const Matrix Az = tlu.solve(A * T), Bz = tlu.solve(b.B());
  Matrix Cz = Ct * T, Dz = M * b.D();
  // Gamma: the chain-output columns; the rest of Cz must vanish (dual Luenberger form).
  const Index q = static_cast<Index>(order.size());
  Matrix Gamma(q, q), rest = Cz;
  for (Index a = 0; a < q; ++a) {
    for (Index c = 0; c < q; ++c) Gamma(a, c) = Cz(order[static_cast<std::size_t>(a)], last_col[static_cast<std::size_t>(c)]);
    rest.col(last_col[static_cast<std::size_t>(a)]).setZero();
  }
  // Consistency of the form (exact in exact arithmetic): what is left outside the chain-output
  // columns must be at the level of the rank tolerance, amplified by the conditioning of T.
  if (rest.norm() > (tol / scale) * r.condition * std::max(1.0, Cz.norm())) {
    r.status = Status::failed;
    r.message = "the observability selection did not give the observer form";
    return r;
  }
  // Output transformation of the chain rows: Gamma^-1, then injection per chain.
  Eigen::PartialPivLU<Matrix> glu(Gamma);
  Matrix Dc(q, b.num_inputs());
  {
    Matrix Drows(q, b.num_inputs());
    for (Index a = 0; a < q; ++a) Drows.row(a) = Dz.row(order[static_cast<std::size_t>(a)]);
    Dc = glu.solve(Drows);
  }
  // With C' = Gamma^-1 Cz (chain a sees its last state), inject K: column a replaces the last
  // column of chain a by the companion coefficients and removes its coupling.
  Matrix Ak = Az, Bk = Bz;
  const bool disc = b.is_discrete();
  for (Index a = 0; a < q; ++a) {
    const Index lc = last_col[static_cast<std::size_t>(a)], off = offset[static_cast<std::size_t>(a)];
    const Index e = eta[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])];
    Vector desired = Vector::Zero(n);
    desired.segment(off, e) = -monic_coefficients(chain_poles(spec, e, disc));
    const Vector kcol = desired - Az.col(lc);
    Ak.col(lc) = desired;
    Bk += kcol * Dc.row(a);
  }
  // Chains to real Schur form (orthogonal similarity per chain), rows: chains then degree 0.
  Matrix Af = Matrix::Zero(n, n), Bf(n, b.num_inputs()), Cf = Matrix::Zero(p, n), Df(p, b.num_inputs());
  for (Index a = 0; a < q; ++a) {
    const Index off = offset[static_cast<std::size_t>(a)];
    const Index e = eta[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])];
    Matrix Tm, Um;
    lapack::real_schur(Ak.block(off, off, e, e), Tm, Um);
    Af.block(off, off, e, e) = Tm;
    Bf.middleRows(off, e) = Um.transpose() * Bk.middleRows(off, e);
    Cf.block(a, off, 1, e) = Um.row(e - 1);  // e_last' Um
    Df.row(a) = Dc.row(a);
    r.degrees.push_back(e);
    r.offsets.push_back(off);
  }
  Index zr = q;
  for (Index i = 0; i < p; ++i)
    if (eta[static_cast<std::size_t>(i)] == 0) {
      Df.row(zr) = Dz.row(i);
      r.degrees.push_back(0);
      r.offsets.push_back(n);
      ++zr;
    }
  r.basis = named_basis(Af, Bf, Cf, Df, b);
  r.orders = r.degrees;
  r.status = Status::solved;
  if (r.condition > 1e8) {
    r.status = Status::solved_inaccurate;
    r.message = "ill-conditioned chain transformation";
  }
  return r;
}

}  // namespace detail

namespace {

// max over fixed complex points of ||N(l) - N(l) Q Q^H|| / ||N(l)||, Q an orthonormal basis of the
// row space of N0(l) (N0 of full row rank). Points off the real axis, away from the poles of
// stable bases (continuous) and outside the unit disc (discrete).
double row_space_residual(const StateSpace& n, const StateSpace& n0) {
  static const Complex points[] = {{0.3, 1.7}, {-0.7, 2.3}, {1.2, 0.9}, {0.1, 3.1}, {-1.5, 1.2}, {0.8, -2.4}};
  const FrequencyResponse fn(n), f0(n0);
  double worst = 0.0;
  for (const Complex& l : points) {
    const CMatrix N = fn.at(l), N0 = f0.at(l);
    const Index q0 = N0.rows();
    const CMatrix Q = Eigen::HouseholderQR<CMatrix>(N0.adjoint()).householderQ() * CMatrix::Identity(N0.cols(), q0);
    const double nn = N.norm();
    if (nn == 0.0) continue;
    const double r = (N - (N * Q) * Q.adjoint()).norm() / nn;
    worst = std::max(worst, std::isfinite(r) ? r : std::numeric_limits<double>::infinity());
  }
  return worst;
}

}  // namespace

SimpleBasis simple_basis(const StateSpace& basis0, const PoleSpec& spec, double tol, SimpleBasisMethod method) {
  const Standardized st = standardize(basis0);
  if (!usable(st.status)) {
    SimpleBasis r;
    r.status = Status::failed;
    r.message = "the basis is not proper: " + st.message;
    return r;
  }
  // The basis is observable as a descriptor pencil (left_nullspace), but E^-1 of an ill-conditioned
  // E can leave modes whose weight in Nl is below the rank tolerance of the standard realization
  // (its scale grows with cond(E)). Those are removed, as any minimal realization would, instead of
  // refusing the basis: both methods then see an observable pair at the tolerance they decide by.
  StateSpace basis = st.system;
  Index removed = 0;
  if (basis.order() > 0 && basis.num_outputs() > 0) {
    StaircaseOptions so;
    so.tol = simple_basis_tolerance(basis, tol);
    const Staircase os = observability_staircase(basis, so);
    removed = basis.order() - os.reduced_order;
    if (removed > 0) basis = trailing_part(os.system, os.reduced_order);
  }
  auto noted = [removed, &basis0](SimpleBasis r) {
    r.removed_unobservable = removed;
    if (removed > 0 && usable(r.status)) {
      r.reduction_residual = row_space_residual(r.basis, basis0);
      r.message += std::string(r.message.empty() ? "" : "; ") + std::to_string(removed) +
                   " modes of the standard realization unobservable at the rank tolerance removed";
      if (!(r.reduction_residual <= tol::simple_basis_reduction)) {
        r.status = Status::solved_inaccurate;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.3g > %.3g relative", r.reduction_residual, tol::simple_basis_reduction);
        r.message += std::string(": the reduced basis is an approximation (row-space residual ") + buf + ")";
      }
    }
    return r;
  };
  if (method == SimpleBasisMethod::chains) return noted(detail::simple_basis_chains(basis, spec, tol));
  if (method == SimpleBasisMethod::deflation) return noted(detail::simple_basis_deflation(basis, spec, tol));
  SimpleBasis chains = detail::simple_basis_chains(basis, spec, tol);
  if (chains.status == Status::solved) return noted(std::move(chains));
  SimpleBasis defl = detail::simple_basis_deflation(basis, spec, tol);
  if (defl.status == Status::solved || (usable(defl.status) && !usable(chains.status))) return noted(std::move(defl));
  if (usable(chains.status)) return noted(std::move(chains));
  defl.message = "chains: " + chains.message + "; deflation: " + defl.message;
  return noted(std::move(defl));
}

}  // namespace fdi
