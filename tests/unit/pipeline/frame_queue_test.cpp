// FrameQueue: the three edge policies, stop handling, and the counters (pushed, popped,
// dropped by reason, high-water depth never above capacity). Threads synchronise through
// latches and the queue's own blocking calls, never sleeps.

#include "pipeline/frame_queue.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <latch>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/core/frame.hpp"

namespace semex::pipeline {
namespace {

using namespace std::chrono_literals;
using FramePtr = std::unique_ptr<Frame>;

FramePtr frame(std::uint64_t id) {
  auto f = std::make_unique<Frame>();
  f->id = id;
  return f;
}

FrameQueue<FramePtr> make_queue(std::size_t capacity, QueuePolicy policy) {
  return FrameQueue<FramePtr>(FrameQueueOptions{"edge", capacity, policy, 1ms});
}

TEST(FrameQueueTest, ParsesPolicyNames) {
  EXPECT_EQ(parse_queue_policy("block"), QueuePolicy::kBlock);
  EXPECT_EQ(parse_queue_policy("drop_newest"), QueuePolicy::kDropNewest);
  EXPECT_EQ(parse_queue_policy("latest"), QueuePolicy::kLatest);
  for (QueuePolicy p : {QueuePolicy::kBlock, QueuePolicy::kDropNewest, QueuePolicy::kLatest}) {
    EXPECT_EQ(queue_policy_from_string(to_string(p)), p);
  }
  EXPECT_FALSE(queue_policy_from_string("Block").has_value());
}

TEST(FrameQueueTest, UnknownPolicyErrorNamesTheAcceptedValues) {
  try {
    (void)parse_queue_policy("newest");
    FAIL() << "no exception";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'newest'"), std::string::npos) << message;
    EXPECT_NE(message.find("block, drop_newest or latest"), std::string::npos) << message;
  }
}

TEST(FrameQueueTest, RejectsZeroCapacity) {
  EXPECT_THROW((void)make_queue(0, QueuePolicy::kBlock), Error);
  EXPECT_THROW(FrameQueue<int>(FrameQueueOptions{"e", 1, QueuePolicy::kBlock, 0ns}), Error);
}

TEST(FrameQueueTest, PopsInPushOrder) {
  auto q = make_queue(3, QueuePolicy::kBlock);
  for (std::uint64_t id = 1; id <= 3; ++id) EXPECT_TRUE(q.push(frame(id)).pushed());
  EXPECT_EQ(q.depth(), 3u);
  for (std::uint64_t id = 1; id <= 3; ++id) {
    auto f = q.pop(0ms);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ((*f)->id, id);
  }
  EXPECT_EQ(q.depth(), 0u);
  const QueueStats s = q.stats();
  EXPECT_EQ(s.pushed, 3u);
  EXPECT_EQ(s.popped, 3u);
  EXPECT_EQ(s.dropped(), 0u);
  EXPECT_EQ(s.high_water, 3u);
}

TEST(FrameQueueTest, DropNewestRefusesWhenFullAndHandsTheFrameBack) {
  auto q = make_queue(2, QueuePolicy::kDropNewest);
  EXPECT_TRUE(q.push(frame(1)).pushed());
  EXPECT_TRUE(q.push(frame(2)).pushed());
  PushResult<FramePtr> r = q.push(frame(3));
  EXPECT_EQ(r.status, PushStatus::kDroppedFull);
  ASSERT_TRUE(r.item.has_value());
  ASSERT_NE(*r.item, nullptr);
  EXPECT_EQ((*r.item)->id, 3u);
  const QueueStats s = q.stats();
  EXPECT_EQ(s.pushed, 2u);
  EXPECT_EQ(s.dropped_full, 1u);
  EXPECT_EQ(s.high_water, 2u);
  // The queued frames are the older ones.
  EXPECT_EQ((*q.pop(0ms))->id, 1u);
  EXPECT_EQ((*q.pop(0ms))->id, 2u);
}

TEST(FrameQueueTest, LatestPopKeepsTheNewestAndHandsTheOlderOnesToTheSink) {
  auto q = make_queue(4, QueuePolicy::kLatest);
  for (std::uint64_t id = 1; id <= 4; ++id) EXPECT_TRUE(q.push(frame(id)).pushed());
  std::vector<std::uint64_t> superseded;
  auto f = q.pop(0ms, [&](FramePtr old) { superseded.push_back(old->id); });
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ((*f)->id, 4u);
  EXPECT_EQ(superseded, (std::vector<std::uint64_t>{1, 2, 3}));
  const QueueStats s = q.stats();
  EXPECT_EQ(s.popped, 1u);
  EXPECT_EQ(s.dropped_superseded, 3u);
  EXPECT_EQ(s.depth, 0u);
  // A single queued frame is not superseded by anything.
  EXPECT_TRUE(q.push(frame(5)).pushed());
  EXPECT_EQ((*q.pop(0ms))->id, 5u);
  EXPECT_EQ(q.stats().dropped_superseded, 3u);
}

TEST(FrameQueueTest, AFullLatestQueueKeepsTheNewestItems) {
  auto q = make_queue(3, QueuePolicy::kLatest);
  std::vector<std::uint64_t> evicted;
  for (std::uint64_t id = 1; id <= 7; ++id) {
    PushResult<FramePtr> r = q.push(frame(id));
    EXPECT_TRUE(r.pushed()) << id;  // the producer is never refused for room
    EXPECT_FALSE(r.item.has_value());
    if (r.evicted) evicted.push_back((*r.evicted)->id);
  }
  // Each push past the capacity gave the oldest back, so 5, 6 and 7 are queued.
  EXPECT_EQ(evicted, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(q.depth(), 3u);
  std::vector<FramePtr> left = q.drain();
  ASSERT_EQ(left.size(), 3u);
  EXPECT_EQ(left[0]->id, 5u);
  EXPECT_EQ(left[1]->id, 6u);
  EXPECT_EQ(left[2]->id, 7u);
  const QueueStats s = q.stats();
  EXPECT_EQ(s.pushed, 7u);
  EXPECT_EQ(s.dropped_full, 4u);  // the queue was full for each of them
  EXPECT_EQ(s.dropped_superseded, 0u);
  // Under latest the full drops were queued first.
  EXPECT_EQ(s.pushed, s.popped + s.dropped_superseded + s.dropped_full + s.drained + s.depth);
}

TEST(FrameQueueTest, AFullLatestQueuePopsTheNewestPushed) {
  auto q = make_queue(1, QueuePolicy::kLatest);
  EXPECT_TRUE(q.push(frame(1)).pushed());
  PushResult<FramePtr> r = q.push(frame(2));
  EXPECT_EQ(r.status, PushStatus::kPushed);
  ASSERT_TRUE(r.evicted.has_value());
  EXPECT_EQ((*r.evicted)->id, 1u);
  EXPECT_EQ((*q.pop(0ms))->id, 2u);
  const QueueStats s = q.stats();
  EXPECT_EQ(s.dropped_full, 1u);
  EXPECT_EQ(s.dropped_superseded, 0u);
  EXPECT_EQ(s.pushed, s.popped + s.dropped_superseded + s.dropped_full + s.drained + s.depth);
}

TEST(FrameQueueTest, APushWithRoomGivesNothingUp) {
  for (QueuePolicy p : {QueuePolicy::kBlock, QueuePolicy::kDropNewest, QueuePolicy::kLatest}) {
    auto q = make_queue(2, p);
    EXPECT_FALSE(q.push(frame(1)).evicted.has_value()) << to_string(p);
    EXPECT_FALSE(q.push(frame(2)).evicted.has_value()) << to_string(p);
  }
}

TEST(FrameQueueTest, BlockedPushCompletesOnceTheConsumerMakesRoom) {
  auto q = make_queue(1, QueuePolicy::kBlock);
  ASSERT_TRUE(q.push(frame(1)).pushed());
  std::latch about_to_push(1);
  PushStatus status = PushStatus::kStopped;
  std::thread producer([&] {
    about_to_push.count_down();
    status = q.push(frame(2)).status;  // waits: the queue is full
  });
  about_to_push.wait();
  auto first = q.pop(10s);
  auto second = q.pop(10s);  // arrives only after the blocked push went through
  producer.join();
  ASSERT_TRUE(first && second);
  EXPECT_EQ((*first)->id, 1u);
  EXPECT_EQ((*second)->id, 2u);
  EXPECT_EQ(status, PushStatus::kPushed);
  EXPECT_EQ(q.stats().high_water, 1u);
  EXPECT_EQ(q.stats().dropped(), 0u);
}

TEST(FrameQueueTest, StopReleasesABlockedPushWithItsFrame) {
  auto q = make_queue(1, QueuePolicy::kBlock);
  ASSERT_TRUE(q.push(frame(1)).pushed());
  std::latch about_to_push(1);
  std::optional<PushResult<FramePtr>> result;
  std::thread producer([&] {
    about_to_push.count_down();
    result.emplace(q.push(frame(2)));
  });
  about_to_push.wait();
  q.request_stop();  // before or during the wait: either way the push gives up
  producer.join();
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status, PushStatus::kStopped);
  ASSERT_TRUE(result->item.has_value());
  EXPECT_EQ((*result->item)->id, 2u);
  EXPECT_EQ(q.stats().refused_stopped, 1u);
  EXPECT_EQ(q.stats().pushed, 1u);
}

TEST(FrameQueueTest, PushAfterStopIsRefusedForEveryPolicy) {
  for (QueuePolicy p : {QueuePolicy::kBlock, QueuePolicy::kDropNewest, QueuePolicy::kLatest}) {
    auto q = make_queue(2, p);
    q.request_stop();
    PushResult<FramePtr> r = q.push(frame(7));
    EXPECT_EQ(r.status, PushStatus::kStopped) << to_string(p);
    EXPECT_EQ((*r.item)->id, 7u);
    EXPECT_EQ(q.depth(), 0u);
  }
}

TEST(FrameQueueTest, EmptyPopTimesOut) {
  auto q = make_queue(2, QueuePolicy::kBlock);
  EXPECT_FALSE(q.pop(2ms).has_value());
  EXPECT_FALSE(q.pop(0ms).has_value());
  EXPECT_EQ(q.stats().popped, 0u);
}

TEST(FrameQueueTest, PopAfterStopReturnsQueuedFramesThenNothingWithoutWaiting) {
  auto q = make_queue(3, QueuePolicy::kBlock);
  ASSERT_TRUE(q.push(frame(1)).pushed());
  ASSERT_TRUE(q.push(frame(2)).pushed());
  q.request_stop();
  EXPECT_EQ((*q.pop(0ms))->id, 1u);
  EXPECT_EQ((*q.pop(0ms))->id, 2u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.pop(60s).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 30s);  // returned, did not wait 60 s
}

TEST(FrameQueueTest, StopWakesAnEmptyPop) {
  auto q = make_queue(1, QueuePolicy::kBlock);
  std::latch waiting(1);
  std::optional<FramePtr> got = frame(99);
  std::thread consumer([&] {
    waiting.count_down();
    got = q.pop(3600s);  // returns within a wait slice of the stop request
  });
  waiting.wait();
  q.request_stop();
  consumer.join();
  EXPECT_FALSE(got.has_value());
}

TEST(FrameQueueTest, DrainTakesEverythingLeftAndTheCountersBalance) {
  auto q = make_queue(4, QueuePolicy::kBlock);
  for (std::uint64_t id = 1; id <= 3; ++id) ASSERT_TRUE(q.push(frame(id)).pushed());
  ASSERT_TRUE(q.pop(0ms).has_value());
  std::vector<FramePtr> left = q.drain();
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0]->id, 2u);
  EXPECT_EQ(left[1]->id, 3u);
  const QueueStats s = q.stats();
  EXPECT_EQ(s.pushed, s.popped + s.dropped_superseded + s.drained + s.depth);
  EXPECT_EQ(s.drained, 2u);
  EXPECT_EQ(s.depth, 0u);
}

// One producer and one consumer at full speed: every pushed item arrives once, in order,
// and the high-water depth never exceeds the capacity.
void run_concurrent(QueuePolicy policy, std::size_t capacity, int items) {
  FrameQueue<int> q(FrameQueueOptions{"edge", capacity, policy, 1ms});
  std::latch start(2);
  std::uint64_t refused = 0;
  std::uint64_t evicted = 0;  // the oldest items a full `latest` queue gave back
  std::thread producer([&] {
    start.arrive_and_wait();
    for (int i = 0; i < items; ++i) {
      PushResult<int> r = q.push(i);
      if (!r.pushed()) ++refused;
      if (r.evicted) ++evicted;
    }
    q.request_stop();  // the consumer still gets what is queued
  });
  std::vector<int> received;
  std::uint64_t superseded = 0;
  start.arrive_and_wait();
  for (;;) {
    std::optional<int> v = q.pop(10s, [&](int) { ++superseded; });
    if (v) {
      received.push_back(*v);
    } else if (q.stop_requested()) {
      // Stopped and empty (pop looks once more after the stop).
      break;
    }
  }
  producer.join();
  const QueueStats s = q.stats();
  EXPECT_LE(s.high_water, capacity);
  EXPECT_GE(s.high_water, 1u);
  // Only `latest` gives the oldest back at a push, and it never refuses one for room; its
  // full drops were queued first, the other policies' never were.
  const bool latest = policy == QueuePolicy::kLatest;
  EXPECT_EQ(latest ? refused : evicted, 0u);
  EXPECT_EQ(refused + evicted, s.dropped_full);
  EXPECT_EQ(s.pushed + refused, static_cast<std::uint64_t>(items));
  EXPECT_EQ(s.popped, received.size());
  EXPECT_EQ(s.dropped_superseded, superseded);
  EXPECT_EQ(s.pushed, s.popped + s.dropped_superseded + evicted);
  for (std::size_t i = 1; i < received.size(); ++i) ASSERT_LT(received[i - 1], received[i]);
  ASSERT_FALSE(received.empty());
  if (policy == QueuePolicy::kBlock) {
    EXPECT_EQ(received.size(), static_cast<std::size_t>(items));
  }
}

TEST(FrameQueueTest, ConcurrentBlockDeliversEverythingInOrderWithinCapacity) {
  run_concurrent(QueuePolicy::kBlock, 3, 20000);
}

TEST(FrameQueueTest, ConcurrentDropNewestAccountsForEveryItem) {
  run_concurrent(QueuePolicy::kDropNewest, 2, 20000);
}

TEST(FrameQueueTest, ConcurrentLatestAccountsForEveryItem) {
  run_concurrent(QueuePolicy::kLatest, 2, 20000);
}

TEST(FrameQueueTest, StatsToJson) {
  auto q = make_queue(2, QueuePolicy::kDropNewest);
  (void)q.push(frame(1));
  (void)q.push(frame(2));
  (void)q.push(frame(3));
  const nlohmann::json j = q.stats();
  EXPECT_EQ(j.at("name"), "edge");
  EXPECT_EQ(j.at("policy"), "drop_newest");
  EXPECT_EQ(j.at("capacity"), 2);
  EXPECT_EQ(j.at("pushed"), 2);
  EXPECT_EQ(j.at("dropped").at("full"), 1);
  EXPECT_EQ(j.at("dropped").at("superseded"), 0);
  EXPECT_EQ(j.at("high_water"), 2);
  EXPECT_EQ(j.at("depth"), 2);
}

}  // namespace
}  // namespace semex::pipeline
