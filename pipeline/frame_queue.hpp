#pragma once
// A bounded single-producer / single-consumer queue for one stage edge, on
// moodycamel's BlockingReaderWriterCircularBuffer: its capacity is fixed at construction and
// no call ever grows it, so a slow stage can hold at most `capacity` frames of an edge.
//
// Policies (per edge, from config/pipeline.yaml):
//   block        the producer waits for room (backpressure). The wait is a loop of timed
//                waits of `wait_slice` that re-checks the stop flag, so a stop request ends it
//                within one slice even when the consumer has gone.
//   drop_newest  a full queue refuses the new item at once; it is counted as dropped "full"
//                and handed back to the producer.
//   latest       the queue keeps the newest items. A push to a full queue takes the oldest
//                queued item out to make room (only a consumer stalled for `capacity`
//                producer periods lets it fill, since every pop empties it); that item is
//                counted as dropped "full", as under drop_newest (the queue was full), and
//                handed back to the producer. The consumer takes everything queued and keeps
//                the newest; the older items are counted as dropped "superseded" and handed
//                to the pop's sink. The circular buffer allows one reader only, so under
//                `latest` every dequeue (the producer's included) holds a mutex; the producer
//                only tries it, and while the consumer holds it (reading, which frees slots)
//                retries the push, yielding, instead of waiting.
//
// No item is ever destroyed unseen: a refused push returns the item, so does a push that
// made room (the oldest), superseded items go to the sink of pop(), and drain() returns what
// is left at shutdown. The counters satisfy, at any quiescent point,
//   pushed == popped + dropped_superseded + evicted + drained + depth
// where evicted is dropped_full under `latest` (its full drops were queued first) and 0 under
// the other policies (theirs never were). Exactly one thread may push and one thread may pop; the
// counters, stats(), depth() and request_stop() may be used from any thread.

#include <readerwriterqueue/readerwritercircularbuffer.h>

#include <atomic>
#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "semex/core/errors.hpp"

namespace semex::pipeline {

enum class QueuePolicy { kBlock, kDropNewest, kLatest };

// "block", "drop_newest", "latest".
[[nodiscard]] std::string_view to_string(QueuePolicy policy);
// The policy named `name`; nullopt for any other text (config readers report it with the key).
[[nodiscard]] std::optional<QueuePolicy> queue_policy_from_string(std::string_view name);
// As queue_policy_from_string, but an unknown name throws semex::Error naming the accepted
// values: "unknown queue policy 'x' (expected block, drop_newest or latest)".
[[nodiscard]] QueuePolicy parse_queue_policy(std::string_view name);
// "block, drop_newest or latest", for error messages.
[[nodiscard]] std::string_view queue_policy_names();

enum class PushStatus { kPushed, kDroppedFull, kStopped };
[[nodiscard]] std::string_view to_string(PushStatus status);

// The outcome of a push. When the item was not queued (dropped_full, stopped) it comes back
// here, and so does the oldest item a full `latest` queue dropped to make room for it, so the
// producer can account for them (FrameAccounting) before letting them go.
template <class T>
struct [[nodiscard]] PushResult {
  PushStatus status = PushStatus::kPushed;
  std::optional<T> item;     // set exactly when status != kPushed
  std::optional<T> evicted;  // `latest` only: the oldest item, dropped ("full") for room

  [[nodiscard]] bool pushed() const { return status == PushStatus::kPushed; }
};

// Drop reasons as FrameAccounting and reports name them.
inline constexpr std::string_view kDropFull = "full";
inline constexpr std::string_view kDropSuperseded = "superseded";

// A snapshot of one queue's counters (each counter is exact; the snapshot as a whole is not
// atomic while the threads run).
struct QueueStats {
  std::string name;
  std::size_t capacity = 0;
  QueuePolicy policy = QueuePolicy::kBlock;
  std::uint64_t pushed = 0;              // items queued
  std::uint64_t popped = 0;              // items handed to the consumer by pop()
  std::uint64_t dropped_full = 0;        // dropped for a full queue: the new item (drop_newest)
                                         // or the oldest (latest)
  std::uint64_t dropped_superseded = 0;  // items discarded by a `latest` pop
  std::uint64_t refused_stopped = 0;     // pushes refused because stop was requested
  std::uint64_t drained = 0;             // items taken out by drain()
  std::size_t high_water = 0;            // largest depth seen right after a push
  std::size_t depth = 0;                 // items queued now (approximate while running)

  [[nodiscard]] std::uint64_t dropped() const { return dropped_full + dropped_superseded; }
};

void to_json(nlohmann::json& j, const QueueStats& s);

struct FrameQueueOptions {
  std::string name;          // the edge, e.g. "capture_to_segmentation"
  std::size_t capacity = 4;  // >= 1
  QueuePolicy policy = QueuePolicy::kBlock;
  std::chrono::nanoseconds wait_slice = std::chrono::milliseconds(5);  // > 0, stop re-check
};

// T: a movable, default-constructible element (std::unique_ptr<Frame> in the pipeline).
template <class T>
requires std::movable<T> && std::default_initializable<T>
class FrameQueue {
 public:
  // Receives the items a `latest` pop discards, oldest first, in the consumer's thread.
  using Sink = std::function<void(T)>;

  explicit FrameQueue(FrameQueueOptions options)
      : options_(checked(std::move(options))), buffer_(options_.capacity) {}
  FrameQueue(const FrameQueue&) = delete;
  FrameQueue& operator=(const FrameQueue&) = delete;

  // Producer thread only. See the policies above.
  [[nodiscard]] PushResult<T> push(T item) {
    if (stop_requested()) return refuse(PushStatus::kStopped, std::move(item));
    std::optional<T> evicted;
    if (options_.policy == QueuePolicy::kBlock) {
      // The rvalue overload moves from `item` only when it enqueues, so a timed-out slice
      // leaves it intact for the next one.
      while (!buffer_.wait_enqueue_timed(std::move(item), slice_us())) {
        if (stop_requested()) return refuse(PushStatus::kStopped, std::move(item));
      }
    } else if (options_.policy == QueuePolicy::kLatest) {
      // Full: take the oldest out, then try again (only this thread enqueues, so a slot
      // freed stays free). take_oldest gives nothing when the consumer is reading: it is
      // emptying the queue, so a retry soon finds room.
      while (!buffer_.try_enqueue(std::move(item))) {
        if (!evicted) {
          evicted = take_oldest();
        }
        if (!evicted) std::this_thread::yield();
      }
    } else if (!buffer_.try_enqueue(std::move(item))) {
      return refuse(PushStatus::kDroppedFull, std::move(item));
    }
    pushed_.fetch_add(1, std::memory_order_relaxed);
    // Only this thread writes high_water_, so a load-compare-store is race free.
    const std::size_t depth = buffer_.size_approx();
    if (depth > high_water_.load(std::memory_order_relaxed)) {
      high_water_.store(depth, std::memory_order_relaxed);
    }
    return {PushStatus::kPushed, std::nullopt, std::move(evicted)};
  }

  // Consumer thread only. Waits up to `timeout` for an item (in slices, so a stop request
  // ends an empty wait within one slice; items already queued are still returned after a
  // stop, so a consumer can finish them). nullopt on timeout, or when stopped and empty.
  // Under `latest` the older items queued with the newest go to `superseded` (when set).
  [[nodiscard]] std::optional<T> pop(std::chrono::nanoseconds timeout, const Sink& superseded) {
    const auto lock = reader_lock();
    std::optional<T> item = wait_for_item(timeout);
    if (!item) return item;
    if (options_.policy == QueuePolicy::kLatest) {
      T next;
      while (buffer_.try_dequeue(next)) {
        dropped_superseded_.fetch_add(1, std::memory_order_relaxed);
        if (superseded) superseded(std::move(*item));
        *item = std::move(next);
      }
    }
    popped_.fetch_add(1, std::memory_order_relaxed);
    return item;
  }
  // As above; superseded items are destroyed (still counted).
  [[nodiscard]] std::optional<T> pop(std::chrono::nanoseconds timeout) {
    return pop(timeout, Sink{});
  }

  // Consumer side (or after the consumer thread ended): takes every queued item, oldest
  // first, without waiting, for in-flight accounting at shutdown.
  [[nodiscard]] std::vector<T> drain() {
    const auto lock = reader_lock();
    std::vector<T> items;
    T item;
    while (buffer_.try_dequeue(item)) items.push_back(std::move(item));
    drained_.fetch_add(items.size(), std::memory_order_relaxed);
    return items;
  }

  // Any thread. Later pushes are refused (kStopped); a blocked push and an empty pop return
  // within one wait slice.
  void request_stop() { stop_.store(true, std::memory_order_release); }
  [[nodiscard]] bool stop_requested() const { return stop_.load(std::memory_order_acquire); }

  [[nodiscard]] const std::string& name() const { return options_.name; }
  [[nodiscard]] std::size_t capacity() const { return options_.capacity; }
  [[nodiscard]] QueuePolicy policy() const { return options_.policy; }
  [[nodiscard]] std::size_t depth() const { return buffer_.size_approx(); }
  [[nodiscard]] std::size_t high_water() const {
    return high_water_.load(std::memory_order_relaxed);
  }

  [[nodiscard]] QueueStats stats() const {
    QueueStats s;
    s.name = options_.name;
    s.capacity = options_.capacity;
    s.policy = options_.policy;
    s.pushed = pushed_.load(std::memory_order_relaxed);
    s.popped = popped_.load(std::memory_order_relaxed);
    s.dropped_full = dropped_full_.load(std::memory_order_relaxed);
    s.dropped_superseded = dropped_superseded_.load(std::memory_order_relaxed);
    s.refused_stopped = refused_stopped_.load(std::memory_order_relaxed);
    s.drained = drained_.load(std::memory_order_relaxed);
    s.high_water = high_water();
    s.depth = depth();
    return s;
  }

 private:
  static FrameQueueOptions checked(FrameQueueOptions o) {
    if (o.capacity < 1) throw Error("frame queue '" + o.name + "': capacity must be >= 1");
    if (o.wait_slice <= std::chrono::nanoseconds::zero()) {
      throw Error("frame queue '" + o.name + "': wait_slice must be > 0");
    }
    return o;
  }

  // The circular buffer waits in whole microseconds; a sub-microsecond slice would spin.
  [[nodiscard]] std::int64_t slice_us() const {
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(options_.wait_slice);
    return us.count() > 0 ? us.count() : 1;
  }

  [[nodiscard]] PushResult<T> refuse(PushStatus status, T item) {
    auto& counter = status == PushStatus::kStopped ? refused_stopped_ : dropped_full_;
    counter.fetch_add(1, std::memory_order_relaxed);
    return {status, std::optional<T>(std::move(item)), std::nullopt};
  }

  // Under `latest` the producer dequeues too (take_oldest), and the buffer allows one reader:
  // every dequeue holds reader_mutex_. The other policies have one reader and take no lock.
  [[nodiscard]] std::unique_lock<std::mutex> reader_lock() {
    return options_.policy == QueuePolicy::kLatest ? std::unique_lock(reader_mutex_)
                                                   : std::unique_lock<std::mutex>();
  }

  // Producer, `latest`, the queue full: takes the oldest item out (counted as dropped full)
  // so the new one fits. Never waits for the lock: the consumer holds it while it reads, and
  // also while it waits on an empty queue, which a push fills without the lock. Nothing when
  // the lock is taken or the queue is empty by now.
  [[nodiscard]] std::optional<T> take_oldest() {
    const std::unique_lock lock(reader_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return std::nullopt;
    T oldest;
    if (!buffer_.try_dequeue(oldest)) return std::nullopt;  // the consumer emptied it
    dropped_full_.fetch_add(1, std::memory_order_relaxed);
    return std::optional<T>(std::move(oldest));
  }

  [[nodiscard]] std::optional<T> wait_for_item(std::chrono::nanoseconds timeout) {
    T item;
    if (buffer_.try_dequeue(item)) return std::optional<T>(std::move(item));
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!stop_requested()) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      const std::int64_t wait_us = left.count() < slice_us() ? left.count() : slice_us();
      if (buffer_.wait_dequeue_timed(item, wait_us)) return std::optional<T>(std::move(item));
    }
    // One last look: an item may have arrived with the stop request or at the deadline.
    if (buffer_.try_dequeue(item)) return std::optional<T>(std::move(item));
    return std::nullopt;
  }

  FrameQueueOptions options_;
  moodycamel::BlockingReaderWriterCircularBuffer<T> buffer_;
  std::mutex reader_mutex_;  // `latest` only: see reader_lock()
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> popped_{0};
  std::atomic<std::uint64_t> dropped_full_{0};
  std::atomic<std::uint64_t> dropped_superseded_{0};
  std::atomic<std::uint64_t> refused_stopped_{0};
  std::atomic<std::uint64_t> drained_{0};
  std::atomic<std::size_t> high_water_{0};
};

}  // namespace semex::pipeline
