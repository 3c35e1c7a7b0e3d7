// The failure log's grouping of reasons into classes and its show-or-count decisions
// (master/failure_tally.hpp), and failures.csv (master/outputs.hpp).
#include <gtest/gtest.h>

#include "master/failure_tally.hpp"
#include "master/outputs.hpp"

namespace longjump {
namespace {

const char* kDrift =
    "joint constraint drift of 0.001000 m at t = 0.761400 s exceeds "
    "simulation.max_joint_separation_m = 0.001000 m";

TEST(FailureClass, ReplacesEveryNumberButKeepsIdentifiers) {
  EXPECT_EQ(failure_class(kDrift),
            "joint constraint drift of # m at t = # s exceeds "
            "simulation.max_joint_separation_m = # m");
  EXPECT_EQ(failure_class("x = -1.5e-09, y = +2E3, z = .5, n = 42"), "x = #, y = #, z = #, n = #");
  EXPECT_EQ(failure_class("J3 of paper-case1 on zdt6 is 1e"), "J3 of paper-case1 on zdt6 is #e");
  EXPECT_EQ(failure_class("the body state is not finite at t = 0.000100 s"),
            "the body state is not finite at t = # s");
  EXPECT_EQ(failure_class(""), "(no reason given)");
  EXPECT_EQ(failure_class("no numbers here"), "no numbers here");
}

TEST(FailureClass, ReasonsDifferingOnlyInNumbersShareAClass) {
  EXPECT_EQ(failure_class("drift of 0.002 m at t = 0.7 s"),
            failure_class("drift of 0.0013 m at t = 0.81 s"));
  EXPECT_NE(failure_class("drift of 0.002 m"), failure_class("the body state is not finite"));
}

TEST(FailureTally, ShowsTheFirstOfEachClassAndCountsTheRest) {
  FailureTally tally(2);
  const auto first = tally.add("drift of 0.1 m");
  EXPECT_TRUE(first.show);
  EXPECT_FALSE(first.last_shown);
  const auto second = tally.add("drift of 0.2 m");
  EXPECT_TRUE(second.show);
  EXPECT_TRUE(second.last_shown);
  EXPECT_FALSE(tally.add("drift of 0.3 m").show);
  EXPECT_FALSE(tally.add("drift of 0.4 m").show);
  EXPECT_TRUE(tally.add("not finite").show);  // another class starts its own count
  EXPECT_EQ(tally.take_unshown(), (std::vector<ClassCount>{{"drift of # m", 2}}));
  EXPECT_TRUE(tally.take_unshown().empty());  // taken once
  EXPECT_FALSE(tally.add("drift of 0.5 m").show);
  EXPECT_EQ(tally.take_unshown(), (std::vector<ClassCount>{{"drift of # m", 1}}));
  EXPECT_EQ(tally.total(), 6u);
}

TEST(FailureTally, TotalsAreByClassMostFrequentFirst) {
  FailureTally tally;
  for (const char* r : {"b at 1", "a at 2", "c at 3", "c at 4", "b at 5", "c at 6"}) tally.add(r);
  EXPECT_EQ(tally.totals(), (std::vector<ClassCount>{{"c at #", 3}, {"b at #", 2}, {"a at #", 1}}));
  EXPECT_TRUE(FailureTally().totals().empty());
}

TEST(FailuresCsv, QuotesTheTextColumnsAndWritesTheGenomeInHex) {
  EXPECT_EQ(failures_csv({}), "generation,task,attempt,worker,reason,genome\n");
  v1::Failure f;
  f.set_generation(2);
  f.set_task(7);
  f.set_attempt(1);
  f.set_worker("host:12:ab");
  f.set_reason("drift, \"large\" at t = 0.5 s");
  f.set_genome(std::string("\x0f\xa0", 2));
  EXPECT_EQ(failures_csv({f}),
            "generation,task,attempt,worker,reason,genome\n"
            "2,7,1,\"host:12:ab\",\"drift, \"\"large\"\" at t = 0.5 s\",0fa0\n");
}

}  // namespace
}  // namespace longjump
