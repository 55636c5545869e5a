// grainflow's command line: each subcommand registers its flags (src/app/*_command.cpp), the
// chosen one runs, and errors become exit statuses: 2 bad input, 3 a numerical failure, 130
// interrupted (checkpointed).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "grainflow/core/input_error.hpp"
#include "grainflow/core/stop_request.hpp"
#include "grainflow/core/version.hpp"

int main(int argc, char** argv) {
  using namespace grainflow::cli;
  CLI::App app{"grainflow: 2D plane shear of frictional disks at prescribed normal stress (Lees-Edwards, DEM)"};
  app.set_version_flag("--version", std::string(grainflow::kVersion) + " (" + grainflow::kGitCommit + ")");
  app.require_subcommand(1);

  std::vector<Command> commands = {add_run_command(app), add_bench_command(app), add_sweep_command(app)};
  for (Command& c : add_db_commands(app)) commands.push_back(std::move(c));
  commands.push_back(add_fit_command(app));
  commands.push_back(add_reproduce_command(app));

  grainflow::install_stop_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grainflow: error: %s\n", e.what());
    return kBadInput;
  }
  try {
    for (const Command& c : commands)
      if (*c.app) return c.run();
  } catch (const grainflow::InputError& e) {
    std::fprintf(stderr, "grainflow: error: %s\n", e.what());
    return kBadInput;
  } catch (const grainflow::RunInterrupted& e) {
    std::fprintf(stderr, "grainflow: interrupted: %s; run the same command again (with --checkpoint) to resume\n",
                 e.what());
    return kInterrupted;
  } catch (const grainflow::SimulationError& e) {
    std::fprintf(stderr, "grainflow: simulation failed: %s\n", e.what());
    return kNumericalFailure;
  }
  return 0;
}
