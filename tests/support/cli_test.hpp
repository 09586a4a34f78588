#pragma once
// Fixture for tests that run the real `semex` binary: run(args) returns its exit status and
// keeps its stdout + stderr for log(); everything lives in a temporary directory removed
// after the test.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "support/temp_dir.hpp"

namespace semex::test {

class CliTest : public ::testing::Test {
 protected:
  int run(const std::string& args) {
    const std::string cmd =
        std::string(SEMEX_CLI_PATH) + " " + args + " > " + (dir_ / "log.txt").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  [[nodiscard]] std::string log() const {
    std::ifstream in(dir_ / "log.txt");
    return {std::istreambuf_iterator<char>(in), {}};
  }

  TempDir temp_;
  const std::filesystem::path dir_ = temp_.path();
};

}  // namespace semex::test
