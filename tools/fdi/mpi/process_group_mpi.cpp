// The ranks of an MPI job (FDI_MPI): process_group.h over MPI_COMM_WORLD. The only translation
// unit that includes <mpi.h>.
//
// MPI starts only when the process was launched by mpirun (OpenMPI's OMPI_COMM_WORLD_SIZE, PMIx's
// PMIX_RANK or PMI's PMI_RANK in the environment): `fdi` run by hand does not touch MPI beyond
// linking it. Threads: MPI_THREAD_FUNNELED, the main thread alone calls MPI while the worker
// threads of a rank compute (work_items.cpp).
//
// dispatch(), rank 0 <-> rank r (byte messages on MPI_COMM_WORLD):
//   r -> 0  kResult  [u64 first][u64 n]([u64 length][bytes]) x n   (n = 0: the first request)
//   r -> 0  kFailed  (empty: its outcome follows in the caller's agree())
//   0 -> r  kWork    [u64 first][u64 last]
//   0 -> r  kStop    (empty)
// A message is at most INT_MAX bytes (MPI counts are int): a chunk's results must fit.
#define OMPI_SKIP_MPICXX 1  // the C API only: no MPI C++ bindings (removed from MPI-3) to link
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "../process_group.h"

namespace fdi::cli::group {
namespace {

enum Tag : int { kResult = 1, kFailed = 2, kWork = 3, kStop = 4 };

struct State {
  bool active = false, settled = false, stopped = false;
  int rank = 0, size = 1;
};
State& state() {
  static State s;
  return s;
}

void put(std::string& b, std::uint64_t v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); }
std::uint64_t get(const std::string& b, std::size_t& at) {
  if (at + sizeof(std::uint64_t) > b.size()) throw std::logic_error("process group: truncated message");
  std::uint64_t v;
  std::memcpy(&v, b.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

void send(const std::string& bytes, int to, int tag) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("process group: a message of " + std::to_string(bytes.size()) + " bytes exceeds MPI's int count");
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// The next message from `from` (MPI_ANY_SOURCE for any): its bytes, source and tag. Polled with
// 1 ms sleeps, not MPI_Probe: OpenMPI's blocking probe spins a core, which the computing ranks of
// an oversubscribed node need (measured: -np 2 on 2 busy cores took 2.4x one process's time).
std::string receive(int from, int& source, int& tag) {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::string b(static_cast<std::size_t>(n), '\0');
  MPI_Recv(b.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  source = st.MPI_SOURCE;
  tag = st.MPI_TAG;
  return b;
}

}  // namespace

void start(int* argc, char*** argv) {
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK") && !std::getenv("PMI_RANK")) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  State& s = state();
  s.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &s.size);
}

void stop() {
  State& s = state();
  if (!s.active || s.stopped) return;
  s.stopped = true;
  MPI_Finalize();
}

int rank() { return state().rank; }
int size() { return state().size; }
bool settled() { return state().settled; }

Outcome agree(const Outcome& mine) {
  State& s = state();
  if (!s.active || s.size == 1) {
    if (mine.code != 0) s.settled = true;
    return mine;
  }
  int failing = mine.code != 0 ? s.rank : INT_MAX;
  int lowest = INT_MAX;
  MPI_Allreduce(&failing, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (lowest == INT_MAX) return {};
  Outcome all = mine;
  int header[2] = {mine.code, static_cast<int>(mine.line.size())};
  MPI_Bcast(header, 2, MPI_INT, lowest, MPI_COMM_WORLD);
  all.code = header[0];
  all.line.resize(static_cast<std::size_t>(header[1]));
  MPI_Bcast(all.line.data(), header[1], MPI_CHAR, lowest, MPI_COMM_WORLD);
  s.settled = true;
  return all;
}

std::string broadcast(const std::string& text) {
  if (!state().active || state().size == 1) return text;
  std::string t = text;
  int n = static_cast<int>(t.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  t.resize(static_cast<std::size_t>(n));
  MPI_Bcast(t.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  return t;
}

Outcome dispatch(std::size_t count, std::size_t chunk, const ChunkCompute& compute, std::vector<std::string>& results,
                 const std::function<void(std::size_t)>& progress) {
  const State& s = state();
  if (s.size < 2) throw std::logic_error("group::dispatch: needs at least 2 ranks");
  chunk = std::max<std::size_t>(1, chunk);
  if (s.rank == 0) try {
    results.assign(count, std::string());
    std::size_t next = 0, done = 0;
    int active = s.size - 1;
    bool failed = false;
    while (active > 0) {
      int source = 0, tag = 0;
      const std::string m = receive(MPI_ANY_SOURCE, source, tag);
      if (tag == kFailed) {
        failed = true;  // the worker asks for nothing more; its outcome comes in the agree()
        --active;
        continue;
      }
      std::size_t at = 0;
      const std::size_t first = get(m, at), n = get(m, at);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t len = get(m, at);
        if (first + i >= count || at + len > m.size()) throw std::logic_error("process group: a result out of range");
        results[first + i].assign(m, at, len);
        at += len;
      }
      done += n;
      if (n && progress) progress(done);
      if (failed || next >= count) {
        send({}, source, kStop);
        --active;
      } else {
        std::string w;
        put(w, next);
        next = std::min(count, next + chunk);
        put(w, next);
        send(w, source, kWork);
      }
    }
    return {};
  } catch (...) {  // rank 0 cannot go on handing out work: end the job (the workers wait for it)
    const Outcome o = outcome_of(std::current_exception());
    std::cerr << o.line << "\n";
    MPI_Abort(MPI_COMM_WORLD, o.code ? o.code : 1);
  }
  std::string request;
  put(request, 0);
  put(request, 0);
  send(request, 0, kResult);
  for (;;) {
    int source = 0, tag = 0;
    const std::string m = receive(0, source, tag);
    if (tag == kStop) return {};
    std::size_t at = 0;
    const std::size_t first = get(m, at), last = get(m, at);
    // Computing, packing and sending in one try: a result too long for one message (send throws
    // length_error beyond INT_MAX bytes) is this worker's failure, reported to rank 0 as kFailed,
    // which would otherwise wait for it forever.
    try {
      const std::vector<std::string> out = compute(first, last);
      std::string r;
      put(r, first);
      put(r, out.size());
      for (const auto& x : out) {
        put(r, x.size());
        r += x;
      }
      send(r, 0, kResult);
    } catch (...) {
      send({}, 0, kFailed);
      return outcome_of(std::current_exception());
    }
  }
}

}  // namespace fdi::cli::group
