#pragma once
// SIGINT/SIGTERM -> a stop request that long-running commands poll between frames, so they
// finish the frame in hand and close their files. A second signal exits at once (the files
// written so far stay valid: every writer flushes per frame and renames whole files).
//
// The flag is the one piece of process-wide mutable state: a signal handler can reach
// nothing else. It is a lock-free atomic, as async-signal safety requires.

namespace semex::app {

class StopSignal {
 public:
  StopSignal();   // installs the handlers
  ~StopSignal();  // restores the previous ones
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  [[nodiscard]] bool requested() const;
};

}  // namespace semex::app
