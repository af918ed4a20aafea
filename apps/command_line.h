// The whole `kickbench` command line as a function: main() calls it, and so does the
// command-line fuzz target (fuzz/cli_fuzz.cc), so both parse, run and report errors the same.
#pragma once

namespace kickbench::apps {

// Parses `argv` (argv[0] the program name) with every command registered and, if `run` is
// true, runs the command given. Returns the exit status: 0 success, 1 a check failed, 2 bad
// input (one line on stderr), 3 an internal error (any exception other than an input error).
// With `run` false a parsed command is not run and the status is 0.
int RunCommandLine(int argc, char** argv, bool run = true);

}  // namespace kickbench::apps
