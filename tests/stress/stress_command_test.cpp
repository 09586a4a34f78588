// `semex stress` end to end: the real binary flies the vessel loop at 3x the camera rate
// (small camera, oracle segmentation) for a second or two with each fault class, then with
// all of them, and its stress.json says every invariant holds and every injected fault that
// is to be rejected shows up as its rejection reason; a bound set too tight (memory, or a
// stall longer than the watchdog) makes it exit 1 with that invariant false. Seeds are fixed.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/faults/fault_kind.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "support/cli_test.hpp"
#include "support/spawned_cli.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;
using pipeline::FaultKind;

// Small frames and the oracle keep the pipeline far ahead of 30 Hz on two cores.
const std::string kSmall =
    "--set segmentation.backend=oracle --set camera.width=128 --set camera.height=72 "
    "--set stress.warmup_s=0.5 ";

class StressCommand : public test::CliTest {
 protected:
  int stress(const std::string& globals, const std::string& args) {
    return run(kSmall + globals + " stress --rate-multiplier 3 --seed 3 --out " + out().string() +
               " " + args);
  }
  fs::path out() const { return dir_ / "out"; }
  nlohmann::json report() const {
    std::ifstream in(out() / "stress.json");
    return nlohmann::json::parse(in);
  }
  static const nlohmann::json& invariant(const nlohmann::json& r, const std::string& name) {
    for (const auto& i : r["invariants"]) {
      if (i["name"] == name) return i;
    }
    throw std::runtime_error("no invariant " + name);
  }
  static std::uint64_t rejected(const nlohmann::json& r, std::string_view stage,
                                std::string_view reason) {
    const auto& rej = r["accounting"]["rejected"];
    const std::string s(stage);
    const std::string why(reason);
    if (!rej.contains(s) || !rej[s].contains(why)) return 0;
    return rej[s][why].get<std::uint64_t>();
  }
  static void expect_all_invariants_hold(const nlohmann::json& r) {
    EXPECT_TRUE(r["ok"].get<bool>());
    for (const auto& i : r["invariants"]) {
      EXPECT_TRUE(i["ok"].get<bool>()) << i["name"] << ": " << i["detail"];
    }
    for (const char* name :
         {"queue_depth", "memory_growth", "stage_silence", "map_saved", "accounting_balanced",
          "queue_high_water", "stop_latency", "fault_rejections"}) {
      EXPECT_NO_THROW((void)invariant(r, name)) << name;
    }
  }
};

// One run per fault class, at 20 % of the frames.
class StressFaultClass : public StressCommand, public ::testing::WithParamInterface<FaultKind> {};

TEST_P(StressFaultClass, IsRejectedWithItsReasonOrSurvivedAndEveryInvariantHolds) {
  const FaultKind fault = GetParam();
  const std::string name(to_string(fault));
  ASSERT_EQ(stress("--set stress.faults.probability=0.2", "--duration 1.2 --faults " + name), 0)
      << log();
  const nlohmann::json r = report();
  expect_all_invariants_hold(r);
  const auto injected = r["faults"]["injected"][name].get<std::uint64_t>();
  EXPECT_GT(injected, 0u) << "no " << name << " was injected";
  EXPECT_EQ(r["faults"]["injected_total"].get<std::uint64_t>(), injected);
  const auto& acc = r["accounting"];
  EXPECT_EQ(acc["dropped_total"], 0);  // block on every edge
  if (const auto expected = pipeline::expected_rejection(fault)) {
    // Every injected frame rejected with its reason, except one the stop caught in flight.
    const std::uint64_t got = rejected(r, expected->stage, expected->reason);
    EXPECT_LE(got, injected);
    EXPECT_GE(got + acc["in_flight_at_stop"].get<std::uint64_t>(), injected);
    EXPECT_EQ(acc["rejected_total"].get<std::uint64_t>(), got) << acc.dump();
  } else {
    EXPECT_EQ(acc["rejected_total"], 0) << acc.dump();
    // Survived: frames still reach the map (how many depends on the machine's load: 3 of
    // 1.2 s seen with stalls beside a training run), and the balanced accounting above says
    // the rest were in flight at the stop.
    EXPECT_GT(acc["completed"].get<int>(), 0);
  }
  if (fault == FaultKind::kDrop) {
    // Dropped frames were rendered but never captured.
    EXPECT_EQ(acc["captured"].get<std::uint64_t>() + injected, r["rate"]["rendered"]);
  }
  if (fault == FaultKind::kDuplicate) {
    EXPECT_EQ(acc["captured"].get<std::uint64_t>(),
              r["rate"]["rendered"].get<std::uint64_t>() + injected);
  }
}

INSTANTIATE_TEST_SUITE_P(EachFault, StressFaultClass, ::testing::ValuesIn(pipeline::kAllFaultKinds),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST_F(StressCommand, AllFaultsTogetherAreAccountedForAndTheMapLoads) {
  // 90 frames (3 s at the camera's 30 Hz), however long a slow machine takes for them: the
  // fault classes drawn depend on the frames, not on the machine's speed.
  ASSERT_EQ(
      stress("--set stress.faults.probability=0.06", "--duration 120 --frames 90 --faults all"), 0)
      << log();
  const nlohmann::json r = report();
  expect_all_invariants_hold(r);
  int classes = 0;
  for (const FaultKind k : pipeline::kAllFaultKinds) {
    classes += r["faults"]["injected"][std::string(to_string(k))].get<int>() > 0;
  }
  EXPECT_GE(classes, 8) << r["faults"].dump();
  EXPECT_EQ(r["faults"]["enabled"].size(), static_cast<std::size_t>(pipeline::kFaultKindCount));
  const auto& acc = r["accounting"];
  EXPECT_TRUE(acc["balanced"].get<bool>());
  // Frames keep reaching the map through every fault class. How many depends on the machine
  // (29 of the 90 seen under TSan pinned to one CPU); a dead stage is the watchdog's
  // invariant above, not this bound's.
  EXPECT_GT(acc["completed"].get<int>(), 10);
  EXPECT_GT(acc["rejected_total"].get<int>(), 0);
  EXPECT_EQ(r["run"]["stopped_by"], "frames");
  EXPECT_EQ(r["run"]["frames"], 90);
  EXPECT_GE(acc["captured"].get<int>(), 90);
  EXPECT_LT(invariant(r, "stop_latency")["value"].get<double>(), 1000.0);
  // Never faster than the camera (pacing is never early); the lower bound only catches a
  // pacer that stalls, since a loaded 2-core machine renders late (24 Hz seen beside a
  // training run).
  EXPECT_GT(r["rate"]["achieved_hz"].get<double>(), 10.0);
  EXPECT_LE(r["rate"]["achieved_hz"].get<double>(), 30.5);
  const auto tree = SemanticOcTree::load(out() / "map.ot", 5);
  EXPECT_EQ(tree->size(), r["map"]["nodes"].get<std::size_t>());
  EXPECT_GT(tree->size(), 1000u);
  EXPECT_NE(log().find("ok   fault_rejections"), std::string::npos) << log();
}

TEST_F(StressCommand, ATinyMemoryBoundFailsTheRunWithThatInvariant) {
  EXPECT_EQ(stress("--set stress.memory_growth_mib=0.001", "--duration 1.5 --faults nan_depth"), 1)
      << log();
  const nlohmann::json r = report();
  EXPECT_FALSE(r["ok"].get<bool>());
  const auto& m = invariant(r, "memory_growth");
  EXPECT_FALSE(m["ok"].get<bool>()) << m.dump();
  EXPECT_GT(m["value"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(m["bound"].get<double>(), 0.001);
  for (const char* other : {"stage_silence", "accounting_balanced", "map_saved", "stop_latency"}) {
    EXPECT_TRUE(invariant(r, other)["ok"].get<bool>()) << other;
  }
  EXPECT_NE(log().find("invariant(s) failed: memory_growth"), std::string::npos) << log();
  EXPECT_TRUE(fs::exists(out() / "map.ot"));  // written all the same
}

TEST_F(StressCommand, AStallLongerThanTheWatchdogFailsTheRunWithThatInvariant) {
  EXPECT_EQ(stress("--set stress.watchdog_ms=300 --set stress.faults.probability=0.3",
                   "--duration 1.5 --faults stall --stall-ms 1200"),
            1)
      << log();
  const nlohmann::json r = report();
  EXPECT_GT(r["faults"]["injected"]["stall"].get<int>(), 0);
  const auto& w = invariant(r, "stage_silence");
  EXPECT_FALSE(w["ok"].get<bool>()) << w.dump();
  EXPECT_GT(w["value"].get<double>(), 300.0);
  // The stall is cut short by the stop, so the stop is still prompt.
  EXPECT_TRUE(invariant(r, "stop_latency")["ok"].get<bool>()) << invariant(r, "stop_latency");
  EXPECT_TRUE(invariant(r, "accounting_balanced")["ok"].get<bool>());
}

TEST_F(StressCommand, SigintStopsTheRunCleanlyAndWritesEverything) {
  // A 60 s run, interrupted once its warm-up is over (so that memory growth is measured):
  // the test reads the log (blocking) up to that mark, however slow the build or machine.
  std::vector<std::string> args = {SEMEX_CLI_PATH};
  std::istringstream small(kSmall);
  for (std::string word; small >> word;) args.push_back(word);
  for (const char* word : {"stress", "--duration", "60", "--faults", "nan_depth", "--out"}) {
    args.emplace_back(word);
  }
  args.push_back(out().string());
  test::SpawnedCli cli(args);
  ASSERT_TRUE(cli.started());
  const bool warmed_up = cli.wait_for_output("warm-up over");
  if (warmed_up) {
    EXPECT_TRUE(cli.signal(SIGINT));
  }
  const int status = cli.wait();
  ASSERT_TRUE(warmed_up) << cli.output();
  ASSERT_TRUE(WIFEXITED(status)) << cli.output();
  EXPECT_EQ(WEXITSTATUS(status), 0) << cli.output();
  const nlohmann::json r = report();
  EXPECT_EQ(r["run"]["stopped_by"], "signal");
  EXPECT_LT(r["run"]["wall_s"].get<double>(), 30.0);
  expect_all_invariants_hold(r);
}

TEST_F(StressCommand, BadArgumentsAreUsageErrorsNamingTheWord) {
  EXPECT_EQ(stress("", "--duration 1 --faults nan_depth,frobnicate"), 2);
  EXPECT_NE(log().find("unknown fault 'frobnicate'"), std::string::npos) << log();
  EXPECT_EQ(stress("--set stress.bogus=1", "--duration 1 --faults drop"), 2);
  EXPECT_NE(log().find("stress.bogus"), std::string::npos) << log();
  // 11 faults at 10 % each cannot be exclusive per frame.
  EXPECT_EQ(stress("--set stress.faults.probability=0.1", "--duration 1 --faults all"), 2);
  EXPECT_NE(log().find("stress.faults.probability"), std::string::npos) << log();
  EXPECT_EQ(stress("", "--duration 0 --faults drop"), 2);
  EXPECT_EQ(stress("", "--duration 1 --faults drop --stall-ms 70000"), 2);
  EXPECT_FALSE(fs::exists(out() / "stress.json"));
}

}  // namespace
}  // namespace semex
