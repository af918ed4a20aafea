// Runs a command's trials on the ranks of an MPI job (OpenMPI; docs/mpi.md). Every rank
// starts the same command line (`mpirun -np 4 build/kickbench run SUITE.toml --mpi`):
//   - rank 0 runs the command itself with an MPI executor (engine::Executor): every
//     Executor::Run hands its trials out by index, on request, one trial per free thread of
//     any rank (dynamic load balancing: kicks that fall end early and their rank asks for the
//     next), runs them on its own threads too, and gathers the outcomes (engine/wire.h: every
//     field, doubles as raw bits) in index order, so every file it writes is byte-identical
//     to a single process's. Only rank 0 writes files and prints.
//   - every other rank rebuilds the trials it is sent from the same inputs (a TrialSource:
//     suite, robot, data files; their fingerprint must equal rank 0's, and each trial's seed),
//     runs them on `threads` threads and sends the outcomes back, until rank 0 is done. It
//     writes nothing and prints nothing but its own fatal error.
// Faults: a rank that dies ends the job (mpirun's default; without it the silence of a peer
// for `timeout_s` does, with a one-line error and MPI_Abort), never a hang; what rank 0 had
// staged stays staged, as after a killed single process (engine/runner.h: the rerun resumes,
// with any number of ranks). On SIGTERM (mpirun's way of ending the job when a rank died,
// or Slurm's scancel), rank 0 says so in one line before it exits.
//
// This header does not include mpi.h; a build without MPI has the same functions, and
// RunDistributed refuses with a one-line input error.
#pragma once

#include <functional>
#include <memory>

#include "engine/executor.h"
#include "engine/trial_source.h"
#include "harness/task_map.h"

namespace kickbench::engine {

// Whether this build has MPI (CMake found it).
bool MpiAvailable();

struct MpiRunOptions {
  int threads = 0;  // trial threads per rank (0: the cores this rank may use)
  // How long a peer may stay silent (ranks exchange a keep-alive every 2 s) before the job is
  // aborted; KICKBENCH_MPI_TIMEOUT_S in the environment overrides it.
  double timeout_s = 30.0;
};

// The command `lead` on rank 0 with the MPI executor, the trial service on the other ranks
// (each calls `source()` and Prepare); returns the process's exit status: `lead`'s on rank 0,
// 0 on the others (rank 0's status is the job's; rank 0 reports their input errors). Call it
// once per process. Throws (on rank 0 only) what `lead` or `source()` threw, after every rank
// has stopped; std::invalid_argument when MPI is not built or the timeout is not a positive
// number.
int RunDistributed(const MpiRunOptions& options, const std::function<int(const Executor&)>& lead,
                   const std::function<std::unique_ptr<TrialSource>()>& source);

// The other way to share work, for the motor experiments (harness/task_map.h), whose tasks are
// few and of equal cost: every rank runs `body` (the whole command, SPMD) with a TaskMap that
// runs task i on rank i mod size (on `threads` TBB threads) and gives every rank every
// result (an all-gather that ends the job with one line when a peer has not joined it within
// `timeout_s` plus twice this rank's own share's time: a peer that died or hangs). So every
// rank computes the same results; `lead` is true on rank 0 only, which alone writes and
// prints. `fingerprint()` (the inputs each rank read: binary, robot, data files) must be the
// same on every rank, or rank 0 throws std::invalid_argument before `body` runs. An error on
// rank 0 is thrown there after every rank has stopped; another rank's ends the job with its
// one line. Returns rank 0's status (0 on the others).
int RunEverywhere(const MpiRunOptions& options, const std::function<std::string()>& fingerprint,
                  const std::function<int(const harness::TaskMap& tasks, bool lead)>& body);

}  // namespace kickbench::engine
