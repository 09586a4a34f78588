// FrameAccounting: the balance captured == completed + dropped + rejected + in flight, the
// description of a mismatch, concurrent updates, and the JSON shape.

#include "pipeline/frame_accounting.hpp"

#include <gtest/gtest.h>

#include <latch>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

namespace semex::pipeline {
namespace {

TEST(FrameAccountingTest, EmptyAccountingIsBalanced) {
  const FrameAccounting a;
  EXPECT_TRUE(a.check().balanced) << a.check().description;
}

TEST(FrameAccountingTest, BalancedRunPassesTheCheck) {
  FrameAccounting a;
  a.add_captured(10);
  a.add_completed(6);
  a.add_dropped("capture_to_segmentation", "full", 2);
  a.add_rejected("projection", "bad probabilities");
  a.add_in_flight_at_stop();
  const AccountingCheck c = a.check();
  EXPECT_TRUE(c.balanced);
  EXPECT_EQ(c.description,
            "captured 10 == completed 6 + dropped 2 + rejected 1 + in flight 1 = 10");
}

TEST(FrameAccountingTest, MissingFramesAreDescribed) {
  FrameAccounting a;
  a.add_captured(10);
  a.add_completed(7);
  a.add_dropped("fusion_to_planning", "superseded");
  a.add_in_flight_at_stop();
  const AccountingCheck c = a.check();
  EXPECT_FALSE(c.balanced);
  EXPECT_EQ(c.description,
            "captured 10 != completed 7 + dropped 1 + rejected 0 + in flight 1 = 9: 1 frame "
            "unaccounted for");
}

TEST(FrameAccountingTest, FramesCountedTwiceAreDescribed) {
  FrameAccounting a;
  a.add_captured(3);
  a.add_completed(3);
  a.add_rejected("segmentation", "empty image", 2);
  const AccountingCheck c = a.check();
  EXPECT_FALSE(c.balanced);
  EXPECT_NE(c.description.find("2 frames more accounted than captured"), std::string::npos)
      << c.description;
}

TEST(FrameAccountingTest, CountsDropsAndRejectionsPerEdgeStageAndReason) {
  FrameAccounting a;
  a.add_dropped("capture_to_segmentation", "full");
  a.add_dropped("capture_to_segmentation", "full");
  a.add_dropped("capture_to_segmentation", "superseded");
  a.add_dropped("fusion_to_planning", "full");
  a.add_rejected("projection", "no depth");
  const FrameCounts c = a.counts();
  EXPECT_EQ(c.dropped.at({"capture_to_segmentation", "full"}), 2u);
  EXPECT_EQ(c.dropped.at({"capture_to_segmentation", "superseded"}), 1u);
  EXPECT_EQ(c.dropped.at({"fusion_to_planning", "full"}), 1u);
  EXPECT_EQ(c.dropped_total(), 4u);
  EXPECT_EQ(c.rejected_total(), 1u);
  EXPECT_EQ(c.accounted(), 5u);
}

TEST(FrameAccountingTest, ConcurrentUpdatesAreAllCounted) {
  constexpr int kThreads = 4;
  constexpr int kFrames = 2000;
  FrameAccounting a;
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      for (int i = 0; i < kFrames; ++i) {
        a.add_captured();
        switch (i % 4) {
          case 0:
          case 1:
            a.add_completed();
            break;
          case 2:
            a.add_dropped(t % 2 == 0 ? "edge_a" : "edge_b", "full");
            break;
          default:
            a.add_rejected("projection", "bad");
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  const FrameCounts c = a.counts();
  EXPECT_EQ(c.captured, static_cast<std::uint64_t>(kThreads * kFrames));
  EXPECT_EQ(c.completed, static_cast<std::uint64_t>(kThreads * kFrames / 2));
  EXPECT_EQ(c.dropped.at({"edge_a", "full"}), static_cast<std::uint64_t>(2 * kFrames / 4));
  EXPECT_EQ(c.dropped.at({"edge_b", "full"}), static_cast<std::uint64_t>(2 * kFrames / 4));
  EXPECT_EQ(c.rejected_total(), static_cast<std::uint64_t>(kThreads * kFrames / 4));
  EXPECT_TRUE(a.check().balanced) << a.check().description;
}

TEST(FrameAccountingTest, ToJsonNestsByEdgeAndReason) {
  FrameAccounting a;
  a.add_captured(4);
  a.add_completed(1);
  a.add_dropped("capture_to_segmentation", "full");
  a.add_rejected("projection", "no depth");
  a.add_in_flight_at_stop();
  const nlohmann::json j = a.to_json();
  EXPECT_EQ(j.at("captured"), 4);
  EXPECT_EQ(j.at("completed"), 1);
  EXPECT_EQ(j.at("dropped").at("capture_to_segmentation").at("full"), 1);
  EXPECT_EQ(j.at("dropped_total"), 1);
  EXPECT_EQ(j.at("rejected").at("projection").at("no depth"), 1);
  EXPECT_EQ(j.at("rejected_total"), 1);
  EXPECT_EQ(j.at("in_flight_at_stop"), 1);
  EXPECT_EQ(j.at("balanced"), true);
  EXPECT_TRUE(j.at("check").is_string());
  EXPECT_TRUE(FrameAccounting().to_json().at("dropped").is_object());
}

}  // namespace
}  // namespace semex::pipeline
