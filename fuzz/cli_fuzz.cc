// Fuzz target: the command-line options (apps::RunCommandLine, the code main() runs). The
// input is the argument list, one argument per line. Every command's options are parsed;
// the commands that read their inputs without simulating or writing are also run (`robot`,
// `stats`, `effects`, and `run` with --dry-run). Exit status 3 (an internal error) or any
// escaping exception is a finding; 0, 1 and 2 are not.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "fuzz/fuzz_util.h"

namespace {

bool Runs(const std::vector<std::string>& args) {
  if (args.size() < 2) return false;
  const std::string& command = args[1];
  if (command == "robot" || command == "stats" || command == "effects") return true;
  if (command != "run") return false;
  bool dry_run = false;
  for (const std::string& a : args) {
    if (a == "--mpi") return false;  // would start MPI in this process
    dry_run = dry_run || a == "--dry-run";
  }
  return dry_run;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args = {"kickbench"};
  std::string current;
  for (const char ch : kickbench::fuzz::Text(data, size)) {
    if (ch == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current += ch;
    }
  }
  if (!current.empty()) args.push_back(current);
  if (args.size() > 64) return 0;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  kickbench::fuzz::ExpectReadOrInputError([&] {
    const int status = kickbench::apps::RunCommandLine(static_cast<int>(args.size()), argv.data(), Runs(args));
    if (status == 3) {
      std::fprintf(stderr, "fuzz: exit status 3 (internal error)\n");
      std::abort();
    }
  });
  return 0;
}
