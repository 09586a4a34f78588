#include "pipeline/app/output_set.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <regex>

#include "pipeline/app/mission_watcher.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

// The temporaries of semex/core/atomic_file.cpp: ".<stem>.tmp<pid>-<tag><ext>".
bool is_orphaned_temporary(const std::string& name) {
  static const std::regex kTemporary(R"(^\..+\.tmp([0-9]{1,10})-[0-9]+(\.[^.]*)?$)");
  std::smatch m;
  if (!std::regex_match(name, m, kTemporary)) return false;
  const long long pid = std::stoll(m[1].str());
  if (pid <= 0 || pid > 0x7fffffff) return false;
  // No such process: its writer is gone. EPERM means it runs (under another user).
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

void prepare_output_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir, "cannot create the output directory: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "the output path is not a directory");
  try {
    write_file_atomically(dir / ".semex_write_check", "");
  } catch (const Error& e) {
    throw IoError(dir, std::string("cannot write in the output directory: ") + e.what());
  }
  fs::remove(dir / ".semex_write_check", ec);
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && is_orphaned_temporary(name)) {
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

void save_map_after_failure(const pipeline::SharedMap& map, const fs::path& dir) {
  try {
    fs::create_directories(dir);
    checkpoint_map(map, dir / "map.ot");
    spdlog::error("stopped by a failure; the map so far is in {}", (dir / "map.ot").string());
  } catch (const std::exception& e) {
    spdlog::error("stopped by a failure, and the map could not be saved: {}", e.what());
  }
}

}  // namespace semex::app
