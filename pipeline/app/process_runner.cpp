#include "pipeline/app/process_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>

#include "semex/core/errors.hpp"

extern char** environ;  // NOLINT: POSIX declares it nowhere else

namespace semex::app {
namespace {

ExitStatus status_of(int wait_status) {
  ExitStatus s;
  if (WIFEXITED(wait_status)) {
    s.exit_code = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    s.signal = WTERMSIG(wait_status);
  }
  return s;
}

// Closes a file descriptor when it goes, on every path out of spawn().
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

// posix_spawn's attribute and file-action objects, destroyed on every path.
struct SpawnSetup {
  posix_spawn_file_actions_t actions{};
  posix_spawnattr_t attributes{};
  SpawnSetup() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

}  // namespace

std::string ExitStatus::describe() const {
  if (!start_error.empty()) return "could not start: " + start_error;
  if (signal != 0) {
    const char* name = ::strsignal(signal);
    return "killed by signal " + std::to_string(signal) +
           (name ? std::string(" (") + name + ")" : "");
  }
  return "exit status " + std::to_string(exit_code);
}

ChildProcess ChildProcess::spawn(const ChildSpec& spec) {
  const FileDescriptor log(
      ::open(spec.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (log.get() < 0)
    throw IoError(spec.log_file, std::string("cannot open: ") + std::strerror(errno));

  SpawnSetup setup;
  posix_spawn_file_actions_addopen(&setup.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // dup2 clears close-on-exec on the copies, so only stdout and stderr reach the child.
  posix_spawn_file_actions_adddup2(&setup.actions, log.get(), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&setup.actions, log.get(), STDERR_FILENO);

  // Default dispositions and an empty mask for the stop signals, whatever the parent has
  // (a parent started with SIGINT ignored, e.g. under nohup, must not pass that on: the
  // children could then never be stopped).
  sigset_t defaults, empty;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&empty);
  posix_spawnattr_setsigdefault(&setup.attributes, &defaults);
  posix_spawnattr_setsigmask(&setup.attributes, &empty);
  posix_spawnattr_setpgroup(&setup.attributes, 0);
  posix_spawnattr_setflags(&setup.attributes,
                           POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);

  const std::string program = spec.program.string();
  std::vector<std::string> strings;
  strings.reserve(spec.args.size() + 1);
  strings.push_back(program);
  strings.insert(strings.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  argv.reserve(strings.size() + 1);
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  const int error =
      ::posix_spawn(&pid, program.c_str(), &setup.actions, &setup.attributes, argv.data(), environ);
  if (error != 0) throw Error(program + ": cannot start: " + std::strerror(error));
  return ChildProcess(pid);
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), status_(std::move(other.status_)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      (void)wait();
    }
    pid_ = std::exchange(other.pid_, -1);
    status_ = std::move(other.status_);
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) {
    ::kill(pid_, SIGKILL);
    (void)wait();
  }
}

std::optional<ExitStatus> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int wait_status = 0;
  pid_t r = 0;
  do {
    r = ::waitpid(pid_, &wait_status, WNOHANG);
  } while (r < 0 && errno == EINTR);
  if (r == pid_) {
    status_ = status_of(wait_status);
  } else if (r < 0) {
    // Reaped elsewhere (e.g. SIGCHLD ignored): the status is lost, not the run's outcome.
    status_ = ExitStatus{-1, 0, std::string("lost its exit status: ") + std::strerror(errno)};
  }
  return status_;
}

ExitStatus ChildProcess::wait() {
  if (status_ || pid_ <= 0) return status_.value_or(ExitStatus{});
  int wait_status = 0;
  pid_t r = 0;
  do {
    r = ::waitpid(pid_, &wait_status, 0);
  } while (r < 0 && errno == EINTR);
  status_ = r == pid_
                ? status_of(wait_status)
                : ExitStatus{-1, 0, std::string("lost its exit status: ") + std::strerror(errno)};
  return *status_;
}

void ChildProcess::send(int signal) const {
  if (pid_ > 0 && !status_) ::kill(pid_, signal);
}

std::vector<std::optional<ExitStatus>> run_process_pool(const std::vector<ChildSpec>& specs,
                                                        const ProcessPoolOptions& options) {
  if (options.parallel < 1) throw std::invalid_argument("run_process_pool: parallel must be >= 1");
  std::vector<std::optional<ExitStatus>> results(specs.size());
  std::vector<std::pair<std::size_t, ChildProcess>> running;
  std::size_t next = 0;
  bool stopping = false;
  const auto finished = [&](std::size_t index, const ExitStatus& status) {
    results[index] = status;
    if (options.on_exit) options.on_exit(index, status);
  };
  while (true) {
    if (!stopping && options.stop_requested && options.stop_requested()) {
      stopping = true;
      for (const auto& [index, child] : running) child.send(options.stop_signal);
    }
    while (!stopping && running.size() < options.parallel && next < specs.size()) {
      const std::size_t index = next++;
      if (options.should_start && !options.should_start(index)) continue;
      try {
        running.emplace_back(index, ChildProcess::spawn(specs[index]));
        if (options.on_start) options.on_start(index);
      } catch (const Error& e) {
        finished(index, ExitStatus{-1, 0, e.what()});
      }
    }
    if (running.empty() && (stopping || next == specs.size())) break;
    bool any_ended = false;
    for (auto it = running.begin(); it != running.end();) {
      if (const std::optional<ExitStatus> status = it->second.poll()) {
        finished(it->first, *status);
        it = running.erase(it);
        any_ended = true;
      } else {
        ++it;
      }
    }
    // Polling, not blocking in waitpid: the stop request must be seen while children run,
    // and StopSignal's handler restarts interrupted calls. Runs last minutes; 50 ms is noise.
    if (!any_ended) std::this_thread::sleep_for(options.poll_interval);
  }
  return results;
}

}  // namespace semex::app
