// SharedMap: readers and the writer see the one tree, and every access, from any thread,
// records its lock wait and hold (histograms, and trace slices when a trace is attached).

#include "pipeline/stage_shared_map.hpp"

#include <gtest/gtest.h>

#include <latch>
#include <nlohmann/json.hpp>
#include <thread>

#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

std::unique_ptr<SemanticOcTree> small_tree() { return std::make_unique<SemanticOcTree>(0.4, 5); }

TEST(SharedMapTest, RecordsEveryReadAndWrite) {
  SharedMap map(small_tree());
  map.write(
      [](SemanticOcTree& t) { (void)t.updateNode(octomap::point3d(1.0f, 2.0f, 3.0f), true); });
  const std::size_t size = map.read([](const SemanticOcTree& t) { return t.size(); });
  EXPECT_GT(size, 0u);
  (void)map.read([](const SemanticOcTree& t) { return t.getNumLeafNodes(); });
  const MapLockReport r = map.lock_report();
  EXPECT_EQ(r.write_wait.count, 1u);
  EXPECT_EQ(r.write_hold.count, 1u);
  EXPECT_EQ(r.read_wait.count, 2u);
  EXPECT_EQ(r.read_hold.count, 2u);
  const nlohmann::json j = r;
  EXPECT_TRUE(j.contains("read_hold"));
}

TEST(SharedMapTest, ConcurrentReaderAndWriterAreBothRecorded) {
  SharedMap map(small_tree());
  profiling::ChromeTrace trace(profiling::steady_now_ns());
  map.attach_trace(trace);
  std::latch writer_holds(1);
  std::latch reader_asked(1);
  std::thread writer([&] {
    map.write([&](SemanticOcTree&) {
      writer_holds.count_down();
      // Hold until the reader thread runs, so the two overlap in time.
      reader_asked.wait();
    });
  });
  writer_holds.wait();
  std::thread reader([&] {
    reader_asked.count_down();
    (void)map.read([](const SemanticOcTree& t) { return t.size(); });
  });
  reader.join();
  writer.join();
  const MapLockReport r = map.lock_report();
  EXPECT_EQ(r.read_wait.count, 1u);
  EXPECT_EQ(r.write_hold.count, 1u);
  EXPECT_GE(trace.event_count(), 2u);  // at least both holds
}

TEST(SharedMapTest, NullTreeIsAnError) { EXPECT_THROW(SharedMap(nullptr), Error); }

}  // namespace
}  // namespace semex::pipeline
