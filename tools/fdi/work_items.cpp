#include "work_items.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <exception>
#include <mutex>
#include <thread>

#include "cli.h"
#include "process_group.h"

namespace fdi::cli {
namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Positions first..last-1 of `items` on `threads` threads; the exception of the lowest failing
// position is rethrown, as in a run on one thread: positions above the lowest failure seen so far
// are not started, those below it still are (one of them may fail first).
std::vector<std::string> compute_range(const std::vector<std::size_t>& items, std::size_t first, std::size_t last,
                                       unsigned threads,
                                       const std::function<std::string(std::size_t, unsigned)>& compute,
                                       const std::function<void()>& one_done) {
  std::vector<std::string> out(last - first);
  std::vector<std::exception_ptr> errors(last - first);
  std::atomic<std::size_t> next{first};
  std::atomic<std::size_t> lowest_failed{last};  // the lowest failing position so far (last: none)
  std::mutex mu;
  auto worker = [&](unsigned t) {
    for (;;) {
      const std::size_t p = next.fetch_add(1);
      if (p >= last || p > lowest_failed.load()) return;
      try {
        out[p - first] = compute(items[p], t);
      } catch (...) {
        errors[p - first] = std::current_exception();
        std::size_t seen = lowest_failed.load();
        while (p < seen && !lowest_failed.compare_exchange_weak(seen, p)) {
        }
        return;
      }
      if (one_done) {
        std::lock_guard<std::mutex> lock(mu);
        one_done();
      }
    }
  };
  const unsigned n = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, last - first)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < n; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

void settle(const Outcome& mine) {
  const Outcome all = group::agree(mine);
  if (all.code != 0) throw SettledFailure{all};
}

}  // namespace

Shard parse_shard(const std::string& s) {
  Shard r;
  const auto slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    r.k = std::stoi(s.substr(0, slash), &a);
    r.n = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw UsageError("--shard: expected k/N (e.g. 1/4), found '" + s + "'");
  }
  if (r.n < 1 || r.k < 1 || r.k > r.n) throw UsageError("--shard: need 1 <= k <= N, found '" + s + "'");
  return r;
}

namespace {
// FDI_PROGRESS=1 asks for the line where standard error is not a terminal (mpirun's pipe: `mpirun
// -x FDI_PROGRESS=1 ...`, a batch job's log).
bool progress_asked() {
  const char* v = std::getenv("FDI_PROGRESS");
  return v != nullptr && std::string(v) == "1";
}
}  // namespace

ProgressLine::ProgressLine(std::string what, std::size_t total, bool enabled)
    : what_(std::move(what)),
      total_(total),
      enabled_(enabled && group::rank() == 0 && (isatty(STDERR_FILENO) != 0 || progress_asked())),
      start_(now_seconds()) {}

ProgressLine::~ProgressLine() {
  if (enabled_ && last_ >= 0) std::fprintf(stderr, "\n");
}

void ProgressLine::update(std::size_t done) {
  if (!enabled_) return;
  const double t = now_seconds();
  if (done < total_ && last_ >= 0 && t - last_ < 0.2) return;  // at most 5 lines a second
  last_ = t;
  const double elapsed = t - start_, rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  std::fprintf(stderr, "\r  %s %zu/%zu, %.3g/s, ETA %.0f s   ", what_.c_str(), done, total_, rate, eta);
  std::fflush(stderr);
}

ItemResults run_items(std::size_t count, const std::function<std::string(std::size_t, unsigned)>& compute,
                      const ItemOptions& o) {
  if (o.threads < 1) throw std::invalid_argument("run_items: threads must be >= 1");
  ItemResults r;
  for (std::size_t i = 0; i < count; ++i)
    if (o.shard.owns(i)) r.items.push_back(i);
  ProgressLine progress(o.what, r.items.size(), o.progress);
  std::size_t done = 0;
  if (group::size() == 1) {
    r.results = compute_range(r.items, 0, r.items.size(), o.threads, compute, [&] { progress.update(++done); });
    return r;
  }
  // MPI: every rank got here with its inputs read (else the agree fails), and with rank 0's work.
  settle({});
  const std::string fingerprint = group::broadcast(o.fingerprint);
  Outcome same;
  if (fingerprint != o.fingerprint)
    same = {2, "fdi: mpirun: rank " + std::to_string(group::rank()) +
                   ": the command's inputs or options differ from rank 0's (every rank must run the same command)"};
  settle(same);
  // Chunks of at least `threads` items, and about 8 per computing rank at the most, so that cheap
  // items (a Monte Carlo run: milliseconds) do not cost a message each.
  const std::size_t workers = static_cast<std::size_t>(group::size() - 1);
  const std::size_t chunk = std::max<std::size_t>(o.threads, r.items.size() / (8 * workers));
  const Outcome failure = group::dispatch(
      r.items.size(), chunk,
      [&](std::size_t first, std::size_t last) { return compute_range(r.items, first, last, o.threads, compute, {}); },
      r.results, [&](std::size_t d) { progress.update(d); });
  settle(failure);
  r.combine = group::rank() == 0;
  if (!r.combine) r.results.clear();
  return r;
}

}  // namespace fdi::cli
