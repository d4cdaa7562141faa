// One batch of independent work items whose results are combined in item order: the candidates
// of `fdi select`, the Monte Carlo runs of `fdi thresholds` and `fdi evaluate`.
//
// Item i has everything it needs from its index (a candidate's seed is seed + i, a run's seed
// run_seed(seed, i)), so its result, a text (JSON), does not depend on where it is computed.
// Where: --shard k/N keeps the items with i % N == k - 1 (a job array: each task writes a part,
// `fdi merge` joins them, batch_parts.h); inside a process, --threads std::threads take the
// items in order from an atomic counter; under `mpirun -np P` (process_group.h) rank 0 hands out
// chunks of max(threads, items / (8 (P - 1))) consecutive items to ranks 1..P-1 as they ask
// (dynamic load balancing: candidates differ in cost by orders of magnitude), each computing its
// chunk with its threads.
// The combining process (the single process, or rank 0) gets every result of its shard in item
// order, so the output is the same bits for any N, P and thread count.
// Progress: a line on stderr (items done/total, rate, ETA) when stderr is a terminal, the
// command prints no JSON, and on rank 0 only.
// Errors: the exception of the lowest failing item (threads), or of the lowest failing rank (MPI),
// ends the batch; under MPI every rank then ends with it (SettledFailure).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace fdi::cli {

struct Shard {
  int k = 1, n = 1;  // shard k of n, 1 <= k <= n
  bool owns(std::size_t item) const { return static_cast<int>(item % static_cast<std::size_t>(n)) == k - 1; }
  bool sharded() const { return n > 1; }
};
// "k/N" (UsageError naming --shard otherwise).
Shard parse_shard(const std::string& text);

struct ItemOptions {
  unsigned threads = 1;      // per process, >= 1
  Shard shard;
  std::string what;          // "fdi thresholds: runs", for the progress line
  bool progress = false;     // a progress line (when stderr is a terminal or FDI_PROGRESS=1, on rank 0)
  // Identifies the work (command, options, input checksums): under MPI every rank must have
  // rank 0's (else exit 2 naming the rank).
  std::string fingerprint;
};

struct ItemResults {
  bool combine = true;                // false on MPI ranks other than 0: nothing to write
  std::vector<std::size_t> items;     // the shard's items, ascending
  std::vector<std::string> results;   // their results, in that order
};

// compute(item, thread) for the items 0..count-1 of the shard; thread < threads names the
// calling thread's scratch. Collective under MPI.
ItemResults run_items(std::size_t count, const std::function<std::string(std::size_t item, unsigned thread)>& compute,
                      const ItemOptions& options);

// The progress line (see above), also used by commands that run their own pool.
class ProgressLine {
 public:
  ProgressLine(std::string what, std::size_t total, bool enabled);
  ~ProgressLine();  // ends the line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  void update(std::size_t done);
  bool enabled() const { return enabled_; }

 private:
  std::string what_;
  std::size_t total_;
  bool enabled_;
  double start_, last_ = -1.0;
};

}  // namespace fdi::cli
