// build/kickbench: the command line of the kickbench harness. See README.md and docs/cli.md.
#include "apps/command_line.h"

int main(int argc, char** argv) { return kickbench::apps::RunCommandLine(argc, argv); }
