// FaultPlan: the --faults list, the seeded per-frame schedule (one fault per frame at most,
// the same whoever asks, each enabled fault at its probability) and the injection counters.

#include "pipeline/faults/fault_plan.hpp"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

TEST(FaultListTest, AllNamesEveryFaultClass) {
  const std::vector<FaultKind> all = parse_fault_list("all");
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kFaultKindCount));
  EXPECT_EQ(parse_fault_list(" all "), all);
}

TEST(FaultListTest, ParsesACommaListOnceEachInTheGivenOrder) {
  EXPECT_EQ(parse_fault_list("drop"), std::vector<FaultKind>{FaultKind::kDrop});
  EXPECT_EQ(parse_fault_list("bad_probs, nan_depth,bad_probs"),
            (std::vector<FaultKind>{FaultKind::kBadProbs, FaultKind::kNanDepth}));
}

TEST(FaultListTest, UnknownOrEmptyWordsAreErrorsNamingThem) {
  try {
    (void)parse_fault_list("nan_depth,frobnicate");
    FAIL() << "no throw";
  } catch (const FaultListError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown fault 'frobnicate'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("bad_probs"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_fault_list(""), FaultListError);
  EXPECT_THROW((void)parse_fault_list("drop,,stall"), FaultListError);
  EXPECT_THROW((void)parse_fault_list("drop,"), FaultListError);
  EXPECT_THROW((void)parse_fault_list("ALL"), FaultListError);
}

TEST(FaultKindTest, NamesRoundTripAndAreStable) {
  for (const FaultKind k : kAllFaultKinds) EXPECT_EQ(fault_from_string(to_string(k)), k);
  EXPECT_EQ(to_string(FaultKind::kNanDepth), "nan_depth");
  EXPECT_EQ(to_string(FaultKind::kInvalidFrame), "invalid_frame");
  EXPECT_EQ(to_string(FaultKind::kBadProbs), "bad_probs");
  EXPECT_FALSE(fault_from_string("nan"));
}

TEST(FaultKindTest, RejectedFaultsNameTheirStageAndReason) {
  const auto jump = expected_rejection(FaultKind::kPoseJump);
  ASSERT_TRUE(jump);
  EXPECT_EQ(jump->stage, "capture");
  EXPECT_EQ(jump->reason, "pose_jump");
  EXPECT_EQ(expected_rejection(FaultKind::kDuplicate)->reason, "stale_stamp");
  EXPECT_EQ(expected_rejection(FaultKind::kInvalidFrame)->stage, "projection");
  EXPECT_EQ(expected_rejection(FaultKind::kInvalidFrame)->reason, "no_valid_depth");
  EXPECT_EQ(expected_rejection(FaultKind::kBadProbs)->reason, "probability_not_normalised");
  for (const FaultKind survived : {FaultKind::kNanDepth, FaultKind::kZeroDepth,
                                   FaultKind::kInfDepth, FaultKind::kDrop, FaultKind::kStall}) {
    EXPECT_FALSE(expected_rejection(survived)) << to_string(survived);
  }
}

TEST(FaultPlanTest, EachFrameCarriesAtMostOneFaultAtTheConfiguredRate) {
  FaultOptions o;
  o.probability = 0.05;
  const FaultPlan plan(parse_fault_list("all"), o, 7);
  constexpr int kFrames = 40000;
  std::map<FaultKind, int> n;
  int clean = 0;
  for (int id = 0; id < kFrames; ++id) {
    const auto f = plan.fault_for(static_cast<std::uint64_t>(id));
    f ? ++n[*f] : ++clean;
  }
  // 11 faults x 5 % = 55 % of the frames; each fault 2000 expected (binomial sd ~44).
  for (const FaultKind k : kAllFaultKinds) {
    EXPECT_NEAR(n[k], 2000, 250) << to_string(k);
  }
  EXPECT_NEAR(clean, 18000, 400);
}

TEST(FaultPlanTest, ScheduleDependsOnlyOnSeedAndFrameId) {
  const FaultOptions o{0.3, 0.25, 10.0, 200};
  const FaultPlan a({FaultKind::kDrop, FaultKind::kStall}, o, 11);
  const FaultPlan b({FaultKind::kStall, FaultKind::kDrop}, o, 11);  // order does not matter
  const FaultPlan other_seed({FaultKind::kDrop, FaultKind::kStall}, o, 12);
  int differ = 0;
  std::vector<std::optional<FaultKind>> forward;
  for (std::uint64_t id = 0; id < 200; ++id) forward.push_back(a.fault_for(id));
  // Asked backwards, and from another thread: the same answers.
  std::thread t([&] {
    for (std::uint64_t id = 200; id-- > 0;) EXPECT_EQ(b.fault_for(id), forward[id]) << id;
  });
  t.join();
  for (std::uint64_t id = 0; id < 200; ++id) differ += other_seed.fault_for(id) != forward[id];
  EXPECT_GT(differ, 20);
  EXPECT_EQ(a.rng_for(5)(), b.rng_for(5)());
  EXPECT_NE(a.rng_for(5)(), a.rng_for(6)());
}

TEST(FaultPlanTest, OnlyEnabledFaultsAreDrawn) {
  const FaultPlan plan({FaultKind::kDuplicate}, {1.0, 0.25, 10.0, 0}, 3);
  for (std::uint64_t id = 0; id < 100; ++id) EXPECT_EQ(plan.fault_for(id), FaultKind::kDuplicate);
  EXPECT_TRUE(plan.enabled(FaultKind::kDuplicate));
  EXPECT_FALSE(plan.enabled(FaultKind::kDrop));
  const FaultPlan none({}, {}, 3);
  for (std::uint64_t id = 0; id < 100; ++id) EXPECT_FALSE(none.fault_for(id));
}

TEST(FaultPlanTest, RejectsProbabilitiesThatCannotBeExclusive) {
  FaultOptions o;
  o.probability = 0.1;  // 11 x 0.1 > 1
  try {
    const FaultPlan plan(parse_fault_list("all"), o, 1);
    FAIL() << "no throw";
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.field(), "probability");
    EXPECT_NE(std::string(e.what()).find("11 faults"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(FaultPlan({FaultKind::kDrop, FaultKind::kStall}, {0.5, 0.25, 10.0, 0}, 1));
}

TEST(FaultOptionsTest, ValidateNamesTheField) {
  const auto field = [](FaultOptions o) {
    try {
      o.validate();
    } catch (const InvalidField& e) {
      return e.field();
    }
    return std::string("none");
  };
  EXPECT_EQ(field({}), "none");
  EXPECT_EQ(field({0.0, 0.25, 10.0, 200}), "probability");
  EXPECT_EQ(field({1.5, 0.25, 10.0, 200}), "probability");
  EXPECT_EQ(field({0.1, 0.0, 10.0, 200}), "patch_fraction");
  EXPECT_EQ(field({0.1, 0.25, -1.0, 200}), "pose_jump_m");
  EXPECT_EQ(field({0.1, 0.25, 10.0, -1}), "stall_ms");
  EXPECT_EQ(field({0.1, 0.25, 10.0, 60001}), "stall_ms");
}

TEST(FaultCountsTest, CountsPerKindFromManyThreads) {
  FaultCounts counts;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) counts.add(FaultKind::kStall);
    });
  }
  for (auto& t : threads) t.join();
  counts.add(FaultKind::kDrop, 3);
  EXPECT_EQ(counts.get(FaultKind::kStall), 4000u);
  EXPECT_EQ(counts.get(FaultKind::kDrop), 3u);
  EXPECT_EQ(counts.total(), 4003u);
  const nlohmann::json j = counts.to_json();
  EXPECT_EQ(j["stall"], 4000);
  EXPECT_EQ(j["nan_depth"], 0);
  EXPECT_EQ(j.size(), static_cast<std::size_t>(kFaultKindCount));
}

}  // namespace
}  // namespace semex::pipeline
