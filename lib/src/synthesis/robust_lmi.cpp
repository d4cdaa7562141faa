#include "fdi/synthesis/robust_lmi.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/model/interconnect.h"
#include "fdi/synthesis/exact_detection.h"
#include "fdi/core/input_error.h"
#include "fdi/core/tolerance.h"
#include "sdp_status.h"

namespace fdi {
namespace {

using namespace detail::lmi;  // LinearForm, Lmi, LmiProblem, Strictness, Var

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxEntryDependence = 12;  // an entry of more uncertain parameters is a theta

// The file's matrices stacked as the model evaluates them: A, B = [Bu Bd Bw Bf], C, D = [Du Dd Dw Df].
struct StackedEntry {
  const Expression* expression;
  int matrix;
  Index row, col;
  std::string key;
};

std::vector<StackedEntry> stacked_entries(const Model& model) {
  std::vector<StackedEntry> out;
  const auto add = [&](int target, const char* name, Index col0) {
    const ExpressionMatrix& M = model.matrix(name);
    for (Index j = 0; j < M.cols(); ++j)
      for (Index i = 0; i < M.rows(); ++i)
        out.push_back({&M(i, j), target, i, col0 + j,
                       std::string("matrices.") + name + "[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "]"});
  };
  add(0, "A", 0);
  const char* groups[4] = {"u", "d", "w", "f"};
  const char* bnames[4] = {"Bu", "Bd", "Bw", "Bf"};
  const char* dnames[4] = {"Du", "Dd", "Dw", "Df"};
  Index col = 0;
  for (int g = 0; g < 4; ++g) {
    add(1, bnames[g], col);
    add(3, dnames[g], col);
    col += static_cast<Index>(model.inputs(groups[g]).size());
  }
  add(2, "C", 0);
  return out;
}

// For every parameter slot, the uncertain parameters (positions in uncertain_names()) it depends on.
std::vector<std::vector<int>> parameter_dependence(const ParameterSet& ps) {
  std::vector<std::vector<int>> dep(ps.size());
  const auto& unc = ps.uncertain_indices();
  for (std::size_t k = 0; k < unc.size(); ++k)
    if (ps.upper()(static_cast<Index>(k)) > ps.lower()(static_cast<Index>(k))) dep[unc[k]] = {static_cast<int>(k)};
  for (std::size_t i : ps.evaluation_order()) {
    std::vector<int> d;
    for (std::size_t v : ps.expression(i).variables()) d.insert(d.end(), dep[v].begin(), dep[v].end());
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    dep[i] = std::move(d);
  }
  return dep;
}

std::vector<int> entry_dependence(const Expression& e, const std::vector<std::vector<int>>& dep) {
  std::vector<int> d;
  for (std::size_t v : e.variables()) d.insert(d.end(), dep[v].begin(), dep[v].end());
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

// The interval of every parameter slot over the box (sound: outward-rounded interval evaluation).
std::vector<Interval> parameter_intervals(const ParameterSet& ps) {
  std::vector<Interval> iv(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) iv[i] = Interval(ps.nominal_values()(static_cast<Index>(i)));
  const auto& unc = ps.uncertain_indices();
  for (std::size_t k = 0; k < unc.size(); ++k)
    iv[unc[k]] = Interval(ps.lower()(static_cast<Index>(k)), ps.upper()(static_cast<Index>(k)));
  for (std::size_t i : ps.evaluation_order()) iv[i] = ps.expression(i).evaluate_interval(iv);
  return iv;
}

// True when the entry equals its multilinear interpolation from the corners of its parameters.
bool is_multi_affine(const Expression& e, const std::vector<int>& d, const ParameterSet& ps, int points,
                     std::mt19937_64& rng, double rel_tol) {
  const int s = static_cast<int>(d.size());
  const std::size_t corners = std::size_t{1} << s;
  std::vector<double> value(corners);
  Vector point = ps.nominal(), all;
  double scale = 0.0;
  for (std::size_t c = 0; c < corners; ++c) {
    for (int k = 0; k < s; ++k) {
      const Index q = d[static_cast<std::size_t>(k)];
      point(q) = (c >> k) & 1 ? ps.upper()(q) : ps.lower()(q);
    }
    ps.evaluate(point, all);
    value[c] = e.evaluate(std::span<const double>(all.data(), static_cast<std::size_t>(all.size())));
    if (!std::isfinite(value[c])) return false;
    scale = std::max(scale, std::abs(value[c]));
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> t(static_cast<std::size_t>(s));
  for (int j = 0; j < points; ++j) {
    for (int k = 0; k < s; ++k) {
      const Index q = d[static_cast<std::size_t>(k)];
      t[static_cast<std::size_t>(k)] = unit(rng);
      point(q) = ps.lower()(q) + t[static_cast<std::size_t>(k)] * (ps.upper()(q) - ps.lower()(q));
    }
    ps.evaluate(point, all);
    const double v = e.evaluate(std::span<const double>(all.data(), static_cast<std::size_t>(all.size())));
    double interp = 0.0;
    for (std::size_t c = 0; c < corners; ++c) {
      double w = 1.0;
      for (int k = 0; k < s; ++k) w *= (c >> k) & 1 ? t[static_cast<std::size_t>(k)] : 1.0 - t[static_cast<std::size_t>(k)];
      interp += w * value[c];
    }
    if (!(std::abs(v - interp) <= rel_tol * std::max(scale, std::abs(v)))) return false;
  }
  return true;
}

// Every LMI of the problem strictly negative at x: -F - tau I has a Cholesky factor. The margin
// bounds the rounding error of assembling F = F0 + sum_i x_i F_i, not the size of F (which can be
// small by cancellation while ||x|| is 1e15): tau = c eps max_jk (|F0| + sum_i |x_i| |F_i|)_jk,
// c = 100 (the entrywise absolute-value sum; eps = 2^-52, tolerance.h).
bool strictly_feasible(const LmiProblem& problem, const Vector& x) {
  constexpr double c = 100.0;
  for (int b = 0; b < static_cast<int>(problem.lmis().size()); ++b) {
    const Matrix F = problem.evaluate(b, x);
    const Index N = F.rows();
    const Vector absum = problem.coefficients(b).cwiseAbs() * x.cwiseAbs();
    const Matrix size = problem.lmis()[static_cast<std::size_t>(b)].F0.cwiseAbs() + Eigen::Map<const Matrix>(absum.data(), N, N);
    const double tau = c * tol::eps * std::max(size.maxCoeff(), tol::eps);
    const Eigen::LLT<Matrix> llt(-F - tau * Matrix::Identity(F.rows(), F.cols()));
    if (llt.info() != Eigen::Success) return false;
  }
  return true;
}

Matrix& pick(int matrix, Matrix& A, Matrix& B, Matrix& C, Matrix& D) {
  return matrix == 0 ? A : matrix == 1 ? B : matrix == 2 ? C : D;
}

}  // namespace

bool robust_lmi_certifies(const RobustLmiProblem& h, const Vector& x, const Matrix& L) {
  const LmiProblem& pr = h.problem;
  if (x.size() != pr.num_scalars() || L.rows() != h.Y.rows || L.cols() != h.Y.cols || !L.allFinite()) return false;
  const Matrix Y = pr.value(h.P2, x) * L;
  Vector xw = x;
  for (Index j = 0; j < Y.cols(); ++j)
    for (Index i = 0; i < Y.rows(); ++i) xw(pr.index(h.Y, i, j)) = Y(i, j);
  return strictly_feasible(pr, xw);
}

ParameterPolytope parameter_polytope(const Model& model, const PolytopeOptions& options) {
  if (options.interior_points < 1) throw std::invalid_argument("parameter_polytope: interior_points must be >= 1");
  if (options.max_vertices < 1) throw std::invalid_argument("parameter_polytope: max_vertices must be >= 1");
  const std::string& file = model.source();
  if (model.is_transfer())
    throw InputError(file, "transfer", "robust-lmi: needs a state-space model ([matrices]), not a transfer-function one");
  ParameterPolytope poly;
  poly.source = file;
  poly.nominal = model.evaluate();
  if (poly.nominal.is_descriptor())
    throw InputError(file, "matrices.E", "robust-lmi: descriptor plants (E != I) are not supported");
  const ParameterSet& ps = model.parameters();
  const double rel_tol = tol::resolve(options.affine_tol, 1e3 * tol::eps);
  const auto dep = parameter_dependence(ps);
  const auto intervals = parameter_intervals(ps);
  std::mt19937_64 rng(options.seed);
  std::vector<int> used;  // uncertain parameters of the multi-affine entries
  struct Candidate {
    StackedEntry se;
    Interval bounds;
  };
  std::vector<Candidate> candidates;  // the entries that are not multi-affine
  for (const StackedEntry& se : stacked_entries(model)) {
    const std::vector<int> d = entry_dependence(*se.expression, dep);
    if (d.empty()) continue;
    if (static_cast<int>(d.size()) <= kMaxEntryDependence &&
        is_multi_affine(*se.expression, d, ps, options.interior_points, rng, rel_tol)) {
      used.insert(used.end(), d.begin(), d.end());
      ++poly.multi_affine_entries;
      continue;
    }
    const Interval b = se.expression->evaluate_interval(intervals);
    if (!(std::isfinite(b.lo) && std::isfinite(b.hi)))
      throw InputError(file, se.key,
                       "robust-lmi: the entry is not multi-affine in the parameters and its interval enclosure over "
                       "the box is not finite");
    candidates.push_back({se, b});
  }
  // The candidates reduced to a basis: an entry that is an affine combination of 1 and the basis
  // entries before it (least squares on samples at seeded random points of the whole box, residual
  // <= dependence_tol of the size of its terms) is that combination, not a coordinate of its own.
  if (!candidates.empty()) {
    const Index T = static_cast<Index>(candidates.size()), K = 2 * T + 8;
    Matrix S(K, T);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Vector point = ps.nominal(), all;
    for (Index k = 0; k < K; ++k) {
      for (Index q = 0; q < point.size(); ++q) point(q) = ps.lower()(q) + unit(rng) * (ps.upper()(q) - ps.lower()(q));
      ps.evaluate(point, all);
      for (Index t = 0; t < T; ++t)
        S(k, t) = candidates[static_cast<std::size_t>(t)].se.expression->evaluate(
            std::span<const double>(all.data(), static_cast<std::size_t>(all.size())));
    }
    const double dep_tol = tol::resolve(options.dependence_tol, 1e-9);
    std::vector<Index> basis;
    for (Index t = 0; t < T; ++t) {
      const Candidate& c = candidates[static_cast<std::size_t>(t)];
      Matrix M(K, 1 + static_cast<Index>(basis.size()));
      M.col(0).setOnes();
      for (std::size_t j = 0; j < basis.size(); ++j) M.col(static_cast<Index>(j) + 1) = S.col(basis[j]);
      const Vector coef = M.colPivHouseholderQr().solve(S.col(t));
      const double residual = (M * coef - S.col(t)).cwiseAbs().maxCoeff();
      const double size = std::max(S.col(t).cwiseAbs().maxCoeff(), (M.cwiseAbs() * coef.cwiseAbs()).maxCoeff());
      if (S.col(t).allFinite() && residual <= dep_tol * size) {
        ParameterPolytope::Combination d{c.se.key, c.se.matrix, c.se.row, c.se.col, coef(0), {}};
        for (Index j = 1; j < coef.size(); ++j) d.coefficients.push_back(coef(j));
        poly.dependent.push_back(std::move(d));
      } else {
        basis.push_back(t);
        poly.theta.push_back({c.se.key, c.se.matrix, c.se.row, c.se.col, c.bounds.lo, c.bounds.hi});
      }
    }
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  for (int k : used) poly.parameters.push_back(ps.uncertain_names()[static_cast<std::size_t>(k)]);
  const std::size_t coords = used.size() + poly.theta.size();
  const double count = std::ldexp(1.0, static_cast<int>(coords));
  if (count > static_cast<double>(options.max_vertices)) {
    std::ostringstream m;
    m << "robust-lmi: " << used.size() << " uncertain parameters and " << poly.theta.size()
      << " independent non-multi-affine entries (of " << candidates.size() << ") give 2^" << coords << " vertices, more than the limit " << options.max_vertices;
    throw InputError(file, "parameters", m.str());
  }
  const std::size_t nv = std::size_t{1} << coords;
  ModelMatrices mm;
  Vector point = ps.nominal();
  const Matrix& A0 = poly.nominal.A();
  const Matrix& C0 = poly.nominal.C();
  for (std::size_t c = 0; c < nv; ++c) {
    for (std::size_t k = 0; k < used.size(); ++k) {
      const Index q = used[k];
      point(q) = (c >> k) & 1 ? ps.upper()(q) : ps.lower()(q);
    }
    model.evaluate(point, mm);
    std::vector<double> theta(poly.theta.size());
    for (std::size_t t = 0; t < poly.theta.size(); ++t) {
      const auto& th = poly.theta[t];
      theta[t] = (c >> (used.size() + t)) & 1 ? th.upper : th.lower;
      pick(th.matrix, mm.A, mm.B, mm.C, mm.D)(th.row, th.col) = theta[t];
    }
    for (const auto& d : poly.dependent) {
      double v = d.constant;
      for (std::size_t j = 0; j < d.coefficients.size(); ++j) v += d.coefficients[j] * theta[j];
      pick(d.matrix, mm.A, mm.B, mm.C, mm.D)(d.row, d.col) = v;
    }
    if (mm.A != A0 || mm.C != C0) poly.dynamic_uncertainty = true;
    poly.A.push_back(mm.A);
    poly.B.push_back(mm.B);
    poly.C.push_back(mm.C);
    poly.D.push_back(mm.D);
  }
  return poly;
}

Matrix default_reference(const ParameterPolytope& poly) {
  const StateSpace& P = poly.nominal;
  const std::vector<Index> f = P.input_indices("f");
  std::vector<Index> rows(static_cast<std::size_t>(P.num_outputs()));
  for (Index i = 0; i < P.num_outputs(); ++i) rows[static_cast<std::size_t>(i)] = i;
  if (f.empty()) return Matrix::Zero(P.num_outputs(), 0);
  const auto g = dc_gain(P.subsystem(rows, f));
  return g ? *g : Matrix();
}

namespace {

Matrix columns_of(const Matrix& M, const std::vector<Index>& cols) {
  Matrix out(M.rows(), static_cast<Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j) out.col(static_cast<Index>(j)) = M.col(cols[j]);
  return out;
}

// The BRL of the error system at vertex s over the input columns `cols` of v with level `level`:
// static reference Mref (q x |cols|, subtracted from the feedthrough), and, when ref is non-null,
// the reference states xr (Lyapunov block P3) with r - Cr xr - Dr v.
Lmi vertex_brl(const ParameterPolytope& poly, std::size_t s, const RobustLmiProblem& h, const std::vector<Index>& cols,
               const solvers::Var& level, const Matrix& Mref, const StateSpace* ref, const std::string& name) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), ny = P0.num_outputs(), nv = P0.num_inputs();
  const Index nc = static_cast<Index>(cols.size()), q = h.V.rows;
  const bool discrete = P0.is_discrete();
  const Matrix& A0 = P0.A();
  const Matrix& C0 = P0.C();
  Matrix Bu0 = Matrix::Zero(n, nv), Du0 = Matrix::Zero(ny, nv);
  for (Index j : P0.input_indices("u")) Bu0.col(j) = P0.B().col(j), Du0.col(j) = P0.D().col(j);
  const Matrix dA = poly.A[s] - A0, dC = poly.C[s] - C0;
  const Matrix B = columns_of(poly.B[s], cols), Bt = columns_of(poly.B[s] - Bu0, cols),
               Dt = columns_of(poly.D[s] - Du0, cols);
  // Blocks: the "P Acl" rows (x, e, xr), in discrete time their columns (x, e, xr) again, inputs
  // v, outputs r; the x blocks only when the plant state is in the LMI, xr only with a reference.
  const Index nr = ref ? ref->order() : 0;
  std::vector<Index> sizes;
  const auto block = [&](Index size) {
    sizes.push_back(size);
    return static_cast<int>(sizes.size()) - 1;
  };
  const int rx = h.state_in_lmi ? block(n) : -1, re = block(n), rr = nr > 0 ? block(nr) : -1;
  const int cx = discrete ? (h.state_in_lmi ? block(n) : -1) : rx, ce = discrete ? block(n) : re;
  const int cr = discrete ? (nr > 0 ? block(nr) : -1) : rr;
  const int iv = block(nc), ir = block(q);
  Lmi F(sizes, name);
  if (discrete) {
    if (h.state_in_lmi) F.add_congruence(rx, h.P1, -1.0).add_congruence(cx, h.P1, -1.0);
    F.add_congruence(re, h.P2, -1.0).add_congruence(ce, h.P2, -1.0);
    if (nr > 0) F.add_congruence(rr, h.P3, -1.0).add_congruence(cr, h.P3, -1.0);
  }
  if (h.state_in_lmi) {
    F.add_term(rx, cx, h.P1, poly.A[s]).add_term(rx, iv, h.P1, B);
    F.add_term(re, cx, h.P2, dA).add_term(re, cx, h.Y, -dC);
    F.add_term(ir, cx, h.V, dC);
  }
  F.add_term(re, ce, h.P2, A0).add_term(re, ce, h.Y, -C0);
  F.add_term(re, iv, h.P2, Bt).add_term(re, iv, h.Y, -Dt);
  F.add_term(ir, ce, h.V, C0).add_term(ir, iv, h.V, Dt);
  if (Mref.size()) F.add_constant(ir, iv, -Mref);
  if (ref) {
    if (nr > 0) {
      F.add_term(rr, cr, h.P3, ref->A()).add_term(rr, iv, h.P3, ref->B());
      F.add_constant(ir, cr, -ref->C());
    }
    F.add_constant(ir, iv, -ref->D());
  }
  F.add_scalar_term(iv, iv, level, -Matrix::Identity(nc, nc));
  F.add_scalar_term(ir, ir, level, -Matrix::Identity(q, q));
  return F;
}

// The unknowns and the positivity LMIs common to both problems.
RobustLmiProblem problem_unknowns(const ParameterPolytope& poly, Index q, Index nr) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), ny = P0.num_outputs();
  if (n == 0) throw std::invalid_argument("robust_lmi_problem: the plant has no states");
  RobustLmiProblem h;
  h.state_in_lmi = poly.dynamic_uncertainty;
  LmiProblem& pr = h.problem;
  if (h.state_in_lmi) h.P1 = pr.add_symmetric(n, "P1");
  h.P2 = pr.add_symmetric(n, "P2");
  h.Y = pr.add_matrix(n, ny, "Y");
  h.V = pr.add_matrix(q, ny, "V");
  h.gamma = pr.add_scalar("gamma");
  if (nr > 0) h.P3 = pr.add_symmetric(nr, "P3");
  return h;
}

void check_dynamic_reference(const StateSpace& P0, const StateSpace& ref) {
  const Index nf = static_cast<Index>(P0.input_indices("f").size());
  if (nf == 0) throw std::invalid_argument("robust_lmi_problem: the plant has no faults to follow a reference of");
  if (ref.num_inputs() != nf || ref.num_outputs() < 1)
    throw std::invalid_argument("robust_lmi_problem: the reference must have one input per fault (" + std::to_string(nf) +
                                ") and at least one output");
  if (ref.is_descriptor()) throw std::invalid_argument("robust_lmi_problem: the reference must be standard (E = I)");
  if (ref.is_discrete() != P0.is_discrete() || (P0.is_discrete() && !tol::same_sample_time(ref.ts(), P0.ts())))
    throw std::invalid_argument("robust_lmi_problem: the reference is not in the plant's domain and sample time");
  if (ref.order() > 0 && !is_stable(poles(ref), ref.is_discrete()))
    throw std::invalid_argument("robust_lmi_problem: the reference is not stable");
}

void add_positivity(RobustLmiProblem& h, Index n, Index nr) {
  LmiProblem& pr = h.problem;
  if (h.state_in_lmi) pr.add_lmi(Lmi({n}, "P1>0").add_congruence(0, h.P1, -1.0), Strictness::strict);
  pr.add_lmi(Lmi({n}, "P2>0").add_congruence(0, h.P2, -1.0), Strictness::strict);
  if (nr > 0) pr.add_lmi(Lmi({nr}, "P3>0").add_congruence(0, h.P3, -1.0), Strictness::strict);
}

}  // namespace

RobustLmiProblem robust_lmi_problem(const ParameterPolytope& poly, const Matrix& Mr) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), nv = P0.num_inputs();
  const std::vector<Index> iff = P0.input_indices("f");
  const Index nf = static_cast<Index>(iff.size());
  if (Mr.cols() != nf || Mr.rows() < 1)
    throw std::invalid_argument("robust_lmi_problem: Mr must have one column per fault (" + std::to_string(nf) +
                                ") and at least one row");
  RobustLmiProblem h = problem_unknowns(poly, Mr.rows(), 0);
  Matrix Mref = Matrix::Zero(Mr.rows(), nv);
  for (Index k = 0; k < nf; ++k) Mref.col(iff[static_cast<std::size_t>(k)]) = Mr.col(k);
  std::vector<Index> all(static_cast<std::size_t>(nv));
  for (Index j = 0; j < nv; ++j) all[static_cast<std::size_t>(j)] = j;
  for (Index k = 0; k < poly.vertices(); ++k)
    h.vertex_lmis.push_back(h.problem.add_lmi(
        vertex_brl(poly, static_cast<std::size_t>(k), h, all, h.gamma, Mref, nullptr, "vertex " + std::to_string(k + 1)),
        Strictness::strict));
  add_positivity(h, n, 0);
  h.problem.minimize(LinearForm().add(h.gamma, 1.0));
  return h;
}

RobustLmiProblem robust_lmi_problem(const ParameterPolytope& poly, const StateSpace& ref) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order();
  const std::vector<Index> iff = P0.input_indices("f");
  check_dynamic_reference(P0, ref);
  const Index nr = ref.order();
  RobustLmiProblem h = problem_unknowns(poly, ref.num_outputs(), nr);
  h.dynamic_reference = true;
  h.gamma_f = h.problem.add_scalar("gamma_f");
  std::vector<Index> udw = P0.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : P0.input_indices(g)) udw.push_back(j);
  for (Index k = 0; k < poly.vertices(); ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    if (!udw.empty())
      h.vertex_lmis.push_back(h.problem.add_lmi(
          vertex_brl(poly, s, h, udw, h.gamma, Matrix(), nullptr, "vertex " + std::to_string(k + 1) + " (u, d, w)"),
          Strictness::strict));
    h.fault_lmis.push_back(h.problem.add_lmi(
        vertex_brl(poly, s, h, iff, h.gamma_f, Matrix(), &ref, "vertex " + std::to_string(k + 1) + " (f)"),
        Strictness::strict));
  }
  add_positivity(h, n, nr);
  // Without u, d, w columns there is no such channel: gamma (reported 0) is left out of the
  // objective and boxed, so that no unknown is free.
  if (udw.empty()) {
    h.problem.set_bounds(h.gamma, 0.0, 1.0);
    h.problem.minimize(LinearForm().add(h.gamma_f, 1.0));
  } else {
    h.problem.minimize(LinearForm().add(h.gamma, 1.0).add(h.gamma_f, 1.0));
  }
  return h;
}

double robust_lmi_work(const ParameterPolytope& poly, Index q, Index nr, bool dynamic_reference) {
  const StateSpace& P = poly.nominal;
  const double n = static_cast<double>(P.order()), ny = static_cast<double>(P.num_outputs());
  const double x = poly.dynamic_uncertainty ? n : 0.0, dq = static_cast<double>(q), dr = static_cast<double>(nr);
  const double nf = static_cast<double>(P.input_indices("f").size()), nv = static_cast<double>(P.num_inputs());
  double m = x * (x + 1) / 2 + n * (n + 1) / 2 + n * ny + dq * ny + 1;
  const double time = P.is_discrete() ? 2.0 : 1.0;
  double N2 = 0.0;
  if (dynamic_reference) {
    m += dr * (dr + 1) / 2 + 1;
    if (nv > nf) N2 += std::pow(time * (x + n) + (nv - nf) + dq, 2);
    N2 += std::pow(time * (x + n + dr) + nf + dq, 2);
  } else {
    N2 = std::pow(time * (x + n) + nv + dq, 2);
  }
  return static_cast<double>(poly.vertices()) * m * m * N2;
}

void check_robust_lmi_work(const ParameterPolytope& poly, double work, double cap, const std::string& what) {
  if (!(cap > 0)) cap = kMaxRobustLmiWork;
  if (!(work > cap)) return;
  std::ostringstream m;
  m << what << ": " << poly.vertices() << " vertices of the box coordinates (";
  std::string sep;
  for (const auto& p : poly.parameters) m << sep << p, sep = ", ";
  for (const auto& t : poly.theta) m << sep << t.key, sep = ", ";
  m << ") give an SDP of work " << work << " (vertices x unknowns^2 x LMI order^2), above the limit " << cap
    << ": fix some of these parameters (min = max) or narrow the model";
  throw InputError(poly.source, "parameters", m.str());
}

namespace {

// Osborne's balancing by powers of 2 (cf. LAPACK DGEBAL, no permutations): d such that
// diag(d)^-1 A diag(d) has off-diagonal row and column norms within a factor 2 of each other.
Vector osborne_scaling(const Matrix& A) {
  const Index n = A.rows();
  Vector d = Vector::Ones(n);
  Matrix B = A;
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Index j = 0; j < n; ++j)
        if (j != i) c += std::abs(B(j, i)), r += std::abs(B(i, j));
      if (c == 0.0 || r == 0.0) continue;
      const double sum = c + r;
      double f = 1.0;
      while (c < r / 2) c *= 2, r /= 2, f *= 2;
      while (c >= 2 * r) c /= 2, r *= 2, f /= 2;
      if (c + r < 0.95 * sum) {
        d(i) *= f;
        B.col(i) *= f;
        B.row(i) /= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

}  // namespace

PlantLyapunov plant_common_lyapunov(const ParameterPolytope& poly, const solvers::SdpOptions& options) {
  PlantLyapunov out;
  if (!poly.dynamic_uncertainty) {
    out.message = "no vertex changes A or C: the plant state is not in the LMI";
    return out;
  }
  const Index n = poly.nominal.order();
  const bool discrete = poly.nominal.is_discrete();
  const Vector d = osborne_scaling(poly.nominal.A());
  LmiProblem pr;
  const Var P = pr.add_symmetric(n, "P");
  for (Index k = 0; k < poly.vertices(); ++k) {
    const Matrix Ak = d.cwiseInverse().asDiagonal() * poly.A[static_cast<std::size_t>(k)] * d.asDiagonal();
    const std::string name = "vertex " + std::to_string(k);
    if (discrete)  // [-P, P A; A' P, -P] < 0  <=>  A' P A - P < 0
      pr.add_lmi(Lmi({n, n}, name).add_congruence(0, P, -1.0).add_congruence(1, P, -1.0).add_term(0, 1, P, Ak),
                 Strictness::strict);
    else
      pr.add_lmi(Lmi({n}, name).add_term(0, 0, P, Ak), Strictness::strict);
  }
  pr.add_lmi(Lmi({n}, "P>0").add_congruence(0, P, -1.0), Strictness::strict);
  pr.add_equality(LinearForm().add(P, 1.0), 1.0);  // trace P = 1
  pr.minimize(LinearForm());
  out.sdp = solvers::solve_sdp(pr, options);
  std::ostringstream m;
  if (out.sdp.status == solvers::SdpStatus::infeasible) {
    out.status = Status::infeasible;
    m << "no common Lyapunov matrix of the plant over the " << poly.vertices()
      << " vertices of the box (P > 0, trace P = 1, " << (discrete ? "A_k' P A_k - P" : "He(P A_k)")
      << " < 0 at every vertex, after a diagonal balancing of the nominal A: " << out.sdp.message
      << "); the robust LMI contains it (the plant state is in it: A or C is uncertain), so this LMI certifies no "
         "filter of this form over the box at any gamma, not even r = 0 (whose trivial bound ||Mr|| it cannot certify either)";
  } else if (usable(detail::to_status(out.sdp.status)) && out.sdp.x.size() == pr.num_scalars() &&
             strictly_feasible(pr, out.sdp.x)) {
    out.status = Status::solved;
    out.P = d.cwiseInverse().asDiagonal() * pr.value(P, out.sdp.x) * d.cwiseInverse().asDiagonal();
    m << "a common Lyapunov matrix of the plant over the " << poly.vertices() << " vertices exists";
  } else {
    out.status = Status::failed;
    m << "undecided whether the plant has a common Lyapunov matrix over the " << poly.vertices()
      << " vertices: " << out.sdp.message;
  }
  out.message = m.str();
  return out;
}

namespace {

// The first stage: the observer with P = diag(P1, P2[, P3]) (the design of the static reference).
RobustLmiResult robust_lmi_block(const ParameterPolytope& poly, const RobustLmiOptions& options) {
  RobustLmiResult r;
  r.gamma_guaranteed = r.gamma_ud = r.gamma_f = kInf;
  r.vertices = poly.vertices();
  r.dynamic_reference = options.reference.has_value();
  if (r.dynamic_reference) {
    r.reference = *options.reference;
  } else {
    r.Mr = options.Mr.size() ? options.Mr : default_reference(poly);
    if (r.Mr.size() == 0 && poly.nominal.input_indices("f").size() > 0) {
      r.status = Status::failed;
      r.message = "the nominal plant has a pole at DC (z = 1): no default reference Mr; give one";
      return r;
    }
  }
  {
    const double work = robust_lmi_work(poly, r.dynamic_reference ? r.reference.num_outputs() : r.Mr.rows(),
                                        r.dynamic_reference ? r.reference.order() : 0, r.dynamic_reference);
    check_robust_lmi_work(poly, work, options.max_work, "robust-lmi");
  }
  RobustLmiProblem h = r.dynamic_reference ? robust_lmi_problem(poly, r.reference) : robust_lmi_problem(poly, r.Mr);
  const bool udw_channel = !r.dynamic_reference || !h.vertex_lmis.empty();
  if (options.gamma_max > 0) {
    if (r.dynamic_reference)
      h.problem.add_inequality(udw_channel ? LinearForm().add(h.gamma, 1.0).add(h.gamma_f, 1.0)
                                           : LinearForm().add(h.gamma_f, 1.0),
                               options.gamma_max);
    else
      h.problem.set_bounds(h.gamma, -LmiProblem::inf, options.gamma_max);
  }
  r.state_in_lmi = h.state_in_lmi;
  solvers::SdpOptions so = options.sdp;
  if (!(so.gap_tolerance > 0)) so.gap_tolerance = 1e-8;
  if (r.dynamic_reference) {
    const HinfResult hn = hinf_norm(r.reference);
    r.reference_norm = usable(hn.status) ? hn.value : 0.0;
  } else {
    r.reference_norm = r.Mr.size() ? sigma_max(CMatrix(r.Mr.cast<Complex>())) : 0.0;
  }
  if (!(so.objective_scale > 0)) so.objective_scale = r.reference_norm > 0 ? r.reference_norm : 1.0;
  if (h.state_in_lmi) {
    PlantLyapunov pl = plant_common_lyapunov(poly);
    r.plant_lyapunov = pl.status;
    if (pl.status == Status::infeasible) {
      r.status = Status::infeasible;
      r.sdp = std::move(pl.sdp);
      r.message = pl.message;
      return r;
    }
  }
  // The guarantee needs every LMI strictly negative at the point returned. The infimum is often
  // approached only as L -> infinity (P2 -> singular, ||x|| -> infinity), where the solver's last
  // centres meet the strict LMIs only to roundoff. Then the problem is solved again with the
  // matrix unknowns (P1, P2, Y, V; not gamma) in a box |x_i| <= R (R = 1e6, 1e4, 1e2 in turn:
  // bounded gains, a slightly larger gamma); the first point (the solver's, else the last centre
  // of its path that passes) meeting every LMI strictly, also with Y = P2 L for the gain L
  // written, is taken.
  const double boxes[] = {0.0, 1e6, 1e4, 1e2};
  const Vector* chosen = nullptr;
  double box_used = 0.0;
  int uncertified = 0;  // points strictly feasible whose written gain L = P2^-1 Y is not
  solvers::SdpResult unboxed;
  std::string box_outcome;
  for (double R : boxes) {
    if (R == 1e6) unboxed = r.sdp;  // the first solve, reported if no box helps
    if (R > 0) {
      // The matrix unknowns only: gamma keeps its own bound (none, or --gamma-max).
      for (const solvers::Var* X : {&h.P1, &h.P2, &h.Y, &h.V, &h.P3}) {
        if (!X->valid()) continue;
        for (Index i = X->offset; i < X->offset + X->size(); ++i) {
          const double hi = std::min(R, h.problem.upper()(i)), lo = std::max(-R, h.problem.lower()(i));
          h.problem.set_bounds(i, lo, hi);
        }
      }
    }
    r.sdp = solvers::solve_sdp(h.problem, so);
    r.status = detail::to_status(r.sdp.status);
    if (!usable(r.status) || r.sdp.x.size() != h.problem.num_scalars()) {
      if (R > 0) {  // the box cut the strictly feasible set off (or the solve failed in it)
        box_outcome += " |x_i| <= " + std::to_string(static_cast<long>(R)) + ": " + solvers::to_string(r.sdp.status) + ";";
        continue;
      }
      if (usable(r.status)) r.status = Status::failed;
      r.message = std::string("the robust LMI was not solved: ") + r.sdp.message;
      return r;
    }
    std::vector<const Vector*> candidates{&r.sdp.x};
    for (auto it = r.sdp.path_x.rbegin(); it != r.sdp.path_x.rend(); ++it) candidates.push_back(&*it);
    for (const Vector* x : candidates) {
      if (x->size() != h.problem.num_scalars() || !strictly_feasible(h.problem, *x)) continue;
      // The filter written: L = P2^-1 Y. With cond(P2) large, P2 L != Y to roundoff, so the
      // certificate is checked again at Y := P2 L (robust_lmi_certifies); else the next point.
      const Eigen::LLT<Matrix> llt(h.problem.value(h.P2, *x));
      if (llt.info() != Eigen::Success) continue;
      const Matrix L = llt.solve(h.problem.value(h.Y, *x));
      if (!robust_lmi_certifies(h, *x, L)) {
        ++uncertified;
        continue;
      }
      chosen = x;
      r.L = L;
      break;
    }
    if (chosen) {
      box_used = R;
      break;
    }
    if (R > 0) box_outcome += " |x_i| <= " + std::to_string(static_cast<long>(R)) + ": no strict point;";
  }
  if (!chosen) {
    r.sdp = unboxed;
    r.status = Status::failed;
    r.message = "no point of the solver's path meets the robust LMIs strictly (Cholesky of -F with margin) with "
                "the gain as written (Y = P2 L; " + std::to_string(uncertified) + " points failed that alone): the "
                "infimum needs unbounded gains, and in the boxes on the unknowns (" + box_outcome +
                ") no strictly feasible point was found: no guarantee; solver: " + r.sdp.message;
    return r;
  }
  if (chosen != &r.sdp.x) r.status = Status::solved_inaccurate;
  r.unknowns_box = box_used;
  const Vector x = *chosen;
  r.V = h.problem.value(h.V, x);
  if (r.dynamic_reference) {
    r.gamma_ud = udw_channel ? h.problem.value(h.gamma, x)(0, 0) : 0.0;
    r.gamma_f = h.problem.value(h.gamma_f, x)(0, 0);
    r.gamma_guaranteed = std::hypot(r.gamma_ud, r.gamma_f);
  } else {
    r.gamma_guaranteed = h.problem.value(h.gamma, x)(0, 0);
    r.gamma_ud = r.gamma_f = r.gamma_guaranteed;
  }
  r.x = x;

  // The generator [y; u] -> r:  xh' = (A0 - L C0) xh + [L, Bu0 - L Du0] [y; u],  r = -V C0 xh + [V, -V Du0] [y; u].
  const StateSpace& P0 = poly.nominal;
  const std::vector<Index> iu = P0.input_indices("u");
  const Index n = P0.order(), ny = P0.num_outputs(), nu = static_cast<Index>(iu.size()), q = r.V.rows();
  Matrix Bu0(n, nu), Du0(ny, nu);
  for (Index j = 0; j < nu; ++j)
    Bu0.col(j) = P0.B().col(iu[static_cast<std::size_t>(j)]), Du0.col(j) = P0.D().col(iu[static_cast<std::size_t>(j)]);
  Matrix Bq(n, ny + nu), Dq(q, ny + nu);
  Bq << r.L, Bu0 - r.L * Du0;
  Dq << r.V, -r.V * Du0;
  StateSpace Q(P0.A() - r.L * P0.C(), Bq, -r.V * P0.C(), Dq, P0.ts());
  Signals in = P0.outputs();
  for (Index j : iu) in.push_back(P0.inputs()[static_cast<std::size_t>(j)]);
  Q.set_inputs(std::move(in));
  Q.set_outputs(numbered_signals("r", q, "r"));
  const FaultPlant fp = fault_plant(P0);
  ResidualGenerator& rg = r.generator;
  rg.name = "robust_lmi";
  rg.Q = std::move(Q);
  certify_generator(fp, rg, iu);
  std::ostringstream m;
  m << "gamma_guaranteed = " << r.gamma_guaranteed;
  if (r.dynamic_reference) m << " (gamma_ud " << r.gamma_ud << ", gamma_f " << r.gamma_f << ", ||Mr|| " << r.reference_norm << ")";
  m << " over " << r.vertices << " vertices"
    << (r.state_in_lmi ? "" : " (no uncertainty in A or C: the plant state is not in the LMI)");
  if (r.unknowns_box > 0) m << " (unknowns bounded by " << r.unknowns_box << ")";
  m << "; solver: "
    << r.sdp.message;
  r.message = m.str();
  return r;
}

// The augmented plant of the coupled problem at vertex s, over all input columns v = [u d w f]
// (robust_lmi.h): xi = (x, xr), m = [y; u]; or, with the pre-observer, xi = (e, xr), m = C0 e + Dt v.
void coupled_plant(const ParameterPolytope& poly, std::size_t s, const StateSpace& ref, const Matrix& L0, bool pre,
                   Matrix& Ag, Matrix& Bg, Matrix& Cm, Matrix& Dm) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), ny = P0.num_outputs(), nv = P0.num_inputs(), nr = ref.order();
  const std::vector<Index> iu = P0.input_indices("u"), iff = P0.input_indices("f");
  const Index nu = static_cast<Index>(iu.size());
  Matrix Bu0 = Matrix::Zero(n, nv), Du0 = Matrix::Zero(ny, nv);
  for (Index j : iu) Bu0.col(j) = P0.B().col(j), Du0.col(j) = P0.D().col(j);
  Ag = Matrix::Zero(n + nr, n + nr);
  Bg = Matrix::Zero(n + nr, nv);
  if (nr > 0) {
    Ag.bottomRightCorner(nr, nr) = ref.A();
    for (std::size_t k = 0; k < iff.size(); ++k) Bg.block(n, iff[k], nr, 1) = ref.B().col(static_cast<Index>(k));
  }
  if (pre) {
    const Matrix Bt = poly.B[s] - Bu0, Dt = poly.D[s] - Du0;
    Ag.topLeftCorner(n, n) = P0.A() - L0 * P0.C();
    Bg.topRows(n) = Bt - L0 * Dt;
    Cm = Matrix::Zero(ny, n + nr);
    Cm.leftCols(n) = P0.C();
    Dm = Dt;
  } else {
    Ag.topLeftCorner(n, n) = poly.A[s];
    Bg.topRows(n) = poly.B[s];
    Cm = Matrix::Zero(ny + nu, n + nr);
    Cm.topLeftCorner(ny, n) = poly.C[s];
    Dm = Matrix::Zero(ny + nu, nv);
    Dm.topRows(ny) = poly.D[s];
    for (Index j = 0; j < nu; ++j) Dm(ny + j, iu[static_cast<std::size_t>(j)]) = 1.0;
  }
}

// The linearised BRL of vertex s over the input columns `cols` at level `level` (robust_lmi.h).
Lmi coupled_brl(const RobustLmiCoupledProblem& h, std::size_t s, const std::vector<Index>& cols, const solvers::Var& level,
                bool discrete, const std::string& name) {
  const Index N = h.Ag[s].rows(), nc = static_cast<Index>(cols.size()), q = h.Ch.rows;
  const Matrix Bg = columns_of(h.Bg[s], cols), Dm = columns_of(h.Dm[s], cols), Dz = columns_of(h.Dz, cols);
  const Matrix& Ag = h.Ag[s];
  const Matrix& Cm = h.Cm[s];
  const std::vector<Index> sizes = discrete ? std::vector<Index>{N, N, N, N, nc, q} : std::vector<Index>{N, N, nc, q};
  const int r1 = 0, r2 = 1, c1 = discrete ? 2 : 0, c2 = discrete ? 3 : 1, iv = discrete ? 4 : 2, ir = discrete ? 5 : 3;
  const Matrix I = Matrix::Identity(N, N);
  Lmi F(sizes, name);
  if (discrete) {  // -[X Z; Z Z] on the rows and on the columns
    F.add_congruence(r1, h.X, -1.0).add_congruence(r2, h.Z, -1.0).add_term(r1, r2, -I, h.Z);
    F.add_congruence(c1, h.X, -1.0).add_congruence(c2, h.Z, -1.0).add_term(c1, c2, -I, h.Z);
  }
  F.add_term(r1, c1, h.X, Ag).add_term(r1, c1, h.Bh, Cm).add_term(r1, c2, h.Ah);
  F.add_term(r2, c1, h.Z, Ag).add_term(r2, c1, h.Bh, Cm).add_term(r2, c2, h.Ah);
  F.add_term(r1, iv, h.X, Bg).add_term(r1, iv, h.Bh, Dm);
  F.add_term(r2, iv, h.Z, Bg).add_term(r2, iv, h.Bh, Dm);
  F.add_term(ir, c1, h.Dh, Cm).add_term(ir, c2, h.Ch).add_term(ir, iv, h.Dh, Dm);
  if (h.Cz.size()) F.add_constant(ir, c1, -h.Cz);
  F.add_constant(ir, iv, -Dz);
  F.add_scalar_term(iv, iv, level, -Matrix::Identity(nc, nc));
  F.add_scalar_term(ir, ir, level, -Matrix::Identity(q, q));
  return F;
}

// The BRL matrix of (A, B, C, D) with Lyapunov matrix P at level g (the Schur complement form).
Matrix brl_matrix(const Matrix& P, const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double g,
                  bool discrete) {
  const Index n = A.rows(), m = B.cols(), p = C.rows();
  Matrix M = Matrix::Zero(n + m + p, n + m + p);
  if (discrete) {
    M.topLeftCorner(n, n) = A.transpose() * P * A - P;
    M.block(0, n, n, m) = A.transpose() * P * B;
    M.block(n, n, m, m) = B.transpose() * P * B - g * Matrix::Identity(m, m);
  } else {
    M.topLeftCorner(n, n) = P * A + A.transpose() * P;
    M.block(0, n, n, m) = P * B;
    M.block(n, n, m, m) = -g * Matrix::Identity(m, m);
  }
  M.block(n, 0, m, n) = M.block(0, n, n, m).transpose();
  M.block(n + m, 0, p, n) = C;
  M.block(0, n + m, n, p) = C.transpose();
  M.block(n + m, n, p, m) = D;
  M.block(n, n + m, m, p) = D.transpose();
  M.block(n + m, n + m, p, p) = -g * Matrix::Identity(p, p);
  return M;
}

// -M - tau I has a Cholesky factor, tau = 100 eps max of Mabs (the entries' size before cancellation).
bool negative_with_margin(const Matrix& M, const Matrix& Mabs) {
  const double tau = 100.0 * tol::eps * std::max(Mabs.maxCoeff(), tol::eps);
  return Eigen::LLT<Matrix>(-M - tau * Matrix::Identity(M.rows(), M.cols())).info() == Eigen::Success;
}

// The cost model of robust_lmi_work for the coupled problem.
double coupled_work(const RobustLmiCoupledProblem& h, bool discrete) {
  const double N = static_cast<double>(h.Ag.empty() ? 0 : h.Ag[0].rows()), nm = static_cast<double>(h.Cm[0].rows());
  const double q = static_cast<double>(h.Ch.rows), t = discrete ? 4.0 : 2.0;
  const double m = N * (N + 1) + N * N + N * nm + q * N + q * nm + 2;
  double N2 = std::pow(t * N + static_cast<double>(h.faults.size()) + q, 2);
  if (!h.udw.empty()) N2 += std::pow(t * N + static_cast<double>(h.udw.size()) + q, 2);
  return static_cast<double>(h.Ag.size()) * m * m * N2;
}

}  // namespace

RobustLmiCoupledProblem robust_lmi_coupled_problem(const ParameterPolytope& poly, const StateSpace& ref, const Matrix& L0) {
  const StateSpace& P0 = poly.nominal;
  check_dynamic_reference(P0, ref);
  const Index n = P0.order(), ny = P0.num_outputs(), nv = P0.num_inputs(), nr = ref.order(), q = ref.num_outputs();
  if (n == 0) throw std::invalid_argument("robust_lmi_coupled_problem: the plant has no states");
  RobustLmiCoupledProblem h;
  h.pre_observer = !poly.dynamic_uncertainty;
  if (h.pre_observer) {
    if (L0.rows() != n || L0.cols() != ny || !L0.allFinite())
      throw std::invalid_argument("robust_lmi_coupled_problem: L0 must be a finite n x ny gain");
    h.L0 = L0;
  }
  h.faults = P0.input_indices("f");
  h.udw = P0.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : P0.input_indices(g)) h.udw.push_back(j);
  for (Index s = 0; s < poly.vertices(); ++s) {
    Matrix Ag, Bg, Cm, Dm;
    coupled_plant(poly, static_cast<std::size_t>(s), ref, h.L0, h.pre_observer, Ag, Bg, Cm, Dm);
    h.Ag.push_back(std::move(Ag)), h.Bg.push_back(std::move(Bg)), h.Cm.push_back(std::move(Cm)), h.Dm.push_back(std::move(Dm));
  }
  const Index N = n + nr, nm = h.Cm[0].rows();
  h.Cz = Matrix::Zero(q, N);
  if (nr > 0) h.Cz.rightCols(nr) = ref.C();
  h.Dz = Matrix::Zero(q, nv);
  for (std::size_t k = 0; k < h.faults.size(); ++k) h.Dz.col(h.faults[k]) = ref.D().col(static_cast<Index>(k));
  LmiProblem& pr = h.problem;
  h.X = pr.add_symmetric(N, "X");
  h.Z = pr.add_symmetric(N, "Z");
  h.Ah = pr.add_matrix(N, N, "Ah");
  h.Bh = pr.add_matrix(N, nm, "Bh");
  h.Ch = pr.add_matrix(q, N, "Ch");
  h.Dh = pr.add_matrix(q, nm, "Dh");
  h.gamma = pr.add_scalar("gamma");
  h.gamma_f = pr.add_scalar("gamma_f");
  const bool discrete = h.discrete = P0.is_discrete();
  for (Index k = 0; k < poly.vertices(); ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    if (!h.udw.empty())
      h.vertex_lmis.push_back(
          pr.add_lmi(coupled_brl(h, s, h.udw, h.gamma, discrete, "vertex " + std::to_string(k + 1) + " (u, d, w)"),
                     Strictness::strict));
    h.fault_lmis.push_back(
        pr.add_lmi(coupled_brl(h, s, h.faults, h.gamma_f, discrete, "vertex " + std::to_string(k + 1) + " (f)"),
                   Strictness::strict));
  }
  pr.add_lmi(Lmi({N, N}, "[X Z; Z Z]>0")
                 .add_congruence(0, h.X, -1.0)
                 .add_term(0, 1, -Matrix::Identity(N, N), h.Z)
                 .add_congruence(1, h.Z, -1.0),
             Strictness::strict);
  if (h.udw.empty()) {
    pr.set_bounds(h.gamma, 0.0, 1.0);
    pr.minimize(LinearForm().add(h.gamma_f, 1.0));
  } else {
    pr.minimize(LinearForm().add(h.gamma, 1.0).add(h.gamma_f, 1.0));
  }
  return h;
}

bool robust_lmi_coupled_filter(const RobustLmiCoupledProblem& h, const Vector& x, CoupledFilter& out) {
  if (x.size() != h.problem.num_scalars()) return false;
  const Eigen::LLT<Matrix> llt(h.problem.value(h.Z, x));
  if (llt.info() != Eigen::Success) return false;
  out.Af = llt.solve(h.problem.value(h.Ah, x));
  out.Bf = llt.solve(h.problem.value(h.Bh, x));
  out.Cf = h.problem.value(h.Ch, x);
  out.Df = h.problem.value(h.Dh, x);
  return out.Af.allFinite() && out.Bf.allFinite() && out.Cf.allFinite() && out.Df.allFinite();
}

bool robust_lmi_coupled_certifies(const RobustLmiCoupledProblem& h, const Vector& x, const CoupledFilter& f,
                                  double gamma_ud, double gamma_f) {
  if (x.size() != h.problem.num_scalars() || h.Ag.empty()) return false;
  const Index N = h.Ag[0].rows(), nm = h.Cm[0].rows(), q = h.Ch.rows;
  if (f.Af.rows() != N || f.Af.cols() != N || f.Bf.rows() != N || f.Bf.cols() != nm || f.Cf.rows() != q ||
      f.Cf.cols() != N || f.Df.rows() != q || f.Df.cols() != nm)
    return false;
  if (!(f.Af.allFinite() && f.Bf.allFinite() && f.Cf.allFinite() && f.Df.allFinite())) return false;
  const Matrix X = h.problem.value(h.X, x), Z = h.problem.value(h.Z, x);
  Matrix P(2 * N, 2 * N);
  P << X, Z, Z, Z;
  if (!negative_with_margin(-P, P.cwiseAbs())) return false;
  for (std::size_t s = 0; s < h.Ag.size(); ++s) {
    for (int channel = 0; channel < 2; ++channel) {
      const std::vector<Index>& cols = channel == 0 ? h.udw : h.faults;
      if (cols.empty()) continue;
      const Matrix Bg = columns_of(h.Bg[s], cols), Dm = columns_of(h.Dm[s], cols), Dz = columns_of(h.Dz, cols);
      Matrix A = Matrix::Zero(2 * N, 2 * N), B(2 * N, Bg.cols()), C(q, 2 * N);
      A.topLeftCorner(N, N) = h.Ag[s];
      A.bottomLeftCorner(N, N) = f.Bf * h.Cm[s];
      A.bottomRightCorner(N, N) = f.Af;
      B << Bg, f.Bf * Dm;
      C << f.Df * h.Cm[s] - h.Cz, f.Cf;
      const Matrix D = f.Df * Dm - Dz;
      const double g = channel == 0 ? gamma_ud : gamma_f;
      if (!(std::isfinite(g) && g > 0)) return false;
      // The entries' size before cancellation: the same products of absolute values.
      Matrix Aa = Matrix::Zero(2 * N, 2 * N), Ba(2 * N, Bg.cols()), Ca(q, 2 * N);
      Aa.topLeftCorner(N, N) = h.Ag[s].cwiseAbs();
      Aa.bottomLeftCorner(N, N) = f.Bf.cwiseAbs() * h.Cm[s].cwiseAbs();
      Aa.bottomRightCorner(N, N) = f.Af.cwiseAbs();
      Ba << Bg.cwiseAbs(), f.Bf.cwiseAbs() * Dm.cwiseAbs();
      Ca << f.Df.cwiseAbs() * h.Cm[s].cwiseAbs() + h.Cz.cwiseAbs(), f.Cf.cwiseAbs();
      const Matrix Da = f.Df.cwiseAbs() * Dm.cwiseAbs() + Dz.cwiseAbs();
      const Matrix M = brl_matrix(P, A, B, C, D, g, h.discrete);
      const Matrix Ma = brl_matrix(P.cwiseAbs(), Aa, Ba, Ca, Da, g, h.discrete).cwiseAbs();
      if (!negative_with_margin(M, Ma)) return false;
    }
  }
  return true;
}

RobustLmiResult robust_lmi_filter(const ParameterPolytope& poly, const RobustLmiOptions& options) {
  RobustLmiResult r = robust_lmi_block(poly, options);
  if (!r.dynamic_reference || !options.coupled) return r;
  r.gamma_ud_block = r.gamma_ud;
  r.gamma_f_block = r.gamma_f;
  const bool pre = !poly.dynamic_uncertainty;
  if (r.plant_lyapunov == Status::infeasible) {
    r.coupled_message = "not solved: its LMI contains the plant's common Lyapunov matrix too, and there is none";
    return r;
  }
  if (pre && !usable(r.status)) {
    r.coupled_message = "not solved: its pre-observer needs the block-diagonal stage's gain";
    return r;
  }
  RobustLmiCoupledProblem h = robust_lmi_coupled_problem(poly, r.reference, pre ? r.L : Matrix());
  const double cap = options.max_work > 0 ? options.max_work : kMaxRobustLmiWork;
  const double work = coupled_work(h, poly.nominal.is_discrete());
  if (work > cap) {
    std::ostringstream m;
    m << "skipped: work " << work << " above the limit " << cap;
    r.coupled_message = m.str();
    return r;
  }
  const bool udw_channel = !h.udw.empty();
  if (options.gamma_max > 0)
    h.problem.add_inequality(udw_channel ? LinearForm().add(h.gamma, 1.0).add(h.gamma_f, 1.0)
                                         : LinearForm().add(h.gamma_f, 1.0),
                             options.gamma_max);
  solvers::SdpOptions so = options.sdp;
  if (!(so.gap_tolerance > 0)) so.gap_tolerance = 1e-8;
  if (!(so.objective_scale > 0)) so.objective_scale = r.reference_norm > 0 ? r.reference_norm : 1.0;
  // As in the first stage: the unbounded problem first, then the matrix unknowns boxed (1e6, 1e4,
  // 1e2) when no point of the path certifies the filter as written.
  // The stages are compared on the figure reported (gamma_guaranteed = hypot(gamma_ud, gamma_f)), not
  // on the SDP objective gamma_ud + gamma_f: the filter written is the one of the smaller guarantee.
  const double block_objective = usable(r.status) ? r.gamma_guaranteed : kInf;
  std::string outcome;
  for (double R : {0.0, 1e6, 1e4, 1e2}) {
    if (R > 0)
      for (const solvers::Var* V : {&h.X, &h.Z, &h.Ah, &h.Bh, &h.Ch, &h.Dh})
        for (Index i = V->offset; i < V->offset + V->size(); ++i) h.problem.set_bounds(i, -R, R);
    solvers::SdpResult sdp = solvers::solve_sdp(h.problem, so);
    const Status st = detail::to_status(sdp.status);
    outcome += (R > 0 ? " |x_i| <= " + std::to_string(static_cast<long>(R)) + ": " : std::string(" unbounded: ")) +
               solvers::to_string(sdp.status);
    if (!usable(st) || sdp.x.size() != h.problem.num_scalars()) {
      outcome += ";";
      continue;
    }
    std::vector<const Vector*> candidates{&sdp.x};
    for (auto it = sdp.path_x.rbegin(); it != sdp.path_x.rend(); ++it) candidates.push_back(&*it);
    for (const Vector* x : candidates) {
      CoupledFilter f;
      if (!robust_lmi_coupled_filter(h, *x, f)) continue;
      const double gud = udw_channel ? h.problem.value(h.gamma, *x)(0, 0) : 0.0;
      const double gf = h.problem.value(h.gamma_f, *x)(0, 0);
      if (!robust_lmi_coupled_certifies(h, *x, f, udw_channel ? gud : 1.0, gf)) continue;
      if (!(std::hypot(gud, gf) < block_objective)) {
        std::ostringstream m;
        m << "not better: gamma_guaranteed " << std::hypot(gud, gf) << " >= the block-diagonal " << block_objective << ";"
          << outcome;
        r.coupled_message = m.str();
        return r;
      }
      // The generator [y; u] -> r: the filter on m = [y; u], or after the pre-observer.
      const StateSpace& P0 = poly.nominal;
      const std::vector<Index> iu = P0.input_indices("u");
      const Index n = P0.order(), ny = P0.num_outputs(), nu = static_cast<Index>(iu.size()), q = f.Cf.rows(),
                  N = f.Af.rows();
      StateSpace Q;
      if (pre) {
        Matrix Bu0(n, nu), Du0(ny, nu);
        for (Index j = 0; j < nu; ++j)
          Bu0.col(j) = P0.B().col(iu[static_cast<std::size_t>(j)]), Du0.col(j) = P0.D().col(iu[static_cast<std::size_t>(j)]);
        Matrix Cn(ny, ny + nu);  // m = -C0 xh + [I, -Du0] [y; u]
        Cn << Matrix::Identity(ny, ny), -Du0;
        Matrix A = Matrix::Zero(n + N, n + N), B(n + N, ny + nu), C(q, n + N);
        A.topLeftCorner(n, n) = P0.A() - h.L0 * P0.C();
        A.bottomLeftCorner(N, n) = -f.Bf * P0.C();
        A.bottomRightCorner(N, N) = f.Af;
        B.topRows(n) << h.L0, Bu0 - h.L0 * Du0;
        B.bottomRows(N) = f.Bf * Cn;
        C << -f.Df * P0.C(), f.Cf;
        Q = StateSpace(A, B, C, f.Df * Cn, P0.ts());
      } else {
        Q = StateSpace(f.Af, f.Bf, f.Cf, f.Df, P0.ts());
      }
      Signals in = P0.outputs();
      for (Index j : iu) in.push_back(P0.inputs()[static_cast<std::size_t>(j)]);
      Q.set_inputs(std::move(in));
      Q.set_outputs(numbered_signals("r", q, "r"));
      ResidualGenerator rg;
      rg.name = "robust_lmi";
      rg.Q = std::move(Q);
      certify_generator(fault_plant(P0), rg, iu);
      r.generator = std::move(rg);
      r.coupled = true;
      r.L0 = h.L0;
      r.x = *x;
      r.unknowns_box = R;
      r.status = x == candidates[0] ? st : Status::solved_inaccurate;
      r.sdp = std::move(sdp);
      r.gamma_ud = gud;
      r.gamma_f = gf;
      r.gamma_guaranteed = std::hypot(gud, gf);
      std::ostringstream m;
      m << "gamma_guaranteed = " << r.gamma_guaranteed << " (gamma_ud " << gud << ", gamma_f " << gf << ", ||Mr|| "
        << r.reference_norm << "; block-diagonal stage: gamma_ud " << r.gamma_ud_block << ", gamma_f "
        << r.gamma_f_block << ") over " << r.vertices << " vertices, coupled Lyapunov matrix (filter order " << N
        << (pre ? ", after the pre-observer" : "") << ")";
      if (R > 0) m << " (unknowns bounded by " << R << ")";
      m << "; solver: " << r.sdp.message;
      r.message = m.str();
      r.coupled_message = "solved:" + outcome;
      return r;
    }
    outcome += ", no certified point;";
  }
  r.coupled_message = "no certified filter:" + outcome;
  return r;
}

ExactReference exact_reference(const ParameterPolytope& poly) {
  ExactReference e;
  if (poly.nominal.input_indices("f").empty()) {
    e.status = Status::failed;
    e.message = "the plant has no faults: no exact reference";
    return e;
  }
  const DetectionResult d = exact_fault_detection(fault_plant(poly.nominal));
  if (!usable(d.status)) {
    e.status = d.status == Status::no_solution ? Status::no_solution : Status::failed;
    e.message = "no exact generator at the nominal point for the reference: " + d.message;
    return e;
  }
  const StateSpace& Rf = d.generator.Rf;
  const HinfResult hn = hinf_norm(Rf);
  if (!usable(hn.status) || !(hn.value > 0) || !std::isfinite(hn.value) || Rf.is_descriptor() ||
      (Rf.order() > 0 && !is_stable(poles(Rf), Rf.is_discrete()))) {
    e.status = Status::failed;
    e.message = "the exact generator's fault map is not a stable standard system of finite nonzero norm (" + hn.message + ")";
    return e;
  }
  e.scale = hn.value;
  e.system = Rf.with_matrices(Rf.A(), Rf.E(), Rf.B(), Rf.C() / hn.value, Rf.D() / hn.value);
  e.status = d.status;
  e.message = "the nominal exact generator's Rf (order " + std::to_string(Rf.order()) + ") / " + std::to_string(hn.value);
  return e;
}

StateSpace robust_lmi_error_system(const Model& model, const RobustLmiResult& r, const Vector& delta) {
  const FaultPlant fp = fault_plant(model.evaluate(delta));
  const StateSpace& P = fp.plant;
  std::vector<Index> cols = P.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : P.input_indices(g)) cols.push_back(j);
  const Index nudw = static_cast<Index>(cols.size());
  for (Index j : P.input_indices("f")) cols.push_back(j);
  const Index nf = static_cast<Index>(cols.size()) - nudw;
  StateSpace R;
  if (r.coupled && r.L0.size()) {
    // The coupled filter after the pre-observer (A, C nominal over the box): the series plant -> Q,
    // built from Q's own matrices (pre-observer block included), in the coordinates
    // (x, e = x - xh, xf) (T = T^-1). There x is exactly unobservable (a staircase cannot find that
    // reliably at the pre-observer's gains): its column of A below it and of C must vanish to
    // tol::rank(m, m, scale) (scale: the largest max-norm of A, B, C of the series), else Q was not
    // assembled as the filter after the pre-observer (NumericalError); then the x block is dropped.
    const StateSpace S = series(plant_to_reads(fp, cols), r.generator.Q);
    const Index n = P.order(), m = S.order();
    if (S.is_descriptor() || r.generator.Q.order() < n)
      throw std::invalid_argument("robust_lmi_error_system: the coupled filter has no pre-observer block");
    Matrix T = Matrix::Identity(m, m);
    T.block(n, 0, n, n) = Matrix::Identity(n, n);
    T.block(n, n, n, n) = -Matrix::Identity(n, n);
    const Matrix A = T * S.A() * T, B = T * S.B(), C = S.C() * T;
    const double scale = std::max({S.A().cwiseAbs().maxCoeff(), S.B().size() ? S.B().cwiseAbs().maxCoeff() : 0.0,
                                   S.C().size() ? S.C().cwiseAbs().maxCoeff() : 0.0, 1.0});
    const double coupling = std::max(A.bottomLeftCorner(m - n, n).cwiseAbs().maxCoeff(),
                                     C.size() ? C.leftCols(n).cwiseAbs().maxCoeff() : 0.0);
    if (!(coupling <= tol::rank(m, m, scale)))
      throw NumericalError("robust_lmi_error_system: the plant state is not decoupled after the pre-observer (" +
                           std::to_string(coupling) + " against " + std::to_string(tol::rank(m, m, scale)) +
                           "): the filter is not the coupled design after its pre-observer");
    R = StateSpace(A.bottomRightCorner(m - n, m - n), B.bottomRows(m - n), C.rightCols(m - n), S.D(), S.ts());
  } else {
    R = series(plant_to_reads(fp, cols), r.generator.Q);
  }
  const Index q = R.num_outputs();
  if (r.dynamic_reference) {
    const StateSpace& M = r.reference;
    if (M.num_inputs() != nf || M.num_outputs() != q)
      throw std::invalid_argument("robust_lmi_error_system: the reference does not match the filter and the plant's faults");
    Matrix B = Matrix::Zero(M.order(), nudw + nf), D = Matrix::Zero(q, nudw + nf);
    B.rightCols(nf) = M.B();
    D.rightCols(nf) = -M.D();
    R = parallel(R, StateSpace(M.A(), B, -M.C(), D, M.ts()));
  } else {
    if (r.Mr.rows() != q || r.Mr.cols() != nf)
      throw std::invalid_argument("robust_lmi_error_system: Mr does not match the filter and the plant's faults");
    Matrix D = R.D();
    D.rightCols(nf) -= r.Mr;
    R = R.with_matrices(R.A(), R.E(), R.B(), R.C(), D);
  }
  // Without uncertainty in A and C the plant's (possibly unstable) modes cancel in the error:
  // removed by the minimal realization (orthogonal staircase) before any norm.
  if (!r.state_in_lmi && !(r.coupled && r.L0.size())) R = minimal_realization(R).system;
  return R;
}

RobustLmiSample robust_lmi_sample(const Model& model, const RobustLmiResult& r, const RobustLmiSampleOptions& o) {
  if (o.points < 0) throw std::invalid_argument("robust_lmi_sample: points must be >= 0");
  RobustLmiSample out;
  if (!usable(r.status)) {
    out.status = Status::failed;
    out.message = "no filter to sample";
    return out;
  }
  const ParameterSet& ps = model.parameters();
  const Index k = static_cast<Index>(ps.num_uncertain());
  const Index nf = static_cast<Index>(model.evaluate().input_indices("f").size());
  std::vector<Vector> pts;
  pts.push_back(ps.nominal());
  if (k < 62 && (std::int64_t{1} << k) <= o.max_corners)
    for (std::int64_t c = 0; c < (std::int64_t{1} << k); ++c) {
      Vector p(k);
      for (Index i = 0; i < k; ++i) p(i) = (c >> i) & 1 ? ps.upper()(i) : ps.lower()(i);
      pts.push_back(p);
    }
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int j = 0; j < o.points; ++j) {
    Vector p(k);
    for (Index i = 0; i < k; ++i) p(i) = ps.lower()(i) + unit(rng) * (ps.upper()(i) - ps.lower()(i));
    pts.push_back(p);
  }
  out.full = out.ud = out.f = 0.0;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    const StateSpace E = robust_lmi_error_system(model, r, pts[j]);
    const Index nudw = E.num_inputs() - nf;
    std::vector<Index> rows(static_cast<std::size_t>(E.num_outputs())), cu, cf;
    for (Index i = 0; i < E.num_outputs(); ++i) rows[static_cast<std::size_t>(i)] = i;
    for (Index i = 0; i < E.num_inputs(); ++i) (i < nudw ? cu : cf).push_back(i);
    double v[3] = {0.0, 0.0, 0.0};
    const std::vector<Index>* sel[3] = {nullptr, &cu, &cf};
    for (int c = 0; c < 3; ++c) {
      if (sel[c] && sel[c]->empty()) continue;
      const HinfResult h = hinf_norm(sel[c] ? E.subsystem(rows, *sel[c]) : E);
      if (!usable(h.status)) {
        out.status = Status::failed;
        out.message = "the H-inf norm of the error system failed at " + ps.describe(pts[j]) + ": " + h.message;
        return out;
      }
      v[c] = h.value;
    }
    if (j == 0) out.nominal = v[0];
    if (v[0] > out.full || out.worst.size() == 0) out.full = v[0], out.worst = pts[j];
    out.ud = std::max(out.ud, v[1]);
    out.f = std::max(out.f, v[2]);
    ++out.evaluated;
  }
  out.status = Status::solved;
  std::ostringstream m;
  m << out.evaluated << " points (nominal, " << (pts.size() - 1 - static_cast<std::size_t>(o.points)) << " corners, "
    << o.points << " random, seed " << o.seed << ")";
  out.message = m.str();
  return out;
}

}  // namespace fdi
