#pragma once
// Child processes for `semex experiment`: each run is a separate `semex run` process (a
// crash or a leak in one run cannot touch another, and runs use all cores without threads
// sharing a map), spawned with posix_spawn, its stdout and stderr into a log file.

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace semex::app {

struct ChildSpec {
  std::filesystem::path program;   // run as is (no PATH search)
  std::vector<std::string> args;   // after argv[0] (which is `program`)
  std::filesystem::path log_file;  // stdout and stderr, truncated; its folder must exist
};

// How a child ended, or why it never started.
struct ExitStatus {
  int exit_code = -1;       // when it exited
  int signal = 0;           // when a signal killed it
  std::string start_error;  // when it could not be started (then neither of the above)

  [[nodiscard]] bool success() const {
    return start_error.empty() && signal == 0 && exit_code == 0;
  }
  // "exit status 3", "killed by signal 9 (Killed)", "could not start: ..."
  [[nodiscard]] std::string describe() const;
};

// One running child. Its own process group, so a Ctrl-C at the terminal reaches only the
// parent, which decides what the children get (a child that saw the terminal's SIGINT and
// then the parent's forwarded one would take the second as "exit at once").
class ChildProcess {
 public:
  // Throws semex::Error naming the program (or IoError naming the log) when it cannot start.
  [[nodiscard]] static ChildProcess spawn(const ChildSpec& spec);

  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // A child still running here (an exception unwound past its owner) is killed and reaped,
  // never left behind.
  ~ChildProcess();

  [[nodiscard]] pid_t pid() const { return pid_; }
  // Non-blocking: the status once it has ended (reaped; later calls return the same).
  [[nodiscard]] std::optional<ExitStatus> poll();
  ExitStatus wait();
  // Sends `signal` if it is still running.
  void send(int signal) const;

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
};

struct ProcessPoolOptions {
  std::size_t parallel = 1;  // children at a time, >= 1
  // Polled between starts and while waiting; once true, nothing new starts and the running
  // children get `stop_signal` (once), then they are waited for.
  std::function<bool()> stop_requested = [] { return false; };
  int stop_signal = SIGINT;  // what `semex run` takes as "finish the iteration and write"
  std::chrono::milliseconds poll_interval{50};
  // Asked just before specs[index] would start; false skips it (its entry stays nullopt).
  std::function<bool(std::size_t index)> should_start;
  std::function<void(std::size_t index)> on_start;
  std::function<void(std::size_t index, const ExitStatus& status)> on_exit;
};

// Runs the specs in order, at most `parallel` at a time, and waits for all of them. Entry i
// is the status of specs[i], or nullopt when it never started (stop requested first, or
// should_start said no). A
// spec that cannot start gets a status with start_error and the others go on.
[[nodiscard]] std::vector<std::optional<ExitStatus>> run_process_pool(
    const std::vector<ChildSpec>& specs, const ProcessPoolOptions& options);

}  // namespace semex::app
