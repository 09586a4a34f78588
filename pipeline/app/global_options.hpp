#pragma once
#include <string>
#include <vector>

namespace semex::app {

// Options every subcommand understands.
struct GlobalOptions {
  std::string config_file;
  std::vector<std::string> assignments;  // --set key.path=value
  bool verbose = false;
};

}  // namespace semex::app
