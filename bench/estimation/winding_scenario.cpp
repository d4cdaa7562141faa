// The seed-003 scenario (MODELS.md 4.5): Omega2 sensor bias of 10 % of its steady state from k = 300,
// unit steps at k = 50, 100, 150, 20 dB output noise. Detection and isolation delays of the fault
// run and the false-alarm rate over fault-free runs, for ELS and plain RLS, with the five sets
// (Table 2) and with Es1-Es3 (Table 1).
//   winding_scenario [RUNS=100] [SEED0=1000]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fdi/estimation/diagnosis.h"
#include "winding_plant.h"

using namespace fdi;
using namespace fdi::estimation;

namespace {

struct Outcome {
  long detect = -1;       // first sample >= onset with a detection
  long isolate = -1;      // first sample >= onset where the candidates are exactly {Omega2}
  long isolate_hold = -1; // from this sample on, Omega2 stays the only candidate to the end
  double share = 0;       // share of the samples after onset where {Omega2} is the candidate set
  long false_before = 0;  // samples with a detection before the onset (after warmup)
  std::vector<std::string> last;  // candidates at the end
};

Outcome run(const EstimationSpec& s, const SignalLog& log, long onset) {
  Outcome o;
  const std::size_t omega2 = 1;
  long k = 0, good = 0, after = 0;
  run_diagnosis(s, log, "log", [&](const Diagnosis& d) {
    const bool only = d.candidates().size() == 1 && d.candidates()[0] == omega2;
    if (k < onset) {
      if (d.symptoms_active() && d.detected()) ++o.false_before;
    } else {
      ++after;
      if (o.detect < 0 && d.detected()) o.detect = k;
      if (o.isolate < 0 && only) o.isolate = k;
      if (only) {
        ++good;
        if (o.isolate_hold < 0) o.isolate_hold = k;
      } else {
        o.isolate_hold = -1;
      }
    }
    if (k + 1 == log.time.size()) {
      o.last.clear();
      for (std::size_t c : d.candidates()) o.last.push_back(d.spec().faults()[c].name);
    }
    ++k;
  });
  o.share = after ? static_cast<double>(good) / static_cast<double>(after) : 0;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 100;
  const unsigned seed0 = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1000u;
  const EstimationSpec base = EstimationSpec::load(FDI_SOURCE_DIR "/designs/winding/estimation.toml");
  const long onset = 300;
  const Matrix u = test::step_inputs(501);
  const test::Fault fault{"f_Omega2", 0.0999988, onset};
  std::printf("seed-003 scenario: Omega2 sensor bias 0.1 * 0.999988 from k = 300, 20 dB SNR, %d fault-free runs\n", runs);
  std::printf("warmup %.0f s, threshold_factor %.1f, short forgetting %.3f\n", base.options().warmup,
              base.options().threshold_factor, base.options().short_forgetting);
  std::printf("%-6s %-7s | %-8s %-8s %-8s %-6s %-22s | %-10s %-10s\n", "method", "sets", "detect", "isolate", "held",
              "share", "candidates at k=500", "FA runs", "FA samples");
  for (Method m : {Method::els, Method::rls}) {
    for (int table = 2; table >= 1; --table) {
      EstimationSpec s = table == 2 ? base : base.with_sets({"Es1", "Es2", "Es3"});
      s.options().method = m;
      // Fault run: the median over the same seeds as the fault-free runs, and the first seed.
      std::vector<long> det, iso;
      Outcome first;
      long fa_runs = 0, fa_samples = 0, total = 0;
      for (int r = 0; r < runs; ++r) {
        const SignalLog lf = test::winding_log(u, 1.0, fault, seed0 + static_cast<unsigned>(r));
        const Outcome of = run(s, lf, onset);
        if (r == 0) first = of;
        det.push_back(of.detect < 0 ? 100000 : of.detect - onset);
        iso.push_back(of.isolate < 0 ? 100000 : of.isolate - onset);
        const SignalLog l0 = test::winding_log(u, 1.0, {}, seed0 + static_cast<unsigned>(r));
        long k = 0, bad = 0;
        run_diagnosis(s, l0, "log", [&](const Diagnosis& d) {
          if (d.symptoms_active()) {
            ++total;
            if (d.detected()) ++bad;
          }
          ++k;
        });
        fa_runs += bad > 0;
        fa_samples += bad;
      }
      std::sort(det.begin(), det.end());
      std::sort(iso.begin(), iso.end());
      std::string cands;
      for (const auto& c : first.last) cands += (cands.empty() ? "" : ",") + c;
      auto show = [](long v) { return v >= 100000 ? std::string("never") : std::to_string(v); };
      std::printf("%-6s %-7s | %-8s %-8s %-8s %-6.2f %-22s | %-10s %-10s\n", m == Method::els ? "ELS" : "RLS",
                  table == 2 ? "Es1-Es5" : "Es1-Es3", show(first.detect < 0 ? 100000 : first.detect - onset).c_str(),
                  show(first.isolate < 0 ? 100000 : first.isolate - onset).c_str(),
                  show(first.isolate_hold < 0 ? 100000 : first.isolate_hold - onset).c_str(), first.share, cands.c_str(),
                  (std::to_string(fa_runs) + "/" + std::to_string(runs)).c_str(),
                  (std::to_string(fa_samples) + "/" + std::to_string(total)).c_str());
      std::printf("       median over %d runs: detection delay %s, isolation delay %s (samples)\n", runs,
                  show(det[det.size() / 2]).c_str(), show(iso[iso.size() / 2]).c_str());
    }
  }
  return 0;
}
