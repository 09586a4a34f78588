#include "profiling/recorder/chrome_trace.hpp"

#include <charconv>
#include <nlohmann/json.hpp>
#include <system_error>

#include "profiling/recorder/stage_names.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

constexpr int kPid = 1;

// Nanoseconds as microseconds with three decimals: exact, and no exponent notation.
void append_us(std::string& out, std::int64_t ns) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), static_cast<double>(ns) / 1000.0,
                               std::chars_format::fixed, 3);
  out.append(buf, r.ptr);
}

void append_quoted(std::string& out, const std::string& text) {
  out += nlohmann::json(text).dump();  // JSON string escaping
}

void append_metadata(std::string& out, const char* what, int tid, const std::string& key,
                     const nlohmann::json& value) {
  nlohmann::json m = {
      {"name", what}, {"ph", "M"}, {"pid", kPid}, {"tid", tid}, {"args", {{key, value}}}};
  out += m.dump();
}

}  // namespace

ChromeTrace::ChromeTrace(std::int64_t origin_ns, std::size_t max_events)
    : origin_ns_(origin_ns), max_events_(max_events) {
  for (const std::string_view name : kStageNames) track_names_.emplace_back(name);
  // Reserve a little: the vector grows with the run, up to the cap.
  events_.reserve(std::min<std::size_t>(max_events_, 1024));
}

int ChromeTrace::add_track(std::string name) {
  const std::lock_guard lock(mutex_);
  track_names_.push_back(std::move(name));
  return static_cast<int>(track_names_.size());
}

bool ChromeTrace::add_complete(TraceEvent event) {
  const std::lock_guard lock(mutex_);
  if (events_.size() >= max_events_) {
    ++dropped_;
    return false;
  }
  if (event.duration_ns < 0) event.duration_ns = 0;
  events_.push_back(std::move(event));
  return true;
}

bool ChromeTrace::add_stage(Stage stage, std::uint64_t frame_id, const StageStamps& stamps) {
  if (stamps.started_ns == 0 || stamps.finished_ns == 0) return false;
  TraceEvent e;
  e.name = std::string(stage_name(stage));
  e.category = "stage";
  e.tid = stage_tid(stage);
  e.start_ns = stamps.started_ns;
  e.duration_ns = stamps.finished_ns - stamps.started_ns;
  e.frame_id = static_cast<std::int64_t>(frame_id);
  if (stamps.enqueued_ns != 0) e.wait_ns = stamps.started_ns - stamps.enqueued_ns;
  return add_complete(std::move(e));
}

std::size_t ChromeTrace::event_count() const {
  const std::lock_guard lock(mutex_);
  return events_.size();
}

std::uint64_t ChromeTrace::dropped_events() const {
  const std::lock_guard lock(mutex_);
  return dropped_;
}

std::string ChromeTrace::to_string() const {
  const std::lock_guard lock(mutex_);
  std::string out;
  out.reserve(256 + 64 * track_names_.size() + 170 * events_.size());
  out += "{\"traceEvents\":[\n";
  append_metadata(out, "process_name", 0, "name", "semex");
  for (std::size_t i = 0; i < track_names_.size(); ++i) {
    const int tid = static_cast<int>(i) + 1;
    out += ",\n";
    append_metadata(out, "thread_name", tid, "name", track_names_[i]);
    out += ",\n";
    append_metadata(out, "thread_sort_index", tid, "sort_index", tid);
  }
  for (const TraceEvent& e : events_) {
    out += ",\n{\"name\":";
    append_quoted(out, e.name);
    out += ",\"cat\":";
    append_quoted(out, e.category);
    out += ",\"ph\":\"X\",\"ts\":";
    append_us(out, e.start_ns - origin_ns_);
    out += ",\"dur\":";
    append_us(out, e.duration_ns);
    out += ",\"pid\":" + std::to_string(kPid) + ",\"tid\":" + std::to_string(e.tid) + ",\"args\":{";
    bool first = true;
    if (e.frame_id >= 0) {
      out += "\"frame\":" + std::to_string(e.frame_id);
      first = false;
    }
    if (e.wait_ns >= 0) {
      out += first ? "" : ",";
      out += "\"queue_wait_us\":";
      append_us(out, e.wait_ns);
    }
    out += "}}";
  }
  out += "\n],\"displayTimeUnit\":\"ms\",\"otherData\":{\"max_events\":" +
         std::to_string(max_events_) + ",\"dropped_events\":" + std::to_string(dropped_) + "}}\n";
  return out;
}

void ChromeTrace::write(const std::filesystem::path& file) const {
  write_file_atomically(file, to_string());
}

}  // namespace semex::profiling
