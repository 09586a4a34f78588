#pragma once
// The stress run's end-of-run invariants (docs/architecture.md, Faults and stress), each an
// Invariant:
//   accounting_balanced   captured == completed + dropped + rejected + in flight
//   queue_high_water      every edge's high-water mark (exact, from its counters) within
//                         its capacity
//   stop_latency          stop request -> run returned (every stage ended, queues drained)
//                         within the bound, and the pipeline's own stop did not time out
//   map_saved             the map file written (atomically) loads back with K classes and
//                         the same number of nodes as the map in memory
//   fault_rejections      every rejection is explained by an injected fault: per expected
//                         (stage, reason) (fault_kind.hpp) the count lies in
//                         [injected - lost, injected], lost = frames dropped on edges or in
//                         flight at stop (a faulty frame may be among them), and no other
//                         rejection reason occurs

#include <chrono>
#include <filesystem>
#include <vector>

#include "pipeline/faults/fault_plan.hpp"
#include "pipeline/staged_pipeline.hpp"
#include "pipeline/stress/stress_monitor.hpp"

namespace semex::pipeline {

[[nodiscard]] Invariant check_accounting(const PipelineResult& result);
[[nodiscard]] Invariant check_queue_high_water(const std::vector<QueueStats>& queues);
[[nodiscard]] Invariant check_stop_latency(std::chrono::nanoseconds measured,
                                           const PipelineResult& result, int bound_ms);
// Loads `file` (written before) and compares it with `tree`.
[[nodiscard]] Invariant check_map_file(const std::filesystem::path& file,
                                       const SemanticOcTree& tree);
[[nodiscard]] Invariant check_fault_rejections(const FaultPlan& plan, const FaultCounts& injected,
                                               const FrameCounts& counts);

}  // namespace semex::pipeline
