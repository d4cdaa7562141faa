#include "fdi/arr/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/arr/export_arr.h"
#include "fdi/core/status.h"
#include "fdi/core/tolerance.h"
#include "fdi/runtime/design.h"

namespace fdi::arr {

Vector ArrTrace::max_min_detectable() const {
  Vector m = Vector::Zero(min_detectable.cols());
  for (Index k = skip_samples; k < min_detectable.rows(); ++k)
    m = m.cwiseMax(min_detectable.row(k).transpose());
  return m;
}

namespace {
// The samples without alarms at the start, at most 1e9 (docs/limits.md): converted in double and
// compared before the cast (1e300 s, or ts = 1e-300, reached an out-of-range float-to-int cast).
constexpr double kMaxSkipSamples = 1e9;
Index samples_to_skip(double skip_s, double ts) {
  const double k = std::ceil(skip_s / ts - 1e-9);
  if (!(k <= kMaxSkipSamples)) throw std::invalid_argument("EvaluationOptions::skip: more than 1e9 samples of ts");
  return static_cast<Index>(std::max(k, 0.0));
}
}  // namespace

ArrEvaluator::ArrEvaluator(const RelationSet& set, double ts, const EvaluationOptions& options) : set_(&set), ts_(ts) {
  if (!(ts > 0)) throw std::invalid_argument("ArrEvaluator: ts must be > 0");
  if (!(options.bandwidth > 0)) throw std::invalid_argument("EvaluationOptions::bandwidth must be > 0");
  K_ = set.max_order();
  nk_ = static_cast<Index>(set.known().size());
  const int n = static_cast<int>(K_) + 1;
  discrete_ = set.model().domain() == Domain::discrete;
  if (!(options.rounding >= 0)) throw std::invalid_argument("EvaluationOptions::rounding must be >= 0");
  rounding_ = options.rounding;
  if (discrete_) {
    // Shifts: the window z[k-K..k], ||q^-j||_1 = 1.
    if (!tol::same_sample_time(ts, set.model().ts()))  // the same grid, to rounding
      throw std::invalid_argument("ArrEvaluator: ts differs from the sample time of the discrete model");
    l1_ = Vector::Ones(K_ + 1);
    skip_ = options.skip >= 0 ? samples_to_skip(options.skip, ts) : K_;
  } else {
    svf_.assign(1, estimation::StateVariableFilter(n, options.bandwidth, ts));
    const double skip_s = options.skip >= 0 ? options.skip : 5.0 * n / options.bandwidth;
    // The impulse response below is summed over 8 settling times 5 n / w: at most 8e9 steps.
    if (!(5.0 * n / (options.bandwidth * ts) <= kMaxSkipSamples))
      throw std::invalid_argument("EvaluationOptions::bandwidth: the filter settles over more than 1e9 samples of ts");
    skip_ = samples_to_skip(skip_s, ts);
    // ||F s^o||_1 of the discrete filter: the impulse response summed until it has died out
    // (40 n / w seconds: the envelope t^n exp(-w t) is below 1e-12 of its peak there).
    estimation::StateVariableFilter f(n, options.bandwidth, ts);
    f.reset(0.0);
    Vector out(n + 1);
    l1_ = Vector::Zero(K_ + 1);
    const long len = std::max<long>(1000, static_cast<long>(40.0 * n / (options.bandwidth * ts)));
    for (long k = 0; k < len; ++k) {
      f.step(k == 0 ? 1.0 : 0.0, out.data());
      for (Index o = 0; o <= K_; ++o) l1_(o) += std::abs(out(o));
    }
  }

  // Coefficients at the vertices.
  const auto& ps = set.model().parameters();
  const Index np = static_cast<Index>(ps.num_uncertain());
  nv_ = Index(1) << np;
  const Index nr = static_cast<Index>(set.relations().size());
  const Index nf = static_cast<Index>(set.faults().size());
  Matrix ck, cf;
  set.coefficients(ps.nominal(), nominal_, cf);
  const Matrix nominal_faults = cf;
  delta_.assign(static_cast<std::size_t>(nr), Matrix(nv_, set.terms()));
  Matrix cmax = Matrix::Zero(nr, set.terms());
  Matrix gmin = Matrix::Constant(nr, nf, std::numeric_limits<double>::infinity());
  Matrix gsign = nominal_faults.leftCols(nf);
  for (Index o = 1; discrete_ && o <= K_; ++o) gsign += nominal_faults.middleCols(o * nf, nf);
  gain_min_ = Matrix::Zero(nr, nf);
  Matrix sign_change = Matrix::Zero(nr, nf);
  // A relation that degenerates at a vertex (its nullity or its pivot changes there) has no vertex
  // bound; it takes the interval rule below, which says whether the box still allows one.
  std::vector<char> at_vertex_degenerate(static_cast<std::size_t>(nr), 0), degenerate;
  for (Index v = 0; v < nv_; ++v) {
    Vector p(np);
    for (Index k = 0; k < np; ++k) p(k) = (v >> k) & 1 ? ps.upper()(k) : ps.lower()(k);
    set.coefficients(p, ck, cf, &degenerate);
    for (Index j = 0; j < nr; ++j) at_vertex_degenerate[static_cast<std::size_t>(j)] |= degenerate[static_cast<std::size_t>(j)];
    for (Index j = 0; j < nr; ++j) delta_[static_cast<std::size_t>(j)].row(v) = nominal_.row(j) - ck.row(j);
    cmax = cmax.cwiseMax(ck.cwiseAbs());
    for (Index j = 0; j < nr; ++j)
      for (Index f = 0; f < nf; ++f) {
        // Static gain of a constant fault: the order-0 coefficient (continuous: derivatives of a
        // constant vanish), the sum over the shifts (discrete).
        double g = cf(j, f);
        for (Index o = 1; discrete_ && o <= K_; ++o) g += cf(j, o * nf + f);
        gmin(j, f) = std::min(gmin(j, f), std::abs(g));
        if (g * gsign(j, f) <= 0) sign_change(j, f) = 1;
      }
  }
  for (Index j = 0; j < nr; ++j)
    for (Index f = 0; f < nf; ++f) gain_min_(j, f) = sign_change(j, f) > 0 ? 0.0 : gmin(j, f);

  // Relations that are not multi-affine: the interval rule replaces the vertex values.
  kind_.assign(static_cast<std::size_t>(nr), BoundKind::vertex);
  lower_.assign(static_cast<std::size_t>(nr), Matrix(0, set.terms()));
  upper_ = lower_;
  enclosure_.assign(static_cast<std::size_t>(nr), RelationEnclosure{});
  for (Index j = 0; j < nr; ++j) {
    const std::size_t js = static_cast<std::size_t>(j);
    if (set.relations()[js].certified && !at_vertex_degenerate[js]) continue;
    enclosure_[js] = enclose_relation(set, j, options.interval);
    const RelationEnclosure& enc = enclosure_[js];
    delta_[js].resize(0, set.terms());
    cmax.row(j).setZero();
    gain_min_.row(j).setZero();
    // rank_sampled: a dropped unknown column that is not structurally zero is annihilated only
    // where the sampled rank test looked (interval_bound.h); that is not a proof (a coefficient
    // such as max(0, a - a1) can leave the rank at the sampled points and change it elsewhere),
    // so such a relation gets no bound.
    if (enc.available && enc.rank_sampled) {
      enclosure_[js].available = false;
      enclosure_[js].message = "the bound would rest on a sampled rank check (an unknown column outside the square "
                               "system is not structurally zero): not proven";
    }
    if (!enc.available) {
      kind_[js] = BoundKind::unavailable;
      continue;
    }
    kind_[js] = BoundKind::interval;
    const Index nb = static_cast<Index>(enc.boxes.size());
    lower_[js].resize(nb, set.terms());
    upper_[js].resize(nb, set.terms());
    Matrix glo = Matrix::Constant(1, nf, std::numeric_limits<double>::infinity());
    std::vector<bool> zero_gain(static_cast<std::size_t>(nf), false);
    for (Index b = 0; b < nb; ++b) {
      const SubBoxEnclosure& e = enc.boxes[static_cast<std::size_t>(b)];
      for (Index m = 0; m < set.terms(); ++m) {
        const Interval& c = e.known[static_cast<std::size_t>(m)];
        const Interval d = Interval(nominal_(j, m)) - c;  // c(p0) - [c], outward rounded
        lower_[js](b, m) = d.lo;
        upper_[js](b, m) = d.hi;
        cmax(j, m) = std::max(cmax(j, m), c.mag());
      }
      for (Index f = 0; f < nf; ++f) {
        Interval g = e.faults[static_cast<std::size_t>(f)];
        for (Index o = 1; discrete_ && o <= K_; ++o) g += e.faults[static_cast<std::size_t>(o * nf + f)];
        // Sure only if no sub-box holds 0 and every one has the nominal sign.
        if (g.contains(0.0) || (g.lo > 0) != (gsign(j, f) > 0)) zero_gain[static_cast<std::size_t>(f)] = true;
        glo(0, f) = std::min(glo(0, f), g.mig());
      }
    }
    for (Index f = 0; f < nf; ++f) gain_min_(j, f) = zero_gain[static_cast<std::size_t>(f)] ? 0.0 : glo(0, f);
  }
  a_meas_ = Vector::Zero(nr);
  for (Index j = 0; j < nr; ++j)
    for (Index o = 0; o <= K_; ++o)
      for (Index s = 0; s < nk_; ++s) a_meas_(j) += set.known_bound()(s) * cmax(j, o * nk_ + s) * l1_(o);
  terms_ = Vector::Zero(set.terms());
}

runtime::ArrUnit& ArrEvaluator::unit() {
  if (!unit_) {
    // The section with one signature row per additive fault (signatures are not stepped here:
    // the decision of an ArrTrace is diagnosis_events', signature_matrix.h).
    SignatureMatrix rows;
    for (const auto& r : set_->relations()) rows.residuals.push_back(r.name);
    for (const auto& f : set_->faults()) {
      SignatureRow row;
      row.name = f;
      row.signature.assign(set_->relations().size(), false);
      rows.rows.push_back(std::move(row));
    }
    try {
      section_ = std::make_shared<const runtime::ArrDesign>(runtime_arr_design(*this, rows, ts_));
    } catch (const runtime::DesignError& e) {
      throw NumericalError(std::string("ArrEvaluator: the relations have no runtime section: ") + e.what());
    }
    unit_ = std::make_unique<runtime::HostedArrUnit>(section_);
  }
  return **unit_;
}

const runtime::ArrOutput& ArrEvaluator::unit_output() { return unit().output(); }

void ArrEvaluator::reset() {
  unit().reset();
  terms_.setZero();
}

void ArrEvaluator::step(const double* known, double* r, double* a) {
  runtime::ArrUnit& u = unit();
  const runtime::ArrOutput& o = u.step(0.0, known);
  std::copy(o.r, o.r + o.relations, r);
  std::copy(o.a, o.a + o.relations, a);
  std::copy(o.terms_value, o.terms_value + o.terms, terms_.data());
}

const char* to_string(BoundKind k) {
  switch (k) {
    case BoundKind::vertex: return "vertex";
    case BoundKind::interval: return "interval";
    default: return "unavailable";
  }
}

ArrTrace ArrEvaluator::evaluate(const Matrix& z) {
  if (z.cols() != nk_) throw std::invalid_argument("ArrEvaluator::evaluate: z must have known().size() columns");
  reset();
  const Index N = z.rows(), nr = relations(), nf = gain_min_.cols();
  ArrTrace t;
  t.r.resize(N, nr);
  t.a.resize(N, nr);
  t.alarm = BoolMatrix::Constant(N, nr, false);
  t.min_detectable.resize(N, nf);
  t.skip_samples = std::min(skip_, N);
  Vector row(nk_), r(nr), a(nr);
  for (Index k = 0; k < N; ++k) {
    row = z.row(k).transpose();
    step(row.data(), r.data(), a.data());
    const runtime::ArrOutput& o = (**unit_).output();
    t.r.row(k) = r.transpose();
    t.a.row(k) = a.transpose();
    for (Index j = 0; j < nr; ++j) t.alarm(k, j) = o.alarm[j] != 0;
    for (Index f = 0; f < nf; ++f) t.min_detectable(k, f) = o.min_detectable[f];
  }
  return t;
}

}  // namespace fdi::arr
