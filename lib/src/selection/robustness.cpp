#include "fdi/selection/robustness.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/status.h"
#include "fdi/model/interconnect.h"
#include "fdi/synthesis/structure_matrix.h"

namespace fdi {
namespace {

std::vector<Index> ud_columns(const StateSpace& plant) {
  std::vector<Index> c = plant.input_indices("u");
  for (Index j : plant.input_indices("d")) c.push_back(j);
  return c;
}

// Evaluates ||map(D)||_inf at points of the scaled box, keeping the largest value and its point.
class Search {
 public:
  Search(const Model& model, const ParameterMap& map, const RobustnessOptions& opt)
      : map_(map), opt_(opt), lo_(model.parameters().lower()), hi_(model.parameters().upper()) {}

  Vector point(const double* x) const {
    Vector d(lo_.size());
    for (Index i = 0; i < d.size(); ++i) d(i) = lo_(i) + x[i] * (hi_(i) - lo_(i));
    return d;
  }
  double eval(const double* x) {
    if (stopped()) return best_;
    const Vector d = point(x);
    ++evaluations_;
    HinfResult h;
    try {
      h = hinf_norm(map_(d));
    } catch (const NumericalError& e) {
      if (failure_.empty()) failure_ = e.what();
      return best_;
    }
    if (!usable(h.status)) {  // no norm at this point: the search cannot go on (status failed)
      if (failure_.empty()) failure_ = "H-infinity norm " + std::string(to_string(h.status)) + ": " + h.message;
      return best_;
    }
    double v = h.value;
    if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
    if (v > best_ || best_point_.size() == 0) {
      best_ = v;
      best_inaccurate_ = h.status == Status::solved_inaccurate ? h.message : std::string();
      best_point_ = d;
      best_x_.assign(x, x + d.size());
    }
    return v;
  }
  bool stopped() const { return (opt_.cancel && opt_.cancel->load()) || !failure_.empty() || std::isinf(best_); }

  double best_ = -1.0;
  std::string best_inaccurate_;  // non-empty: the norm at the maximiser is not certified (its message)
  Vector best_point_;
  std::vector<double> best_x_;
  long evaluations_ = 0;
  std::string failure_;

 private:
  const ParameterMap& map_;
  const RobustnessOptions& opt_;
  Vector lo_, hi_;
};

double gamma_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  auto* s = static_cast<Search*>(data);
  if (s->stopped()) throw nlopt::forced_stop();  // cancelled, failed, or infinite: no more points
  return s->eval(x);
}

}  // namespace

StateSpace uncertainty_map(const Model& model, const StateSpace& Q, const Vector& delta) {
  const StateSpace plant = model.evaluate(delta);
  const FaultPlant fp = fault_plant(plant);
  if (Q.num_inputs() != fp.ny + fp.nu)
    throw std::invalid_argument("uncertainty_map: Q has " + std::to_string(Q.num_inputs()) +
                                " inputs, the plant has " + std::to_string(fp.ny + fp.nu) + " reads [y; u]");
  StateSpace G = series(plant_to_reads(fp, ud_columns(plant)), Q);
  if (is_stable(G)) return G;  // as built: a reduction would only add rounding (and risk)
  // Unstable realization: without uncertainty in A and C the plant's modes, unstable ones
  // included, cancel in Q [Gu Gd; I 0] (uncontrollable or unobservable there) and must not make
  // the norm infinite. Removed by the orthogonal staircase (as robust_lmi_error_system), then
  // certified: the transfer matrix at three frequencies is unchanged to kReductionTol relative
  // (a reduction whose rank decisions drop a real mode fails here: NumericalError).
  StateSpace R = minimal_realization(G).system;
  constexpr double kReductionTol = 1e-8;
  for (double w : {0.1, 1.0, 10.0}) {
    const Complex s = G.is_discrete() ? std::polar(1.0, 0.25 * w) : Complex(0.0, w);
    const CMatrix full = frequency_response(G, s), red = frequency_response(R, s);
    const double d = (full - red).norm(), ref = std::max(1.0, full.norm());
    if (!(d <= kReductionTol * ref))
      throw NumericalError("uncertainty_map: the minimal realization of Q [Gu Gd; I 0] changes its frequency response "
                           "at w = " + std::to_string(w) + " (relative difference " + std::to_string(d / ref) + ")");
  }
  return R;
}

RobustnessResult robustness_gamma(const Model& model, const ParameterMap& map, const RobustnessOptions& opt,
                                  const std::vector<Vector>& starts) {
  if (opt.budget < 1) throw std::invalid_argument("robustness_gamma: budget must be >= 1");
  if (opt.polish_budget < 0) throw std::invalid_argument("robustness_gamma: polish_budget must be >= 0");
  if (opt.grid < 2) throw std::invalid_argument("robustness_gamma: grid must be >= 2");
  RobustnessResult res;
  const ParameterSet& ps = model.parameters();
  const std::size_t p = ps.num_uncertain();
  for (const Vector& d : starts)
    if (d.size() != static_cast<Index>(p))
      throw std::invalid_argument("robustness_gamma: a start point has " + std::to_string(d.size()) +
                                  " coordinates, the model has " + std::to_string(p) + " uncertain parameters");
  res.nominal = hinf_norm(map(ps.nominal())).value;
  Search s(model, map, opt);

  // 0. The caller's start points (in the scaled box coordinates).
  std::vector<double> x(p, 0.0);
  for (const Vector& d : starts) {
    for (std::size_t i = 0; i < p; ++i) {
      const Index k = static_cast<Index>(i);
      const double w = ps.upper()(k) - ps.lower()(k);
      x[i] = w > 0 ? std::clamp((d(k) - ps.lower()(k)) / w, 0.0, 1.0) : 0.0;
    }
    s.eval(x.data());
  }
  std::fill(x.begin(), x.end(), 0.0);

  // 1. Vertices and the coarse grid (the lower bound).
  long points = 1;
  for (std::size_t i = 0; i < p && points <= opt.max_grid_points; ++i) points *= opt.grid;
  if (p == 0) {
    s.eval(x.data());
  } else if (points <= opt.max_grid_points) {
    std::vector<int> k(p, 0);
    for (long c = 0; c < points && !s.stopped(); ++c) {
      long r = c;
      for (std::size_t i = 0; i < p; ++i) {
        x[i] = static_cast<double>(r % opt.grid) / (opt.grid - 1);
        r /= opt.grid;
      }
      s.eval(x.data());
    }
  } else {
    // Every vertex while there are at most max_grid_points of them; beyond (p = 24 has 2^24), a
    // fixed sample of max_grid_points vertices (each coordinate a bit of splitmix64(c), so the
    // result stays a function of the options), and the note says so.
    const bool all = p < 62 && (1L << p) <= opt.max_grid_points;
    const long vertices = all ? 1L << p : opt.max_grid_points;
    for (long c = 0; c < vertices && !s.stopped(); ++c) {
      std::uint64_t bits = static_cast<std::uint64_t>(c);
      for (std::size_t i = 0; i < p; ++i) {
        if (!all && i % 64 == 0) {  // splitmix64 of (c, i / 64)
          std::uint64_t z = static_cast<std::uint64_t>(c) * 0x9E3779B97F4A7C15ULL + (i / 64 + 1) * 0xBF58476D1CE4E5B9ULL;
          z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
          z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
          bits = z ^ (z >> 31);
        }
        x[i] = (bits >> (i % 64)) & 1 ? 1.0 : 0.0;
      }
      s.eval(x.data());
    }
    if (!all)
      res.message = "lower bound from " + std::to_string(vertices) + " of the 2^" + std::to_string(p) +
                    " vertices (max_grid_points) and the centre";
    std::fill(x.begin(), x.end(), 0.5);
    s.eval(x.data());
  }
  res.lower_bound = s.best_;

  // 2. DIRECT-L, 3. BOBYQA polish.
  if (p > 0 && !s.stopped()) {
    const std::vector<double> lb(p, 0.0), ub(p, 1.0);
    auto run = [&](nlopt::algorithm a, int budget, std::vector<double> x0) {
      if (budget <= 0 || s.stopped()) return;
      nlopt::opt o(a, static_cast<unsigned>(p));
      o.set_lower_bounds(lb);
      o.set_upper_bounds(ub);
      o.set_max_objective(gamma_objective, &s);
      o.set_maxeval(budget);
      o.set_xtol_rel(opt.x_rel_tol);
      if (a == nlopt::LN_BOBYQA) o.set_initial_step(std::vector<double>(p, 0.05));
      double f = 0.0;
      try {
        o.optimize(x0, f);
      } catch (const std::exception&) {
        // NLopt's roundoff/forced stops: the best point so far is kept by Search.
      }
    };
    run(nlopt::GN_DIRECT_L, opt.budget, std::vector<double>(p, 0.5));
    run(nlopt::LN_BOBYQA, opt.polish_budget, s.best_x_);
  }
  res.evaluations = s.evaluations_;
  res.gamma = s.best_;
  res.maximiser = s.best_point_;
  if (!s.failure_.empty()) {
    res.status = Status::failed;
    res.message = "the model cannot be evaluated in the box: " + s.failure_;
    return res;
  }
  if (opt.cancel && opt.cancel->load()) {
    res.status = Status::failed;
    res.message = "cancelled";
    return res;
  }
  res.status = Status::solved;
  if (!s.best_inaccurate_.empty()) {
    res.status = Status::solved_inaccurate;
    res.message += (res.message.empty() ? "" : "; ") +
                   std::string("the H-infinity norm at the maximiser is not certified: ") + s.best_inaccurate_;
  }
  if (std::isinf(res.gamma)) {
    res.status = Status::unbounded;
    res.message = "the uncertainty-to-residual map is unstable at " + ps.describe(res.maximiser) +
                  " (gamma infinite)";
  }
  return res;
}

RobustnessResult robustness_gamma(const Model& model, const StateSpace& Q, const RobustnessOptions& opt) {
  const ParameterMap map = [&model, &Q](const Vector& d) { return uncertainty_map(model, Q, d); };
  RobustnessResult res = robustness_gamma(model, map, opt);
  {
    const FaultPlant fp = fault_plant(model.evaluate());
    res.scale = hinf_norm(Q).value * hinf_norm(plant_to_reads(fp, ud_columns(fp.plant))).value;
  }
  if (res.status != Status::solved && res.status != Status::unbounded) return res;
  // An unstable plant has an infinite scale: no relative test, never exact.
  res.exact = std::isfinite(res.scale) && res.gamma <= (opt.zero_tol > 0 ? opt.zero_tol : 1e-10) * res.scale;
  // The input channel that dominates at the maximiser.
  const StateSpace G = uncertainty_map(model, Q, res.maximiser);
  const HinfResult h = hinf_norm(G);
  res.peak_frequency = h.peak_frequency;
  res.input_gain = column_norms(G);
  for (const Signal& sgl : G.inputs()) {
    res.inputs.push_back(sgl.name);
    res.input_groups.push_back(sgl.group);
  }
  double best = -1.0;
  for (std::size_t j = 0; j < res.input_gain.size(); ++j)
    if (res.input_gain[j] > best) {
      best = res.input_gain[j];
      res.dominant_input = static_cast<Index>(j);
    }
  return res;
}

}  // namespace fdi
