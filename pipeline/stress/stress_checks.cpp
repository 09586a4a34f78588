#include "pipeline/stress/stress_checks.hpp"

#include <map>
#include <string>

#include "semex/core/errors.hpp"

namespace semex::pipeline {

Invariant check_accounting(const PipelineResult& result) {
  const FrameCounts& c = result.counts;
  return {"accounting_balanced", result.check.balanced, static_cast<double>(c.accounted()),
          static_cast<double>(c.captured), result.check.description};
}

Invariant check_queue_high_water(const std::vector<QueueStats>& queues) {
  Invariant inv{"queue_high_water", !queues.empty(), 0.0, 0.0, ""};
  if (queues.empty()) inv.detail = "no queue statistics (not a threaded run?)";
  double worst = -1.0;
  for (const QueueStats& q : queues) {
    const bool ok = q.high_water <= q.capacity;
    inv.ok = inv.ok && ok;
    const double ratio = static_cast<double>(q.high_water) / static_cast<double>(q.capacity);
    if (ratio > worst) {
      worst = ratio;
      inv.value = static_cast<double>(q.high_water);
      inv.bound = static_cast<double>(q.capacity);
    }
    inv.detail += (inv.detail.empty() ? "" : "; ") + q.name + ": high water " +
                  std::to_string(q.high_water) + " of " + std::to_string(q.capacity) +
                  (ok ? "" : " (ABOVE CAPACITY)");
  }
  return inv;
}

Invariant check_stop_latency(std::chrono::nanoseconds measured, const PipelineResult& result,
                             int bound_ms) {
  const double ms = std::chrono::duration<double, std::milli>(measured).count();
  const double stages_ms = std::chrono::duration<double, std::milli>(result.stop_latency).count();
  Invariant inv{"stop_latency", result.stopped && !result.stop_timed_out && ms <= bound_ms, ms,
                static_cast<double>(bound_ms), ""};
  if (!result.stopped) {
    inv.detail = "the run ended without a stop request";
  } else {
    inv.detail = "stop request -> run returned " + std::to_string(ms) +
                 " ms (-> last stage ended " + std::to_string(stages_ms) + " ms)" +
                 (result.stop_timed_out ? "; the stage threads outlived stop_timeout_ms" : "");
  }
  return inv;
}

Invariant check_map_file(const std::filesystem::path& file, const SemanticOcTree& tree) {
  Invariant inv{"map_saved", false, 0.0, static_cast<double>(tree.size()), ""};
  try {
    const auto loaded = SemanticOcTree::load(file, tree.num_classes());
    inv.value = static_cast<double>(loaded->size());
    inv.ok = loaded->size() == tree.size();
    inv.detail = file.filename().string() + " loads with " + std::to_string(loaded->size()) +
                 " nodes and " + std::to_string(loaded->num_classes()) + " classes; the map has " +
                 std::to_string(tree.size()) + " nodes";
  } catch (const Error& e) {
    inv.detail = std::string("does not load: ") + e.what();
  }
  return inv;
}

Invariant check_fault_rejections(const FaultPlan& plan, const FaultCounts& injected,
                                 const FrameCounts& counts) {
  // Expected (stage, reason) -> injected frames that carry it.
  std::map<std::pair<std::string, std::string>, std::uint64_t> expected;
  for (const FaultKind k : plan.enabled_faults()) {
    if (const auto r = expected_rejection(k)) {
      expected[{std::string(r->stage), std::string(r->reason)}] += injected.get(k);
    }
  }
  const std::uint64_t lost = counts.dropped_total() + counts.in_flight_at_stop;
  Invariant inv{"fault_rejections", true, static_cast<double>(counts.rejected_total()), 0.0, ""};
  std::uint64_t bound = 0;
  for (const auto& [key, n] : expected) bound += n;
  inv.bound = static_cast<double>(bound);
  std::string detail;
  const auto add = [&detail](const std::string& s) { detail += (detail.empty() ? "" : "; ") + s; };
  for (const auto& [key, n] : expected) {
    const auto it = counts.rejected.find(key);
    const std::uint64_t got = it == counts.rejected.end() ? 0 : it->second;
    const std::uint64_t low = n > lost ? n - lost : 0;
    const bool ok = got >= low && got <= n;
    inv.ok = inv.ok && ok;
    add(key.first + "/" + key.second + ": " + std::to_string(got) + " rejected, " +
        std::to_string(n) + " injected" + (ok ? "" : " (MISMATCH)"));
  }
  for (const auto& [key, n] : counts.rejected) {
    if (expected.count(key) == 0) {
      inv.ok = false;
      add(key.first + "/" + key.second + ": " + std::to_string(n) +
          " rejected, no injected fault explains it");
    }
  }
  if (detail.empty()) detail = "no rejections expected and none occurred";
  inv.detail = detail + " (frames lost to drops or the stop: " + std::to_string(lost) + ")";
  return inv;
}

}  // namespace semex::pipeline
