// A build without MPI: RunDistributed and RunEverywhere refuse (engine/mpi/mpi_executor.h).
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

int RunEverywhere(const MpiRunOptions& options, const std::function<std::string()>&,
                  const std::function<int(const harness::TaskMap&, bool)>&) {
  return RunDistributed(options, {}, {});
}

}  // namespace kickbench::engine
