#pragma once
// Helpers for the configuration tests (temporary directories come from
// support/temp_dir.hpp): a check that a call throws semex::ConfigError whose message names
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
#include "support/temp_dir.hpp"

namespace semex::test {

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
