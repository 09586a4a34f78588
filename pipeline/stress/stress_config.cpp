#include "pipeline/stress/stress_config.hpp"

#include <cmath>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {

void StressBounds::validate() const {
  check_field(sample_period_ms >= 1 && sample_period_ms <= 10000, "sample_period_ms",
              "must be in [1, 10000] ms");
  check_field(std::isfinite(warmup_s) && warmup_s >= 0.0 && warmup_s <= 3600.0, "warmup_s",
              "must be in [0, 3600] s");
  check_field(
      std::isfinite(memory_growth_mib) && memory_growth_mib >= 0.0 && memory_growth_mib <= 1e6,
      "memory_growth_mib", "must be in [0, 1e6] MiB");
  check_field(watchdog_ms >= 1 && watchdog_ms <= 600000, "watchdog_ms",
              "must be in [1, 600000] ms");
  check_field(stop_latency_ms >= 1 && stop_latency_ms <= 600000, "stop_latency_ms",
              "must be in [1, 600000] ms");
}

void StressConfig::validate() const {
  bounds.validate();
  try {
    faults.validate();
  } catch (const InvalidField& e) {
    throw InvalidField("faults." + e.field(), e.what());
  }
}

StressConfig StressConfig::from_config(const ConfigReader& root) {
  StressConfig c;
  ConfigReader r = root.child("stress");
  r.get("sample_period_ms", c.bounds.sample_period_ms)
      .get("warmup_s", c.bounds.warmup_s)
      .get("memory_growth_mib", c.bounds.memory_growth_mib)
      .get("watchdog_ms", c.bounds.watchdog_ms)
      .get("stop_latency_ms", c.bounds.stop_latency_ms);
  ConfigReader f = r.child("faults");
  f.get("probability", c.faults.probability)
      .get("patch_fraction", c.faults.patch_fraction)
      .get("pose_jump_m", c.faults.pose_jump_m)
      .get("stall_ms", c.faults.stall_ms);
  f.finish();
  f.validate(c.faults);
  r.finish();
  r.validate(c.bounds);
  return c;
}

}  // namespace semex::pipeline
