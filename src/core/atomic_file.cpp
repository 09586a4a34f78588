#include "semex/core/atomic_file.hpp"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

// Unique per call: concurrent writers of the same file (threads or processes) must not share
// a temporary.
std::filesystem::path temporary_for(const std::filesystem::path& file) {
  std::random_device random;
  const std::uint64_t tag = (static_cast<std::uint64_t>(random()) << 32) ^ random() ^
                            std::hash<std::thread::id>{}(std::this_thread::get_id());
  return file.parent_path() / ("." + file.stem().string() + ".tmp" + std::to_string(::getpid()) +
                               "-" + std::to_string(tag) + file.extension().string());
}

}  // namespace

void replace_file_atomically(const std::filesystem::path& file,
                             const std::function<void(const std::filesystem::path& tmp)>& write) {
  const auto tmp = temporary_for(file);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError(file, "cannot rename the temporary file into place: " + ec.message());
  }
}

void write_file_atomically(const std::filesystem::path& file, std::string_view bytes) {
  replace_file_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(file, "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw IoError(file, "write failed (disk full?)");
  });
}

}  // namespace semex
