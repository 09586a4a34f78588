#pragma once
// A CLI process spawned by a test with its stdout and stderr on a pipe that the test reads,
// so that a test can wait (blocking, no timed sleeps) until the process has logged that it
// reached a point, then signal it, and wait for its exit status.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

namespace semex::test {

class SpawnedCli {
 public:
  // args[0] is the executable's path. Check started() before using the process.
  explicit SpawnedCli(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const int spawned = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (spawned != 0) {
      close(fds[0]);
      pid_ = 0;
      return;
    }
    read_fd_ = fds[0];
  }
  ~SpawnedCli() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      (void)wait();
    }
    if (read_fd_ >= 0) close(read_fd_);
  }
  SpawnedCli(const SpawnedCli&) = delete;
  SpawnedCli& operator=(const SpawnedCli&) = delete;

  [[nodiscard]] bool started() const { return pid_ > 0; }

  // Reads the output until it contains `text` (true) or the process closed it (false: it
  // has exited without logging it).
  bool wait_for_output(std::string_view text) {
    while (output_.find(text) == std::string::npos) {
      if (!read_more()) return false;
    }
    return true;
  }

  bool signal(int sig) const { return pid_ > 0 && kill(pid_, sig) == 0; }

  // Reads the rest of the output and reaps the process: its waitpid status (-1 on failure).
  int wait() {
    while (read_more()) {
    }
    int status = -1;
    if (pid_ > 0 && !exited_ && waitpid(pid_, &status, 0) == pid_) {
      exited_ = true;
      status_ = status;
    }
    return status_;
  }

  [[nodiscard]] const std::string& output() const { return output_; }

 private:
  // More output; false at its end (the process closed its side).
  bool read_more() {
    if (read_fd_ < 0) return false;
    char buffer[4096];
    ssize_t n = 0;
    do {
      n = read(read_fd_, buffer, sizeof buffer);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return false;
    output_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  pid_t pid_ = 0;
  int read_fd_ = -1;
  bool exited_ = false;
  int status_ = -1;
  std::string output_;
};

}  // namespace semex::test
