#pragma once
// The whole content of a file as text, for tests that check what a command wrote.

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

}  // namespace semex::test
