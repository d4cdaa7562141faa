#include "fdi/evaluation/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fdi/core/text_format.h"
#include "fdi/evaluation/reconstruction_error.h"

namespace fdi {
namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
const char* const kShade[] = {"#fdd0a2", "#c7e9c0", "#dadaeb", "#c6dbef", "#fcbba1", "#d9d9d9"};

std::string esc(const std::string& s) { return xml_escape(s); }
std::string coord(double x) { return format_double("%.2f", x); }
std::string label(double x) { return format_double("%.4g", x); }

// "Nice" tick step for a range (1, 2 or 5 times a power of ten, about `n` ticks).
double nice_step(double range, int n) {
  if (!(range > 0)) return 1.0;
  const double raw = range / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

struct Frame {
  double x0, y0, w, h;   // pixel box
  double t0, t1, v0, v1; // data box
  double x(double t) const { return x0 + (t - t0) / (t1 - t0) * w; }
  double y(double v) const { return y0 + h - (v - v0) / (v1 - v0) * h; }
};

// A polyline of (t, v), decimated to min/max per pixel column; NaN breaks the line.
std::string polyline(const Frame& f, const Vector& t, const Vector& v, const char* color, double width,
                     const char* dash = nullptr) {
  std::ostringstream o;
  std::string pts;
  auto flush = [&] {
    if (pts.empty()) return;
    o << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << width << "\""
      << (dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string()) << " points=\"" << pts
      << "\"/>\n";
    pts.clear();
  };
  const Index N = t.size();
  Index k = 0;
  while (k < N) {
    if (!std::isfinite(v(k))) {
      flush();
      ++k;
      continue;
    }
    const double px = std::floor(f.x(t(k)));
    double lo = v(k), hi = v(k);
    Index klo = k, khi = k, j = k + 1;
    while (j < N && std::isfinite(v(j)) && std::floor(f.x(t(j))) == px) {
      if (v(j) < lo) lo = v(j), klo = j;
      if (v(j) > hi) hi = v(j), khi = j;
      ++j;
    }
    const Index a = std::min(klo, khi), b = std::max(klo, khi);
    pts += coord(f.x(t(a))) + "," + coord(f.y(v(a))) + " ";
    if (b != a) pts += coord(f.x(t(b))) + "," + coord(f.y(v(b))) + " ";
    if (j - 1 != b && j - 1 != a) pts += coord(f.x(t(j - 1))) + "," + coord(f.y(v(j - 1))) + " ";
    k = j;
  }
  flush();
  return o.str();
}

}  // namespace

std::string residual_plot_svg(const Log& trace, const std::vector<ScenarioFault>& faults, const PlotOptions& opt) {
  std::vector<std::string> cols = opt.columns;
  auto has_fault = [&](const std::string& estimate) {
    const auto dot = estimate.rfind('.');
    for (const auto& f : faults)
      if (dot != std::string::npos && f.name == estimate.substr(dot + 1)) return true;
    return false;
  };
  if (cols.empty())
    for (const auto& n : trace.names)
      if (n.rfind("J_", 0) == 0) {
        cols.push_back(n);
        // An observer's row: its raw estimate with the true fault beside it.
        if (trace.column(n.substr(2)) >= 0 && has_fault(n.substr(2))) cols.push_back(n.substr(2));
      }
  if (cols.empty()) throw std::invalid_argument("plot: the trace has no J_<row> column (is it the -o output of fdi replay?)");
  for (const auto& c : cols)
    if (trace.column(c) < 0) throw std::invalid_argument("plot: no column \"" + c + "\" in " + trace.file);
  if (trace.samples() < 1) throw std::invalid_argument("plot: the trace has no samples");

  const double left = 90, right = 20, top = opt.title.empty() ? 20 : 44, gap = 34, bottom = 40;
  const double W = opt.width, ph = opt.panel_height;
  const double H = top + static_cast<double>(cols.size()) * (ph + gap) - gap + bottom;
  const double t0 = trace.time(0), t1 = trace.samples() > 1 ? trace.time(trace.samples() - 1) : t0 + 1;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!opt.title.empty())
    o << "<text x=\"" << W / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">" << esc(opt.title) << "</text>\n";

  for (std::size_t p = 0; p < cols.size(); ++p) {
    const std::string& c = cols[p];
    const Vector v = trace.values.col(trace.column(c));
    // The threshold of a J_ column, and the injected fault of an observer output column.
    Vector thr;
    std::string row = c.rfind("J_", 0) == 0 ? c.substr(2) : c;
    if (c.rfind("J_", 0) == 0 && trace.column("threshold_" + row) >= 0) thr = trace.values.col(trace.column("threshold_" + row));
    Vector injected;
    const auto dot = c.rfind('.');
    if (dot != std::string::npos && c.rfind("J_", 0) != 0) {
      const std::string fault = c.substr(dot + 1);
      bool any = false;
      injected = Vector::Zero(trace.samples());
      for (const auto& f : faults)
        if (f.name == fault) {
          any = true;
          for (Index k = 0; k < trace.samples(); ++k) injected(k) += f.at(trace.time(k));
        }
      if (!any) injected.resize(0);
    }
    // The error band of a reconstruction: the true fault +- 2 RMS(f_hat - f) over the run.
    Vector band_lo, band_hi;
    double band = 0.0;
    if (injected.size()) {
      band = 2.0 * reconstruction_error(trace.time, v, faults, c.substr(dot + 1)).rms;
      if (std::isfinite(band)) {
        band_lo = injected.array() - band;
        band_hi = injected.array() + band;
      }
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto extend = [&](const Vector& x) {
      for (Index k = 0; k < x.size(); ++k)
        if (std::isfinite(x(k))) lo = std::min(lo, x(k)), hi = std::max(hi, x(k));
    };
    extend(v);
    extend(thr);
    extend(injected);
    extend(band_lo);
    extend(band_hi);
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (c.rfind("J_", 0) == 0) lo = std::min(lo, 0.0);
    if (hi - lo <= 0) hi = lo + 1;
    const double pad = 0.06 * (hi - lo);
    Frame f{left, top + static_cast<double>(p) * (ph + gap), W - left - right, ph, t0, t1, lo - (lo < 0 ? pad : 0), hi + pad};
    // Fault intervals.
    for (std::size_t i = 0; i < faults.size(); ++i) {
      const double a = std::max(faults[i].start, t0), b = std::min(faults[i].end, t1);
      if (!(b >= a)) continue;
      o << "<rect x=\"" << coord(f.x(a)) << "\" y=\"" << coord(f.y0) << "\" width=\"" << coord(std::max(1.0, f.x(b) - f.x(a)))
        << "\" height=\"" << coord(f.h) << "\" fill=\"" << kShade[i % 6] << "\" fill-opacity=\"0.7\"/>\n";
      if (p == 0)
        o << "<text x=\"" << coord(f.x(a) + 3) << "\" y=\"" << coord(f.y0 + 12) << "\" font-size=\"11\" fill=\"#555\">"
          << esc(faults[i].name) << "</text>\n";
    }
    o << "<rect x=\"" << coord(f.x0) << "\" y=\"" << coord(f.y0) << "\" width=\"" << coord(f.w) << "\" height=\"" << coord(f.h)
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
    // Y ticks.
    const double ys = nice_step(f.v1 - f.v0, 4);
    for (double yv = std::ceil(f.v0 / ys) * ys; yv <= f.v1 + 1e-12 * ys; yv += ys) {
      const double yy = f.y(yv);
      o << "<line x1=\"" << coord(f.x0 - 4) << "\" y1=\"" << coord(yy) << "\" x2=\"" << coord(f.x0 + f.w) << "\" y2=\""
        << coord(yy) << "\" stroke=\"#ddd\"/>\n";
      o << "<text x=\"" << coord(f.x0 - 6) << "\" y=\"" << coord(yy + 4) << "\" text-anchor=\"end\">"
        << label(std::abs(yv) < 1e-12 * ys ? 0.0 : yv) << "</text>\n";
    }
    // X ticks (every panel gets grid lines, the last one the labels).
    const double xs = nice_step(t1 - t0, 10);
    for (double xv = std::ceil(t0 / xs) * xs; xv <= t1 + 1e-12 * xs; xv += xs) {
      const double xx = f.x(xv);
      o << "<line x1=\"" << coord(xx) << "\" y1=\"" << coord(f.y0) << "\" x2=\"" << coord(xx) << "\" y2=\"" << coord(f.y0 + f.h + 4)
        << "\" stroke=\"#eee\"/>\n";
      if (p + 1 == cols.size())
        o << "<text x=\"" << coord(xx) << "\" y=\"" << coord(f.y0 + f.h + 18) << "\" text-anchor=\"middle\">" << label(xv)
          << "</text>\n";
    }
    o << polyline(f, trace.time, v, kPalette[p % 10], 1.3);
    if (band_lo.size()) {
      o << polyline(f, trace.time, band_lo, "#777777", 1.0, "3,3");
      o << polyline(f, trace.time, band_hi, "#777777", 1.0, "3,3");
    }
    if (injected.size()) o << polyline(f, trace.time, injected, "#000000", 2.0);  // on top of a noisy signal
    if (thr.size()) o << polyline(f, trace.time, thr, "#000000", 1.2, "6,4");
    // A CUSUM row's change-time estimates (the trace's change_<row>): a dotted line at each one.
    std::size_t marks = 0;
    if (c.rfind("J_", 0) == 0 && trace.column("change_" + row) >= 0) {
      const Vector ct = trace.values.col(trace.column("change_" + row));
      for (Index k = 0; k < ct.size(); ++k) {
        if (!std::isfinite(ct(k)) || (k > 0 && ct(k) == ct(k - 1)) || ct(k) < t0 || ct(k) > t1) continue;
        o << "<line x1=\"" << coord(f.x(ct(k))) << "\" y1=\"" << coord(f.y0) << "\" x2=\"" << coord(f.x(ct(k)))
          << "\" y2=\"" << coord(f.y0 + f.h) << "\" stroke=\"#b2182b\" stroke-dasharray=\"1,2\"/>\n";
        ++marks;
      }
    }
    std::string note;
    if (c.rfind("J_", 0) == 0)
      for (const auto& [name, text] : opt.row_notes)
        if (name == row) note = text;
    o << "<text x=\"" << coord(f.x0 + 6) << "\" y=\"" << coord(f.y0 - 6) << "\" font-weight=\"bold\">" << esc(c)
      << (note.empty() ? std::string() : "<tspan font-weight=\"normal\" fill=\"#333\">: " + esc(note) + "</tspan>")
      << "</text>\n";
    if (thr.size() && std::isfinite(thr(0)))
      o << "<text x=\"" << coord(f.x0 + f.w) << "\" y=\"" << coord(f.y0 - 6) << "\" text-anchor=\"end\" fill=\"#333\">threshold "
        << label(thr(0)) << " (dashed)" << (marks ? "; dotted: the change-time estimate of each alarm" : "") << "</text>\n";
    else if (injected.size())
      o << "<text x=\"" << coord(f.x0 + f.w) << "\" y=\"" << coord(f.y0 - 6)
        << "\" text-anchor=\"end\" fill=\"#333\">black: injected fault"
        << (band_lo.size() ? ", grey: \u00b1 2 RMS(estimate - fault) = \u00b1 " + label(band) : std::string()) << "</text>\n";
  }
  o << "<text x=\"" << W / 2 << "\" y=\"" << H - 6 << "\" text-anchor=\"middle\">time [s]</text>\n";
  o << "</svg>\n";
  return o.str();
}

namespace {

// One 0/1 heatmap with row and column labels at (x, y); returns its height.
double heatmap(std::ostringstream& o, double x, double y, const std::string& title, const std::vector<std::string>& rows,
               const std::vector<std::string>& cols, const std::vector<std::vector<int>>& m, double cell) {
  const double label_w = 8.0 + 7.0 * static_cast<double>(std::max_element(rows.begin(), rows.end(), [](auto& a, auto& b) {
                                                           return a.size() < b.size();
                                                         })->size());
  const double col_h = 8.0 + 6.5 * static_cast<double>(std::max_element(cols.begin(), cols.end(), [](auto& a, auto& b) {
                                                          return a.size() < b.size();
                                                        })->size());
  o << "<text x=\"" << coord(x) << "\" y=\"" << coord(y + 14) << "\" font-size=\"14\" font-weight=\"bold\">" << esc(title)
    << "</text>\n";
  const double gx = x + label_w, gy = y + 24 + col_h;
  for (std::size_t j = 0; j < cols.size(); ++j) {
    const double cx = gx + (static_cast<double>(j) + 0.5) * cell;
    o << "<text transform=\"translate(" << coord(cx + 4) << "," << coord(gy - 6) << ") rotate(-60)\">" << esc(cols[j])
      << "</text>\n";
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double cy = gy + static_cast<double>(i) * cell;
    o << "<text x=\"" << coord(gx - 6) << "\" y=\"" << coord(cy + cell / 2 + 4) << "\" text-anchor=\"end\">" << esc(rows[i])
      << "</text>\n";
    for (std::size_t j = 0; j < cols.size(); ++j) {
      const bool one = m[i][j] != 0;
      o << "<rect x=\"" << coord(gx + static_cast<double>(j) * cell) << "\" y=\"" << coord(cy) << "\" width=\"" << coord(cell)
        << "\" height=\"" << coord(cell) << "\" fill=\"" << (one ? "#08519c" : "#f7fbff") << "\" stroke=\"#999\"/>\n";
      o << "<text x=\"" << coord(gx + (static_cast<double>(j) + 0.5) * cell) << "\" y=\"" << coord(cy + cell / 2 + 4)
        << "\" text-anchor=\"middle\" fill=\"" << (one ? "white" : "#999") << "\">" << (one ? "1" : "0") << "</text>\n";
    }
  }
  return 24 + col_h + static_cast<double>(rows.size()) * cell;
}

}  // namespace

std::string matrices_svg(const DesignSpec& d, const PlotOptions& opt) {
  if (d.faults.empty()) throw std::invalid_argument("plot: the design has no faults");
  const double cell = 26;
  std::vector<std::string> rows;
  std::vector<std::vector<int>> sig;
  for (const auto& g : d.generators) {
    rows.push_back(g.name);
    sig.push_back(g.signature);
  }
  for (const auto& ob : d.observers) {
    const auto f = ob.faults.empty() ? ob.system.output_names() : ob.faults;
    for (const auto& n : f) {
      rows.push_back(ob.name + "." + n);
      std::vector<int> r(d.faults.size(), 0);
      for (std::size_t j = 0; j < d.faults.size(); ++j) r[j] = d.faults[j] == n;
      sig.push_back(r);
    }
  }
  std::ostringstream body;
  double y = opt.title.empty() ? 10 : 40;
  if (!rows.empty()) y += heatmap(body, 10, y, "signature matrix (rows: residuals, columns: faults)", rows, d.faults, sig, cell) + 30;
  if (!d.decision.isolation_matrix.empty())
    y += heatmap(body, 10, y, "isolation matrix ([i][j] = 1: fault i can be taken for j)", d.faults, d.faults,
                 d.decision.isolation_matrix, cell) + 30;
  double maxlen = 0;
  for (const auto& r : rows) maxlen = std::max(maxlen, static_cast<double>(r.size()));
  for (const auto& r : d.faults) maxlen = std::max(maxlen, static_cast<double>(r.size()));
  const double W = std::max(420.0, 40 + 7 * maxlen + cell * static_cast<double>(d.faults.size()) + 60);
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << y << "\" viewBox=\"0 0 " << W << " "
    << y << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!opt.title.empty())
    o << "<text x=\"10\" y=\"24\" font-size=\"16\">" << esc(opt.title) << "</text>\n";
  o << body.str() << "</svg>\n";
  return o.str();
}

std::string svg_to_png(const std::string& svg, const std::string& png) {
  namespace fs = std::filesystem;
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::pair<const char*, std::string> tools[] = {
      {"rsvg-convert", "rsvg-convert -o " + quote(png) + " " + quote(svg)},
      {"inkscape", "inkscape " + quote(svg) + " --export-type=png --export-filename=" + quote(png)},
      {"convert", "convert " + quote(svg) + " " + quote(png)},
  };
  for (const auto& [name, cmd] : tools) {
    std::error_code ec;
    fs::remove(png, ec);
    const std::string probe = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) continue;
    if (std::system((cmd + " > /dev/null 2>&1").c_str()) != 0) continue;
    std::ifstream f(png, std::ios::binary);
    char sig[8] = {};
    if (f.read(sig, 8) && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G') return name;
  }
  std::error_code ec;
  fs::remove(png, ec);
  return "";
}

std::vector<std::pair<std::string, std::string>> statistic_notes(const DesignSpec& design) {
  std::vector<std::pair<std::string, std::string>> notes;
  auto note = [](const ResidualEvaluation& e, Index p) -> std::string {
    if (e.kind == EvaluationKind::chi2)
      return format_double("chi-square window sum |r|^2, %g samples", static_cast<double>(e.window)) +
             format_double(" (%g dof)", static_cast<double>(e.window) * static_cast<double>(p));
    if (e.kind == EvaluationKind::cusum) return format_double("two-sided CUSUM max(g+, g-), nu %g", e.nu);
    if (e.kind == EvaluationKind::glr && e.profile.size())
      return "GLR of a " + e.shape + " of " + e.fault + format_double(", window %g", static_cast<double>(e.window));
    if (e.kind == EvaluationKind::glr) return format_double("GLR of a mean change, window %g", static_cast<double>(e.window));
    return {};
  };
  for (const ResidualGeneratorSpec& g : design.generators) {
    const std::string n = note(g.evaluation, g.system.num_outputs());
    if (!n.empty()) notes.emplace_back(g.name, n);
  }
  for (const ObserverSpec& o : design.observers)
    for (Index j = 0; j < o.system.num_outputs(); ++j) {
      const std::string n = note(o.evaluation, 1);
      const std::string fault = o.faults.empty() ? o.system.outputs().at(static_cast<std::size_t>(j)).name
                                                 : o.faults.at(static_cast<std::size_t>(j));
      if (!n.empty()) notes.emplace_back(o.name + "." + fault, n);
    }
  return notes;
}

}  // namespace fdi
