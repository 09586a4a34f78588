#pragma once
// Helpers for the configuration tests: a fresh temporary directory per test for YAML
// fixtures, and a check that a call throws semex::ConfigError whose message names
// everything it should (file, key path, reason).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>
#include <system_error>

#include "semex/core/errors.hpp"

namespace semex::test {

// A directory under the system's temp directory, unique to the running test and process,
// removed with everything in it when the object goes.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "semex_cfg_";
    if (info != nullptr) name += std::string(info->test_suite_name()) + "_" + info->name() + "_";
    name += std::to_string(::getpid()) + "_" + std::to_string(counter++);
    for (char& c : name) {
      if (c == '/') c = '_';  // parameterised test names
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // Writes `text` to `relative` (parent directories are created) and returns its path.
  std::filesystem::path write(const std::string& relative, const std::string& text) const {
    const auto file = path_ / relative;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::trunc);
    out << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

[[nodiscard]] inline bool contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

// Success when `f()` throws a ConfigError whose message contains every one of `parts`.
template <class F>
::testing::AssertionResult throws_config_error(F&& f,
                                               std::initializer_list<std::string_view> parts) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    for (const auto part : parts) {
      if (!contains(message, part)) {
        return ::testing::AssertionFailure()
               << "ConfigError message \"" << message << "\" does not contain \"" << part << "\"";
      }
    }
    return ::testing::AssertionSuccess() << message;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception type: " << e.what();
  }
  return ::testing::AssertionFailure() << "threw nothing";
}

// The message of the ConfigError `f()` throws; "" (and a test failure) otherwise.
template <class F>
[[nodiscard]] std::string config_error_message(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "threw no ConfigError";
  return "";
}

}  // namespace semex::test
