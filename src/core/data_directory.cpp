#include "semex/core/data_directory.hpp"

#include <array>
#include <system_error>

namespace semex {

std::filesystem::path executable_directory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path();
}

std::optional<std::filesystem::path> find_data_directory() {
  const std::filesystem::path exe_dir = executable_directory();
  if (exe_dir.empty()) return std::nullopt;
  const std::array<std::filesystem::path, 2> candidates = {
      exe_dir.parent_path() / "share" / "semex", exe_dir / "share" / "semex"};
  for (const std::filesystem::path& dir : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(dir / "config" / "default.yaml", ec)) {
      return dir.lexically_normal();
    }
  }
  return std::nullopt;
}

std::filesystem::path data_file(const std::filesystem::path& relative) {
  const std::optional<std::filesystem::path> dir = find_data_directory();
  return dir ? *dir / relative : relative;
}

}  // namespace semex
