#include "fdi/selection/select_study.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "fdi/analysis/minimal_plant.h"
#include "fdi/core/input_error.h"
#include "fdi/selection/dc_blindness.h"
#include "fdi/selection/generator_tuning.h"
#include "fdi/selection/residual_selection.h"
#include "fdi/synthesis/fault_normalisation.h"

namespace fdi {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::optional<SelectRank> select_rank_from_string(std::string_view s) {
  for (SelectRank r : {SelectRank::gamma, SelectRank::margin, SelectRank::noise_margin, SelectRank::gap})
    if (s == to_string(r)) return r;
  return std::nullopt;
}

StateSpace design_plant(const Model& model) { return minimal_plant(model); }

FaultPlant selection_plant(const Model& model, const std::vector<double>& output_scale) {
  const StateSpace plant = design_plant(model);
  if (output_scale.empty()) return fault_plant(plant);
  if (static_cast<Index>(output_scale.size()) != plant.num_outputs())
    throw std::invalid_argument("output_scale: " + std::to_string(output_scale.size()) + " values for " +
                                std::to_string(plant.num_outputs()) + " outputs");
  for (double v : output_scale)
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument("output_scale: every value must be positive and finite");
  return fault_plant(normalise_faults(plant, output_scale).scaled);
}

bool ranked_candidate(const CandidateResult& c) {
  return c.order >= 0 && (usable(c.status) || c.status == Status::unbounded);
}

double candidate_margin(const CandidateResult& c) {
  const RobustnessResult& r = c.robustness;
  if (c.order < 0 || c.generator.fault_dc_gain.size() != c.signature.size() || !(r.gamma >= 0)) return kNaN;
  return detection_margin(c.generator.fault_dc_gain, c.signature, r.gamma, r.exact).weakest;
}

NoiseMargin generator_noise_margin(const ResidualGenerator& g, const std::vector<int>& signature,
                                   const RobustnessResult& r, const NoiseSettings& n) {
  std::vector<double> peak(r.inputs.size(), 0.0), size(n.fault_size.size());
  for (std::size_t i = 0; i < r.inputs.size(); ++i) {
    const auto it = n.input_peak.find(r.inputs[i]);
    if (it != n.input_peak.end()) peak[i] = it->second;
  }
  for (std::size_t j = 0; j < size.size(); ++j) size[j] = n.fault_size[j] / n.fault_unit[j];
  const double b = r.input_gain.size() == peak.size() ? box_peak(r.input_gain, peak, r.exact)
                                                      : std::numeric_limits<double>::infinity();
  const NoiseStd sr = residual_noise_std(g.Q, n.noise_std, n.ts);
  if (!usable(sr.status)) {
    NoiseMargin none;
    none.status = sr.status;
    none.message = sr.message;
    none.margin.weakest = kNaN;
    return none;
  }
  return noise_margin(g.fault_dc_gain, signature, size, b, sr.value, n.kappa);
}

SelectStudy select_study(const Model& model, const FaultPlant& fp, const BatchResult& batch, const SelectOptions& options) {
  SelectStudy st;
  const BatchOptions& opt = options.batch;
  const std::size_t nc = batch.candidates.size();
  const bool noisy = options.rank == SelectRank::noise_margin;
  const bool by_margin = options.rank != SelectRank::gamma;
  const bool by_gap = options.rank == SelectRank::gap;
  if (by_gap != opt.approximate)
    throw std::invalid_argument("select_study: rank gap goes with approximate candidates (BatchOptions::approximate) and only with them");
  for (const auto& c : batch.candidates)
    if (by_gap && c.robust_lmi)
      throw std::invalid_argument("select_study: robust LMI candidates are not ranked by gap (rank gap is for approximate candidates)");
  auto slot = [](const CandidateResult& c) { return static_cast<std::size_t>(c.index); };

  // The noise-aware margins. A candidate of a merged batch carries no generator; it is designed
  // again (deterministic: the Q of the batch). A candidate whose margin cannot be computed (e.g.
  // an unstable generator: infinite noise variance) is ranked last with the reason.
  st.noise.assign(nc, std::nullopt);
  st.noise_error.assign(nc, std::string());
  if (noisy) {
    bool any = false;
    std::string first_error;
    for (const auto& c : batch.candidates) {
      if (!ranked_candidate(c)) continue;
      ResidualGenerator g = c.generator;
      if (g.Q.num_inputs() == 0) {
        const DetectionResult d = exact_fault_detection(fp, candidate_options(fp, c.signature, c.index, opt.detection, opt.seed));
        if (!usable(d.status)) continue;
        g = d.generator;
      }
      NoiseMargin nm = generator_noise_margin(g, c.signature, c.robustness, options.noise);
      if (usable(nm.status)) {
        st.noise[slot(c)] = std::move(nm);
        any = true;
      } else {
        if (first_error.empty()) first_error = "candidate " + std::to_string(c.index + 1) + ": " + nm.message;
        st.noise_error[slot(c)] = std::move(nm.message);
      }
    }
    if (!any) {
      st.noise_margin_unavailable = true;
      st.message = "no candidate has a noise margin (" + first_error + ")";
      return st;
    }
  }
  // The margin the ranking uses: mu (detection_margin.h) or nu (noise_margin.h); NaN: none.
  auto rank_margin = [&](const CandidateResult& c) {
    if (by_gap) return c.figures ? c.figures->gap : kNaN;
    if (!noisy) return candidate_margin(c);
    const auto& n = st.noise[slot(c)];
    return n ? n->margin.weakest : kNaN;
  };
  st.margin.assign(nc, kNaN);
  st.dc_blind.assign(nc, {});
  for (const auto& c : batch.candidates) {
    const ResidualGenerator& g = c.generator;  // without both gains (a hand-made candidate): not judged
    if (ranked_candidate(c) && g.fault_dc_gain.size() == c.signature.size() && g.fault_gain.size() == c.signature.size())
      st.dc_blind[slot(c)] = dc_blind_faults(c.signature, g.fault_dc_gain, g.fault_gain);
  }
  std::vector<Signature> S;
  std::vector<double> gamma, margin;
  std::vector<Index> usable_idx;  // candidate index of each row of S
  for (const auto& c : batch.candidates)
    if (ranked_candidate(c) && (options.keep_dc_blind || st.dc_blind[slot(c)].empty())) {
      st.margin[slot(c)] = rank_margin(c);
      S.push_back(c.signature);
      gamma.push_back(c.robustness.gamma);
      margin.push_back(st.margin[slot(c)]);
      usable_idx.push_back(c.index);
    }
  if (S.empty()) {
    std::size_t blind = 0;
    for (const auto& c : batch.candidates) blind += ranked_candidate(c) && !st.dc_blind[slot(c)].empty();
    st.message = "no candidate could be designed and ranked";
    if (blind > 0)
      st.message += ": " + std::to_string(blind) +
                    (blind == 1 ? " candidate is" : " candidates are") +
                    " blind at DC to a fault of the signature (--keep-dc-blind ranks them)";
    return st;
  }
  auto to_candidates = [&](const std::vector<Index>& rows) {
    std::vector<Index> r;
    for (Index i : rows) r.push_back(usable_idx[static_cast<std::size_t>(i)]);
    return r;
  };
  const SelectionResult rob = by_margin ? margin_selection(S, margin, gamma) : robust_selection(S, gamma);
  const SelectionResult greedy = greedy_selection(S, gamma);
  st.selected = to_candidates(rob.selected);
  st.greedy_selected = to_candidates(greedy.selected);
  st.ranking = to_candidates(rob.ranking);
  st.removed = to_candidates(rob.removed);
  st.isolation = rob.isolation;
  st.greedy_isolation = greedy.isolation;
  st.classes = isolability_classes(rob.isolation);
  st.rank_of.assign(nc, -1);
  for (std::size_t k = 0; k < st.ranking.size(); ++k) st.rank_of[static_cast<std::size_t>(st.ranking[k])] = static_cast<Index>(k);

  // Re-design the selected candidates (deterministic: the same Q as in the batch), tune, re-rank.
  // A selected candidate that cannot be had again fails the study.
  auto stop = [&st](const CandidateResult& c, const std::string& why) {
    st.message = "candidate " + std::to_string(c.index + 1) + ": " + why;
    st.generators.clear();
    st.tuning.clear();
    return st;
  };
  for (std::size_t s = 0; s < st.selected.size(); ++s) {
    const CandidateResult& c = batch.candidates[static_cast<std::size_t>(st.selected[s])];
    if (by_gap) {
      ApproximateResult a = approximate_fault_detection(fp, candidate_approximate_options(fp, c.signature, c.index, opt));
      if (!usable(a.status)) {
        st.message = "candidate " + std::to_string(c.index + 1) + ": " + a.message;
        st.generators.clear();
        st.tuning.clear();
        st.figures.clear();
        return st;
      }
      SelectTuning t;
      t.candidate = c.index;
      t.gamma_before = t.gamma_after = c.robustness.gamma;
      t.ratio_before = t.ratio_after = gain_ratio(a.generator.fault_gain, c.signature);
      t.message = "approximate filter: not tuned (its combination of the nullspace reaches the gap)";
      t.margin_before = t.margin_after = a.performance.gap;
      double beta = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < c.signature.size(); ++j)
        if (c.signature[j] && a.generator.fault_gain[j] < beta) {
          beta = a.generator.fault_gain[j];
          t.weakest_fault = static_cast<Index>(j);
        }
      st.tuning.push_back(std::move(t));
      st.figures.push_back(approximate_figures(a));
      a.generator.name = "r" + std::to_string(s + 1);
      st.generators.push_back(std::move(a.generator));
      continue;
    }
    if (c.robust_lmi) {
      // A robust LMI filter (robust_candidates.h): the batch's generator, not tuned (its gains are
      // the LMI's; another combination would void gamma_guaranteed); its gamma is the batch's.
      if (c.generator.Q.num_inputs() == 0) return stop(c, "the robust LMI filter is not in the batch");
      ResidualGenerator g = c.generator;
      SelectTuning t;
      t.candidate = c.index;
      t.gamma_before = t.gamma_after = c.robustness.gamma;
      t.ratio_before = t.ratio_after = gain_ratio(g.fault_gain, c.signature);
      t.message = "robust LMI filter: not tuned (its gains are the LMI's, which gamma_guaranteed certifies)";
      t.margin_before = t.margin_after = rank_margin(c);
      if (noisy) {
        const auto& n = st.noise[slot(c)];
        if (n) t.weakest_fault = n->margin.weakest_fault;
      } else {
        t.weakest_fault = detection_margin(g.fault_dc_gain, c.signature, c.robustness.gamma, c.robustness.exact).weakest_fault;
      }
      st.tuning.push_back(std::move(t));
      g.name = "r" + std::to_string(s + 1);
      st.generators.push_back(std::move(g));
      continue;
    }
    const DetectionOptions dopt = candidate_options(fp, c.signature, c.index, opt.detection, opt.seed);
    DetectionResult d = exact_fault_detection(fp, dopt);
    if (!usable(d.status)) return stop(c, d.message);
    ResidualGenerator g = d.generator;
    SelectTuning t;
    t.candidate = c.index;
    t.gamma_before = c.robustness.gamma;
    t.ratio_before = gain_ratio(g.fault_gain, c.signature);
    if (options.tune_budget > 0) {
      TuningOptions to;
      to.budget = options.tune_budget;
      TuningResult tr = tune_generator(fp, g, c.signature, dopt, to);
      t.tuned = true;
      t.free_parameters = tr.free_parameters;
      t.evaluations = tr.evaluations;
      t.improved = tr.improved;
      t.message = tr.message;
      // The tuning evens the H-inf gains; it must not make a fault of the signature blind at DC.
      if (tr.improved && !options.keep_dc_blind &&
          !dc_blind_faults(c.signature, tr.generator.fault_dc_gain, tr.generator.fault_gain).empty()) {
        t.improved = false;
        t.message = "tuned combination is blind at DC to a fault of its signature: candidate kept";
      }
      if (t.improved) g = std::move(tr.generator);
    }
    t.ratio_after = gain_ratio(g.fault_gain, c.signature);
    RobustnessOptions ro = opt.robustness;
    RobustnessResult after = robustness_gamma(model, g.Q, ro);
    // The ranking's margin of a (tuned) generator with its robustness; weakest NaN (and the
    // reason in `why`) when the noise margin cannot be computed (e.g. an unstable generator).
    auto margin_after = [&](const ResidualGenerator& x, const RobustnessResult& rr, std::string& why) {
      if (!noisy) return detection_margin(x.fault_dc_gain, c.signature, rr.gamma, rr.exact);
      NoiseMargin nm = generator_noise_margin(x, c.signature, rr, options.noise);
      if (!usable(nm.status)) why = nm.message;
      return nm.margin;  // weakest NaN when not usable
    };
    // Ranked by margin, the tuning (which evens the H-inf gains) must not lower the margin (nor
    // leave it unknown).
    std::string why;
    if (by_margin && t.improved && !(margin_after(g, after, why).weakest >= rank_margin(c))) {
      g = std::move(d.generator);
      after = c.robustness;
      t.improved = false;
      t.message = why.empty() ? "tuned combination has a smaller detection margin: candidate kept"
                              : "tuned combination has no noise margin (" + why + "): candidate kept";
      t.ratio_after = gain_ratio(g.fault_gain, c.signature);
    }
    t.gamma_after = after.gamma;
    t.margin_before = rank_margin(c);
    const DetectionMargin ma = margin_after(g, after, why);
    t.margin_after = ma.weakest;
    t.weakest_fault = ma.weakest_fault;
    st.tuning.push_back(std::move(t));
    g.name = "r" + std::to_string(s + 1);
    st.generators.push_back(std::move(g));
  }
  st.status = Status::solved;
  st.message.clear();
  return st;
}

std::string pole_note(const PoleSpec& p) {
  std::string s;
  for (const Complex& z : p.poles) {
    char b[64];
    std::snprintf(b, sizeof b, "%s%g", s.empty() ? ", poles " : ",", z.real());
    s += b;
    if (z.imag() != 0) {
      std::snprintf(b, sizeof b, "%+gj", z.imag());
      s += b;
    }
  }
  if (p.sdeg != 0.0) {
    char b[64];
    std::snprintf(b, sizeof b, ", sdeg %g", p.sdeg);
    s += b;
  }
  return s;
}

}  // namespace fdi
