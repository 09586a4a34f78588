#pragma once
#include <CLI/CLI.hpp>

namespace semex::app {

struct GlobalOptions;
// `semex record`: fly the vehicle along waypoints and write a TUM RGB-D sequence.
void add_record_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
