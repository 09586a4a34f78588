#include "pipeline/app/mission_watcher.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <sstream>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

WatchedRun mission_run(pipeline::ThreadedMission& mission, std::filesystem::path map_file,
                       double checkpoint_s) {
  WatchedRun run;
  run.request_finish = [&mission] { mission.request_finish(); };
  run.request_stop = [&mission] { mission.request_stop(); };
  run.stop_timeout = [&mission] { return mission.pipeline().config().stop_timeout(); };
  run.finishing = "the camera stops; fusing the frames it captured";
  run.then = "writing the outputs";
  run.progress = [&mission] {
    const pipeline::FrameCounts c = mission.pipeline().accounting().counts();
    return fmt::format("{} frames captured, {} mapped, {} dropped, {} rejected", c.captured,
                       c.completed, c.dropped_total(), c.rejected_total());
  };
  if (checkpoint_s > 0.0) {
    run.period_s = checkpoint_s;
    run.periodic = [&mission, map_file = std::move(map_file)] {
      try {
        std::filesystem::create_directories(map_file.parent_path());
        checkpoint_map(mission.map(), map_file);
      } catch (const std::exception& e) {
        spdlog::warn("map checkpoint: {}", e.what());
      }
    };
  }
  return run;
}

}  // namespace

void checkpoint_map(const pipeline::SharedMap& map, const std::filesystem::path& file) {
  std::ostringstream bytes;
  bool serialised = false;
  map.read([&](const SemanticOcTree& tree) { serialised = tree.write(bytes) && bytes.good(); });
  // A truncated stream must not replace the last good checkpoint.
  if (!serialised) throw IoError(file, "the map could not be serialised");
  const StopSignal::ExitDeferral whole_file;  // a second signal waits for the rename
  write_file_atomically(file, bytes.str());
}

MissionWatcher::MissionWatcher(pipeline::ThreadedMission& mission, const StopSignal& stop,
                               std::filesystem::path map_file, double checkpoint_s)
    : watcher_(mission_run(mission, std::move(map_file), checkpoint_s), stop) {}

}  // namespace semex::app
