#include "pipeline/app/stop_signal.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>

namespace semex::app {
namespace {

std::atomic<int> g_signals{0};
// A second signal came (it exits at once unless a deferral is alive; then the last
// deferral to end exits).
std::atomic<bool> g_exit_pending{false};
std::atomic<int> g_deferrals{0};
static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<bool>::is_always_lock_free);

constexpr int kInterruptedExit = 130;

using Handler = void (*)(int);
Handler g_previous_int = SIG_DFL;
Handler g_previous_term = SIG_DFL;

extern "C" void on_stop_signal(int) {
  if (g_signals.fetch_add(1) < 1) return;  // the first: a stop request
  // Flag first, then look (both sequentially consistent): either this sees no deferral and
  // exits, or the deferral's end, which decrements first and then looks, sees the flag.
  g_exit_pending.store(true);
  if (g_deferrals.load() == 0) std::_Exit(kInterruptedExit);
}

}  // namespace

StopSignal::StopSignal() {
  g_signals.store(0);
  g_exit_pending.store(false);
  g_previous_int = std::signal(SIGINT, on_stop_signal);
  g_previous_term = std::signal(SIGTERM, on_stop_signal);
}

StopSignal::~StopSignal() {
  std::signal(SIGINT, g_previous_int);
  std::signal(SIGTERM, g_previous_term);
}

bool StopSignal::requested() const { return g_signals.load() > 0; }

StopSignal::ExitDeferral::ExitDeferral() { g_deferrals.fetch_add(1); }

StopSignal::ExitDeferral::~ExitDeferral() {
  if (g_deferrals.fetch_sub(1) == 1 && g_exit_pending.load()) std::_Exit(kInterruptedExit);
}

}  // namespace semex::app
