#pragma once
// The message of the IoError a call throws, for tests that check what an error names.

#include <string>

#include "semex/core/errors.hpp"

namespace semex::test {

// The IoError message of `f`, or "" when it does not throw one.
template <class F>
std::string io_error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

}  // namespace semex::test
