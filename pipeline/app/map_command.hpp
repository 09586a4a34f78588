#pragma once
#include <CLI/CLI.hpp>

namespace semex::app {

struct GlobalOptions;
// `semex map`: fuse a recorded sequence, or a simulated flight along waypoints, into the
// semantic map and write it (.ot, ColorOcTree .ot, PLY, pictures) with its metrics.
void add_map_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
