#include "pipeline/app/output_set.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <string>

#include "pipeline/app/mission_watcher.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

// Digits at `at` in `name` (at least one, at most `most`); their end, or npos.
std::size_t digits_end(const std::string& name, std::size_t at, std::size_t most) {
  std::size_t end = at;
  while (end < name.size() && end - at < most && name[end] >= '0' && name[end] <= '9') ++end;
  const bool more = end < name.size() && name[end] >= '0' && name[end] <= '9';
  return end == at || more ? std::string::npos : end;
}

// The temporaries of semex/core/atomic_file.cpp: ".<stem>.tmp<pid>-<tag><ext>" (ext: empty or
// a dot and no further dot), of a process that no longer runs.
bool is_orphaned_temporary(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  const std::size_t tmp = name.rfind(".tmp");
  if (tmp == std::string::npos || tmp == 0) return false;
  const std::size_t pid_end = digits_end(name, tmp + 4, 10);
  if (pid_end == std::string::npos || pid_end >= name.size() || name[pid_end] != '-') {
    return false;
  }
  const std::size_t tag_end = digits_end(name, pid_end + 1, 20);
  if (tag_end == std::string::npos) return false;
  if (tag_end < name.size() &&
      (name[tag_end] != '.' || name.find('.', tag_end + 1) != std::string::npos)) {
    return false;
  }
  const long long pid = std::stoll(name.substr(tmp + 4, pid_end - tmp - 4));
  if (pid <= 0 || pid > 0x7fffffff) return false;
  // No such process: its writer is gone. EPERM means it runs (under another user).
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// A writer in another pid namespace (a container sharing the volume) has a pid this process
// cannot see: only a temporary nobody has touched for this long is taken for an orphan.
constexpr std::chrono::minutes kOrphanAge{10};

bool older_than(const fs::path& file, std::chrono::minutes age) {
  std::error_code ec;
  const fs::file_time_type written = fs::last_write_time(file, ec);
  return !ec && fs::file_time_type::clock::now() - written > age;
}

}  // namespace

void create_output_directory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw IoError(dir, "the output path is not a directory");
  }
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir, "cannot create the output directory: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "the output path is not a directory");
}

void prepare_output_directory(const fs::path& dir) {
  create_output_directory(dir);
  std::error_code ec;
  try {
    write_file_atomically(dir / ".semex_write_check", "");
  } catch (const Error& e) {
    throw IoError(dir, std::string("cannot write in the output directory: ") + e.what());
  }
  fs::remove(dir / ".semex_write_check", ec);
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && is_orphaned_temporary(name) &&
        older_than(entry.path(), kOrphanAge)) {
      spdlog::info("removing {}, left by a writer that was killed mid-write",
                   entry.path().string());
      fs::remove(entry.path(), ec);
    }
  }
}

OutputSet::OutputSet(fs::path dir) : dir_(std::move(dir)) {}

void OutputSet::write(const std::string& name, const std::function<void()>& write_it) {
  try {
    write_it();
    written_.push_back(name);
  } catch (const std::exception& e) {
    spdlog::error("could not write {}: {}", name, e.what());
    failures_.push_back(name + ": " + e.what());
  }
}

void OutputSet::finish() const {
  if (failures_.empty()) return;
  std::string list;
  for (const std::string& f : failures_) list += (list.empty() ? "" : "; ") + f;
  throw IoError(dir_, "could not write " + std::to_string(failures_.size()) + " of " +
                          std::to_string(failures_.size() + written_.size()) +
                          " outputs (the others were written): " + list);
}

namespace {

void save_after_failure(const fs::path& dir, const std::function<void(const fs::path&)>& save) {
  try {
    fs::create_directories(dir);
    save(dir / "map.ot");
    spdlog::error("stopped by a failure; the map so far is in {}", (dir / "map.ot").string());
  } catch (const std::exception& e) {
    spdlog::error("stopped by a failure, and the map could not be saved: {}", e.what());
  }
}

}  // namespace

void save_map_after_failure(const pipeline::SharedMap& map, const fs::path& dir) {
  save_after_failure(dir, [&](const fs::path& file) { checkpoint_map(map, file); });
}

void save_map_after_failure(const SemanticOcTree& map, const fs::path& dir) {
  save_after_failure(dir, [&](const fs::path& file) {
    const StopSignal::ExitDeferral whole_map;
    map.save(file);
  });
}

}  // namespace semex::app
