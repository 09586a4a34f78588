#include "pipeline/app/cli_app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "semex/core/errors.hpp"

namespace semex::app {

int run_cli(int argc, char** argv) {
  CLI::App app{"semex: semantic exploration and mapping for drones"};
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return kExitOk;
}

}  // namespace semex::app
