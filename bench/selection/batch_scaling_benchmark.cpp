// The batch of `fdi select` on a generated problem (generate_problem.cpp): what one candidate
// costs, how the batch scales over threads and MPI ranks on this machine, and what the large case
// would take on 1 and on 64 cores.
//
//   batch_scaling_benchmark [--large] [--sample K] [--budget B] [--polish P] [--grid G] [--keep DIR]
//
// default  20 thermal zones, 12 faults, 6 uncertain parameters (generate_problem --zones 20
//          --faults 12 --actuators 4 --disturbances 5 --uncertain 6 --seed 1), select budgets
//          --budget 30 --polish 10 --grid 2 --tune-budget 0 (a short run: about 3 min on 2 cores);
// --large  30 zones, 16 faults, 10 uncertain parameters (--zones 30 --faults 16 --actuators 6
//          --disturbances 7 --uncertain 10 --seed 1), select's default budgets
//          (300/60, grid 3, i.e. the 2^10 vertices + the centre); only every K-th candidate is
//          timed (--sample, default 8) and no fdi select is run.
//
// Lines printed (ratios and projections, never asserted):
//  1. per-candidate cost (design + gamma, one thread, in this process: compute_candidate of
//     fdi/selection/candidate_batch.h) min / median / max seconds and the spread max/min, and the
//     serial part (the signature enumeration, before any candidate);
//  2. (default size) wall time of `fdi select` with --threads 1 and 2 (one process: 1 rank), and
//     with MPI (when fdi was built with FDI_MPI) `mpirun -np 2` x threads 1, 2; speed-ups against
//     the 1-thread run, and whether every run wrote the same design file byte for byte apart from
//     the provenance's creation time and command line (exit 1 if not);
//  3. the projected batch wall time on 1 and on 64 cores from the measured costs: 1 core = serial +
//     sum; 64 cores = serial + max(sum / 64, largest candidate) (a lower bound: perfect dynamic
//     balancing, no communication; the largest candidate bounds it below); the sum scaled by K
//     when sampled.
// The machine is shared (2 cores): the speed-ups are bounded by the other load.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/select_study.h"
#include "fdi/synthesis/achievable_signatures.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Args {
  bool large = false;
  int sample = 0;  // 0: 1 (default size) or 8 (--large)
  int budget = -1, polish = -1, grid = -1;
  std::string keep;
};

// A design file without its provenance's creation time and command line (the two lines that
// differ between runs of different options or launchers).
std::string design_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("\"created\":") == std::string::npos && line.find("\"command\":") == std::string::npos) text += line + "\n";
  return text;
}

// Runs a command (stdout to /dev/null), returns its wall time; exits on failure.
double timed(const std::string& cmd) {
  const auto t0 = Clock::now();
  const int rc = std::system((cmd + " > /dev/null").c_str());
  const double s = since(t0);
  if (rc != 0) {
    std::fprintf(stderr, "batch_scaling_benchmark: failed (%d): %s\n", rc, cmd.c_str());
    std::exit(1);
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it is measured, also into a file
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto value = [&](const char* name) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "batch_scaling_benchmark: %s: missing value\n", name);
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (s == "--large") a.large = true;
    else if (s == "--sample") a.sample = std::atoi(value("--sample").c_str());
    else if (s == "--budget") a.budget = std::atoi(value("--budget").c_str());
    else if (s == "--polish") a.polish = std::atoi(value("--polish").c_str());
    else if (s == "--grid") a.grid = std::atoi(value("--grid").c_str());
    else if (s == "--keep") a.keep = value("--keep");
    else {
      std::fprintf(stderr, "batch_scaling_benchmark: %s: unknown option\n", s.c_str());
      return 2;
    }
  }
  if (a.sample <= 0) a.sample = a.large ? 8 : 1;
  if (a.budget < 0) a.budget = a.large ? 300 : 30;
  if (a.polish < 0) a.polish = a.large ? 60 : 10;
  if (a.grid < 0) a.grid = a.large ? 3 : 2;

  const std::filesystem::path dir =
      a.keep.empty() ? std::filesystem::temp_directory_path() / ("fdi_batch_bench." + std::to_string(::getpid())) : std::filesystem::path(a.keep);
  std::filesystem::create_directories(dir);
  const std::string model_file = (dir / "problem.toml").string();
  const std::string size = a.large ? "--zones 30 --faults 16 --actuators 6 --disturbances 7 --uncertain 10 --seed 1"
                                   : "--zones 20 --faults 12 --actuators 4 --disturbances 5 --uncertain 6 --seed 1";
  timed(std::string(FDI_GENERATOR) + " " + size + " -o " + model_file);

  // 1. Per-candidate costs, one thread, in this process (the batch's jobs as run_batch runs them).
  const fdi::Model model = fdi::Model::load(model_file);
  auto t0 = Clock::now();
  const fdi::FaultPlant fp = fdi::selection_plant(model, {});
  const std::vector<std::vector<int>> S = fdi::achievable_signatures(fp).signatures;
  const double serial = since(t0);
  fdi::BatchOptions o;
  o.robustness.budget = a.budget;
  o.robustness.polish_budget = a.polish;
  o.robustness.grid = a.grid;
  std::vector<double> cost, designed;  // all timed candidates; those designed (order >= 0)
  for (std::size_t k = 0; k < S.size(); k += static_cast<std::size_t>(a.sample)) {
    t0 = Clock::now();
    const fdi::CandidateResult c = fdi::compute_candidate(model, fp, S[k], static_cast<fdi::Index>(k), o);
    cost.push_back(since(t0));
    if (c.order >= 0) designed.push_back(cost.back());
  }
  if (cost.empty()) {
    std::fprintf(stderr, "batch_scaling_benchmark: %s: no candidate signature\n", model_file.c_str());
    return 1;
  }
  double sum = 0.0;
  for (double c : cost) sum += c;
  const double cmin = *std::min_element(cost.begin(), cost.end()), cmax = *std::max_element(cost.begin(), cost.end());
  std::printf("problem: generate_problem %s: n = %lld, %zu faults, %zu candidate signatures\n", size.c_str(),
              static_cast<long long>(fp.plant.order()), fp.faults.size(), S.size());
  std::printf("select budgets: --budget %d --polish %d --grid %d --tune-budget 0\n", a.budget, a.polish, a.grid);
  std::printf("serial part (signature enumeration): %.3f s\n", serial);
  std::printf("per-candidate cost, %zu candidates timed (every %d-th): min %.4f s, median %.4f s, max %.4f s, "
              "spread max/min %.1f\n",
              cost.size(), a.sample, cmin, median(cost), cmax, cmax / cmin);
  if (!designed.empty()) {
    const double dmin = *std::min_element(designed.begin(), designed.end());
    const double dmax = *std::max_element(designed.begin(), designed.end());
    std::printf("  of them %zu designed (the others end at the design, no gamma search): min %.4f s, median %.4f s, "
                "max %.4f s, spread max/min %.1f\n",
                designed.size(), dmin, median(designed), dmax, dmax / dmin);
  }

  // 2. Speed-up of fdi select over threads and ranks (default size only).
  int status = 0;
  if (!a.large) {
    const std::string opts = " --budget " + std::to_string(a.budget) + " --polish " + std::to_string(a.polish) +
                             " --grid " + std::to_string(a.grid) + " --tune-budget 0";
    const auto select = [&](const std::string& launcher, int threads, const std::string& out) {
      return timed(launcher + std::string(FDI_EXECUTABLE) + " select " + model_file + opts + " --threads " +
                   std::to_string(threads) + " -o " + (dir / out).string());
    };
    const double t1 = select("", 1, "t1.json"), t2 = select("", 2, "t2.json");
    const std::string reference = design_text((dir / "t1.json").string());
    bool same = design_text((dir / "t2.json").string()) == reference;
    std::printf("fdi select, 1 process: 1 thread %.2f s, 2 threads %.2f s, speed-up %.2f\n", t1, t2, t1 / t2);
#if FDI_BENCH_MPI
    const std::string mpirun = std::string(FDI_MPIEXEC) + " --allow-run-as-root --oversubscribe -np ";
    for (int threads : {1, 2}) {  // 1 rank: the single-process runs above
      const std::string out = "r2t" + std::to_string(threads) + ".json";
      const double t = select(mpirun + "2 ", threads, out);
      same = same && design_text((dir / out).string()) == reference;
      std::printf("fdi select, mpirun -np 2, %d thread(s): %.2f s, speed-up over 1 process x 1 thread %.2f\n", threads,
                  t, t1 / t);
    }
#else
    std::printf("fdi select over MPI ranks: not measured (fdi built without FDI_MPI)\n");
#endif
    std::printf("every run wrote the same design file: %s\n", same ? "yes" : "NO");
    if (!same) status = 1;
  }

  // 3. Projection.
  const double total = sum * a.sample;
  const double p1 = serial + total, p64 = serial + std::max(total / 64.0, cmax);
  std::printf("projected batch wall time: 1 core %.1f s (%.2f h), 64 cores %.1f s (%.2f min): serial + max(sum/64 = "
              "%.1f s, largest candidate %.1f s), a lower bound; ratio %.1f\n",
              p1, p1 / 3600.0, p64, p64 / 60.0, total / 64.0, cmax, p1 / p64);
  if (a.keep.empty()) std::filesystem::remove_all(dir);
  return status;
}
