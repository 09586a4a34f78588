#include "semex/core/errors.hpp"

namespace semex {

IoError::IoError(const std::filesystem::path& file, const std::string& message)
    : Error(file.string() + ": " + message) {}

IoError::IoError(const std::filesystem::path& file, std::size_t line, const std::string& message)
    : Error(file.string() + ":" + std::to_string(line) + ": " + message) {}

}  // namespace semex
