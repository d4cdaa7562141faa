#include "fdi/synthesis/bank_realization.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/staircase.h"

namespace fdi {

StateSpace stack_generators(const std::vector<StateSpace>& generators) {
  if (generators.empty()) throw std::invalid_argument("stack_generators: generators: the bank is empty");
  const StateSpace& g0 = generators.front();
  Signals inputs;
  Index n = 0, p = 0;
  for (std::size_t i = 0; i < generators.size(); ++i) {
    const StateSpace& g = generators[i];
    if (!same_domain(g, g0))
      throw std::invalid_argument("stack_generators: generators[" + std::to_string(i) +
                                  "]: not in the domain (and sample time) of generators[0]");
    for (const Signal& s : g.inputs()) {
      bool found = false;
      for (const Signal& t : inputs)
        if (t.name == s.name) {
          if (t.group != s.group)
            throw std::invalid_argument("stack_generators: generators[" + std::to_string(i) + "]: input '" + s.name +
                                        "' in group '" + s.group + "', another generator has it in '" + t.group + "'");
          found = true;
        }
      if (!found) inputs.push_back(s);
    }
    n += g.order();
    p += g.num_outputs();
  }
  const Index m = static_cast<Index>(inputs.size());
  Matrix A = Matrix::Zero(n, n), E = Matrix::Zero(n, n), B = Matrix::Zero(n, m), C = Matrix::Zero(p, n),
         D = Matrix::Zero(p, m);
  bool descriptor = false;
  Signals outputs;
  Index r0 = 0, x0 = 0;
  for (const StateSpace& g : generators) {
    const Index ni = g.order(), pi = g.num_outputs();
    A.block(x0, x0, ni, ni) = g.A();
    E.block(x0, x0, ni, ni) = g.E();
    C.block(r0, x0, pi, ni) = g.C();
    for (Index j = 0; j < g.num_inputs(); ++j) {
      Index col = 0;
      while (inputs[static_cast<std::size_t>(col)].name != g.inputs()[static_cast<std::size_t>(j)].name) ++col;
      B.block(x0, col, ni, 1) = g.B().col(j);
      D.block(r0, col, pi, 1) = g.D().col(j);
    }
    descriptor = descriptor || g.is_descriptor();
    outputs.insert(outputs.end(), g.outputs().begin(), g.outputs().end());
    x0 += ni;
    r0 += pi;
  }
  StateSpace s = descriptor ? StateSpace(A, E, B, C, D, g0.ts()) : StateSpace(A, B, C, D, g0.ts());
  s.set_inputs(inputs);
  s.set_outputs(outputs);
  s.set_states(numbered_signals("x", n, "x"));
  return s;
}

namespace {

// The sample points of the certificate (bank_realization.h).
std::vector<Complex> sample_points(const StateSpace& s) {
  std::vector<Complex> pts;
  if (s.is_discrete()) {
    for (double th : {0.0, 0.5, 1.0, 2.0, 3.0}) pts.push_back(std::polar(1.0, th));
  } else {
    const double rho = std::max(1.0, s.order() ? s.A().cwiseAbs().colwise().sum().maxCoeff() : 0.0);
    for (double w : {0.0, 0.5, 1.0, 2.0, 5.0}) pts.emplace_back(0.0, w * rho);
  }
  return pts;
}

bool finite(const CMatrix& G) {
  for (Index j = 0; j < G.cols(); ++j)
    for (Index i = 0; i < G.rows(); ++i)
      if (!std::isfinite(G(i, j).real()) || !std::isfinite(G(i, j).imag())) return false;
  return true;
}

}  // namespace

BankRealization bank_realization(const std::vector<StateSpace>& generators, const BankRealizationOptions& opt) {
  BankRealization out;
  const StateSpace stacked = stack_generators(generators);
  out.stacked_order = stacked.order();
  Index r0 = 0;
  for (const StateSpace& g : generators) {
    out.row_first.push_back(r0);
    out.row_count.push_back(g.num_outputs());
    r0 += g.num_outputs();
  }
  StaircaseOptions so;
  so.tol = opt.tol;
  const MinimalRealization mr = minimal_realization(stacked, so);
  out.system = mr.system;
  out.tol = mr.tol;
  out.margin = mr.margin;

  // Minimality, by the rank tests of the staircases on the result (the tolerance of the reduction).
  StaircaseOptions again;
  again.tol = mr.tol;
  const Index n = out.system.order();
  out.controllable_order = n ? controllability_staircase(out.system, again).reduced_order : 0;
  out.observable_order = n ? observability_staircase(out.system, again).reduced_order : 0;

  // Equality of the transfer matrices at the sample points.
  const double check = opt.check > 0 ? opt.check : BankRealizationOptions::kCheck;
  const FrequencyResponse full(stacked), reduced(out.system);
  for (const Complex l : sample_points(stacked)) {
    const CMatrix G = full.at(l);
    if (!finite(G)) continue;
    const CMatrix H = reduced.at(l);
    // Per generator, relative to its own rows: a generator whose rows are small beside the
    // others' must be kept as accurately as a large one (its threshold scales with it).
    const double whole = G.norm();
    for (std::size_t k = 0; k < out.row_first.size(); ++k) {
      const Index r = out.row_first[k], c = out.row_count[k];
      const double scale = G.middleRows(r, c).norm();
      const double d = finite(H) ? (H.middleRows(r, c) - G.middleRows(r, c)).norm()
                                 : std::numeric_limits<double>::infinity();
      const double ref = scale > 0 ? scale : whole;
      out.mismatch = std::max(out.mismatch, ref > 0 ? d / ref : d);
    }
    ++out.points;
  }
  char b[320];
  if (out.points < 3) {
    out.status = Status::failed;
    std::snprintf(b, sizeof b, "only %ld of the sample points are off the poles of the stacked bank (3 needed)",
                  static_cast<long>(out.points));
    out.message = b;
    return out;
  }
  if (!(out.mismatch <= check)) {
    out.status = Status::solved_inaccurate;
    std::snprintf(b, sizeof b, "the minimal realization differs from the stacked bank by %.3g relative (> %.3g)",
                  out.mismatch, check);
    out.message = b;
  } else if (out.controllable_order != n || out.observable_order != n) {
    out.status = Status::solved_inaccurate;
    std::snprintf(b, sizeof b, "the rank tests of the order-%ld result find %ld controllable and %ld observable states",
                  static_cast<long>(n), static_cast<long>(out.controllable_order),
                  static_cast<long>(out.observable_order));
    out.message = b;
  } else {
    out.status = Status::solved;
    std::snprintf(b, sizeof b, "order %ld (stacked %ld), transfer matrices equal to %.2g relative at %ld points",
                  static_cast<long>(n), static_cast<long>(out.stacked_order), out.mismatch,
                  static_cast<long>(out.points));
    out.message = b;
  }
  return out;
}

}  // namespace fdi
