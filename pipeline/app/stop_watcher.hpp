#pragma once
// The stop watcher of an open-loop StagedPipeline run (`semex map`, `semex profile
// --sequence`): a RunWatcher that finishes the pipeline on a stop signal (the source stops,
// the frames it delivered are still fused) and logs progress every 10 s. Works for both
// modes: the sequential run checks the pipeline's stop flag between frames.

#include <cstddef>
#include <optional>

#include "pipeline/app/run_watcher.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/staged_pipeline.hpp"

namespace semex::app {

class StopWatcher {
 public:
  // `pipeline` and `stop` must outlive the watcher; `total` is the frames the source holds,
  // when known.
  StopWatcher(pipeline::StagedPipeline& pipeline, const StopSignal& stop,
              std::optional<std::size_t> total);

  // Ends the thread (idempotent).
  void finish() { watcher_.finish(); }

 private:
  RunWatcher watcher_;
};

}  // namespace semex::app
