#pragma once
#include <CLI/CLI.hpp>

#include "pipeline/app/global_options.hpp"

namespace semex::app {

// `semex run`: the exploration mission in the simulator, on the five stage threads of the
// onboard runtime (--mode threaded, the default) or the deterministic sequential loop.
void add_run_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
