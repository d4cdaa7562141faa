// H-infinity norm and minimal realization benchmark (README.md beside this file).
//
// For n = 10, 50, 100, 200 (or the sizes given on the command line):
//   t_ref     one DGEEV (fdi::lapack::eigenvalues: eigenvalues only, with balancing) of a dense
//             random 2n x 2n matrix: the size of the Hamiltonian the H-inf iteration
//             decomposes at each level;
//   t_hinf    hinf_norm of a seeded random stable system (n states, 3 inputs, 2 outputs, with
//             feedthrough; tests/support/random_systems.h random_stable);
//   t_minreal minimal_realization of a seeded system in hidden Kalman form
//             (random_systems.h kalman_system: n/2 controllable-observable states, n/6 in
//             each of the three other parts, 5 inputs, 5 outputs), whose minimal order is known.
//             Five inputs and outputs make chains of width 5 (about n/7 staircase steps): with
//             width 2 or 3 the generator's uncontrollable part, hidden behind 30..60 steps, is
//             no longer numerically uncontrollable from n ~ 90..200 on (README.md).
// Each time is the minimum over repeats of thread CPU time, all measured in this run; one line
// per n on stdout: n, t_ref, t_hinf, ratio, t_minreal, ratio, plus a check of each result
// (H-inf iterations and status; minimal order found vs known). No timing is asserted.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/core/lapack.h"
#include "random_systems.h"

int main(int argc, char** argv) {
  using namespace fdi;
  std::vector<Index> sizes = {10, 50, 100, 200};
  if (argc > 1) {
    sizes.clear();
    for (int i = 1; i < argc; ++i) sizes.push_back(std::atol(argv[i]));
  }
  std::printf("# times: thread CPU seconds, minimum over repeats; ratio = t / t_ref (t_ref: one DGEEV of 2n x 2n)\n");
  std::printf("%5s %11s %11s %8s %11s %8s   %s\n", "n", "t_ref", "t_hinf", "ratio", "t_minreal", "ratio", "checks");
  for (const Index n : sizes) {
    test::Rng rng(1000 + static_cast<std::uint64_t>(n));
    const Matrix M = rng.normal(2 * n, 2 * n);
    CVector lambda;
    const double t_ref = bench::min_time([&] {
      if (!lapack::eigenvalues(M, lambda)) std::abort();
    });

    const StateSpace g = test::random_stable(rng, n, 3, 2, true);
    HinfResult h;
    const double t_hinf = bench::min_time([&] { h = hinf_norm(g); });

    const Index nco = n / 2, part = n / 6, rest = n - nco - 2 * part;
    test::Rng krng(7);
    const test::KalmanSystem k = test::kalman_system(krng, nco, part, part, rest, 5, 5);
    MinimalRealization mr;
    const double t_min = bench::min_time([&] { mr = minimal_realization(k.system); });

    std::printf("%5ld %11.3e %11.3e %8.2f %11.3e %8.2f   hinf: %d iterations, %s; minreal: order %ld (known %ld), margin %.1e\n",
                static_cast<long>(n), t_ref, t_hinf, t_hinf / t_ref, t_min, t_min / t_ref, h.iterations,
                std::string(to_string(h.status)).c_str(), static_cast<long>(mr.system.order()),
                static_cast<long>(nco), mr.margin);
    std::fflush(stdout);
  }
  return 0;
}
