#pragma once
#include <CLI/CLI.hpp>

namespace semex::app {

struct GlobalOptions;
// `semex map`: fuse a recorded sequence (pipeline::ReplaySource, paced or as fast as
// possible), or a simulated flight along waypoints (pipeline::GeneratorSource), into the
// semantic map on pipeline::StagedPipeline (threaded, or sequential with --mode), and write
// it (.ot, ColorOcTree .ot, PLY, pictures) with its metrics and the frame accounting.
void add_map_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
