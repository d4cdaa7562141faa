// Singular-value (sigma) plots of the maps of a plant or of a design's residual generators
// (`fdi plot --sigma`, fdi.plot_sigma):
//
//   plant_sigma   sigma_i(G_g(jw)) of each input group g in {u, d, w, f} of the model at its
//                 nominal point: one panel per group, curve "Gu", "Gd", "Gw", "Gf".
//   design_sigma  for each residual generator r = Q [y; u] of a design, its internal form
//                 R = Q [Gu Gd Gw Gf; I 0 0 0] (internal_forms, fdi/synthesis/performance.h: series
//                 connection and minimal realization, the blocks fdi performance measures):
//                   "Rf"   one curve per plant fault j, |Rf_j(jw)|_2 (a column: one singular value),
//                   "Rw"   sigma_i(Rw(jw)), "Rd" sigma_i(Rd(jw)) when the plant has w / d inputs,
//                   "leak" the residual's uncertainty leak: max over the vertices D of the
//                          parameter box of sigma_max(G_rD(D)(jw)), G_rD = Q [Gu(D) Gd(D); I 0]
//                          (uncertainty_map, fdi/selection/robustness.h; Ho & Ossmann 2014,
//                          eqs. 8-9), pointwise in w: the envelope the robustness measure gamma
//                          is the H-inf norm of at one vertex. Only for models with uncertain
//                          parameters and generators in the model's domain (a discrete generator
//                          of a continuous model has no series connection with it).
//                 A discrete generator of a continuous model is compared with the model
//                 discretized at its sample time by the design's method (plant_in_domain_of),
//                 as fdi performance does.
//
// Method: FrequencyResponse (Hessenberg reduction once per map, O(n^2 m) per point,
// fdi/analysis/frequency_response.h), then the singular values of each G(jw) by one-sided
// Jacobi SVD (Eigen::JacobiSVD, the values only), in decreasing order. w on the stability
// boundary: s = jw, or z = exp(jw ts). A point at a pole gives +inf (written null in JSON).
//
// Frequency range (sigma_frequency_range): the characteristic frequencies are |lambda| of the
// finite poles of the plotted maps, of the plant and of each generator Q, and of the invariant
// zeros of the plotted maps (continuous; discrete: |log z| / ts, z != 0); those below
// `negligible` times the largest (integrators, rounding of a zero pole) are left out. Then
//     w_min = 10^(floor(log10 min) - 1),   w_max = 10^(ceil(log10 max) + 1)
// (one decade beyond the slowest and the fastest dynamics), [0.01, 100] rad/s when there is no
// characteristic frequency, and w_max <= pi / ts (Nyquist) for a discrete map (w_min then at
// most w_max / 100). `points` frequencies, logarithmically spaced, ends included.
// Cost: per map one Hessenberg reduction and `points` O(n^2 m + p m min(p, m)) evaluations; the
// leak one series connection per vertex (2^p of them, at most `max_vertices`).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/evaluation/plot.h"
#include "fdi/export/design_file.h"
#include "fdi/model/model_file.h"

namespace fdi {

// At most this many frequencies (`fdi plot --sigma --points`, fdi.plot_sigma points): each map
// holds min(p, m) x points doubles and the SVG a polyline point per frequency (docs/limits.md).
inline constexpr int kMaxSigmaPoints = 100'000;

struct SigmaOptions {
  double w_min = 0.0, w_max = 0.0;  // rad/s; both 0: sigma_frequency_range (else 0 < w_min < w_max)
  int points = 400;                 // frequencies (2 .. kMaxSigmaPoints)
  double negligible = 1e-8;         // characteristic frequencies below this times the largest are 0
  long max_vertices = 4096;         // leak: more vertices than this -> the first max_vertices of a
                                    // fixed stride through the 2^p (said in the panel's notes)
  std::vector<std::string> maps;    // which curves: Gu, Gd, Gw, Gf (plant) or Rf, Rw, Rd, leak
                                    // (design); empty: every one the model has
};

struct SigmaCurve {
  std::string map;     // "Gu", "Gd", "Gw", "Gf", "Rf", "Rw", "Rd", "leak"
  std::string input;   // the fault of an Rf curve, "" otherwise
  std::string label;   // "Rf f_r", "Rw", ...
  Matrix sigma;        // min(p, m) x points: the singular values at each frequency, decreasing
};

struct SigmaPanel {
  std::string name;                // the generator's name, or "plant Gu" ...
  std::vector<SigmaCurve> curves;
  std::vector<std::string> notes;  // e.g. "leak: no uncertain parameters"
};

struct SigmaData {
  Vector freqs;                    // rad/s, increasing
  bool discrete = false;           // some map is discrete (then freqs <= pi / ts)
  double ts = 0.0;                 // the smallest sample time of the discrete maps
  std::string range_rule;          // how [w_min, w_max] was chosen ("poles/zeros ..." or "given")
  std::vector<SigmaPanel> panels;
};

// [w_min, w_max] by the rule above, for the poles of `poles_of` and the invariant zeros of
// `zeros_of`; `negligible` <= 0: 1e-8.
std::pair<double, double> sigma_frequency_range(const std::vector<StateSpace>& poles_of,
                                                const std::vector<StateSpace>& zeros_of, double negligible = 0.0);

// The singular values of G at each frequency: min(p, m) x freqs.size() (+inf at a pole).
Matrix singular_values(const StateSpace& G, const Vector& freqs);

// InputError(model file, "inputs.<g>", ...) for a map of a group the model does not have;
// std::invalid_argument for an unknown map name or invalid options.
SigmaData plant_sigma(const Model& model, const SigmaOptions& options = {});

// InputError naming `design_file` and the key for a generator input that is not an output or
// control of the model (residual_generators[i].inputs[k]), a design fault that is not a model
// fault (faults[k]), a continuous generator of a discrete model or another sample time; and
// naming the model for a map of a group it does not have (inputs.w, inputs.d); for a design
// without residual generators (residual_generators).
SigmaData design_sigma(const DesignSpec& design, const std::string& design_file, const Model& model,
                       const SigmaOptions& options = {});

// One panel per SigmaPanel in the look of residual_plot_svg: log-log axes with decade ticks,
// "frequency [rad/s]" and "singular value" axis titles, a legend per panel; sigma_1 of a map
// solid, the smaller singular values dashed in the same colour; each curve is a <g> with a
// <title> "panel: label" and one <polyline> per singular value (values <= 0 or non-finite
// break the line; values below the panel's axis are not drawn: the axis spans at most
// 10^12 below the panel's largest value, the legend marks a curve that lies entirely below).
std::string sigma_svg(const SigmaData& data, const PlotOptions& options = {});

}  // namespace fdi
