// Child processes with /bin/sh as the trivial child: exit status and log, death by signal,
// a program that does not exist, stdin at EOF, the pool's limit and concurrency (a FIFO
// makes one child wait for the other: no sleeps), stop forwarding, skipping, and a running
// child never outliving its owner.

#include "pipeline/app/process_runner.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>

#include "semex/core/errors.hpp"
#include "support/file_text.hpp"
#include "support/temp_dir.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

class ProcessRunnerTest : public ::testing::Test {
 protected:
  [[nodiscard]] ChildSpec shell(const std::string& script,
                                const std::string& log = "log.txt") const {
    return {"/bin/sh", {"-c", script}, temp_.path() / log};
  }
  test::TempDir temp_;
};

TEST_F(ProcessRunnerTest, ReportsTheExitStatusAndLogsStdoutAndStderr) {
  ChildProcess child = ChildProcess::spawn(shell("echo to-stdout; echo to-stderr >&2; exit 3"));
  const ExitStatus status = child.wait();
  EXPECT_EQ(status.exit_code, 3);
  EXPECT_FALSE(status.success());
  EXPECT_EQ(status.describe(), "exit status 3");
  const std::string log = test::read_text(temp_.path() / "log.txt");
  EXPECT_NE(log.find("to-stdout"), std::string::npos) << log;
  EXPECT_NE(log.find("to-stderr"), std::string::npos) << log;
  EXPECT_EQ(child.poll()->exit_code, 3);  // reaped once, remembered
}

TEST_F(ProcessRunnerTest, ReportsDeathBySignal) {
  ChildProcess child = ChildProcess::spawn(shell("kill -9 $$"));
  const ExitStatus status = child.wait();
  EXPECT_EQ(status.signal, SIGKILL);
  EXPECT_NE(status.describe().find("signal 9"), std::string::npos) << status.describe();
}

TEST_F(ProcessRunnerTest, ChildReadsEndOfFileFromStdin) {
  ChildProcess child = ChildProcess::spawn(shell("if read line; then echo got; else echo eof; fi"));
  EXPECT_TRUE(child.wait().success());
  EXPECT_EQ(test::read_text(temp_.path() / "log.txt"), "eof\n");
}

TEST_F(ProcessRunnerTest, AProgramThatDoesNotExistIsAStartError) {
  const ChildSpec missing{temp_.path() / "no_such_program", {}, temp_.path() / "log.txt"};
  EXPECT_THROW((void)ChildProcess::spawn(missing), Error);
  const ChildSpec bad_log{"/bin/sh", {"-c", "true"}, temp_.path() / "no_dir" / "log.txt"};
  try {
    (void)ChildProcess::spawn(bad_log);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no_dir"), std::string::npos) << e.what();
  }

  const auto results = run_process_pool({missing, shell("exit 0", "ok.txt")}, {});
  ASSERT_EQ(results.size(), 2u);
  ASSERT_TRUE(results[0].has_value());
  EXPECT_FALSE(results[0]->start_error.empty());
  EXPECT_NE(results[0]->describe().find("could not start"), std::string::npos);
  ASSERT_TRUE(results[1].has_value());
  EXPECT_TRUE(results[1]->success());  // the others go on
}

TEST_F(ProcessRunnerTest, PoolRunsEverySpecAndNeverMoreThanTheLimitAtOnce) {
  std::vector<ChildSpec> specs;
  for (int i = 0; i < 6; ++i) {
    specs.push_back(shell("exit " + std::to_string(i), "log" + std::to_string(i) + ".txt"));
  }
  ProcessPoolOptions options;
  options.parallel = 2;
  int running = 0, most = 0, exits = 0;
  options.on_start = [&](std::size_t) { most = std::max(most, ++running); };
  options.on_exit = [&](std::size_t, const ExitStatus&) {
    --running;
    ++exits;
  };
  const auto results = run_process_pool(specs, options);
  EXPECT_EQ(exits, 6);
  EXPECT_LE(most, 2);
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(results[i].has_value());
    EXPECT_EQ(results[i]->exit_code, i);
  }
}

TEST_F(ProcessRunnerTest, PoolRunsChildrenConcurrently) {
  // The reader blocks opening the FIFO until the writer opens it: with one child at a time
  // this would never finish, with two it does.
  const fs::path fifo = temp_.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  ProcessPoolOptions options;
  options.parallel = 2;
  const auto results =
      run_process_pool({shell("read line < '" + fifo.string() + "'; echo \"$line\"", "reader.txt"),
                        shell("echo hello > '" + fifo.string() + "'", "writer.txt")},
                       options);
  ASSERT_TRUE(results[0] && results[1]);
  EXPECT_TRUE(results[0]->success());
  EXPECT_TRUE(results[1]->success());
  EXPECT_EQ(test::read_text(temp_.path() / "reader.txt"), "hello\n");
}

TEST_F(ProcessRunnerTest, StopForwardsTheSignalAndStartsNothingMore) {
  ProcessPoolOptions options;
  bool started = false;
  options.on_start = [&](std::size_t) { started = true; };
  // True from the first poll after the first start: the running child gets SIGINT.
  options.stop_requested = [&] { return started; };
  std::vector<std::size_t> exited;
  options.on_exit = [&](std::size_t i, const ExitStatus&) { exited.push_back(i); };
  const auto results = run_process_pool(
      {shell("exec sleep 1000", "a.txt"), shell("exit 0", "b.txt"), shell("exit 0", "c.txt")},
      options);
  ASSERT_TRUE(results[0].has_value());
  EXPECT_EQ(results[0]->signal, SIGINT);
  EXPECT_FALSE(results[1].has_value());
  EXPECT_FALSE(results[2].has_value());
  EXPECT_EQ(exited, (std::vector<std::size_t>{0}));
}

TEST_F(ProcessRunnerTest, ShouldStartSkipsSpecs) {
  ProcessPoolOptions options;
  options.should_start = [](std::size_t i) { return i != 1; };
  const auto results = run_process_pool(
      {shell("exit 0", "a.txt"), shell("exit 0", "b.txt"), shell("exit 0", "c.txt")}, options);
  EXPECT_TRUE(results[0].has_value());
  EXPECT_FALSE(results[1].has_value());
  EXPECT_FALSE(fs::exists(temp_.path() / "b.txt"));
  EXPECT_TRUE(results[2].has_value());
}

TEST_F(ProcessRunnerTest, ARunningChildIsKilledAndReapedWithItsOwner) {
  pid_t pid = 0;
  {
    ChildProcess child = ChildProcess::spawn(shell("exec sleep 1000"));
    pid = child.pid();
    ASSERT_GT(pid, 0);
    EXPECT_FALSE(child.poll().has_value());
  }
  // Reaped: the pid no longer names a process (not even a zombie) of ours.
  EXPECT_EQ(::kill(pid, 0), -1);
  EXPECT_EQ(errno, ESRCH);
}

}  // namespace
}  // namespace semex::app
