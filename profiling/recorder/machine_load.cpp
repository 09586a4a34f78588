#include "profiling/recorder/machine_load.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "profiling/recorder/thread_cpu.hpp"
#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

constexpr std::array<const char*, 8> kFieldNames = {"user",   "nice", "system",  "idle",
                                                    "iowait", "irq",  "softirq", "steal"};

double share(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

// A counter that went backwards advanced by nothing (see load_between).
std::uint64_t advance(std::uint64_t before, std::uint64_t after) {
  return after > before ? after - before : 0;
}

}  // namespace

CpuTicks parse_cpu_ticks(std::istream& in, const std::filesystem::path& source) {
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("cpu ", 0) != 0) continue;
    std::istringstream fields(line.substr(4));
    std::array<std::uint64_t, kFieldNames.size()> values{};
    std::size_t read = 0;
    std::string token;
    while (read < values.size() && fields >> token) {
      const auto [end, ec] =
          std::from_chars(token.data(), token.data() + token.size(), values[read]);
      if (ec != std::errc() || end != token.data() + token.size()) {
        throw IoError(
            source, number,
            std::string("CPU field ") + kFieldNames[read] + " is not a count: '" + token + "'");
      }
      ++read;
    }
    // user, nice, system, idle are in every kernel's line; later fields came with later kernels.
    if (read < 4) {
      throw IoError(source, number,
                    "the aggregate CPU line has " + std::to_string(read) +
                        " fields, at least 4 (user nice system idle) expected");
    }
    return CpuTicks{values[0], values[1], values[2], values[3],
                    values[4], values[5], values[6], values[7]};
  }
  throw IoError(source, "no aggregate CPU line (\"cpu ...\")");
}

CpuTicks read_cpu_ticks(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw IoError(file, "cannot be opened");
  return parse_cpu_ticks(in, file);
}

MachineLoad load_between(const CpuTicks& before, const CpuTicks& after,
                         std::chrono::nanoseconds wall, std::chrono::nanoseconds own_cpu,
                         long ticks_per_second) {
  if (ticks_per_second <= 0) throw std::invalid_argument("ticks_per_second must be positive");
  const std::uint64_t user = advance(before.user, after.user);
  const std::uint64_t nice = advance(before.nice, after.nice);
  const std::uint64_t system = advance(before.system, after.system);
  const std::uint64_t idle = advance(before.idle, after.idle);
  const std::uint64_t iowait = advance(before.iowait, after.iowait);
  const std::uint64_t irq = advance(before.irq, after.irq);
  const std::uint64_t softirq = advance(before.softirq, after.softirq);
  const std::uint64_t steal = advance(before.steal, after.steal);
  const std::uint64_t busy = user + nice + system + irq + softirq;
  const std::uint64_t total = busy + idle + iowait + steal;

  MachineLoad load;
  load.wall_s = std::chrono::duration<double>(wall).count();
  load.cpus = load.wall_s > 0.0
                  ? static_cast<double>(total) / static_cast<double>(ticks_per_second) / load.wall_s
                  : 0.0;
  load.steal_share = share(steal, total);
  load.busy_share = share(busy, total);
  load.idle_share = share(idle + iowait, total);
  if (total > 0) {
    // The process clock is exact, the counters are sampled in ticks: its share can exceed
    // the counted busy share by up to a tick per CPU at each end, so it is clamped to it.
    const double total_s = static_cast<double>(total) / static_cast<double>(ticks_per_second);
    load.own_share =
        std::clamp(std::chrono::duration<double>(own_cpu).count() / total_s, 0.0, load.busy_share);
    load.others_share = std::max(0.0, load.busy_share - load.own_share);
  }
  return load;
}

nlohmann::json to_json(const MachineLoad& load) {
  return {{"wall_s", load.wall_s},           {"cpus", load.cpus},
          {"steal_share", load.steal_share}, {"busy_share", load.busy_share},
          {"own_share", load.own_share},     {"others_share", load.others_share},
          {"idle_share", load.idle_share}};
}

std::string describe(const MachineLoad& load) {
  char text[160];
  std::snprintf(text, sizeof text,
                "steal %.1f %%, other processes %.1f %%, this process %.1f %% of %.1f CPUs over "
                "%.1f s",
                100.0 * load.steal_share, 100.0 * load.others_share, 100.0 * load.own_share,
                load.cpus, load.wall_s);
  return text;
}

MachineLoadMeter::MachineLoadMeter(std::filesystem::path file) : file_(std::move(file)) {
  restart();
}

void MachineLoadMeter::restart() {
  try {
    ticks_ = read_cpu_ticks(file_);
    own_ = process_cpu_time();
    reason_.reset();
  } catch (const std::exception& e) {
    reason_ = e.what();
  }
  wall_ = std::chrono::steady_clock::now();
}

std::optional<MachineLoad> MachineLoadMeter::measure() {
  if (reason_) return std::nullopt;
  try {
    const CpuTicks now = read_cpu_ticks(file_);
    const auto wall = std::chrono::steady_clock::now() - wall_;
    const auto own = process_cpu_time() - own_;
    if (now.total() <= ticks_.total() && wall >= kMinMeasuredWall) {
      char text[96];
      std::snprintf(text, sizeof text, ": the CPU counters did not move in %.2f s",
                    std::chrono::duration<double>(wall).count());
      reason_ = file_.string() + text + " (a sandbox that prints no CPU times)";
      return std::nullopt;
    }
    return load_between(ticks_, now, wall, own, ::sysconf(_SC_CLK_TCK));
  } catch (const IoError& e) {
    reason_ = e.what();  // names the file already
  } catch (const std::exception& e) {
    reason_ = file_.string() + ": " + e.what();
  }
  return std::nullopt;
}

}  // namespace semex::profiling
