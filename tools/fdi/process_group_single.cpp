// One process (fdi built without FDI_MPI): process_group.h for a group of size 1.
#include <stdexcept>

#include "process_group.h"

namespace fdi::cli::group {

void start(int*, char***) {}
void stop() {}
int rank() { return 0; }
int size() { return 1; }
bool settled() { return false; }
Outcome agree(const Outcome& mine) { return mine; }
std::string broadcast(const std::string& text) { return text; }
Outcome dispatch(std::size_t, std::size_t, const ChunkCompute&, std::vector<std::string>&,
                 const std::function<void(std::size_t)>&) {
  throw std::logic_error("group::dispatch: a single process has no ranks to hand work to");
}

}  // namespace fdi::cli::group
