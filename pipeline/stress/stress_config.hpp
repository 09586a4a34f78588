#pragma once
// config/stress.yaml: the bounds of the stress run's invariants and the fault parameters.
//
//   stress:
//     sample_period_ms: 50, warmup_s: 2.0, memory_growth_mib: 256.0, watchdog_ms: 1000,
//     stop_latency_ms: 1000
//     faults: {probability: 0.02, patch_fraction: 0.25, pose_jump_m: 10.0, stall_ms: 200}

#include "pipeline/faults/fault_plan.hpp"

namespace semex {
class ConfigReader;
}

namespace semex::pipeline {

struct StressBounds {
  int sample_period_ms = 50;         // [1, 10000]
  double warmup_s = 2.0;             // [0, 3600]
  double memory_growth_mib = 256.0;  // [0, 1e6]
  int watchdog_ms = 1000;            // [1, 600000]
  int stop_latency_ms = 1000;        // [1, 600000]

  void validate() const;  // throws InvalidField naming the field
};

struct StressConfig {
  StressBounds bounds;
  FaultOptions faults;

  void validate() const;  // field names below `stress` (faults.* for the fault options)
  // Reads the `stress` map of the document root (absent: the defaults); unknown keys and
  // out-of-range values are ConfigErrors naming file and key.
  [[nodiscard]] static StressConfig from_config(const ConfigReader& root);
};

}  // namespace semex::pipeline
