#include "pipeline/app/stop_watcher.hpp"

#include <spdlog/spdlog.h>

#include <string>

namespace semex::app {
namespace {

WatchedRun pipeline_run(pipeline::StagedPipeline& pipeline, std::optional<std::size_t> total) {
  WatchedRun run;
  run.request_finish = [&pipeline] { pipeline.request_finish(); };
  run.request_stop = [&pipeline] { pipeline.request_stop(); };
  run.stop_timeout = [&pipeline] { return pipeline.config().stop_timeout(); };
  run.finishing = "fusing the frames read so far";
  run.then = "writing the map";
  run.progress = [&pipeline, total] {
    const pipeline::FrameCounts c = pipeline.accounting().counts();
    return fmt::format("{} of {} frames captured, {} fused, {} dropped, {} rejected", c.captured,
                       total ? std::to_string(*total) : std::string("?"), c.completed,
                       c.dropped_total(), c.rejected_total());
  };
  return run;
}

}  // namespace

StopWatcher::StopWatcher(pipeline::StagedPipeline& pipeline, const StopSignal& stop,
                         std::optional<std::size_t> total)
    : watcher_(pipeline_run(pipeline, total), stop) {}

}  // namespace semex::app
