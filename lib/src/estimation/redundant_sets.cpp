#include "fdi/estimation/redundant_sets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace fdi::estimation {
namespace {

// q^-delay (c_0 + c_1 q^-1 + ...); an empty c is the zero polynomial.
struct DPoly {
  int delay = 0;
  std::vector<double> c;
};

DPoly mul(const DPoly& a, const DPoly& b) {
  if (a.c.empty() || b.c.empty()) return {};
  DPoly r{a.delay + b.delay, std::vector<double>(a.c.size() + b.c.size() - 1, 0.0)};
  for (std::size_t i = 0; i < a.c.size(); ++i)
    for (std::size_t j = 0; j < b.c.size(); ++j) r.c[i + j] += a.c[i] * b.c[j];
  return r;
}

DPoly add(const DPoly& a, const DPoly& b, double sign = 1.0) {
  if (a.c.empty()) {
    DPoly r = b;
    for (double& v : r.c) v *= sign;
    return r;
  }
  if (b.c.empty()) return a;
  const int start = std::min(a.delay, b.delay);
  const int end = std::max(a.delay + static_cast<int>(a.c.size()), b.delay + static_cast<int>(b.c.size()));
  DPoly r{start, std::vector<double>(static_cast<std::size_t>(end - start), 0.0)};
  for (std::size_t i = 0; i < a.c.size(); ++i) r.c[static_cast<std::size_t>(a.delay - start) + i] += a.c[i];
  for (std::size_t i = 0; i < b.c.size(); ++i) r.c[static_cast<std::size_t>(b.delay - start) + i] += sign * b.c[i];
  return r;
}

// Removes leading and trailing coefficients with |c| <= tol (the delay follows the leading ones).
DPoly trim(DPoly p, double tol) {
  std::size_t b = 0, e = p.c.size();
  while (b < e && std::abs(p.c[b]) <= tol) ++b;
  while (e > b && std::abs(p.c[e - 1]) <= tol) --e;
  if (b == e) return {};
  DPoly r{p.delay + static_cast<int>(b), std::vector<double>(p.c.begin() + static_cast<long>(b), p.c.begin() + static_cast<long>(e))};
  return r;
}

DPoly a_poly(const ArmaxModel& m, bool structural) {
  DPoly p{0, std::vector<double>(static_cast<std::size_t>(m.structure.na) + 1, 1.0)};
  if (!structural)
    for (int i = 0; i < m.structure.na; ++i) p.c[static_cast<std::size_t>(i) + 1] = m.coefficients.a(i);
  return p;
}

DPoly b_poly(const ArmaxModel& m, std::size_t l, bool structural) {
  const auto& in = m.structure.inputs[l];
  DPoly p{in.delay, std::vector<double>(static_cast<std::size_t>(in.nb), 1.0)};
  if (!structural)
    for (int j = 0; j < in.nb; ++j) p.c[static_cast<std::size_t>(j)] = m.coefficients.b[l](j);
  return p;
}

}  // namespace

ArmaxModel substitute(const ArmaxModel& target, const ArmaxModel& source) {
  target.structure.validate();
  source.structure.validate();
  const std::string& s = source.structure.output;
  const std::string& y = target.structure.output;
  if (s == y) throw std::invalid_argument("substitute: both sets have the output " + y);
  const auto& tin = target.structure.inputs;
  const auto it = std::find_if(tin.begin(), tin.end(), [&](const ArmaxInput& i) { return i.signal == s; });
  if (it == tin.end())
    throw std::invalid_argument("substitute: the set of output " + y + " does not use " + s + " (nothing to eliminate)");
  const std::size_t ls = static_cast<std::size_t>(it - tin.begin());
  const bool structural = !(target.has_coefficients && source.has_coefficients);

  const DPoly At = a_poly(target, structural), As = a_poly(source, structural);
  const DPoly Bts = b_poly(target, ls, structural);
  DPoly A = mul(At, As);
  std::vector<std::string> order;
  std::map<std::string, DPoly> B;
  for (std::size_t l = 0; l < tin.size(); ++l) {
    if (l == ls) continue;
    order.push_back(tin[l].signal);
    B[tin[l].signal] = mul(As, b_poly(target, l, structural));
  }
  for (std::size_t l = 0; l < source.structure.inputs.size(); ++l) {
    const std::string& m = source.structure.inputs[l].signal;
    const DPoly q = mul(Bts, b_poly(source, l, structural));
    if (m == y) {
      if (q.delay < 1)
        throw std::invalid_argument("substitute: " + y + "(k) would appear on the right (zero delay through " + s + ")");
      A = add(A, q, structural ? 1.0 : -1.0);
      continue;
    }
    if (!B.count(m)) order.push_back(m);
    B[m] = add(B[m], q);
  }
  ArmaxModel r;
  r.has_coefficients = !structural;
  r.structure.output = y;
  const DPoly At2 = trim(A, 0.0);
  r.structure.na = static_cast<int>(At2.c.size()) - 1 + At2.delay;
  for (const auto& m : order) {
    const DPoly p = trim(B[m], 0.0);
    if (p.c.empty()) continue;
    r.structure.inputs.push_back({m, static_cast<int>(p.c.size()), p.delay});
    if (!structural) r.coefficients.b.push_back(Eigen::Map<const Vector>(p.c.data(), static_cast<Index>(p.c.size())));
  }
  const int tc = target.structure.nc, sc = source.structure.nc;
  if (tc > 0 || sc > 0)
    r.structure.nc = std::max(source.structure.na + tc, Bts.delay + static_cast<int>(Bts.c.size()) - 1 + sc);
  if (!structural) {
    r.coefficients.a = Vector::Zero(r.structure.na);
    for (int i = 1; i <= r.structure.na; ++i)
      if (static_cast<std::size_t>(i) < A.c.size()) r.coefficients.a(i - 1) = A.c[static_cast<std::size_t>(i)];
    r.coefficients.c = Vector::Zero(r.structure.nc);
  }
  r.structure.validate();
  return r;
}

ArmaxModel derive_set(const StateSpace& plant, const std::string& output,
                      const std::vector<std::string>& signals, const DeriveOptions& opt) {
  if (!plant.is_discrete()) throw std::invalid_argument("derive_set: the plant must be in discrete time");
  if (plant.is_descriptor()) throw std::invalid_argument("derive_set: descriptor plants are not supported");
  const Index n = plant.order();
  const std::vector<Index> uidx = plant.input_indices("u");
  Matrix A = plant.A(), B = plant.B();
  // A measured output that is a state measurement -> its state.
  auto state_of_output = [&](const std::string& name) -> Index {
    const Index o = plant.output_index(name);
    if (o < 0) return -1;
    Index st = -1;
    for (Index j = 0; j < n; ++j) {
      const double c = plant.C()(o, j);
      if (c == 0.0) continue;
      if (c != 1.0 || st >= 0)
        throw std::invalid_argument("derive_set: output " + name + " is not the measurement of one state (C row)");
      st = j;
    }
    for (Index u : uidx)
      if (plant.D()(o, u) != 0.0)
        throw std::invalid_argument("derive_set: output " + name + " has a direct term from the inputs");
    if (st < 0) throw std::invalid_argument("derive_set: output " + name + " measures no state");
    return st;
  };
  for (const auto& [to, from] : opt.neglect) {
    const Index i = plant.state_index(to);
    if (i < 0) throw std::invalid_argument("derive_set: neglect: unknown state " + to);
    const Index j = plant.state_index(from);
    if (j >= 0) {
      A(i, j) = 0.0;
      continue;
    }
    const Index u = plant.input_index(from);
    if (u < 0) throw std::invalid_argument("derive_set: neglect: unknown state or input " + from);
    B(i, u) = 0.0;
  }
  const Index o = state_of_output(output);
  if (o < 0) throw std::invalid_argument("derive_set: unknown output " + output);
  std::vector<Index> known(static_cast<std::size_t>(n), -1);  // state -> position in signals
  std::vector<Index> input_pos;                               // u input -> position in signals
  std::map<Index, std::size_t> u_signal;
  for (std::size_t k = 0; k < signals.size(); ++k) {
    const std::string& s = signals[k];
    if (s == output) throw std::invalid_argument("derive_set: the output " + s + " cannot be an input");
    if (plant.output_index(s) >= 0) {
      known[static_cast<std::size_t>(state_of_output(s))] = static_cast<Index>(k);
      continue;
    }
    const Index u = plant.input_index(s);
    if (u < 0 || std::find(uidx.begin(), uidx.end(), u) == uidx.end())
      throw std::invalid_argument("derive_set: " + s + " is neither a measured output nor a control input");
    u_signal[u] = k;
  }
  if (known[static_cast<std::size_t>(o)] >= 0) throw std::invalid_argument("derive_set: the output cannot be an input");
  // States to eliminate: everything that reaches y_o without passing a known signal.
  std::vector<Index> R{o};
  std::vector<char> inR(static_cast<std::size_t>(n), 0);
  inR[static_cast<std::size_t>(o)] = 1;
  for (std::size_t q = 0; q < R.size(); ++q)
    for (Index j = 0; j < n; ++j)
      if (A(R[q], j) != 0.0 && !inR[static_cast<std::size_t>(j)] && known[static_cast<std::size_t>(j)] < 0) {
        inR[static_cast<std::size_t>(j)] = 1;
        R.push_back(j);
      }
  std::sort(R.begin(), R.end());
  const Index r = static_cast<Index>(R.size());
  Index pos_o = 0;
  Matrix Arr(r, r);
  for (Index i = 0; i < r; ++i) {
    if (R[static_cast<std::size_t>(i)] == o) pos_o = i;
    for (Index j = 0; j < r; ++j) Arr(i, j) = A(R[static_cast<std::size_t>(i)], R[static_cast<std::size_t>(j)]);
  }
  // Faddeev-LeVerrier: det(zI - A) = z^r + c_1 z^(r-1) + ..., adj = sum_k N_k z^(r-1-k).
  std::vector<Matrix> N{Matrix::Identity(r, r)};
  std::vector<double> cpoly{1.0};
  for (Index k = 1; k <= r; ++k) {
    const Matrix AN = Arr * N.back();
    const double ck = -AN.trace() / static_cast<double>(k);
    cpoly.push_back(ck);
    if (k < r) N.push_back(AN + ck * Matrix::Identity(r, r));
  }
  // Candidate input columns: the known states, then the u inputs, each with its signal name.
  struct Col {
    std::string name;
    Vector b;
    bool allowed;
    std::size_t pos;
  };
  std::vector<Col> cols;
  for (Index j = 0; j < n; ++j) {
    if (known[static_cast<std::size_t>(j)] < 0) continue;
    Vector b(r);
    for (Index i = 0; i < r; ++i) b(i) = A(R[static_cast<std::size_t>(i)], j);
    cols.push_back({signals[static_cast<std::size_t>(known[static_cast<std::size_t>(j)])], b, true,
                    static_cast<std::size_t>(known[static_cast<std::size_t>(j)])});
  }
  for (Index u : uidx) {
    Vector b(r);
    for (Index i = 0; i < r; ++i) b(i) = B(R[static_cast<std::size_t>(i)], u);
    const auto it = u_signal.find(u);
    cols.push_back({plant.inputs()[static_cast<std::size_t>(u)].name, b, it != u_signal.end(),
                    it != u_signal.end() ? it->second : signals.size()});
  }
  std::vector<DPoly> num(cols.size());
  double scale = 0.0;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    num[c].delay = 1;
    for (Index k = 0; k < r; ++k) {
      const double v = N[static_cast<std::size_t>(k)].row(pos_o).dot(cols[c].b);
      num[c].c.push_back(v);
      scale = std::max(scale, std::abs(v));
    }
  }
  ArmaxModel m;
  m.has_coefficients = true;
  m.structure.output = output;
  double dscale = 0.0;
  for (double v : cpoly) dscale = std::max(dscale, std::abs(v));
  const DPoly den = trim(DPoly{0, cpoly}, opt.tolerance * dscale);
  m.structure.na = static_cast<int>(den.c.size()) - 1;
  m.coefficients.a = Vector(m.structure.na);
  for (int i = 0; i < m.structure.na; ++i) m.coefficients.a(i) = den.c[static_cast<std::size_t>(i) + 1];
  std::vector<std::pair<std::size_t, std::size_t>> keep;  // (position in signals, column)
  for (std::size_t c = 0; c < cols.size(); ++c) {
    num[c] = trim(num[c], opt.tolerance * scale);
    if (num[c].c.empty()) continue;
    if (!cols[c].allowed)
      throw std::invalid_argument("derive_set: " + output + " depends on " + cols[c].name +
                                  ", which is not among the signals allowed (add it, or neglect the coupling)");
    keep.emplace_back(cols[c].pos, c);
  }
  std::sort(keep.begin(), keep.end());
  for (const auto& [pos, c] : keep) {
    m.structure.inputs.push_back({cols[c].name, static_cast<int>(num[c].c.size()), num[c].delay});
    m.coefficients.b.push_back(Eigen::Map<const Vector>(num[c].c.data(), static_cast<Index>(num[c].c.size())));
  }
  m.coefficients.c = Vector(0);
  m.structure.validate();
  return m;
}

}  // namespace fdi::estimation
