#include "pipeline/app/mission_watcher.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <sstream>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

using Clock = std::chrono::steady_clock;
// How often the stop flag is polled: a stop takes effect within this.
constexpr std::chrono::milliseconds kPoll{20};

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
    : mission_(mission),
      stop_(stop),
      map_file_(std::move(map_file)),
      checkpoint_s_(checkpoint_s),
      thread_([this] { watch(); }) {}

MissionWatcher::~MissionWatcher() { finish(); }

void MissionWatcher::finish() {
  {
    const std::lock_guard lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MissionWatcher::watch() {
  const auto t0 = Clock::now();
  auto last_log = t0;
  auto last_checkpoint = t0;
  std::unique_lock lock(mutex_);
  while (!cv_.wait_for(lock, kPoll, [this] { return done_; })) {
    if (stop_.requested()) {
      // The camera stops and what it captured is still fused (nothing is lost), for at most
      // the pipeline's stop_timeout; then the stages stop where they are.
      const auto drain = mission_.pipeline().config().stop_timeout();
      spdlog::warn(
          "stop requested: the camera stops; fusing the frames it captured (at most {} "
          "ms), then writing the outputs",
          std::chrono::duration_cast<std::chrono::milliseconds>(drain).count());
      mission_.request_finish();
      if (!cv_.wait_for(lock, drain, [this] { return done_; })) {
        spdlog::warn("the frames in the pipeline took longer than stop_timeout_ms: stopping it");
        mission_.request_stop();
      }
      return;
    }
    const auto now = Clock::now();
    if (now - last_log >= std::chrono::seconds(10)) {
      last_log = now;
      const pipeline::FrameCounts c = mission_.pipeline().accounting().counts();
      spdlog::info("{:.0f} s: {} frames captured, {} mapped, {} dropped, {} rejected",
                   std::chrono::duration<double>(now - t0).count(), c.captured, c.completed,
                   c.dropped_total(), c.rejected_total());
    }
    if (checkpoint_s_ > 0.0 &&
        std::chrono::duration<double>(now - last_checkpoint).count() >= checkpoint_s_) {
      last_checkpoint = now;
      lock.unlock();
      try {
        std::filesystem::create_directories(map_file_.parent_path());
        checkpoint_map(mission_.map(), map_file_);
      } catch (const std::exception& e) {
        spdlog::warn("map checkpoint: {}", e.what());
      }
      lock.lock();
    }
  }
}

}  // namespace semex::app
