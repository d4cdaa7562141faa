// Timing for the ratio benchmarks of bench/analysis and bench/nullspace: thread CPU time,
// minimum over repeats (the least disturbed run on a shared machine), with the number of
// repeats chosen so that each measurement takes about `budget` seconds.
#pragma once

#include <algorithm>
#include <ctime>
#include <limits>

namespace fdi::bench {

inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Minimum time of one call of f over at least `min_reps` calls and about `budget` seconds.
template <class F>
double min_time(F&& f, double budget = 0.3, int min_reps = 3, int max_reps = 1000) {
  double best = std::numeric_limits<double>::infinity(), spent = 0.0;
  for (int k = 0; k < max_reps && (k < min_reps || spent < budget); ++k) {
    const double t0 = cpu_seconds();
    f();
    const double dt = cpu_seconds() - t0;
    best = std::min(best, dt);
    spent += dt;
  }
  return best;
}

}  // namespace fdi::bench
