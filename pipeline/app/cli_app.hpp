#pragma once
// The `semex` command line: subcommands, shared options, exit codes.
// Exit status: 0 success, 1 runtime failure, 2 usage or configuration error.

namespace semex::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

[[nodiscard]] int run_cli(int argc, char** argv);

}  // namespace semex::app
