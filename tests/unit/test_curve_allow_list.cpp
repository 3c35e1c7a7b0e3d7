// The master's allow-list of worker keys (master/curve_allow_list) and the rate limit of its
// refusal log (master/peer_log_budget): a key added or removed while the master runs counts at the
// next handshake, nothing but public *.key files lets anyone in, and a flood of strangers costs
// a bounded number of log lines.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/curve_keys.hpp"
#include "master/curve_allow_list.hpp"
#include "master/peer_log_budget.hpp"
#include "tests/unit/temp_dir.hpp"

namespace longjump {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

class AllowList : public ::testing::Test {
 protected:
  // A worker's public key, as its public.key, copied into the allow-list as `name`.
  std::string add(const std::string& name) const {
    const CurveKeyPair keys = generate_key_pair();
    std::ofstream(dir_ / name) << format_public_key_file(keys.public_z85);
    return keys.public_z85;
  }

  testing_support::TempDir temp_{"longjump-allow"};
  const fs::path& dir_ = temp_.path();
  Clock::time_point t0_ = Clock::now();
};

TEST_F(AllowList, LetsInTheKeysOfItsKeyFilesAndItsInMemoryKeys) {
  const std::string a = add("worker-a.key"), b = add("worker-b.key");
  const std::string local = generate_key_pair().public_z85;
  CurveAllowList list(dir_, {{local, "the local workers' key"}});
  EXPECT_EQ(list.find(a, t0_), "worker-a.key");
  EXPECT_EQ(list.find(b, t0_), "worker-b.key");
  EXPECT_EQ(list.find(local, t0_), "the local workers' key");
  EXPECT_TRUE(list.in_memory(local));
  EXPECT_FALSE(list.in_memory(a));
  EXPECT_EQ(list.find(generate_key_pair().public_z85, t0_), std::nullopt);
  EXPECT_EQ(list.directory_keys(), 2u);
  EXPECT_TRUE(list.take_warnings().empty());
}

TEST_F(AllowList, OnlyPublicKeyFilesNamedDotKeyCount) {
  const std::string hidden = add(".hidden.key");  // Kubernetes' ..data and the like
  const std::string no_suffix = add("worker-c");  // not a *.key file
  const std::string good = add("good.key");
  const CurveKeyPair secret = generate_key_pair();
  std::ofstream(dir_ / "oops.key") << format_secret_key_file(secret);
  std::ofstream(dir_ / "broken.key") << "public-key = \"short\"\n";
  fs::create_directory(dir_ / "sub.key");
  CurveAllowList list(dir_, {});
  EXPECT_EQ(list.find(good, t0_), "good.key");
  for (const auto& key : {hidden, no_suffix, secret.public_z85})
    EXPECT_EQ(list.find(key, t0_), std::nullopt) << key;
  const auto warnings = list.take_warnings();
  ASSERT_EQ(warnings.size(), 2u) << ::testing::PrintToString(warnings);
  const std::string all = warnings[0] + "\n" + warnings[1];
  EXPECT_NE(all.find("oops.key holds a secret key"), std::string::npos) << all;
  EXPECT_NE(all.find("broken.key: line 1: public-key has 5 characters"), std::string::npos) << all;
  // Reported once, however often the directory is read again.
  list.rescan(t0_ + 5s);
  EXPECT_TRUE(list.take_warnings().empty());
}

TEST_F(AllowList, AKeyAddedAfterStartLetsItsWorkerInAtItsNextHandshake) {
  CurveAllowList list(dir_, {});
  const std::string stranger = generate_key_pair().public_z85;
  EXPECT_EQ(list.find(stranger, t0_), std::nullopt);
  const std::string added = add("new.key");
  // No time has passed: the directory's changed modification time is what makes it look again.
  EXPECT_EQ(list.find(added, t0_), "new.key");
}

TEST_F(AllowList, ARemovedKeyLetsNoNewConnectionIn) {
  const std::string key = add("leaving.key");
  CurveAllowList list(dir_, {});
  EXPECT_EQ(list.find(key, t0_), "leaving.key");
  fs::remove(dir_ / "leaving.key");
  EXPECT_EQ(list.find(key, t0_), std::nullopt);
}

TEST_F(AllowList, AFileRewrittenInPlaceCountsWithinTheRescanInterval) {
  const std::string old_key = add("worker.key");
  CurveAllowList list(dir_, {}, 1000ms);
  EXPECT_EQ(list.find(old_key, t0_), "worker.key");
  // Rewritten in place: the directory does not change (its time is put back, as a file system
  // with coarse times would show it).
  const auto dir_time = fs::last_write_time(dir_);
  const std::string new_key = generate_key_pair().public_z85;
  std::ofstream(dir_ / "worker.key", std::ios::trunc) << format_public_key_file(new_key);
  fs::last_write_time(dir_, dir_time);
  EXPECT_EQ(list.find(new_key, t0_ + 500ms), std::nullopt) << "rescanned before its interval";
  EXPECT_EQ(list.find(new_key, t0_ + 1100ms), "worker.key");
  EXPECT_EQ(list.find(old_key, t0_ + 1100ms), std::nullopt);
}

TEST_F(AllowList, ADirectoryThatCannotBeReadLetsNobodyIn) {
  const std::string key = add("worker.key");
  CurveAllowList list(dir_, {});
  EXPECT_EQ(list.find(key, t0_), "worker.key");
  fs::remove_all(dir_);
  EXPECT_EQ(list.find(key, t0_ + 2s), std::nullopt);
  const auto warnings = list.take_warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("cannot be read"), std::string::npos) << warnings[0];
}

TEST(PeerLogBudget, TheFirstRefusalOfEachPeerIsLoggedUpToTheCap) {
  PeerLogBudget log(60s, 3);
  const auto t = Clock::now();
  EXPECT_TRUE(log.admit("a", t));
  EXPECT_FALSE(log.admit("a", t + 1s)) << "the same peer twice in a window";
  EXPECT_TRUE(log.admit("b", t + 2s));
  EXPECT_TRUE(log.admit("c", t + 3s));
  EXPECT_FALSE(log.admit("d", t + 4s)) << "past the cap";
  EXPECT_EQ(log.take_summary(t + 59s), std::nullopt) << "the window is not over";
  const auto summary = log.take_summary(t + 60s);
  ASSERT_TRUE(summary.has_value());
  EXPECT_EQ(summary->events, 2u);
  EXPECT_EQ(summary->peers, 2u);
  EXPECT_EQ(summary->window, 60s);
  // A new window: the peer is logged again, once.
  EXPECT_TRUE(log.admit("a", t + 61s));
  EXPECT_FALSE(log.admit("a", t + 62s));
}

TEST(PeerLogBudget, AFloodOfStrangersCostsAFewLinesAndOneSummaryAMinute) {
  PeerLogBudget log;
  const auto t = Clock::now();
  std::size_t logged = 0, summaries = 0;
  std::uint64_t summarised = 0;
  for (int i = 0; i < 100000; ++i) {
    const auto now = t + std::chrono::milliseconds(i * 3);  // 300 s of refusals, new key each
    if (log.admit("stranger " + std::to_string(i), now)) ++logged;
    if (const auto summary = log.take_summary(now)) {
      ++summaries;
      summarised += summary->events;
      EXPECT_LE(summary->peers, PeerLogBudget::kMaxPeers);
    }
  }
  EXPECT_LE(logged, 5u * 6u);  // five a window, 5 or 6 windows
  EXPECT_GE(summaries, 4u);
  EXPECT_LE(summaries, 5u);
  EXPECT_GT(summarised, 70000u);
}

TEST(PeerLogBudget, NoSummaryWhenEveryRefusalWasLogged) {
  PeerLogBudget log;
  const auto t = Clock::now();
  EXPECT_TRUE(log.admit("a", t));
  EXPECT_EQ(log.take_summary(t + 120s), std::nullopt);
}

}  // namespace
}  // namespace longjump
