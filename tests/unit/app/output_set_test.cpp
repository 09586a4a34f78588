// OutputSet writes every output it can and reports the ones it could not; the output
// directory is checked before a mission, and the temporaries of killed writers are swept.

#include "pipeline/app/output_set.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "semex/core/errors.hpp"
#include "support/temp_dir.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

TEST(OutputSet, AFailedOutputCostsNoneOfTheOthersAndIsReportedAtTheEnd) {
  const test::TempDir tmp;
  OutputSet outputs(tmp.path());
  int later = 0;
  outputs.write("map.ot", [] {});
  outputs.write("metrics.csv", [] { throw IoError("metrics.csv", "disk full"); });
  outputs.write("map.ply", [&] { ++later; });
  outputs.write("plots", [] { throw std::runtime_error("no font"); });
  EXPECT_EQ(later, 1);
  EXPECT_EQ(outputs.written(), (std::vector<std::string>{"map.ot", "map.ply"}));
  ASSERT_EQ(outputs.failures().size(), 2u);
  try {
    outputs.finish();
    FAIL() << "finish() did not throw";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(tmp.path().string()), std::string::npos) << what;
    EXPECT_NE(what.find("2 of 4"), std::string::npos) << what;
    EXPECT_NE(what.find("metrics.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("disk full"), std::string::npos) << what;
    EXPECT_NE(what.find("no font"), std::string::npos) << what;
  }
}

TEST(OutputSet, FinishIsQuietWhenEverythingWasWritten) {
  const test::TempDir tmp;
  OutputSet outputs(tmp.path());
  outputs.write("a", [] {});
  EXPECT_NO_THROW(outputs.finish());
}

TEST(PrepareOutputDirectory, CreatesItAndLeavesNoFileBehind) {
  const test::TempDir tmp;
  const fs::path dir = tmp.path() / "a" / "b";
  prepare_output_directory(dir);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(PrepareOutputDirectory, AFileInTheWayIsAnErrorNamingThePath) {
  const test::TempDir tmp;
  const fs::path file = tmp.write("taken", "x");
  for (const fs::path& dir : {file, file / "below"}) {
    try {
      prepare_output_directory(dir);
      FAIL() << "no error for " << dir;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    }
  }
}

TEST(PrepareOutputDirectory, RemovesTheTemporariesOfWritersThatAreGoneAndKeepsTheRest) {
  const test::TempDir tmp;
  // A pid past the kernel's pid_max (at most 2^22): no process has it.
  const std::string gone = ".map.tmp4194305-1234.ot";
  const std::string live = ".map.tmp" + std::to_string(::getpid()) + "-99.ot";
  const auto an_hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  const auto aged = [&](const std::string& name, const std::string& text) {
    fs::last_write_time(tmp.write(name, text), an_hour_ago);
  };
  aged(gone, "half a map");
  aged(live, "being written");
  // Its writer may run in another pid namespace: too fresh to be taken for an orphan.
  const std::string fresh = ".map.tmp4194305-5678.ot";
  tmp.write(fresh, "being written elsewhere");
  tmp.write("map.ot", "the map");
  tmp.write(".hidden", "not ours");
  aged(".map.tmp4194305-12x.ot", "not a temporary's name");
  aged(".map.tmp4194305-12.o.t", "nor this");
  aged(".tmp4194305-12.ot", "nor this: no stem");
  prepare_output_directory(tmp.path());
  EXPECT_FALSE(fs::exists(tmp.path() / gone));
  EXPECT_TRUE(fs::exists(tmp.path() / live));
  EXPECT_TRUE(fs::exists(tmp.path() / fresh));
  EXPECT_TRUE(fs::exists(tmp.path() / "map.ot"));
  EXPECT_TRUE(fs::exists(tmp.path() / ".hidden"));
  for (const char* kept :
       {".map.tmp4194305-12x.ot", ".map.tmp4194305-12.o.t", ".tmp4194305-12.ot"}) {
    EXPECT_TRUE(fs::exists(tmp.path() / kept)) << kept;
  }
  // One without an extension, as atomic_file writes for such a file.
  aged(".notes.tmp4194305-7", "half");
  prepare_output_directory(tmp.path());
  EXPECT_FALSE(fs::exists(tmp.path() / ".notes.tmp4194305-7"));
}

}  // namespace
}  // namespace semex::app
