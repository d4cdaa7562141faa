#include "fdi/synthesis/approximate_isolation.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/hinf_norm.h"

namespace fdi {
namespace {

// The plant with the named faults regrouped into w (an attenuated row's problem).
FaultPlant faults_as_noise(const FaultPlant& fp, const std::vector<std::string>& names) {
  Signals in = fp.plant.inputs();
  for (auto& s : in)
    if (s.group == "f" && std::find(names.begin(), names.end(), s.name) != names.end()) s.group = "w";
  StateSpace p = fp.plant;
  p.set_inputs(std::move(in));
  return fault_plant(p);
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
  return s;
}

// ||[Rf_j, j not in row]||_inf of the internal form (L-inf when unstable).
double off_row_gain(const StateSpace& Rf, const std::vector<int>& row) {
  std::vector<Index> off, rows(static_cast<std::size_t>(Rf.num_outputs()));
  std::iota(rows.begin(), rows.end(), Index{0});
  for (std::size_t j = 0; j < row.size(); ++j)
    if (!row[j]) off.push_back(static_cast<Index>(j));
  if (off.empty() || Rf.num_outputs() == 0) return 0.0;
  HinfOptions ho;
  ho.allow_unstable = true;
  return hinf_norm(Rf.subsystem(rows, off), ho).value;
}

// Q measured against the original plant with the row as its signature (attenuated rows).
void remeasure(const FaultPlant& fp, const std::vector<int>& row, const ApproximateOptions& o, ApproximateResult& r) {
  ResidualGenerator& rg = r.generator;
  internal_form(fp, rg, o.tol);
  PerformanceOptions po;
  po.freqs = o.freqs;
  po.tol = o.tol;
  r.performance = generator_performance(fp, rg.Q, row, po);
  rg.signature = row;
  rg.strong_signature = row;
  rg.fault_gain = r.performance.fault_gain;
  rg.fault_dc_gain.assign(rg.fault_gain.size(), 0.0);
  if (const auto g0 = dc_gain(rg.Rf))
    for (Index j = 0; j < g0->cols(); ++j) rg.fault_dc_gain[static_cast<std::size_t>(j)] = g0->col(j).norm();
  rg.decoupling_residual = decoupling_residual(rg.Q, plant_to_reads(fp, decoupled_columns(fp, {})));
}

}  // namespace

ApproximateIsolationBank approximate_isolation_bank(const FaultPlant& fp, const std::vector<std::vector<int>>& S,
                                                    const ApproximateIsolationOptions& opt) {
  if (fp.nw == 0) throw std::invalid_argument("approximate_isolation_bank: the plant has no noise inputs (group w)");
  ApproximateIsolationBank bank;
  Status worst = Status::solved;
  for (std::size_t i = 0; i < S.size(); ++i) {
    const std::vector<int>& row = S[i];
    if (row.size() != fp.faults.size())
      throw std::invalid_argument("approximate_isolation_bank: row " + std::to_string(i + 1) + " has " +
                                  std::to_string(row.size()) + " entries for " + std::to_string(fp.faults.size()) + " faults");
    std::vector<std::string> detect, other;
    for (std::size_t j = 0; j < row.size(); ++j) (row[j] ? detect : other).push_back(fp.faults[j]);
    if (detect.empty()) throw std::invalid_argument("approximate_isolation_bank: row " + std::to_string(i + 1) + " detects no fault");
    ApproximateIsolationRow out;
    ApproximateOptions o = opt.base;
    o.detect = detect;
    o.decouple.clear();
    out.others = other.empty() ? "none" : "decoupled";
    bool attenuate = opt.attenuate_other && !other.empty();
    if (!attenuate) {
      o.decouple = other;
      out.result = approximate_fault_detection(fp, o);
      if (!usable(out.result.status) && !other.empty()) {
        out.decoupling_failure = out.result.message;
        attenuate = true;
      }
    }
    if (attenuate) {
      o.decouple.clear();
      const FaultPlant fpa = faults_as_noise(fp, other);
      ApproximateResult ra = approximate_fault_detection(fpa, o);
      out.others = "attenuated";
      if (usable(ra.status)) {
        out.gap_combined = ra.performance.gap;
        remeasure(fp, row, o, ra);
        ra.suboptimal = true;
        ra.status = Status::solved_inaccurate;
        ra.message = "the faults " + joined(other) + " are attenuated with w, not decoupled" +
                     (out.decoupling_failure.empty() ? std::string(" (--attenuate-other)")
                                                     : " (exact decoupling: " + out.decoupling_failure + ")") +
                     (ra.message.empty() ? "" : "; " + ra.message);
      }
      out.result = std::move(ra);
    }
    if (usable(out.result.status)) {
      out.gamma_other = off_row_gain(out.result.performance.forms.Rf, row);
      if (out.others == "decoupled" || out.others == "none") out.gap_combined = out.result.performance.gap;
    } else {
      bank.message += (bank.message.empty() ? "" : "; ") + ("row " + std::to_string(i + 1) + ": " + out.result.message);
      worst = Status::no_solution;
    }
    out.result.generator.name = "r" + std::to_string(i + 1);
    if (worst == Status::solved && out.result.status != Status::solved) worst = Status::solved_inaccurate;
    bank.rows.push_back(std::move(out));
  }
  bank.status = worst;
  return bank;
}

}  // namespace fdi
