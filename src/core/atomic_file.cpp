#include "semex/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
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

// Forces `path`'s data (a file) or entries (a directory) to the disk: without it a power cut
// soon after the rename can leave the new name on an empty file. Returns 0 or an errno.
int sync_to_disk(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int failed = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return failed;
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
  if (const int failed = sync_to_disk(tmp, /*directory=*/false); failed != 0) {
    std::filesystem::remove(tmp, ec);
    throw IoError(file,
                  std::string("cannot flush the temporary file to disk: ") + std::strerror(failed));
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError(file, "cannot rename the temporary file into place: " + ec.message());
  }
  // The rename is done and readers see the new file; a directory that cannot be synced (some
  // file systems refuse) leaves it as durable as the file system makes renames, so it is
  // not an error.
  const auto dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  (void)sync_to_disk(dir, /*directory=*/true);
}

void write_file_atomically(const std::filesystem::path& file, std::string_view bytes) {
  replace_file_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(file, "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();  // its errors (a deferred write) count: the destructor would swallow them
    if (!out) throw IoError(file, "write failed (disk full?)");
  });
}

}  // namespace semex
