// The processes one fdi command runs as: a single process, or the ranks of an MPI job
// (`mpirun -np N fdi ...`) when fdi is built with FDI_MPI and launched by mpirun. The MPI code
// is one translation unit (mpi/process_group_mpi.cpp); without FDI_MPI, process_group_single.cpp
// implements the same interface for one process.
//
// The rules every rank follows (main.cpp, work_items.cpp):
//  - every rank parses the command line and reads the inputs;
//  - the only collective calls are agree() and broadcast(), in the same order on every rank:
//    a rank that fails early goes straight to main's final agree(), which matches the agree() the
//    others make before the work is handed out, so a failure anywhere ends every rank;
//  - an agreed failure is the one of the lowest failing rank: rank 0 prints its line (the
//    single-process message), every rank exits with its code, and nothing is written;
//  - rank 0 hands out the work (dispatch()), combines the results in item order and writes the
//    outputs; the other ranks compute and write nothing.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace fdi::cli {

// How a command ended: its exit status and the one line it prints on stderr ("" on success).
struct Outcome {
  int code = 0;
  std::string line;
};

// main()'s mapping of an exception to an outcome (CONTRACTS.md section 2: 2 bad input, 1 numerical).
Outcome outcome_of(std::exception_ptr error);

// Thrown on every rank once the ranks agreed on a failure (main prints it on rank 0 and exits).
struct SettledFailure {
  Outcome outcome;
};

namespace group {

// MPI_Init when launched by mpirun (its environment: OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK)
// and built with FDI_MPI; otherwise nothing. stop() finalizes (idempotent).
void start(int* argc, char*** argv);
void stop();
int rank();
int size();
// Whether the ranks agreed on a failure already (main's final agree is then skipped).
bool settled();
// Collective: every rank gives its outcome; all return the outcome of the lowest failing rank
// (code 0 when none failed). A failure marks the group settled.
Outcome agree(const Outcome& mine);
// Collective: rank 0's text on every rank.
std::string broadcast(const std::string& text);

// The results of positions first..last-1 of a work list, one text each (may throw).
using ChunkCompute = std::function<std::vector<std::string>(std::size_t first, std::size_t last)>;
// Collective over size() > 1 ranks: rank 0 hands out chunks of at most `chunk` consecutive
// positions of 0..count-1 to the other ranks as they ask for work (dynamic load balancing),
// gathers their results into `results` (one per position) and calls progress(done) as they
// arrive; the other ranks compute the chunks they are given. Returns this rank's failure (an
// exception from compute, as outcome_of gives it; rank 0 then stops handing out work), to be
// agreed on by the caller.
Outcome dispatch(std::size_t count, std::size_t chunk, const ChunkCompute& compute, std::vector<std::string>& results,
                 const std::function<void(std::size_t done)>& progress);

}  // namespace group
}  // namespace fdi::cli
