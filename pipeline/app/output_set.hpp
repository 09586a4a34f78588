#pragma once
// A command's outputs (the map, reports, plots) in one directory: checked writable before the
// work starts, and written one by one so that one that fails does not cost the others.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/stage_shared_map.hpp"

namespace semex::app {

// Creates `dir` and its parents if missing. Throws IoError naming `dir` when it cannot be made
// a directory (a file has its name, say), never a bare filesystem error.
void create_output_directory(const std::filesystem::path& dir);

// Creates `dir` if missing (create_output_directory) and writes and removes a file in it, so a
// mission does not fly to its end with nowhere to put its map. Also removes the temporaries that
// writers killed mid-write (by a second signal) left there: `.<stem>.tmp<pid>-<tag><ext>` of a
// process that no longer runs, untouched for 10 minutes. Throws IoError naming `dir`.
void prepare_output_directory(const std::filesystem::path& dir);

class OutputSet {
 public:
  explicit OutputSet(std::filesystem::path dir);

  // Runs `write_it` (which writes `name` in the directory); an exception is logged and kept,
  // and the next output is still written.
  void write(const std::string& name, const std::function<void()>& write_it);

  [[nodiscard]] const std::vector<std::string>& written() const { return written_; }
  [[nodiscard]] const std::vector<std::string>& failures() const { return failures_; }

  // Throws IoError naming the directory and every output that failed, if any did.
  void finish() const;

 private:
  std::filesystem::path dir_;
  std::vector<std::string> written_;
  std::vector<std::string> failures_;  // "name: what went wrong"
};

// The map as it is, after a mission failed (a stage threw): saved to dir/map.ot, the outcome
// logged. Never throws: it runs while another error is on its way up.
void save_map_after_failure(const pipeline::SharedMap& map, const std::filesystem::path& dir);
// The same for the sequential mission's own map.
void save_map_after_failure(const SemanticOcTree& map, const std::filesystem::path& dir);

}  // namespace semex::app
