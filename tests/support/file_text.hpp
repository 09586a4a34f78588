#pragma once
// The whole content of a file, as text or as bytes, for tests that check what was written.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace semex::test {

// "" when the file cannot be read.
[[nodiscard]] inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The file's bytes unchanged (binary mode); "" when it cannot be read.
[[nodiscard]] inline std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace semex::test
