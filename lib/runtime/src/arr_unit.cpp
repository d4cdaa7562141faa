#include "fdi/runtime/arr_unit.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "fdi/runtime/name_rule.h"

#include "arr_unit_state.h"
#include "hosted_unit.h"
#include "section_io.h"
#include "svf_step.h"

namespace fdi::runtime {

using detail::key_at;

// ---------------------------------------------------------------------------------------------
// Validation.

void validate(const ArrDesign& d, const std::string& file) {
  const std::string k = "arr";
  auto fail = [&](const std::string& key, const std::string& p) { throw DesignError(file, key, p); };
  if (d.domain != "continuous" && d.domain != "discrete")
    fail(k + ".domain", "expected \"continuous\" or \"discrete\", found \"" + d.domain + "\"");
  if (!(d.sample_time > 0) || !std::isfinite(d.sample_time)) fail(k + ".sample_time", "must be > 0");
  if (d.order < 1 || d.order > 10) fail(k + ".order", "must be in 1 .. 10");
  if (d.signals.empty()) fail(k + ".signals", "no signal");
  auto unique = [&](const std::vector<std::string>& v, const std::string& key) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (const std::string p = name_problem(v[i]); !p.empty()) fail(key_at(key, i), p);
      for (std::size_t j = 0; j < i; ++j)
        if (v[i] == v[j]) fail(key_at(key, i), "\"" + v[i] + "\" is listed twice");
    }
  };
  unique(d.signals, k + ".signals");
  unique(d.layout, "signals");
  for (std::size_t s = 0; s < d.signals.size(); ++s)
    if (std::find(d.layout.begin(), d.layout.end(), d.signals[s]) == d.layout.end())
      fail(key_at(k + ".signals", s), "signal \"" + d.signals[s] + "\" is not in the sample layout (signals.outputs, signals.controls)");
  unique(d.faults, k + ".faults");
  if (d.parametric.size() != d.faults.size())
    fail(k + ".parametric", std::to_string(d.parametric.size()) + " flags for " + std::to_string(d.faults.size()) + " faults");
  for (std::size_t i = 0; i < d.parametric.size(); ++i)
    if (d.parametric[i] > 1) fail(key_at(k + ".parametric", i), "a flag is 0 or 1");
  if (d.vertices < 1 || d.vertices > (std::size_t{1} << 20)) fail(k + ".vertices", "must be in 1 .. 2^20");
  if (d.skip_samples < 0) fail(k + ".skip_samples", "must be >= 0");
  if (!(d.rounding >= 0) || !std::isfinite(d.rounding)) fail(k + ".rounding", "must be >= 0");
  if (d.domain == "continuous") {
    detail::validate_svf(d.svf, k + ".svf", file);
    if (d.svf.order != d.order + 1) fail(k + ".svf.order", "must be arr.order + 1 (" + std::to_string(d.order + 1) + ")");
  } else if (d.svf.order != 0) {
    fail(k + ".svf", "a discrete-time section has no filter (null)");
  }
  if (d.relations.empty()) fail(k + ".relations", "no relation");
  const std::size_t T = d.terms();
  for (std::size_t j = 0; j < d.relations.size(); ++j) {
    const ArrRelationDesc& r = d.relations[j];
    // the key is built only for a message: validation of a valid design allocates nothing
    auto rk = [&] { return key_at(k + ".relations", j); };
    if (r.name.empty()) fail(rk() + ".name", "empty");
    for (std::size_t i = 0; i < j; ++i)
      if (d.relations[i].name == r.name) fail(rk() + ".name", "relation " + r.name + " is defined twice");
    if (r.nominal.size() != T)
      fail(rk() + ".nominal", std::to_string(r.nominal.size()) + " entries, expected " + std::to_string(T) + " (terms)");
    for (std::size_t m = 0; m < T; ++m)
      if (!std::isfinite(r.nominal[m])) fail(key_at(rk() + ".nominal", m), "not finite");
    const bool vertex = r.bound == kArrBoundVertex, interval = r.bound == kArrBoundInterval;
    if (!vertex && !interval && r.bound != kArrBoundUnavailable)
      fail(rk() + ".bound", "expected \"vertex\", \"interval\" or \"unavailable\", found \"" + r.bound + "\"");
    if (vertex && r.delta.size() != d.vertices * T)
      fail(rk() + ".delta", "expected " + std::to_string(d.vertices) + " rows (vertices) of " + std::to_string(T) + " (terms)");
    if (!vertex && !r.delta.empty()) fail(rk() + ".delta", "only a \"vertex\" bound has vertex rows");
    for (std::size_t m = 0; m < r.delta.size(); ++m)
      if (!std::isfinite(r.delta[m])) fail(key_at(key_at(rk() + ".delta", m / T), m % T), "not finite");
    if (interval && (r.boxes < 1 || r.boxes > (std::size_t{1} << 20))) fail(rk() + ".delta_lower", "an \"interval\" bound needs 1 .. 2^20 rows (sub-boxes)");
    if (!interval && (r.boxes != 0 || !r.delta_lower.empty() || !r.delta_upper.empty()))
      fail(rk() + ".delta_lower", "only an \"interval\" bound has sub-box rows");
    for (const char* side : {"delta_lower", "delta_upper"}) {
      const std::vector<double>& v = side[6] == 'l' ? r.delta_lower : r.delta_upper;
      if (v.size() != r.boxes * T)
        fail(rk() + "." + side, "expected " + std::to_string(r.boxes) + " rows (sub-boxes) of " + std::to_string(T) + " (terms)");
      for (std::size_t m = 0; m < v.size(); ++m)
        if (!std::isfinite(v[m])) fail(key_at(key_at(rk() + "." + side, m / T), m % T), "not finite");
    }
    for (std::size_t m = 0; m < r.delta_lower.size(); ++m)
      if (!(r.delta_lower[m] <= r.delta_upper[m]))
        fail(key_at(key_at(rk() + ".delta_lower", m / T), m % T), "above delta_upper (lower <= upper)");
    if (!(r.measurement_bound >= 0) || !std::isfinite(r.measurement_bound)) fail(rk() + ".measurement_bound", "must be >= 0");
    if (r.signature.size() != d.faults.size())
      fail(rk() + ".signature", std::to_string(r.signature.size()) + " bits for " + std::to_string(d.faults.size()) + " faults");
    for (std::size_t i = 0; i < r.signature.size(); ++i)
      if (r.signature[i] > 1) fail(key_at(rk() + ".signature", i), "a signature bit is 0 or 1");
    if (r.fault_gain.size() != d.faults.size())
      fail(rk() + ".fault_gain", std::to_string(r.fault_gain.size()) + " gains for " + std::to_string(d.faults.size()) + " faults");
    for (std::size_t i = 0; i < r.fault_gain.size(); ++i)
      if (!(r.fault_gain[i] >= 0) || !std::isfinite(r.fault_gain[i])) fail(key_at(rk() + ".fault_gain", i), "must be >= 0");
  }
}

// ---------------------------------------------------------------------------------------------
// Reading and writing the section.

namespace {

using detail::Json;

std::vector<std::uint8_t> flags(const detail::SectionReader& rd, const Json& v, const std::string& key) {
  std::vector<std::uint8_t> out;
  const auto x = rd.numbers(v, key);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] != 0 && x[i] != 1) rd.fail(key_at(key, i), "expected 0 or 1");
    out.push_back(static_cast<std::uint8_t>(x[i]));
  }
  return out;
}

std::string strs(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + detail::quote(v[i]);
  return s + "]";
}

std::string bits(const std::vector<std::uint8_t>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

}  // namespace

ArrDesign parse_arr(std::string_view text, const std::string& file) {
  return detail::read_arr_root(detail::parse_json(text, file), file);
}

ArrDesign detail::read_arr_root(const Json& root, const std::string& file) {
  detail::SectionReader rd{file};
  if (!root.is(Json::Type::object)) rd.fail("(document)", "a design file is a JSON object");
  const Json* fmt = root.find("format");
  if (!fmt || !fmt->is(Json::Type::string) || fmt->text != "fdi-design/1") rd.fail("format", "expected \"fdi-design/1\"");
  const std::string k = "arr";
  const Json& e = rd.obj(rd.req(root, "", "arr"), k);
  ArrDesign d;
  if (const Json* n = e.find("name")) d.name = rd.str(*n, k + ".name");
  if (const Json* n = e.find("domain")) d.domain = rd.str(*n, k + ".domain");
  d.sample_time = rd.num(rd.req(e, k, "sample_time"), k + ".sample_time");
  d.order = static_cast<int>(rd.integer(rd.req(e, k, "order"), k + ".order"));
  d.signals = rd.strings(rd.req(e, k, "signals"), k + ".signals");
  d.layout = detail::read_layout(rd, root);
  if (!root.find("signals")) d.layout = d.signals;
  d.faults = rd.strings(rd.req(e, k, "faults"), k + ".faults");
  if (const Json* p = e.find("parametric")) d.parametric = flags(rd, *p, k + ".parametric");
  else d.parametric.assign(d.faults.size(), 0);
  const long nv = rd.integer(rd.req(e, k, "vertices"), k + ".vertices");
  if (nv < 1) rd.fail(k + ".vertices", "must be >= 1");
  d.vertices = static_cast<std::size_t>(nv);
  d.skip_samples = rd.integer(rd.req(e, k, "skip_samples"), k + ".skip_samples");
  d.rounding = rd.num(e, k, "rounding", 0.0);
  if (const Json* sv = e.find("svf"); sv && !sv->is(Json::Type::null)) d.svf = detail::read_svf(rd, *sv, k + ".svf");
  const Json& rel = rd.arr(rd.req(e, k, "relations"), k + ".relations");
  for (std::size_t j = 0; j < rel.items.size(); ++j) {
    const std::string rk = key_at(k + ".relations", j);
    const Json& ro = rd.obj(rel.items[j], rk);
    ArrRelationDesc r;
    r.name = rd.str(rd.req(ro, rk, "name"), rk + ".name");
    if (const Json* t = ro.find("text")) r.text = rd.str(*t, rk + ".text");
    if (const Json* c = ro.find("certified")) {
      if (!c->is(Json::Type::boolean)) rd.fail(rk + ".certified", "expected true or false");
      r.certified = c->boolean;
    }
    r.nominal = rd.numbers(rd.req(ro, rk, "nominal"), rk + ".nominal");
    if (const Json* b = ro.find("bound")) r.bound = rd.str(*b, rk + ".bound");
    // Rows of T numbers each, appended to out; returns the number of rows.
    auto rows = [&](const Json& node, const std::string& key, std::vector<double>& out) {
      const Json& a = rd.arr(node, key);
      for (std::size_t v = 0; v < a.items.size(); ++v) {
        const auto row = rd.numbers(a.items[v], key_at(key, v));
        if (row.size() != r.nominal.size())
          rd.fail(key_at(key, v), std::to_string(row.size()) + " entries, expected " + std::to_string(r.nominal.size()) + " (terms)");
        out.insert(out.end(), row.begin(), row.end());
      }
      return a.items.size();
    };
    if (r.bound == kArrBoundVertex) rows(rd.req(ro, rk, "delta"), rk + ".delta", r.delta);
    else if (const Json* dv = ro.find("delta")) rows(*dv, rk + ".delta", r.delta);
    if (r.bound == kArrBoundInterval) {
      r.boxes = rows(rd.req(ro, rk, "delta_lower"), rk + ".delta_lower", r.delta_lower);
      if (rows(rd.req(ro, rk, "delta_upper"), rk + ".delta_upper", r.delta_upper) != r.boxes)
        rd.fail(rk + ".delta_upper", "expected " + std::to_string(r.boxes) + " rows, as delta_lower");
    } else {
      for (const char* side : {"delta_lower", "delta_upper"})
        if (const Json* x = ro.find(side)) r.boxes += rows(*x, rk + "." + side, side[6] == 'l' ? r.delta_lower : r.delta_upper);
    }
    r.measurement_bound = rd.num(rd.req(ro, rk, "measurement_bound"), rk + ".measurement_bound");
    r.signature = flags(rd, rd.req(ro, rk, "signature"), rk + ".signature");
    r.fault_gain = rd.numbers(rd.req(ro, rk, "fault_gain"), rk + ".fault_gain");
    d.relations.push_back(std::move(r));
  }
  validate(d, file);
  return d;
}

ArrDesign load_arr(const std::string& path) { return parse_arr(detail::read_file(path), path); }

std::string arr_to_json(const ArrDesign& d) {
  using detail::number;
  using detail::quote;
  const std::size_t T = d.terms();
  std::string o = "{";
  o += "\n    \"name\": " + quote(d.name);
  o += ",\n    \"domain\": " + quote(d.domain);
  o += ",\n    \"sample_time\": " + number(d.sample_time);
  o += ",\n    \"order\": " + std::to_string(d.order);
  o += ",\n    \"signals\": " + strs(d.signals);
  o += ",\n    \"faults\": " + strs(d.faults);
  o += ",\n    \"parametric\": " + bits(d.parametric);
  o += ",\n    \"vertices\": " + std::to_string(d.vertices);
  o += ",\n    \"skip_samples\": " + std::to_string(d.skip_samples);
  o += ",\n    \"rounding\": " + number(d.rounding);
  o += ",\n    \"svf\": " + (d.svf.order > 0 ? detail::svf_to_json(d.svf) : std::string("null"));
  o += ",\n    \"relations\": [";
  for (std::size_t j = 0; j < d.relations.size(); ++j) {
    const ArrRelationDesc& r = d.relations[j];
    o += j ? ",\n      {" : "\n      {";
    o += "\"name\": " + quote(r.name) + ", \"text\": " + quote(r.text) + ", \"certified\": " + (r.certified ? "true" : "false");
    o += ",\n       \"nominal\": " + detail::numbers_json(r.nominal);
    o += ",\n       \"measurement_bound\": " + number(r.measurement_bound);
    o += ", \"signature\": " + bits(r.signature) + ", \"fault_gain\": " + detail::numbers_json(r.fault_gain);
    o += ",\n       \"bound\": " + quote(r.bound);
    auto rows = [&](const char* key, const std::vector<double>& v, std::size_t n) {
      o += std::string(",\n       \"") + key + "\": [";
      for (std::size_t i = 0; i < n && v.size() == n * T; ++i) o += (i ? ",\n         " : "") + detail::numbers_json(v.data() + i * T, T);
      o += "]";
    };
    if (r.bound == kArrBoundInterval) {
      rows("delta_lower", r.delta_lower, r.boxes);
      rows("delta_upper", r.delta_upper, r.boxes);
    } else {
      rows("delta", r.delta, r.bound == kArrBoundVertex ? d.vertices : 0);
    }
    o += "}";
  }
  o += "\n    ]\n  }";
  return o;
}

// ---------------------------------------------------------------------------------------------
// Workspace layout: one pass that only counts (base == nullptr), one that places.

namespace {

using detail::ArrUnitState;

// The ArrUnit at the start, its state right after it, then the state's arrays.
struct ArrLayout : detail::WorkspaceLayout {
  ArrUnitState* run(const ArrDesign& d) {
    take<ArrUnit>(1);  // placed by ArrUnit::create once the state is complete
    ArrUnitState* u = take<ArrUnitState>(1);
    if (u) u = new (u) ArrUnitState();
    const std::size_t S = d.signals.size(), L = d.layout.size(), T = d.terms(), R = d.relations.size(),
                      F = d.faults.size(), V = d.vertices, K = static_cast<std::size_t>(d.order);
    const bool discrete = d.domain == "discrete";
    const std::size_t n = discrete ? 0 : static_cast<std::size_t>(d.svf.order);
    std::size_t* col = take<std::size_t>(S);
    ArrUnitState::Relation* rel = take<ArrUnitState::Relation>(R);
    double* held = take<double>(L);
    double* x = take<double>(S * n);
    double* tmp = take<double>(n);
    double* up = take<double>(S);
    double* win = take<double>(discrete ? (K + 1) * S : 0);
    double* terms = take<double>(T);
    double* r = take<double>(R);
    double* a = take<double>(R);
    std::uint8_t* alarm = take<std::uint8_t>(R);
    std::uint8_t* cur = take<std::uint8_t>(R);
    double* mdf = take<double>(F);
    std::uint8_t* cand = take<std::uint8_t>(F);
    if (u) {
      u->d_ = &d;
      u->S_ = S;
      u->L_ = L;
      u->T_ = T;
      u->R_ = R;
      u->F_ = F;
      u->n_ = n;
      u->K_ = K;
      u->discrete_ = discrete;
      for (std::size_t s = 0; s < S; ++s)
        col[s] = static_cast<std::size_t>(std::find(d.layout.begin(), d.layout.end(), d.signals[s]) - d.layout.begin());
      u->col_ = col;
      u->rel_ = rel;
      u->held_ = held;
      u->x_ = x;
      u->tmp_ = tmp;
      u->u_prev_ = up;
      u->window_ = win;
      u->terms_ = terms;
      u->r_ = r;
      u->a_ = a;
      u->alarm_ = alarm;
      u->current_ = cur;
      u->mdf_ = mdf;
      u->cand_ = cand;
    }
    for (std::size_t j = 0; j < R; ++j) {
      const ArrRelationDesc& rd = d.relations[j];
      const bool vertex = rd.bound == kArrBoundVertex;
      const std::size_t nvx = vertex ? V : 0, B = rd.boxes;
      auto used = [&](std::size_t m) {
        bool any = rd.nominal[m] != 0.0;
        for (std::size_t v = 0; v < nvx && !any; ++v) any = rd.delta[v * T + m] != 0.0;
        for (std::size_t b = 0; b < B && !any; ++b) any = rd.delta_lower[b * T + m] != 0.0 || rd.delta_upper[b * T + m] != 0.0;
        return any;
      };
      std::size_t nt = 0;
      for (std::size_t m = 0; m < T; ++m) nt += used(m);
      // Distinct vertex rows only: a parameter that does not enter the relation repeats every row
      // (identical rows give identical products, so the maximum is the same). Row v is kept when
      // no earlier row equals it, found in place (create() allocates nothing).
      auto distinct = [&](std::size_t v) {
        const double* row = rd.delta.data() + v * T;
        for (std::size_t w = 0; w < v; ++w)
          if (std::equal(row, row + T, rd.delta.data() + w * T)) return false;
        return true;
      };
      std::size_t nv = 0;
      for (std::size_t v = 0; v < nvx; ++v) nv += distinct(v);
      std::size_t* term = take<std::size_t>(nt);
      double* c = take<double>(nt);
      double* ac = take<double>(nt);
      double* dl = take<double>(nv * nt);
      double* lo = take<double>(B * nt);
      double* hi = take<double>(B * nt);
      if (u) {
        ArrUnitState::Relation* q = new (&rel[j]) ArrUnitState::Relation();
        std::size_t i = 0;
        for (std::size_t m = 0; m < T; ++m) {
          if (!used(m)) continue;
          term[i] = m;
          c[i] = rd.nominal[m];
          ac[i] = std::abs(rd.nominal[m]);
          for (std::size_t v = 0, w = 0; v < nvx; ++v)
            if (distinct(v)) dl[w++ * nt + i] = rd.delta[v * T + m];
          for (std::size_t b = 0; b < B; ++b) {
            lo[b * nt + i] = rd.delta_lower[b * T + m];
            hi[b * nt + i] = rd.delta_upper[b * T + m];
          }
          ++i;
        }
        q->nt = nt;
        q->nv = nv;
        q->term = term;
        q->c = c;
        q->abs_c = ac;
        q->delta = dl;
        q->kind = vertex ? 0 : (rd.bound == kArrBoundInterval ? 1 : 2);
        q->nb = B;
        q->lower = lo;
        q->upper = hi;
        q->meas = rd.measurement_bound;
        q->gain = rd.fault_gain.data();
        q->signature = rd.signature.data();
      }
    }
    return u;
  }
};

}  // namespace

// create() places the state in the caller's memory and nothing ever destroys it (the host frees
// the memory): it must own nothing.
static_assert(std::is_trivially_destructible_v<ArrUnitState>, "ArrUnitState lives in caller memory, never destroyed");

std::size_t ArrUnit::workspace_size(const ArrDesign& d) noexcept { return detail::workspace_bytes<ArrLayout>(d); }

ArrUnit* ArrUnit::create(const ArrDesign& d, void* mem, std::size_t size) noexcept {
  ArrUnitState* const state = detail::place_unit<ArrLayout>(d, mem, size);
  return state ? new (detail::aligned_start(mem)) ArrUnit(state) : nullptr;
}

void ArrUnitState::reset() noexcept {
  std::fill(held_, held_ + L_, 0.0);
  std::fill(terms_, terms_ + T_, 0.0);
  std::fill(r_, r_ + R_, 0.0);
  std::fill(a_, a_ + R_, 0.0);
  std::fill(alarm_, alarm_ + R_, std::uint8_t{0});
  std::fill(current_, current_ + R_, std::uint8_t{0});
  std::fill(mdf_, mdf_ + F_, std::numeric_limits<double>::infinity());
  std::fill(cand_, cand_ + F_, std::uint8_t{0});
  k_ = 0;
  stale_until_ = 0;
  started_ = false;
  detected_ = false;
  out_ = ArrOutput{};
  out_.relations = R_;
  out_.rows = F_;
  out_.terms = T_;
  out_.r = r_;
  out_.a = a_;
  out_.alarm = alarm_;
  out_.terms_value = terms_;
  out_.min_detectable = mdf_;
  out_.candidate = cand_;
  out_.valid = 0;
}

[[gnu::always_inline]] inline const ArrOutput& ArrUnitState::step(double t, const double* sample) noexcept {
  const ArrDesign& d = *d_;
  bool missing = false;
  for (std::size_t i = 0; i < L_; ++i) {
    const double v = sample ? sample[i] : std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(v)) held_[i] = v;
    else missing = true;
  }
  // Terms: filtered signals and their derivatives, or the window of the last K+1 samples.
  if (discrete_) {
    for (std::size_t s = 0; s < S_; ++s) {
      const double z = held_[col_[s]];
      if (!started_)
        for (std::size_t o = 0; o <= K_; ++o) window_[o * S_ + s] = z;
      for (std::size_t o = 0; o < K_; ++o) window_[o * S_ + s] = window_[(o + 1) * S_ + s];
      window_[K_ * S_ + s] = z;
    }
    std::copy(window_, window_ + T_, terms_);
    started_ = true;
  } else {
    for (std::size_t s = 0; s < S_; ++s) {
      double* x = x_ + s * n_;
      bool started = started_;  // every filter starts at the first sample
      detail::svf_step(d.svf, x, tmp_, u_prev_[s], started, held_[col_[s]]);
      for (std::size_t o = 0; o <= K_; ++o) terms_[o * S_ + s] = x[o];
    }
    started_ = true;
  }
  // Residuals and bounds, in the operation order of the engine.
  for (std::size_t j = 0; j < R_; ++j) {
    const Relation& q = rel_[j];
    double r = 0.0, s = 0.0, m = 0.0;
    for (std::size_t i = 0; i < q.nt; ++i) {
      const double z = terms_[q.term[i]];
      r += q.c[i] * z;
      s += q.abs_c[i] * std::abs(z);
    }
    for (std::size_t v = 0; v < q.nv; ++v) {
      const double* dv = q.delta + v * q.nt;
      double p = 0.0;
      for (std::size_t i = 0; i < q.nt; ++i) p += dv[i] * terms_[q.term[i]];
      m = std::max(m, std::abs(p));
    }
    // Sub-box rows: the largest |d . z| over d in [lower_b, upper_b].
    for (std::size_t b = 0; b < q.nb; ++b) {
      const double* lo = q.lower + b * q.nt;
      const double* hi = q.upper + b * q.nt;
      double top = 0.0, bottom = 0.0;
      for (std::size_t i = 0; i < q.nt; ++i) {
        const double z = terms_[q.term[i]], pl = lo[i] * z, pu = hi[i] * z;
        top += std::max(pl, pu);
        bottom += std::min(pl, pu);
      }
      m = std::max(m, std::max(top, -bottom));
    }
    if (q.kind == 2) m = std::numeric_limits<double>::infinity();
    r_[j] = r;
    a_[j] = m + q.meas + d.rounding * s;
  }
  if (missing) stale_until_ = k_ + d.skip_samples;
  const bool valid = k_ >= d.skip_samples && !missing && k_ >= stale_until_;
  for (std::size_t j = 0; j < R_; ++j) alarm_[j] = valid && std::abs(r_[j]) > a_[j];
  for (std::size_t f = 0; f < F_; ++f) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < R_; ++j)
      if (rel_[j].gain[f] > 0) best = std::min(best, 2.0 * a_[j] / rel_[j].gain[f]);
    mdf_[f] = best;
  }
  out_.t = t;
  out_.valid = valid ? 1 : 0;
  out_.missing = missing ? 1 : 0;
  out_.events = 0;
  if (valid) decide();  // stale data: the decision holds
  ++k_;
  return out_;
}

void ArrUnitState::decide() noexcept {
  bool same = true, any = false;
  for (std::size_t j = 0; j < R_; ++j) {
    same = same && alarm_[j] == current_[j];
    any = any || alarm_[j];
  }
  if (same) return;
  std::copy(alarm_, alarm_ + R_, current_);
  std::size_t exact = 0;
  for (std::size_t f = 0; f < F_; ++f) {
    bool eq = true;
    for (std::size_t j = 0; j < R_; ++j) eq = eq && (rel_[j].signature[f] != 0) == (current_[j] != 0);
    cand_[f] = any && eq;
    exact += cand_[f];
  }
  if (any && exact == 0)
    for (std::size_t f = 0; f < F_; ++f) {
      bool covers = true;
      for (std::size_t j = 0; j < R_; ++j) covers = covers && (!current_[j] || rel_[j].signature[f]);
      cand_[f] = covers;
    }
  if (any && !detected_) out_.events |= kArrDetected;
  if (any && exact == 1) out_.events |= kArrIsolated;
  if (!any && detected_) out_.events |= kArrCleared;
  detected_ = any;
  out_.detected = any ? 1 : 0;
  out_.isolated = any && exact == 1 ? 1 : 0;
}

// The state pointer is loaded once per call; everything after runs on the state.
const ArrOutput& ArrUnit::step(double t, const double* sample) noexcept { return state_->step(t, sample); }

void ArrUnit::reset() noexcept { state_->reset(); }

const ArrOutput& ArrUnit::output() const noexcept { return state_->out_; }

const ArrDesign& ArrUnit::design() const noexcept { return *state_->d_; }

struct HostedArrUnit::Storage : detail::HostedStorage<ArrDesign> {};

HostedArrUnit::HostedArrUnit(std::shared_ptr<const ArrDesign> d)
    : storage_(std::make_unique<Storage>()), unit_(storage_->place<ArrUnit>(std::move(d), "HostedArrUnit")) {}

HostedArrUnit::HostedArrUnit(HostedArrUnit&& o) noexcept
    : storage_(std::move(o.storage_)), unit_(std::exchange(o.unit_, nullptr)) {}

HostedArrUnit& HostedArrUnit::operator=(HostedArrUnit&& o) noexcept {
  storage_ = std::move(o.storage_);
  unit_ = std::exchange(o.unit_, nullptr);
  return *this;
}

HostedArrUnit::~HostedArrUnit() = default;

}  // namespace fdi::runtime
