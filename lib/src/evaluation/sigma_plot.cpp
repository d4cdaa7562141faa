#include "fdi/evaluation/sigma_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/system_pencil.h"
#include "fdi/core/input_error.h"
#include "fdi/core/text_format.h"
#include "fdi/core/tolerance.h"
#include "fdi/selection/robustness.h"
#include "fdi/synthesis/performance.h"

namespace fdi {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kAxisDecades = 12;  // a panel's y axis spans at most this far below its peak

void check_options(const SigmaOptions& o) {
  if (o.points < 2) throw std::invalid_argument("sigma: points must be >= 2");
  if (o.points > kMaxSigmaPoints)
    throw std::invalid_argument("points: " + std::to_string(o.points) + " exceeds the limit of " +
                                std::to_string(kMaxSigmaPoints) + " frequencies");
  if (o.max_vertices < 1) throw std::invalid_argument("sigma: max_vertices must be >= 1");
  const bool given = o.w_min != 0.0 || o.w_max != 0.0;
  if (given && !(std::isfinite(o.w_min) && std::isfinite(o.w_max) && o.w_min > 0 && o.w_max > o.w_min))
    throw std::invalid_argument("sigma: the frequency range needs 0 < w_min < w_max (both finite)");
}

bool wanted(const SigmaOptions& o, const std::string& map) {
  return o.maps.empty() || std::find(o.maps.begin(), o.maps.end(), map) != o.maps.end();
}

void check_map_names(const SigmaOptions& o, const std::vector<std::string>& known, const char* what) {
  for (const auto& m : o.maps)
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument(std::string("sigma: unknown map '") + m + "' for " + what + " (one of " + list + ")");
    }
}

// The frequency grid: the given range or the rule of sigma_frequency_range.
void set_grid(SigmaData& out, const SigmaOptions& o, const std::vector<StateSpace>& poles_of,
              const std::vector<StateSpace>& zeros_of) {
  double lo = o.w_min, hi = o.w_max;
  if (lo == 0.0 && hi == 0.0) {
    std::tie(lo, hi) = sigma_frequency_range(poles_of, zeros_of, o.negligible);
    out.range_rule = "poles/zeros: one decade beyond the slowest and the fastest characteristic frequency";
  } else {
    out.range_rule = "given";
  }
  for (const auto& s : poles_of)
    if (s.is_discrete()) {
      out.discrete = true;
      out.ts = out.ts > 0 ? std::min(out.ts, s.ts()) : s.ts();
    }
  const double a = std::log10(lo), b = std::log10(hi);
  out.freqs.resize(o.points);
  for (int k = 0; k < o.points; ++k) out.freqs(k) = std::pow(10.0, a + (b - a) * k / (o.points - 1));
  out.freqs(0) = lo;
  out.freqs(o.points - 1) = hi;
}

SigmaCurve curve(const std::string& map, const std::string& input, const StateSpace& G, const Vector& freqs) {
  SigmaCurve c;
  c.map = map;
  c.input = input;
  c.label = input.empty() ? map : map + " " + input;
  c.sigma = singular_values(G, freqs);
  return c;
}

const char* const kGroups[] = {"u", "d", "w", "f"};

// Input column j of G with every output.
StateSpace column(const StateSpace& G, Index j) {
  std::vector<Index> rows(static_cast<std::size_t>(G.num_outputs()));
  for (Index i = 0; i < G.num_outputs(); ++i) rows[static_cast<std::size_t>(i)] = i;
  return G.subsystem(rows, {j});
}

}  // namespace

std::pair<double, double> sigma_frequency_range(const std::vector<StateSpace>& poles_of,
                                                const std::vector<StateSpace>& zeros_of, double negligible) {
  if (!(negligible > 0)) negligible = 1e-8;
  std::vector<double> w;
  double ts = 0.0;
  auto add = [&](const CVector& lam, const StateSpace& s) {
    for (Index k = 0; k < lam.size(); ++k) {
      const double v = s.is_discrete() ? std::abs(std::log(lam(k))) / s.ts() : std::abs(lam(k));
      if (std::isfinite(v)) w.push_back(v);  // z = 0 (a delay) has no finite frequency
    }
  };
  for (const auto& s : poles_of) {
    if (s.is_discrete()) ts = ts > 0 ? std::min(ts, s.ts()) : s.ts();
    if (s.order() > 0) add(poles(s).finite, s);
  }
  for (const auto& s : zeros_of)
    if (s.order() > 0 && s.num_inputs() > 0 && s.num_outputs() > 0) add(invariant_zeros(s), s);
  double top = 0.0;
  for (double v : w) top = std::max(top, v);
  double lo = kInf, hi = 0.0;
  for (double v : w)
    if (v > negligible * top) lo = std::min(lo, v), hi = std::max(hi, v);
  double w_min = 1e-2, w_max = 1e2;
  if (hi > 0) {
    w_min = std::pow(10.0, std::floor(std::log10(lo)) - 1);
    w_max = std::pow(10.0, std::ceil(std::log10(hi)) + 1);
  }
  if (ts > 0) {
    w_max = std::min(w_max, std::numbers::pi / ts);
    w_min = std::min(w_min, w_max / 100);
  }
  return {w_min, w_max};
}

Matrix singular_values(const StateSpace& G, const Vector& freqs) {
  const Index k = std::min(G.num_outputs(), G.num_inputs());
  Matrix s(k, freqs.size());
  if (k == 0) return s;
  const FrequencyResponse fr(G);
  for (Index i = 0; i < freqs.size(); ++i) {
    const CMatrix H = fr.at_frequency(freqs(i));
    if (!H.allFinite()) {
      s.col(i).setConstant(kInf);
    } else if (k == 1) {
      s(0, i) = H.norm();
    } else {
      Eigen::JacobiSVD<CMatrix> svd(H);
      s.col(i) = svd.singularValues().head(k);
    }
  }
  return s;
}

SigmaData plant_sigma(const Model& model, const SigmaOptions& o) {
  check_options(o);
  check_map_names(o, {"Gu", "Gd", "Gw", "Gf"}, "a model");
  const StateSpace plant = model.evaluate();
  std::vector<std::pair<std::string, StateSpace>> maps;
  for (const char* g : kGroups) {
    const std::string map = std::string("G") + g;
    const bool has = !model.inputs(g).empty();
    if (!o.maps.empty() && wanted(o, map) && !has)
      throw InputError(model.source(), std::string("inputs.") + g, "the model has no " + std::string(g) + " inputs (" + map + ")");
    if (has && wanted(o, map)) maps.emplace_back(map, plant.input_group(g));
  }
  if (maps.empty()) throw InputError(model.source(), "inputs", "the model has no inputs to plot");
  SigmaData out;
  std::vector<StateSpace> zeros_of;
  for (const auto& m : maps) zeros_of.push_back(m.second);
  set_grid(out, o, {plant}, zeros_of);
  for (const auto& [map, G] : maps) {
    SigmaPanel p;
    p.name = map + ": " + map.substr(1) + " -> y";
    p.curves.push_back(curve(map, "", G, out.freqs));
    out.panels.push_back(std::move(p));
  }
  return out;
}

SigmaData design_sigma(const DesignSpec& design, const std::string& file, const Model& model, const SigmaOptions& o) {
  check_options(o);
  check_map_names(o, {"Rf", "Rw", "Rd", "leak"}, "a design");
  if (design.generators.empty())
    throw InputError(file, "residual_generators", "the design has no residual generators (an observer has no internal form to plot)");
  const StateSpace plant = model.evaluate();
  const FaultPlant fp0 = fault_plant(plant);
  const std::size_t uncertain = model.parameters().num_uncertain();
  struct Need {
    const char* map;
    bool has;
    std::string key, problem;
  };
  const Need needs[] = {
      {"Rf", fp0.nf > 0, "inputs.f", "the model has no faults (Rf)"},
      {"Rw", fp0.nw > 0, "inputs.w", "the model has no w inputs (Rw)"},
      {"Rd", fp0.nd > 0, "inputs.d", "the model has no d inputs (Rd)"},
      {"leak", uncertain > 0, "parameters", "the model has no uncertain parameters (the leak is over their box)"},
  };
  for (const auto& n : needs)
    if (!o.maps.empty() && wanted(o, n.map) && !n.has) throw InputError(model.source(), n.key, n.problem);
  for (std::size_t k = 0; k < design.faults.size(); ++k)
    if (std::find(fp0.faults.begin(), fp0.faults.end(), design.faults[k]) == fp0.faults.end())
      throw InputError(file, "faults[" + std::to_string(k) + "]", "'" + design.faults[k] + "' is not a fault of " + model.source());
  DiscretizeOptions dopt;
  if (design.discretization.method == "tustin") {
    dopt.method = Discretization::tustin;
    dopt.prewarp = design.discretization.prewarp.value_or(0.0);
  }
  // Each generator against the model in its domain, checked before anything is computed.
  struct Item {
    const ResidualGeneratorSpec* g;
    FaultPlant fp;
    StateSpace Q;  // on fp.reads
    InternalForms forms;
  };
  std::vector<Item> items;
  std::vector<StateSpace> poles_of, zeros_of;
  for (std::size_t i = 0; i < design.generators.size(); ++i) {
    const ResidualGeneratorSpec& g = design.generators[i];
    const std::string key = "residual_generators[" + std::to_string(i) + "]";
    const StateSpace& Q = g.system;
    for (Index k = 0; k < Q.num_inputs(); ++k) {
      const std::string& n = Q.inputs()[static_cast<std::size_t>(k)].name;
      if (std::find(fp0.reads.begin(), fp0.reads.end(), n) == fp0.reads.end())
        throw InputError(file, key + ".inputs[" + std::to_string(k) + "]",
                         "'" + n + "' is not an output or control input of " + model.source());
    }
    if (plant.is_discrete() && !Q.is_discrete())
      throw InputError(file, key + ".domain", "a continuous-time generator of the discrete-time model " + model.source());
    if (plant.is_discrete() && !tol::same_sample_time(plant.ts(), Q.ts()))
      throw InputError(file, key + ".ts", "sample time " + format_double("%.17g", Q.ts()) + " s, the model's is " +
                                              format_double("%.17g", plant.ts()) + " s");
    Item it{&g, Q.is_discrete() && !plant.is_discrete() ? fault_plant(plant_in_domain_of(plant, Q, dopt)) : fp0, {}, {}};
    it.Q = generator_on_reads(it.fp, Q);
    it.forms = internal_forms(it.fp, it.Q);
    poles_of.push_back(it.fp.plant);
    poles_of.push_back(Q);
    if (wanted(o, "Rf"))
      for (Index j = 0; j < it.forms.Rf.num_inputs(); ++j) zeros_of.push_back(column(it.forms.Rf, j));
    if (wanted(o, "Rw")) zeros_of.push_back(it.forms.Rw);
    if (wanted(o, "Rd")) zeros_of.push_back(it.forms.Rd);
    items.push_back(std::move(it));
  }
  SigmaData out;
  set_grid(out, o, poles_of, zeros_of);
  // The box's vertices (or a fixed stride through them), shared by every generator.
  std::vector<Vector> vertices;
  std::string vertex_note;
  if (uncertain > 0 && wanted(o, "leak")) {
    const ParameterSet& ps = model.parameters();
    const double total = std::ldexp(1.0, static_cast<int>(uncertain));
    const long count = total > static_cast<double>(o.max_vertices) ? o.max_vertices : static_cast<long>(total);
    const double stride = total / static_cast<double>(count);
    for (long v = 0; v < count; ++v) {
      const double index = std::floor(static_cast<double>(v) * stride);  // exact below 2^53
      Vector d(static_cast<Index>(uncertain));
      for (std::size_t k = 0; k < uncertain; ++k) {
        const bool upper = std::fmod(std::floor(std::ldexp(index, -static_cast<int>(k))), 2.0) != 0.0;
        d(static_cast<Index>(k)) = upper ? ps.upper()(static_cast<Index>(k)) : ps.lower()(static_cast<Index>(k));
      }
      vertices.push_back(std::move(d));
    }
    vertex_note = "leak: max over " + std::to_string(count) + " of the " + format_double("%.0f", total) + " vertices of the box";
  }
  for (const Item& it : items) {
    SigmaPanel p;
    p.name = it.g->name;
    if (wanted(o, "Rf"))
      for (Index j = 0; j < it.forms.Rf.num_inputs(); ++j)
        p.curves.push_back(curve("Rf", it.fp.faults[static_cast<std::size_t>(j)], column(it.forms.Rf, j), out.freqs));
    if (wanted(o, "Rw") && it.fp.nw > 0) p.curves.push_back(curve("Rw", "", it.forms.Rw, out.freqs));
    if (wanted(o, "Rd") && it.fp.nd > 0) p.curves.push_back(curve("Rd", "", it.forms.Rd, out.freqs));
    if (wanted(o, "leak")) {
      if (uncertain == 0) {
        p.notes.push_back("leak: the model has no uncertain parameters");
      } else if (it.Q.is_discrete() != plant.is_discrete()) {
        p.notes.push_back("leak: not drawn for a discrete generator of the continuous model");
      } else {
        SigmaCurve c;
        c.map = c.label = "leak";
        c.sigma = Matrix::Zero(1, out.freqs.size());
        for (const Vector& d : vertices) {
          const Matrix s = singular_values(uncertainty_map(model, it.Q, d), out.freqs);
          if (s.rows() > 0) c.sigma = c.sigma.cwiseMax(s.row(0));
        }
        p.curves.push_back(std::move(c));
        p.notes.push_back(vertex_note);
      }
    }
    out.panels.push_back(std::move(p));
  }
  return out;
}

// ---- SVG ---------------------------------------------------------------------------------------

namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

std::string px(double x) { return format_double("%.2f", x); }

// 10^k as text with a superscript exponent.
std::string decade(int k) {
  if (k == 0) return "1";
  if (k == 1) return "10";
  return "10<tspan dy=\"-5\" font-size=\"9\">" + std::to_string(k) + "</tspan>";
}

struct LogBox {
  double x0, y0, w, h;    // pixels
  double a, b, lo, hi;    // log10 of the frequency and of the value at the box edges
  double x(double f) const { return x0 + (std::log10(f) - a) / (b - a) * w; }
  double y(double v) const { return y0 + h - (std::log10(v) - lo) / (hi - lo) * h; }
};

}  // namespace

std::string sigma_svg(const SigmaData& d, const PlotOptions& opt) {
  if (d.panels.empty() || d.freqs.size() < 2) throw std::invalid_argument("sigma_svg: nothing to plot");
  std::size_t longest = 8;
  for (const auto& p : d.panels)
    for (const auto& c : p.curves) longest = std::max(longest, c.label.size() + 10);
  const double legend = 14 + 7.0 * static_cast<double>(longest);
  const double left = 80, top = opt.title.empty() ? 24 : 48, gap = 52, bottom = 46;
  const double W = opt.width, ph = opt.panel_height;
  const double H = top + static_cast<double>(d.panels.size()) * (ph + gap) - gap + bottom;
  const double a = std::log10(d.freqs(0)), b = std::log10(d.freqs(d.freqs.size() - 1));
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
    << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!opt.title.empty())
    o << "<text x=\"" << W / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">" << xml_escape(opt.title) << "</text>\n";
  for (std::size_t p = 0; p < d.panels.size(); ++p) {
    const SigmaPanel& panel = d.panels[p];
    double peak = 0.0, low = kInf;
    for (const auto& c : panel.curves)
      for (Index i = 0; i < c.sigma.size(); ++i) {
        const double v = c.sigma.data()[i];
        if (std::isfinite(v) && v > 0) peak = std::max(peak, v);
      }
    for (const auto& c : panel.curves)
      for (Index i = 0; i < c.sigma.size(); ++i) {
        const double v = c.sigma.data()[i];
        if (std::isfinite(v) && v >= peak * std::pow(10.0, -kAxisDecades)) low = std::min(low, v);
      }
    double lo = -1, hi = 1;
    if (peak > 0) {
      lo = std::floor(std::log10(low));
      hi = std::ceil(std::log10(peak));
      if (hi - lo < 1) lo -= 1, hi += 1;
    }
    const LogBox f{left, top + static_cast<double>(p) * (ph + gap), W - left - legend - 20, ph, a, b, lo, hi};
    o << "<rect x=\"" << px(f.x0) << "\" y=\"" << px(f.y0) << "\" width=\"" << px(f.w) << "\" height=\"" << px(f.h)
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
    // Decade grid: y every `ys` decades from the top, x every decade (labels on every panel).
    const int ys = static_cast<int>(std::ceil((hi - lo) / 6));
    for (int k = static_cast<int>(hi); k >= static_cast<int>(lo); k -= ys) {
      const double yy = f.y(std::pow(10.0, k));
      o << "<line x1=\"" << px(f.x0 - 4) << "\" y1=\"" << px(yy) << "\" x2=\"" << px(f.x0 + f.w) << "\" y2=\"" << px(yy)
        << "\" stroke=\"#ddd\"/>\n";
      o << "<text x=\"" << px(f.x0 - 6) << "\" y=\"" << px(yy + 4) << "\" text-anchor=\"end\">" << decade(k) << "</text>\n";
    }
    for (int k = static_cast<int>(std::ceil(a - 1e-9)); k <= static_cast<int>(std::floor(b + 1e-9)); ++k) {
      const double xx = f.x(std::pow(10.0, k));
      o << "<line x1=\"" << px(xx) << "\" y1=\"" << px(f.y0) << "\" x2=\"" << px(xx) << "\" y2=\"" << px(f.y0 + f.h + 4)
        << "\" stroke=\"#eee\"/>\n";
      o << "<text x=\"" << px(xx) << "\" y=\"" << px(f.y0 + f.h + 18) << "\" text-anchor=\"middle\">" << decade(k) << "</text>\n";
    }
    o << "<text x=\"" << px(f.x0 + f.w / 2) << "\" y=\"" << px(f.y0 + f.h + 34) << "\" text-anchor=\"middle\">frequency [rad/s]</text>\n";
    o << "<text transform=\"translate(" << px(f.x0 - 52) << "," << px(f.y0 + f.h / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
      << "singular value</text>\n";
    o << "<text x=\"" << px(f.x0 + 6) << "\" y=\"" << px(f.y0 - 6) << "\" font-weight=\"bold\">" << xml_escape(panel.name) << "</text>\n";
    std::string notes;
    for (const auto& n : panel.notes) notes += (notes.empty() ? "" : "; ") + n;
    if (!notes.empty())
      o << "<text x=\"" << px(f.x0 + f.w) << "\" y=\"" << px(f.y0 - 6) << "\" text-anchor=\"end\" fill=\"#333\" font-size=\"11\">"
        << xml_escape(notes) << "</text>\n";
    for (std::size_t c = 0; c < panel.curves.size(); ++c) {
      const SigmaCurve& cv = panel.curves[c];
      const char* colour = kColours[c % 10];
      bool drawn = false;
      o << "<g><title>" << xml_escape(panel.name + ": " + cv.label) << "</title>\n";
      for (Index r = 0; r < cv.sigma.rows(); ++r) {
        std::string pts;
        auto flush = [&] {
          if (pts.empty()) return;
          o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.4\""
            << (r > 0 ? " stroke-dasharray=\"5,3\"" : "") << " points=\"" << pts << "\"/>\n";
          pts.clear();
          drawn = true;
        };
        for (Index i = 0; i < d.freqs.size(); ++i) {
          const double v = cv.sigma(r, i);
          if (!std::isfinite(v) || v <= 0 || std::log10(v) < lo) {
            flush();
            continue;
          }
          pts += px(f.x(d.freqs(i))) + "," + px(f.y(v)) + " ";
        }
        flush();
      }
      o << "</g>\n";
      const double step = std::min(16.0, (f.h - 4) / static_cast<double>(panel.curves.size()));
      const double ly = f.y0 + 12 + step * static_cast<double>(c);
      const double lx = f.x0 + f.w + 12;
      o << "<line x1=\"" << px(lx) << "\" y1=\"" << px(ly - 4) << "\" x2=\"" << px(lx + 18) << "\" y2=\"" << px(ly - 4)
        << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
      o << "<text x=\"" << px(lx + 24) << "\" y=\"" << px(ly) << "\">" << xml_escape(cv.label)
        << (drawn ? "" : " (below axis)") << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace fdi
