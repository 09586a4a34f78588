#pragma once
#include <CLI/CLI.hpp>

namespace semex::app {

struct GlobalOptions;
// `semex render`: one RGB-D + labels view of the scene, as PNG files for people and tools.
void add_render_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
