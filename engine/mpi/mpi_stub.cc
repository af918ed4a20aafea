// A build without MPI: RunDistributed refuses (engine/mpi/mpi_executor.h).
#include <stdexcept>

#include "engine/mpi/mpi_executor.h"

namespace kickbench::engine {

bool MpiAvailable() { return false; }

int RunDistributed(const MpiRunOptions&, const std::function<int(const Executor&)>&,
                   const std::function<std::unique_ptr<TrialSource>()>&) {
  throw std::invalid_argument(
      "option --mpi: expected a build with MPI, got one without (install libopenmpi-dev and openmpi-bin, "
      "scripts/install_deps.sh, and configure again)");
}

}  // namespace kickbench::engine
