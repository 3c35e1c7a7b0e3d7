// run_state.hpp: the checkpoint the run writes from its pre-serialised cache is, byte for byte, the
// serialisation of the whole Checkpoint message (protobuf's own encoding, the reference), so a
// run's checkpoints read back as before.
#include <gtest/gtest.h>

#include <string>

#include "common/config.hpp"
#include "master/run_state.hpp"

namespace longjump {
namespace {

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

TEST(RunState, CheckpointPayloadIsTheWholeMessagesSerialisation) {
  const RunConfig config = make_effective(load_preset("zdt1"));
  const std::string hash = config_hash(config);
  const RunState s = sample_state();
  const v1::Checkpoint whole = to_checkpoint(config, hash, s);
  ASSERT_EQ(whole.cache_size(), 3);
  // In the order stored, the replaced entry where its replacement was stored.
  EXPECT_EQ(whole.cache(0).genome(), "\x07");
  EXPECT_EQ(whole.cache(2).genome(), "\x01\x02");
  EXPECT_TRUE(whole.cache(2).valid());
  EXPECT_EQ(checkpoint_payload(config, hash, s).joined(), whole.SerializeAsString());

  RunState empty;
  EXPECT_EQ(checkpoint_payload(config, hash, empty).joined(),
            to_checkpoint(config, hash, empty).SerializeAsString());
}

// Generation after generation the new records are appended to the old ones' bytes.
TEST(RunState, EachGenerationsRecordsFollowTheOnesBefore) {
  const RunConfig config = make_effective(load_preset("zdt1"));
  RunState s;
  for (int g = 0; g < 3; ++g) {
    for (int t = 0; t < 4; ++t)
      s.cache.insert(evaluation(std::string(1, static_cast<char>(40 - 4 * g - t)), true, 0.1 * t));
    EXPECT_EQ(checkpoint_payload(config, "h", s).joined(),
              to_checkpoint(config, "h", s).SerializeAsString())
        << "generation " << g;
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
  EXPECT_EQ(checkpoint_payload(config, "h", s).joined(), whole.SerializeAsString());
}

}  // namespace
}  // namespace longjump
