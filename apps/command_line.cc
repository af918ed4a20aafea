// The `kickbench` command line as one function (apps/command_line.h): every command
// registered, the arguments parsed, the command run, its errors turned into exit statuses.
#include "apps/command_line.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/files.h"
#include "text/echo.h"

namespace kickbench::apps {

int RunCommandLine(int argc, char** argv, bool run_command) {
  // Every message is printed through text::OneLine: whatever an input held (line breaks,
  // terminal escapes), the error stays one line on stderr.
  CLI::App app{"kickbench: Monte Carlo evaluation of NAO kick motions in Bullet"};
  app.require_subcommand(1);
  app.set_version_flag("--version", engine::CodeVersion() + " (" + engine::BuildType() + ")");
  CommandRegistry registry;
  RegisterRobotCommand(app, registry);
  RegisterSimCommand(app, registry);
  RegisterKickCommand(app, registry);
  RegisterKmcCommand(app, registry);
  RegisterRunCommand(app, registry);
  RegisterStatsCommand(app, registry);
  RegisterMotorCommand(app, registry);
  RegisterDmpCommand(app, registry);
  RegisterReportCommand(app, registry);
  RegisterCompareCommand(app, registry);
  RegisterGateCommand(app, registry);
  RegisterEffectsCommand(app, registry);
  RegisterReplayCommand(app, registry);
  RegisterSynthCommand(app, registry);
  RegisterDiscrepancyCommand(app, registry);
  RegisterViewCommand(app, registry);

  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "kickbench: unknown command " << text::Quote(argv[1]) << " (expected one of: " << names
                << "; see --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kickbench: " << text::OneLine(e.what()) << " (see --help)\n";
    return 2;
  }
  const CommandRunner* run = registry.Find();
  if (!run_command) return 0;
  if (run == nullptr) {
    std::cerr << "kickbench: no command given (see --help)\n";
    return 2;
  }
  try {
    const int status = (*run)();
    std::cerr << TakeBuildWarning();
    return status;
  } catch (const std::invalid_argument& e) {
    std::cerr << "kickbench: " << text::OneLine(e.what()) << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // An output path that cannot be made (through a file, no permission): the user's to mend.
    std::cerr << "kickbench: " << text::OneLine(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kickbench: internal error: " << text::OneLine(e.what()) << "\n";
    return 3;
  }
}

}  // namespace kickbench::apps
