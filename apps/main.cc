// build/kickbench: the command line of the kickbench harness. See README.md and docs/cli.md.
#include <csignal>

#include "apps/command_line.h"

int main(int argc, char** argv) {
  // Under a file-size limit (ulimit -f) a write beyond it raises SIGXFSZ, which would end the
  // process with a core dump; ignored, the write fails with EFBIG and the command reports a
  // one-line error, as on a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
  return kickbench::apps::RunCommandLine(argc, argv);
}
