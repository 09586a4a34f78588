#pragma once
#include <string>
#include <vector>

#include "semex/core/errors.hpp"

namespace semex::app {

// A bad command-line argument found after parsing (e.g. a malformed --pose): exit status 2,
// like CLI11's own parse errors.
class UsageError : public Error {
 public:
  using Error::Error;
};

// Options every subcommand understands.
struct GlobalOptions {
  std::string config_file;
  std::vector<std::string> assignments;  // --set key.path=value
};

}  // namespace semex::app
