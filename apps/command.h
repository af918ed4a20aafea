// The `kickbench` command line: how a command module plugs into the main program.
//
// Each module (robot_command.cc, stats_command.cc, ...) defines one Register...Command
// function that adds its CLI11 subcommand(s) to `app` and registers, for each, the function
// that runs it. Runners return the process exit status:
//   0 success, 1 a check or gate failed, 2 usage or input error.
// Input errors are thrown as std::invalid_argument with a one-line message that names the
// file, key or value, what was expected and what arrived; main() prints it and exits with 2.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace kickbench::apps {

using CommandRunner = std::function<int()>;

class CommandRegistry {
 public:
  // Runs `run` when `subcommand` (a CLI11 subcommand of any depth) was given.
  void Add(CLI::App* subcommand, CommandRunner run) { entries_.push_back({subcommand, run}); }

  // The runner of the deepest parsed subcommand, or nullptr if none was parsed.
  const CommandRunner* Find() const {
    const CommandRunner* found = nullptr;
    for (const auto& e : entries_) {
      if (e.subcommand->parsed()) found = &e.run;  // later (deeper) entries win
    }
    return found;
  }

 private:
  struct Entry {
    CLI::App* subcommand;
    CommandRunner run;
  };
  std::vector<Entry> entries_;
};

// The `--robot SIDECAR.toml` option every command that simulates the robot has (read it with
// LoadRobotOption, apps/output.h).
inline CLI::Option* AddRobotOption(CLI::App* command, std::string* sidecar_path) {
  return command->add_option("--robot", *sidecar_path,
                             "Robot sidecar TOML (default: the NAO V5 in robot_model/data)");
}

// The `--mpi` flag of a command that runs many trials (apps/output.h: RunOnExecutor).
inline CLI::Option* AddMpiFlag(CLI::App* command, bool* mpi) {
  return command->add_flag("--mpi", *mpi,
                           "Run the kicks under MPI (mpirun/srun; every rank with the same options, --threads per "
                           "rank); rank 0 writes (docs/mpi.md)");
}

// A seed option's check: a whole number in [0, 2^64 - 1] (not "-1", which an unsigned option
// would wrap, nor 2^64 and beyond).
inline CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        const bool digits = !value.empty() && value.size() <= 20 &&
                            value.find_first_not_of("0123456789") == std::string::npos;
        if (digits && (value.size() < 20 || value <= "18446744073709551615")) return "";
        return "expected a seed in [0, 18446744073709551615], got '" + value.substr(0, 40) + "'";
      },
      "SEED");
}

// One function per module; each is defined in its own .cc file.
void RegisterRobotCommand(CLI::App& app, CommandRegistry& registry);
void RegisterSimCommand(CLI::App& app, CommandRegistry& registry);
void RegisterStatsCommand(CLI::App& app, CommandRegistry& registry);
void RegisterDmpCommand(CLI::App& app, CommandRegistry& registry);
void RegisterMotorCommand(CLI::App& app, CommandRegistry& registry);
void RegisterKickCommand(CLI::App& app, CommandRegistry& registry);
void RegisterKmcCommand(CLI::App& app, CommandRegistry& registry);
void RegisterRunCommand(CLI::App& app, CommandRegistry& registry);
void RegisterReportCommand(CLI::App& app, CommandRegistry& registry);
void RegisterCompareCommand(CLI::App& app, CommandRegistry& registry);
void RegisterGateCommand(CLI::App& app, CommandRegistry& registry);
void RegisterEffectsCommand(CLI::App& app, CommandRegistry& registry);
void RegisterReplayCommand(CLI::App& app, CommandRegistry& registry);
void RegisterSynthCommand(CLI::App& app, CommandRegistry& registry);
void RegisterDiscrepancyCommand(CLI::App& app, CommandRegistry& registry);
void RegisterViewCommand(CLI::App& app, CommandRegistry& registry);

}  // namespace kickbench::apps
