// run_state.hpp: the checkpoint the run writes from its pre-serialised cache is, byte for byte,
// protobuf's own serialisation (the reference) of the cache's field followed by that of the
// others, so it parses as the whole Checkpoint message; and the checksum the cache keeps of its
// records is libsodium's BLAKE2b-256 of them in one call.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <sodium.h>

#include <string>

#include "common/config.hpp"
#include "master/run_state.hpp"

namespace longjump {
namespace {

// The reference payload: the message's cache alone, serialised by protobuf, then the message
// without its cache.
std::string cache_first(const v1::Checkpoint& whole) {
  v1::Checkpoint cache_only;
  *cache_only.mutable_cache() = whole.cache();
  v1::Checkpoint rest = whole;
  rest.clear_cache();
  return cache_only.SerializeAsString() + rest.SerializeAsString();
}

// BLAKE2b-256 in one call, as crypto_generichash computes it.
CheckpointChecksum::Digest one_shot_digest(std::string_view bytes) {
  CheckpointChecksum::Digest d{};
  crypto_generichash(d.data(), d.size(), reinterpret_cast<const unsigned char*>(bytes.data()),
                     bytes.size(), nullptr, 0);
  return d;
}

// What the payload must be, and what its cache checksum must say.
void expect_payload_of(const RunConfig& config, const std::string& hash, const RunState& s) {
  const v1::Checkpoint whole = to_checkpoint(config, hash, s);
  const CheckpointPayload payload = checkpoint_payload(config, hash, s);
  EXPECT_EQ(payload.joined(), cache_first(whole));
  v1::Checkpoint parsed;
  ASSERT_TRUE(parsed.ParseFromString(payload.joined()));
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(parsed, whole));
  ASSERT_NE(payload.cache_checksum, nullptr);
  EXPECT_EQ(payload.cache_checksum->digest(), one_shot_digest(payload.cache));
}

v1::Evaluation evaluation(const std::string& genome, bool valid, double f1) {
  v1::Evaluation e;
  e.set_genome(genome);
  e.set_valid(valid);
  if (valid) {
    e.add_objectives(f1);
    e.add_objectives(1.0 - f1);
  } else {
    e.set_error("FAILED: diverged");
  }
  return e;
}

// Every field of the checkpoint set, the cache with entries of both validities and genomes whose
// records need one and two bytes of length, inserted out of order and one replaced.
RunState sample_state() {
  RunState s;
  s.completed = 3;
  v1::Evaluation member = evaluation("\x01\x02", true, 0.25);
  member.set_fitness(0.5);
  s.archive.push_back(member);
  for (unsigned g = 1; g <= 3; ++g) {
    v1::HistoryRow h;
    h.set_generation(g);
    h.set_evaluations(4 * g);
    h.set_hypervolume(0.1 * g);
    s.history.push_back(h);
  }
  s.cache.insert(evaluation("\x07", true, 0.75));
  s.cache.insert(evaluation(std::string(200, '\x03'), true, 0.5));  // a record over 127 bytes
  s.cache.insert(evaluation("\x01\x02", false, 0));
  s.cache.insert(evaluation("\x01\x02", true, 0.25));  // replaces the failed one
  v1::Evaluation running = evaluation("\x09", true, 0.125);
  running.mutable_evaluated_by()->set_task_id(7);
  running.mutable_evaluated_by()->set_worker("host:1:ab");
  s.in_progress[running.genome()] = running;
  v1::Failure f;
  f.set_generation(2);
  f.set_reason("diverged");
  s.failures.push_back(f);
  return s;
}

TEST(RunState, CheckpointPayloadIsTheCacheThenTheRestAndParsesAsTheWholeMessage) {
  const RunConfig config = make_effective(load_preset("zdt1"));
  const std::string hash = config_hash(config);
  const RunState s = sample_state();
  const v1::Checkpoint whole = to_checkpoint(config, hash, s);
  ASSERT_EQ(whole.cache_size(), 3);
  // In the order stored, the replaced entry where its replacement was stored.
  EXPECT_EQ(whole.cache(0).genome(), "\x07");
  EXPECT_EQ(whole.cache(2).genome(), "\x01\x02");
  EXPECT_TRUE(whole.cache(2).valid());
  expect_payload_of(config, hash, s);
  expect_payload_of(config, hash, RunState{});
}

// Generation after generation the new records are appended to the old ones' bytes, and the
// checksum follows them.
TEST(RunState, EachGenerationsRecordsFollowTheOnesBefore) {
  const RunConfig config = make_effective(load_preset("zdt1"));
  RunState s;
  for (int g = 0; g < 3; ++g) {
    for (int t = 0; t < 4; ++t)
      s.cache.insert(evaluation(std::string(1, static_cast<char>(40 - 4 * g - t)), true, 0.1 * t));
    SCOPED_TRACE("generation " + std::to_string(g));
    expect_payload_of(config, "h", s);
  }
  EXPECT_EQ(to_checkpoint(config, "h", s).cache(0).genome(), std::string(1, '\x28'));
}

TEST(RunState, ACheckpointReadBackGivesTheSameState) {
  const RunConfig config = make_effective(load_preset("zdt1"));
  const std::string hash = config_hash(config);
  const RunState s = sample_state();
  v1::Checkpoint parsed;
  ASSERT_TRUE(parsed.ParseFromString(checkpoint_payload(config, hash, s).joined()));
  const RunState back = from_checkpoint(parsed);
  EXPECT_EQ(checkpoint_payload(config, hash, back).joined(),
            checkpoint_payload(config, hash, s).joined());
  ASSERT_NE(back.cache.find(std::string(200, '\x03')), nullptr);
  EXPECT_EQ(back.cache.find("\x05"), nullptr);
}

TEST(RunState, TrimmingTheCacheDropsItsRecords) {
  const RunConfig config = make_effective(load_preset("zdt1"));
  RunState s = sample_state();
  s.cache.erase_if([](const std::string& genome) { return genome == "\x07"; });
  s.cache.erase_last();  // the largest genome: "\x03..."
  EXPECT_EQ(s.cache.size(), 1u);
  const v1::Checkpoint whole = to_checkpoint(config, "h", s);
  ASSERT_EQ(whole.cache_size(), 1);
  EXPECT_EQ(whole.cache(0).genome(), "\x01\x02");
  expect_payload_of(config, "h", s);              // the records and their checksum made again
  s.cache.insert(evaluation("\x11", true, 0.5));  // and grown from there
  expect_payload_of(config, "h", s);
}

}  // namespace
}  // namespace longjump
