#pragma once
// SIGINT/SIGTERM -> a stop request that long-running commands poll between frames, so they
// finish the frames in hand and close their files. A second signal exits at once, except
// while an ExitDeferral is alive (the map being written): then it exits as soon as the last
// deferral ends, so the map on disk is whole and no temporary of it is left behind.
//
// The flags are the one piece of process-wide mutable state: a signal handler can reach
// nothing else. They are lock-free atomics, as async-signal safety requires.

namespace semex::app {

class StopSignal {
 public:
  StopSignal();   // installs the handlers
  ~StopSignal();  // restores the previous ones
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  [[nodiscard]] bool requested() const;

  // While one is alive, a second signal waits for it to end before the process exits
  // (130, as an interrupted program). Nestable; for short, bounded writes only.
  class ExitDeferral {
   public:
    ExitDeferral();
    ~ExitDeferral();
    ExitDeferral(const ExitDeferral&) = delete;
    ExitDeferral& operator=(const ExitDeferral&) = delete;
  };
};

}  // namespace semex::app
