// StopSignal: the first SIGINT/SIGTERM is a stop request; a second exits at once (130),
// except while an ExitDeferral is alive (a map being written): then at the deferral's end.
// Each case runs in a forked child (a death test), since it ends the process.

#include "pipeline/app/stop_signal.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace semex::app {
namespace {

constexpr int kInterrupted = 130;

TEST(StopSignalDeathTest, FirstSignalIsAStopRequestSecondExits) {
  EXPECT_EXIT(
      {
        const StopSignal stop;
        std::raise(SIGINT);
        if (!stop.requested()) std::_Exit(3);
        std::fputs("after the first\n", stderr);
        std::raise(SIGTERM);
        std::fputs("after the second\n", stderr);  // never reached
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(kInterrupted), "after the first\n$");
}

TEST(StopSignalDeathTest, ASecondSignalWaitsForTheDeferralToEnd) {
  EXPECT_EXIT(
      {
        const StopSignal stop;
        std::raise(SIGINT);
        {
          const StopSignal::ExitDeferral outer;
          {
            const StopSignal::ExitDeferral inner;
            std::raise(SIGINT);
            std::fputs("map renamed\n", stderr);
          }
          std::fputs("outer done\n", stderr);  // nested: the outer one still holds the exit
        }
        std::fputs("after the deferral\n", stderr);  // never reached
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(kInterrupted), "map renamed\nouter done\n$");
}

TEST(StopSignalDeathTest, ADeferralWithoutASecondSignalChangesNothing) {
  EXPECT_EXIT(
      {
        const StopSignal stop;
        std::raise(SIGINT);
        { const StopSignal::ExitDeferral d; }
        std::_Exit(stop.requested() ? 7 : 3);
      },
      ::testing::ExitedWithCode(7), "");
}

}  // namespace
}  // namespace semex::app
