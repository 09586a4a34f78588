#pragma once
// Where the capture stage gets its frames (stage 1): a recorded sequence replayed
// from disk (ReplaySource), or any producer of frames one at a time (GeneratorSource: the
// simulator rendering along a flight, a test's synthetic frames).
//
// A source is driven by one thread (the capture stage, or the sequential loop); only
// request_stop() may be called from another. The caller owns the source; a pipeline or a
// ClosedLoop borrows it for its run and owns each frame from the moment next() returns it.
// A drone's camera driver is one more implementation: each frame carries its camera pose
// (T_W_C, from the vehicle's state estimate at the frame's stamp), colour and depth in metres,
// and camera() describes every frame's intrinsics. A frame the source cannot produce (a corrupt
// image on disk) is skipped, named in a warning and counted in unreadable(), never dropped
// silently: the pipeline books it in its frame accounting as rejected by capture.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>

#include "semex/core/frame.hpp"
#include "semex/core/pinhole_camera.hpp"
#include "semex/io/tum_sequence_reader.hpp"

namespace semex::pipeline {

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // The next frame, or nullptr when the source has no more or stop was requested. May block
  // (pacing, a camera). A source may set frame.at(Stage::kCapture).started_ns to when its
  // work on the frame began (after any pacing wait), so that the wait is not counted as
  // capture service time; the pipeline stamps the call's start otherwise.
  [[nodiscard]] virtual std::unique_ptr<Frame> next() = 0;
  // The camera every frame is taken with (the projection stage's intrinsics).
  [[nodiscard]] virtual PinholeCamera camera() const = 0;
  // How many frames the source will offer in all (delivered + unreadable), when known.
  [[nodiscard]] virtual std::optional<std::size_t> size() const { return std::nullopt; }
  // Frames skipped so far because they could not be produced.
  [[nodiscard]] virtual std::uint64_t unreadable() const { return 0; }
  // Any thread: a next() that is waiting returns nullptr promptly, and later calls too.
  virtual void request_stop() {}
};

enum class ReplayPacing {
  kAsFastAsPossible,  // each next() reads the following frame at once
  kRealTime,          // frame i is released at (stamp_i - stamp_0) / rate after the first
};

[[nodiscard]] std::string_view to_string(ReplayPacing pacing);

inline constexpr double kMinReplayRate = 0.001;
inline constexpr double kMaxReplayRate = 1000.0;

struct ReplayOptions {
  ReplayPacing pacing = ReplayPacing::kAsFastAsPossible;
  // Real-time multiplier: 2 replays twice as fast as recorded. In [kMinReplayRate,
  // kMaxReplayRate].
  double rate = 1.0;
  // Refuse a sequence without labels/ (the oracle segmenter fuses ground-truth labels).
  bool require_labels = false;
  TumReadOptions read;

  void validate() const;  // throws InvalidField ("rate")
};

// A TUM-layout sequence (TumSequenceReader) replayed frame by frame.
class ReplaySource final : public FrameSource {
 public:
  // Throws what TumSequenceReader::open throws, IoError when labels are required and
  // missing, InvalidField for bad options.
  explicit ReplaySource(const std::filesystem::path& dir, ReplayOptions options = {});

  // Paced frames come out late, never early, and never in a burst to catch up: a consumer
  // that falls behind gets the next frame at once (the queue policy decides what to drop).
  [[nodiscard]] std::unique_ptr<Frame> next() override;
  [[nodiscard]] PinholeCamera camera() const override { return reader_.camera(); }
  [[nodiscard]] std::optional<std::size_t> size() const override { return reader_.size(); }
  [[nodiscard]] std::uint64_t unreadable() const override {
    return unreadable_.load(std::memory_order_relaxed);
  }
  void request_stop() override;

  [[nodiscard]] const TumSequenceReader& reader() const { return reader_; }
  [[nodiscard]] const ReplayOptions& options() const { return options_; }

 private:
  // Waits until frame `index` is due; false when stop was requested meanwhile.
  [[nodiscard]] bool wait_until_due(std::size_t index);

  TumSequenceReader reader_;
  ReplayOptions options_;
  std::size_t index_ = 0;
  std::atomic<std::uint64_t> unreadable_{0};
  std::optional<std::chrono::steady_clock::time_point> start_;  // when frame 0 was due
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  std::atomic<bool> stop_{false};
};

// Frames from a callable, until it returns nullptr: the hook for a simulator-driven capture
// (render the next pose of a flight) and for tests. Stop is honoured between calls.
class GeneratorSource final : public FrameSource {
 public:
  using Generator = std::function<std::unique_ptr<Frame>()>;

  GeneratorSource(PinholeCamera camera, Generator generator,
                  std::optional<std::size_t> size = std::nullopt);

  [[nodiscard]] std::unique_ptr<Frame> next() override;
  [[nodiscard]] PinholeCamera camera() const override { return camera_; }
  [[nodiscard]] std::optional<std::size_t> size() const override { return size_; }
  void request_stop() override { stop_.store(true, std::memory_order_release); }

 private:
  PinholeCamera camera_;
  Generator generator_;
  std::optional<std::size_t> size_;
  std::atomic<bool> stop_{false};
  bool ended_ = false;
};

}  // namespace semex::pipeline
