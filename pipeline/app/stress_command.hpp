#pragma once
#include <CLI/CLI.hpp>

#include "pipeline/app/global_options.hpp"

namespace semex::app {

// `semex stress`: the staged mapping pipeline fed by a simulated flight at a multiple of
// the camera rate, with injected faults, under a watchdog; writes stress.json and map.ot and
// exits 1 when an invariant fails (docs/architecture.md, Faults and stress).
void add_stress_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
