#pragma once
// How busy the machine was while a benchmark or a profile ran: the share of the CPUs' time
// the hypervisor took (steal), other processes used, and this process used, from the
// kernel's aggregate CPU counters (/proc/stat). On shared 2-core VMs the same network takes
// 20 ms in one hour and 39 ms in the next; a latency figure is only read with these beside it.
// What the counters cannot see: a neighbour on the same physical core or memory bus, which
// slows this process without taking its CPU time. They are the host's (or the VM's) CPUs,
// all of them: in a container limited to some CPUs, other tenants' cores count too.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

namespace semex::profiling {

// The aggregate "cpu" line of /proc/stat: clock ticks (USER_HZ) summed over every CPU since
// boot. guest and guest_nice are already inside user and nice, so they are not kept.
struct CpuTicks {
  std::uint64_t user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0,
                steal = 0;
  [[nodiscard]] std::uint64_t busy() const { return user + nice + system + irq + softirq; }
  [[nodiscard]] std::uint64_t total() const { return busy() + idle + iowait + steal; }
};

// Reads the first line that starts with "cpu " (the aggregate) from `in`. Kernels before 2.6.11
// print fewer fields; missing trailing fields count as zero, but user, nice, system and idle
// must be there. Throws IoError naming `source` for no such line or a field that is no
// unsigned number.
[[nodiscard]] CpuTicks parse_cpu_ticks(std::istream& in, const std::filesystem::path& source);

// parse_cpu_ticks of the file. Throws IoError naming it when it cannot be opened.
[[nodiscard]] CpuTicks read_cpu_ticks(const std::filesystem::path& file = "/proc/stat");

// Shares of all CPUs' time between two readings, each in [0, 1]; steal + busy + idle = 1.
struct MachineLoad {
  double wall_s = 0.0;        // steady-clock time between the readings
  double cpus = 0.0;          // CPU-seconds the counters advanced per wall second
  double steal_share = 0.0;   // taken by the hypervisor for other guests
  double busy_share = 0.0;    // user + nice + system + interrupts, every process
  double own_share = 0.0;     // this process (its CPU clock), at most busy_share
  double others_share = 0.0;  // busy_share - own_share
  double idle_share = 0.0;    // idle + iowait
};

// The load between `before` and `after`, taken `wall` apart, this process having used
// `own_cpu` in between; `ticks_per_second` is USER_HZ (sysconf(_SC_CLK_TCK)). A counter that
// went backwards advanced by nothing (proc(5): iowait can decrease; idle and steal have been
// seen to after CPU hotplug or migration). All shares are zero when no counter advanced.
// The process clock is exact and the counters are sampled in ticks (up to a tick per CPU off
// at each end), so own_share is clamped to busy_share; on a guest whose clock also counts
// stolen time, own_share is then too large and others_share too small. Throws
// std::invalid_argument when ticks_per_second is not positive.
[[nodiscard]] MachineLoad load_between(const CpuTicks& before, const CpuTicks& after,
                                       std::chrono::nanoseconds wall,
                                       std::chrono::nanoseconds own_cpu, long ticks_per_second);

// Whether the run had the CPUs to itself: steal and other processes together took at most
// `max_taken` of them, inclusive (5 % by default: on the quiet hours of these VMs they take
// under 1 %, on the busy ones 10-60 %).
inline constexpr double kQuietMachineMaxTaken = 0.05;
[[nodiscard]] inline bool is_quiet(const MachineLoad& load,
                                   double max_taken = kQuietMachineMaxTaken) {
  return load.steal_share + load.others_share <= max_taken;
}

// {"wall_s", "cpus", "steal_share", "busy_share", "own_share", "others_share", "idle_share"}.
[[nodiscard]] nlohmann::json to_json(const MachineLoad& load);

// One line for reports: "steal 3.1 %, other processes 0.4 %, this process 92.0 % of 2.0 CPUs
// over 12.3 s".
[[nodiscard]] std::string describe(const MachineLoad& load);

// Measures from construction (or restart()) to each measure(): reads /proc/stat, the steady
// clock and this process' CPU clock at both ends. Where /proc/stat cannot be read (not
// Linux, a sandbox) it is unavailable: available() is false, reason() says why (naming the
// file), and measure() returns nothing, so that a benchmark still runs and reports its
// figures without the load. A file whose counters do not move over kMinMeasuredWall or more
// (gVisor prints zeros) is unavailable too, rather than a machine that looks idle. Never
// throws.
class MachineLoadMeter {
 public:
  static constexpr std::chrono::milliseconds kMinMeasuredWall{50};

  explicit MachineLoadMeter(std::filesystem::path file = "/proc/stat");
  [[nodiscard]] bool available() const { return !reason_; }
  [[nodiscard]] const std::optional<std::string>& reason() const { return reason_; }
  // The load since construction (or the last restart()); nothing when unavailable, when the
  // file stopped being readable or when its counters did not move (reason() then says why).
  [[nodiscard]] std::optional<MachineLoad> measure();
  void restart();

 private:
  std::filesystem::path file_;
  CpuTicks ticks_{};
  std::chrono::steady_clock::time_point wall_{};
  std::chrono::nanoseconds own_{0};
  std::optional<std::string> reason_;
};

}  // namespace semex::profiling
