#pragma once
// The companion thread of a threaded mission in the CLI (`semex run`, `semex profile`): turns
// a stop signal into ThreadedMission::request_finish (the camera stops and the frames it
// captured are still fused), and into request_stop when that takes longer than the pipeline's
// stop_timeout (the signal handler itself may only set a flag, so this thread polls it);
// logs progress every 10 s; and every checkpoint_s saves the map atomically, so a second
// signal (which exits as soon as no map is being written) still leaves the last good map on
// disk.

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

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
  ~MissionWatcher();
  MissionWatcher(const MissionWatcher&) = delete;
  MissionWatcher& operator=(const MissionWatcher&) = delete;

  // Ends the thread (idempotent).
  void finish();

 private:
  void watch();

  pipeline::ThreadedMission& mission_;
  const StopSignal& stop_;
  std::filesystem::path map_file_;
  double checkpoint_s_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;  // last: starts once the rest is set
};

}  // namespace semex::app
