#include "pipeline/frame_queue.hpp"

#include <nlohmann/json.hpp>

namespace semex::pipeline {

std::string_view to_string(QueuePolicy policy) {
  switch (policy) {
    case QueuePolicy::kBlock:
      return "block";
    case QueuePolicy::kDropNewest:
      return "drop_newest";
    case QueuePolicy::kLatest:
      return "latest";
  }
  return "block";
}

std::optional<QueuePolicy> queue_policy_from_string(std::string_view name) {
  for (QueuePolicy p : {QueuePolicy::kBlock, QueuePolicy::kDropNewest, QueuePolicy::kLatest}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

std::string_view queue_policy_names() { return "block, drop_newest or latest"; }

QueuePolicy parse_queue_policy(std::string_view name) {
  if (const auto p = queue_policy_from_string(name)) return *p;
  throw Error("unknown queue policy '" + std::string(name) + "' (expected " +
              std::string(queue_policy_names()) + ")");
}

std::string_view to_string(PushStatus status) {
  switch (status) {
    case PushStatus::kPushed:
      return "pushed";
    case PushStatus::kDroppedFull:
      return "dropped_full";
    case PushStatus::kStopped:
      return "stopped";
  }
  return "pushed";
}

void to_json(nlohmann::json& j, const QueueStats& s) {
  j = nlohmann::json{{"name", s.name},
                     {"capacity", s.capacity},
                     {"policy", std::string(to_string(s.policy))},
                     {"pushed", s.pushed},
                     {"popped", s.popped},
                     {"dropped",
                      {{std::string(kDropFull), s.dropped_full},
                       {std::string(kDropSuperseded), s.dropped_superseded}}},
                     {"refused_stopped", s.refused_stopped},
                     {"drained", s.drained},
                     {"high_water", s.high_water},
                     {"depth", s.depth}};
}

}  // namespace semex::pipeline
