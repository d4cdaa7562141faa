#include "fdi/synthesis/exact_detection.h"

#include <algorithm>
#include <chrono>
#include <random>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"
#include "fdi/nullspace/left_nullspace.h"

namespace fdi {
namespace {

// A generator whose relative decoupling residual (residual_generator.h) exceeds this is
// solved_inaccurate (the deflation basis truncates numerically unobservable modes, simple_basis.h).
constexpr double kDecouplingBound = 1e-8;

// The cost model (DetectionResult::stages): wall time and calls per stage, in first-use order.
class Stages {
 public:
  void add(const char* name, double seconds) {
    for (SynthesisStage& s : v_)
      if (s.name == name) {
        s.seconds += seconds;
        ++s.calls;
        return;
      }
    v_.push_back({name, seconds, 1});
  }
  const std::vector<SynthesisStage>& all() const { return v_; }

 private:
  std::vector<SynthesisStage> v_;
};

// Adds the time from construction to destruction to one stage.
class StageTimer {
 public:
  StageTimer(Stages& st, const char* name) : st_(st), name_(name), t0_(std::chrono::steady_clock::now()) {}
  ~StageTimer() { st_.add(name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count()); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  Stages& st_;
  const char* name_;
  std::chrono::steady_clock::time_point t0_;
};

// The combination h * rows of the simple basis, realized on the chains of those rows only.
StateSpace combine(const SimpleBasis& sb, const std::vector<Index>& rows, const Matrix& h) {
  const StateSpace& b = sb.basis;
  std::vector<Index> states;
  for (Index i : rows) {
    const Index off = sb.offsets[static_cast<std::size_t>(i)], e = sb.orders[static_cast<std::size_t>(i)];
    for (Index k = 0; k < e; ++k) states.push_back(off + k);
  }
  const Index n = static_cast<Index>(states.size()), m = b.num_inputs();
  Matrix A(n, n), B(n, m), C(b.num_outputs(), n);
  for (Index a = 0; a < n; ++a) {
    for (Index c = 0; c < n; ++c) A(a, c) = b.A()(states[static_cast<std::size_t>(a)], states[static_cast<std::size_t>(c)]);
    B.row(a) = b.B().row(states[static_cast<std::size_t>(a)]);
  }
  for (Index a = 0; a < n; ++a) C.col(a) = b.C().col(states[static_cast<std::size_t>(a)]);
  Matrix Cr(static_cast<Index>(rows.size()), n), Dr(static_cast<Index>(rows.size()), m);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    Cr.row(static_cast<Index>(k)) = C.row(rows[k]);
    Dr.row(static_cast<Index>(k)) = b.D().row(rows[k]);
  }
  StateSpace q(A, B, h * Cr, h * Dr, b.ts());
  q.set_inputs(b.inputs());
  q.set_outputs(numbered_signals("r", h.rows(), "r"));
  return q;
}

// Row i of unit_rows (residual_generator.h) with its H-inf norm taken on its own chain (row i
// of a simple basis depends on chain i only): the same scaling, on order eta_i instead of the
// whole basis, and only for the rows a decision or a combination reads (the H-inf norm of a
// chain of order ~100 costs tens of SVDs of the plant; bench/nullspace). The rows are scaled
// one by one, each by the same factor as all at once.
void unit_row_by_chain(SimpleBasis& sb, Index i) {
  const StateSpace& b = sb.basis;
  HinfOptions ho;
  ho.allow_unstable = true;
  const double h = hinf_norm(combine(sb, {i}, Matrix::Identity(1, 1)), ho).value;
  const double w = h > 0 && std::isfinite(h) ? 1.0 / h : 1.0;
  Matrix C = b.C(), D = b.D();
  C.row(i) *= w;
  D.row(i) *= w;
  sb.basis = b.with_matrices(b.A(), b.E(), b.B(), C, D);
}

// Rf = Q [Gf; 0] of an exact Q: on Q's states when certified (ExactInternalForm), else by the
// series connection: unreduced when the plant is stable (the decisions evaluate it pointwise;
// a minimal realization would decide on the plant's modes at a rank tolerance scaled by the
// whole series, and on thermal networks, whose bases carry entries of 1e6-1e7 from an
// ill-conditioned descriptor E, it cut fault paths with relative gains up to 0.9 to zero),
// else reduced to a minimal realization (poles on the axis: the product is infinite there).
// The plant's stability is decided once per plant (`gf_stable`, filled on first use: the
// eigenvalues of the order-n plant, O(n^3), were recomputed for every row and draw).
// `as_internal_form` (if given) says whether the result is internal_form's Rf (residual_generator.h:
// the series reduced by minimal_realization at so.tol), which the chosen generator then keeps.
StateSpace fault_internal_form(const ExactInternalForm& xf, const StateSpace& Gf, const StateSpace& Q,
                               const StaircaseOptions& so, std::optional<bool>& gf_stable,
                               bool* as_internal_form = nullptr) {
  if (as_internal_form) *as_internal_form = false;
  if (std::optional<StateSpace> r = xf.of(Q)) return std::move(*r);
  if (!gf_stable) gf_stable = is_stable(Gf);
  if (*gf_stable) return series(Gf, Q);
  if (as_internal_form) *as_internal_form = true;
  return minimal_realization(series(Gf, Q), so).system;
}

// The weak structure alone (the rule of structure_matrix.h: rel_j > FDtol on the pointwise
// gains), without the H-inf norm per column that only the strong test needs: all that weak
// detection decides on. strong / strong_gain are left at 0.
FaultStructure weak_structure(const StateSpace& R, const StateSpace& Q, const FrequencyResponse& Gf,
                              const StructureOptions& o) {
  FaultStructure s;
  const double ft = o.fd_tol > 0 ? o.fd_tol : tol::fd_weak;
  s.gain = pointwise_fault_gains(R, Q, Gf);
  for (double g : s.gain) s.weak.push_back(g > ft ? 1 : 0);
  s.strong.assign(s.gain.size(), 0);
  s.strong_gain.assign(s.gain.size(), 0.0);
  return s;
}

// The weights h (1 x useful) as weights over the least level's rows (sb.least.rows order).
Vector least_weights(const SimpleBasis& sb, const std::vector<Index>& useful, const Matrix& h) {
  Vector w = Vector::Zero(static_cast<Index>(sb.least.rows.size()));
  for (std::size_t k = 0; k < useful.size(); ++k) {
    const auto it = std::find(sb.least.rows.begin(), sb.least.rows.end(), useful[k]);
    w(it - sb.least.rows.begin()) = h(0, static_cast<Index>(k));
  }
  return w;
}

DetectionResult detect_on_basis(const FaultPlant& fp, const DetectionOptions& opt, const LeftNullspace& ln,
                                const StateSpace& G1, const std::vector<std::string>& detect,
                                const std::vector<Index>& detpos, DetectionResult res, SimpleBasis sb,
                                const ExactInternalForm& xf, Stages& st);

}  // namespace

DetectionResult exact_fault_detection(const FaultPlant& fp, const DetectionOptions& options) {
  DetectionResult res;
  const StateSpace& P = fp.plant;
  // One absolute rank tolerance for every decision when the caller gave atol / rtol.
  DetectionOptions opt = options;
  opt.tol = tol::user_rank_tolerance(options.tol, options.rtol, tol::scale_of(P.A(), P.E(), P.B(), P.C(), P.D()));
  // Inputs to decouple: u, d and the faults named in `decouple`.
  const std::vector<Index> dec = decoupled_columns(fp, opt.decouple);
  const std::vector<std::string> detect = detected_faults(fp, opt.detect, opt.decouple);
  const std::vector<Index> fdet = fault_columns(fp, detect);
  const std::vector<Index> fall = P.input_indices("f");
  std::vector<Index> detpos;  // positions of `detect` among all faults
  for (Index j : fdet) detpos.push_back(static_cast<Index>(std::find(fall.begin(), fall.end(), j) - fall.begin()));

  Stages st;
  auto with_stages = [&st](DetectionResult r) {
    r.stages = st.all();
    return r;
  };
  const StateSpace G1 = plant_to_reads(fp, dec);
  NullspaceOptions no;
  no.tol = opt.tol;
  LeftNullspace ln;
  {
    StageTimer t(st, "nullspace");
    ln = left_nullspace(G1, no);
  }
  res.basis_degrees = ln.degrees;
  if (ln.basis.num_outputs() == 0) {
    res.status = Status::no_solution;
    res.message = "the left nullspace of [Gu Gd; I 0] is empty: no exact residual exists";
    return with_stages(std::move(res));
  }
  // The automatic basis first (chains when well conditioned); when that generator stays above
  // the least order (long chains, simple_basis.h) or fails, the deflation basis, and the better.
  SimpleBasis sb;
  {
    StageTimer t(st, "simple_basis");
    sb = simple_basis(ln.basis, opt.poles, opt.tol);
  }
  std::optional<ExactInternalForm> xf;
  {
    StageTimer t(st, "plant_schur");
    xf.emplace(fp, fall);
  }
  DetectionResult first = detect_on_basis(fp, opt, ln, G1, detect, detpos, res, sb, *xf, st);
  const bool retry = opt.hdesign.size() == 0 && sb.method == SimpleBasisMethod::chains &&
                     (first.status == Status::failed ||
                      (usable(first.status) && first.generator.Q.order() > first.least_order));
  if (!retry) return with_stages(std::move(first));
  SimpleBasis sb2;
  {
    StageTimer t(st, "simple_basis");
    sb2 = simple_basis(ln.basis, opt.poles, opt.tol, SimpleBasisMethod::deflation);
  }
  DetectionResult second = detect_on_basis(fp, opt, ln, G1, detect, detpos, res, std::move(sb2), *xf, st);
  if (!usable(first.status)) return with_stages(usable(second.status) ? std::move(second) : std::move(first));
  if (usable(second.status) && second.generator.Q.order() < first.generator.Q.order()) return with_stages(std::move(second));
  return with_stages(std::move(first));
}

namespace {

DetectionResult detect_on_basis(const FaultPlant& fp, const DetectionOptions& opt, const LeftNullspace& ln,
                                const StateSpace& G1, const std::vector<std::string>& detect,
                                const std::vector<Index>& detpos, DetectionResult res, SimpleBasis sb,
                                const ExactInternalForm& xf, Stages& st) {
  const StateSpace& P = fp.plant;
  const std::vector<Index> fall = P.input_indices("f");
  if (!usable(sb.status)) {
    res.status = Status::failed;
    res.message = "simple basis: " + sb.message;
    return res;
  }
  // The plant's fault columns, their frequency response (Hessenberg form) and stability are
  // computed once for every test below.
  const StateSpace Gf = plant_to_reads(fp, fall);
  const FrequencyResponse fgf(Gf);
  std::optional<bool> gf_stable;
  const Index q = sb.basis.num_outputs();
  StaircaseOptions so;
  so.tol = opt.tol;
  // Each row's unit scaling and its structure over the faults, computed when first asked for:
  // the least order is decided on the rows by ascending degree, so the rows above it (the
  // longest chains) are never scaled or tested unless a fault needs them, rdim asks for more
  // rows, or an H weighs every row.
  std::vector<char> scaled(static_cast<std::size_t>(q), 0);
  auto scale_row = [&](Index i) {
    if (scaled[static_cast<std::size_t>(i)]) return;
    StageTimer t(st, "unit_rows");
    unit_row_by_chain(sb, i);
    scaled[static_cast<std::size_t>(i)] = 1;
  };
  std::vector<std::optional<FaultStructure>> row_struct(static_cast<std::size_t>(q));
  auto structure_of = [&](Index i) -> const FaultStructure& {
    std::optional<FaultStructure>& s = row_struct[static_cast<std::size_t>(i)];
    if (!s) {
      scale_row(i);
      const StateSpace row = combine(sb, {i}, Matrix::Identity(1, 1));  // on chain i only
      StateSpace Ri;
      {
        StageTimer t(st, "row_internal_form");
        Ri = fault_internal_form(xf, Gf, row, so, gf_stable);
      }
      StageTimer t(st, "row_structure");
      s = opt.strong ? fault_structure(Ri, row, fgf, opt.structure) : weak_structure(Ri, row, fgf, opt.structure);
    }
    return *s;
  };
  // Detectability and the least order.
  std::vector<Index> rows_by_degree(static_cast<std::size_t>(q));
  for (Index i = 0; i < q; ++i) rows_by_degree[static_cast<std::size_t>(i)] = i;
  std::stable_sort(rows_by_degree.begin(), rows_by_degree.end(), [&](Index a, Index b) {
    return sb.degrees[static_cast<std::size_t>(a)] < sb.degrees[static_cast<std::size_t>(b)];
  });
  auto detected_by = [&](Index i, Index fpos) {
    const FaultStructure& s = structure_of(i);
    return opt.strong ? s.strong[static_cast<std::size_t>(fpos)] == 1 : s.weak[static_cast<std::size_t>(fpos)] == 1;
  };
  // The least order: the smallest degree whose rows (those of that degree or less) detect every
  // fault. None exists exactly when some fault is detected by no row (the last candidate set is
  // every row): then the faults no row detects are named.
  Index nu = -1;
  std::vector<Index> use;
  for (std::size_t k = 0; k < rows_by_degree.size(); ++k) {
    const Index d = sb.degrees[static_cast<std::size_t>(rows_by_degree[k])];
    std::vector<Index> cand;
    for (Index i : rows_by_degree)
      if (sb.degrees[static_cast<std::size_t>(i)] <= d) cand.push_back(i);
    bool all = true;
    for (Index fpos : detpos) {
      bool any = false;
      for (Index i : cand) any = any || detected_by(i, fpos);
      all = all && any;
    }
    if (all) {
      nu = d;
      use = cand;
      break;
    }
  }
  if (nu < 0) {
    for (std::size_t k = 0; k < detect.size(); ++k) {
      bool any = false;
      for (Index i = 0; i < q; ++i) any = any || detected_by(i, detpos[k]);
      if (!any) res.undetectable.push_back(detect[k]);
    }
    res.status = Status::no_solution;
    res.message = std::string("not ") + (opt.strong ? "strongly " : "") + "detectable with the decoupling asked: ";
    for (std::size_t k = 0; k < res.undetectable.size(); ++k) res.message += (k ? ", " : "") + res.undetectable[k];
    return res;
  }
  res.least_order = nu;
  const bool given_h = opt.hdesign.size() > 0;
  if (given_h && opt.hdesign.cols() != q)
    throw std::invalid_argument("hdesign: " + std::to_string(opt.hdesign.cols()) + " columns; the left nullspace basis has " +
                                std::to_string(q) + " rows (expected " + std::to_string(q) + " columns)");
  if (given_h) use = rows_by_degree;  // H weighs every row, in ascending degree
  // rdim outputs need at least rdim rows: the next rows by degree join those of degree <= nu
  // (efdsyn's selection of more basis vectors for a multi-output least-order filter).
  for (std::size_t k = use.size(); k < rows_by_degree.size() && static_cast<Index>(use.size()) < opt.rdim; ++k)
    use.push_back(rows_by_degree[k]);
  const Index rdim = given_h ? opt.hdesign.rows()
                     : opt.rdim <= 0 ? static_cast<Index>(use.size())
                                     : std::min<Index>(opt.rdim, static_cast<Index>(use.size()));
  // Rows detecting nothing of `detect` are left out of the combination.
  std::vector<Index> useful;
  for (Index i : use) {
    bool any = false;
    for (Index fpos : detpos) any = any || detected_by(i, fpos);
    if (any) useful.push_back(i);
  }
  if (given_h || static_cast<Index>(useful.size()) < rdim) useful = use;
  for (Index i : useful) scale_row(i);  // the rows the combinations read
  // Rows all of the least level of a deflation basis: each combination is realized directly
  // with the least degree (simple_basis.h), not stacked and reduced.
  bool least_level_only = sb.method == SimpleBasisMethod::deflation && sb.least.degree > 0 && !useful.empty();
  for (Index i : useful)
    least_level_only = least_level_only &&
                       std::find(sb.least.rows.begin(), sb.least.rows.end(), i) != sb.least.rows.end();
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> nd;
  // The combination: among a few seeded random draws of h, the one whose weakest relative gain
  // over `detect` is largest (any generic h detects every fault; this keeps the residual well
  // away from the FDtol / FDGainTol limits). The tuning of issue 5 refines it further.
  ResidualGenerator rg;
  bool rf_final = false;  // rg.Rf is internal_form's (the fallback of fault_internal_form)
  double best_score = -1.0;
  std::vector<char> missed(detect.size(), 0);         // a fault missed by some combination
  std::vector<double> missed_gain(detect.size(), 0.0);  // and its best relative gain then
  // 16 draws for short generators; 3 beyond order 10, where each draw costs O(n^3) with a large
  // constant (H-inf norms, minimal realizations) and the choice matters less.
  const int draws = opt.rdim <= 0 || given_h ? 1 : (nu <= 10 ? 16 : 3);
  Matrix best_h;
  // The rows stabilized by the minimum-energy injection keep poles that were not assigned
  // (injected_rows, simple_basis.h): the simple basis' rows when the generator combines them,
  // the combination's own row when least_degree_combination realizes it.
  const auto unassigned = [](Status s, Index injected_rows, const std::string& m, const char* step) {
    return s == Status::solved_inaccurate && injected_rows > 0 ? std::string(step) + ": " + m : std::string();
  };
  std::string best_unassigned;
  for (int attempt = 0; attempt < draws; ++attempt) {
    Matrix h(rdim, static_cast<Index>(useful.size()));
    if (given_h) {
      h = opt.hdesign;
    } else if (opt.rdim <= 0) {
      h = Matrix::Identity(rdim, rdim);
    } else {
      for (Index a = 0; a < h.rows(); ++a)
        for (Index b = 0; b < h.cols(); ++b) h(a, b) = nd(rng);
    }
    ResidualGenerator cand;
    bool cand_rf_final = false;  // cand.Rf is already internal_form's
    std::string cand_unassigned;
    StateSpace Q;
    {
      StageTimer t(st, "combination");
      if (least_level_only && h.rows() == 1) {
        LeastCombination lc = least_degree_combination(sb, least_weights(sb, useful, h), opt.poles, opt.tol);
        if (usable(lc.status)) {
          Q = std::move(lc.row);
          cand_unassigned = unassigned(lc.status, lc.injected_rows, lc.message, "least-order combination");
        }
      }
      if (Q.num_outputs() == 0) {
        Q = minimal_realization(combine(sb, useful, h), so).system;
        cand_unassigned = unassigned(sb.status, sb.injected_rows, sb.message, "simple basis");
      }
    }
    Q.set_inputs(ln.basis.inputs());
    Q.set_outputs(numbered_signals("r", rdim, "r"));
    cand.Q = Q;
    {
      StageTimer t(st, "internal_form");
      if (!fall.empty()) cand.Rf = fault_internal_form(xf, Gf, Q, so, gf_stable, &cand_rf_final);  // Rw: the chosen one's (below)
    }
    FaultStructure fs;
    {
      StageTimer t(st, "fault_tests");
      // Weak detection scores the draws by the weak test; the chosen one's strong structure below.
      fs = opt.strong ? fault_structure(cand.Rf, Q, fgf, opt.structure) : weak_structure(cand.Rf, Q, fgf, opt.structure);
    }
    double score = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < detpos.size(); ++j) {
      const std::size_t k = static_cast<std::size_t>(detpos[j]);
      const bool hit = opt.strong ? fs.strong[k] : fs.weak[k];
      const double gain = opt.strong ? fs.strong_gain[k] : fs.gain[k];
      score = std::min(score, hit ? gain : -1.0);
      if (!hit) {
        missed[j] = true;
        missed_gain[j] = std::max(missed_gain[j], gain);
      }
    }
    cand.signature = fs.weak;
    cand.strong_signature = fs.strong;
    if (score > best_score) {
      best_score = score;
      rg = std::move(cand);
      rf_final = cand_rf_final;
      best_h = h;
      best_unassigned = cand_unassigned;
    }
  }
  if (best_score < 0) {
    res.status = Status::failed;
    // Each fault is detected by some row, but in every combination tried one of them fell
    // below the relative test: name them with their best relative gain (a tolerance matter).
    res.message = std::string("no combination of the basis rows detected every fault ") +
                  (opt.strong ? "strongly" : "") + "; below the relative " +
                  (opt.strong ? "FDGainTol" : "FDtol") + " in some combination:";
    for (std::size_t k = 0; k < detect.size(); ++k)
      if (missed[k]) {
        char b[96];
        std::snprintf(b, sizeof b, " %s (best relative gain %.3g)", detect[k].c_str(), missed_gain[k]);
        res.message += b;
      }
    return res;
  }
  std::optional<StageTimer> timer;
  // The chosen generator's internal form as every generator's (internal_form: series and
  // minimal realization), so that its gains and scaling are those of that realization; the
  // certified form on Q's states served the decisions above.
  timer.emplace(st, "internal_form");
  if (!rf_final) {
    internal_form(fp, rg, opt.tol);
  } else if (const std::vector<Index> w = P.input_indices("w"); !w.empty()) {
    rg.Rw = minimal_realization(series(plant_to_reads(fp, w), rg.Q), so).system;  // Rf: the draw's, the same
  }
  std::vector<double> hn;  // ||R_fj||_inf of that internal form
  if (!opt.strong) {
    timer.emplace(st, "fault_tests");
    FaultStructure fs = fault_structure(rg.Rf, rg.Q, fgf, opt.structure);
    rg.signature = fs.weak;
    rg.strong_signature = fs.strong;
    hn = std::move(fs.peak);  // column_norms(rg.Rf), taken once (they cost two O(n^3) H-inf norms per fault)
  }
  // Scaling: the smallest gain over `detect` becomes 1 (DC gain when strong, else H-inf).
  timer.emplace(st, "normalisation");
  if (opt.strong) hn = column_norms(rg.Rf);
  std::vector<double> dc(hn.size(), 0.0);
  if (const auto g0 = dc_gain(rg.Rf))
    for (Index j = 0; j < g0->cols(); ++j) dc[static_cast<std::size_t>(j)] = g0->col(j).norm();
  if (opt.scaling == ResidualScaling::min_gain_one) {
    double gmin = std::numeric_limits<double>::infinity();
    for (Index fpos : detpos) gmin = std::min(gmin, opt.strong ? dc[static_cast<std::size_t>(fpos)] : hn[static_cast<std::size_t>(fpos)]);
    if (std::isfinite(gmin) && gmin > 0) {
      const double s = 1.0 / gmin;
      rg.Q = rg.Q.with_matrices(rg.Q.A(), rg.Q.E(), rg.Q.B(), s * rg.Q.C(), s * rg.Q.D());
      rg.Rf = rg.Rf.with_matrices(rg.Rf.A(), rg.Rf.E(), rg.Rf.B(), s * rg.Rf.C(), s * rg.Rf.D());
      if (rg.Rw.num_outputs() > 0) rg.Rw = rg.Rw.with_matrices(rg.Rw.A(), rg.Rw.E(), rg.Rw.B(), s * rg.Rw.C(), s * rg.Rw.D());
      for (auto& x : hn) x *= s;
      for (auto& x : dc) x *= s;
    }
  }
  rg.fault_gain = hn;
  rg.fault_dc_gain = dc;
  timer.emplace(st, "certificates");
  rg.decoupling_residual = decoupling_residual(rg.Q, G1);
  res.generator = std::move(rg);
  // The H of the chosen combination over every basis row (columns by ascending degree, zero for
  // the rows left out): what --hdesign takes to design the same generator again.
  res.hdesign = Matrix::Zero(best_h.rows(), q);
  for (std::size_t k = 0; k < useful.size(); ++k) {
    const auto pos = std::find(rows_by_degree.begin(), rows_by_degree.end(), useful[k]) - rows_by_degree.begin();
    res.hdesign.col(static_cast<Index>(pos)) = best_h.col(static_cast<Index>(k));
  }
  res.basis_method = sb.method;
  res.status = Status::solved;  // then marked down by the certificates below
  if (!(res.generator.decoupling_residual <= kDecouplingBound)) {
    res.status = Status::solved_inaccurate;
    res.message = "decoupling residual " + std::to_string(res.generator.decoupling_residual) + " above " +
                  std::to_string(kDecouplingBound);
  }
  if (usable(res.status) && !is_stable(res.generator.Q)) {
    res.status = Status::failed;
    res.message = "the generator is not stable (check the requested poles)";
  }
  // The nested poles make the combination reduce to the least order in exact arithmetic; the
  // chain transformation of the simple basis is not orthogonal, and for long chains (basis
  // degrees beyond ~10, bench/nullspace/README.md) its rounding keeps states that should cancel.
  // Such a generator still decouples (its certificate is reported) but is not of least order.
  if (usable(res.status) && opt.rdim == 1 && !given_h && res.generator.Q.order() > nu) {
    res.status = Status::solved_inaccurate;
    res.message = "order " + std::to_string(res.generator.Q.order()) + " exceeds the least order " +
                  std::to_string(nu) + " (ill-conditioned simple basis, condition " +
                  std::to_string(sb.condition) + ")";
  }
  if (usable(res.status) && !best_unassigned.empty()) {
    res.status = Status::solved_inaccurate;
    res.message += (res.message.empty() ? "" : "; ") + best_unassigned;
  }
  return res;
}

}  // namespace

}  // namespace fdi
