#pragma once
// `semex profile`: a latency profiling session (docs/architecture.md, Profiling). Flies the closed
// loop on its five threads with the camera paced in real time at --rate for --duration seconds, and
// writes profile.json, profile.md, trace.json (Chrome trace events, one track per stage), the PNG
// plots of profiling/report/profile_report.hpp and the map (map.ot).

#include <CLI/CLI.hpp>

#include "pipeline/app/global_options.hpp"

namespace semex::app {

void add_profile_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
