#pragma once
#include <CLI/CLI.hpp>

namespace semex::app {

struct GlobalOptions;
// `semex observable`: which ground-truth surface voxels some allowed pose sees, per class
// (observable.json), computed once per scene and configuration and then read from the cache.
void add_observable_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
