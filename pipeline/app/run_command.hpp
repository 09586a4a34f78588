#pragma once
#include <CLI/CLI.hpp>

#include "pipeline/app/global_options.hpp"

namespace semex::app {

// `semex run`: the exploration mission in the simulator (sequential closed loop).
void add_run_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
