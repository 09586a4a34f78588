#pragma once
// The companion thread of a threaded mission in the CLI (`semex run`, `semex profile`): a
// RunWatcher that turns a stop signal into ThreadedMission::request_finish (the camera stops
// and the frames it captured are still fused), and into request_stop when that takes longer
// than the pipeline's stop_timeout; logs progress every 10 s; and every checkpoint_s saves the
// map atomically, so a second signal (which exits as soon as no map is being written) still
// leaves the last good map on disk.

#include <filesystem>

#include "pipeline/app/run_watcher.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/simulation/threaded_mission.hpp"

namespace semex::app {

// Saves the map as it is now: serialised under the reader lock, written (temp file + rename)
// outside it. Throws IoError naming `file`.
void checkpoint_map(const pipeline::SharedMap& map, const std::filesystem::path& file);

class MissionWatcher {
 public:
  // checkpoint_s <= 0: no checkpoints. Starts its thread; `mission` and `stop` must outlive it.
  MissionWatcher(pipeline::ThreadedMission& mission, const StopSignal& stop,
                 std::filesystem::path map_file, double checkpoint_s);

  // Ends the thread (idempotent).
  void finish() { watcher_.finish(); }

 private:
  RunWatcher watcher_;
};

}  // namespace semex::app
