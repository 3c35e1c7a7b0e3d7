#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "master/checkpoint_checksum.hpp"
#include "master/checkpoint_store.hpp"
#include "master/run_state.hpp"
#include "tests/unit/temp_dir.hpp"

namespace longjump {
namespace {

namespace fs = std::filesystem;

using testing_support::TempDir;

RunConfig zdt1() {
  RunConfig layered = load_preset("zdt1");
  layered.set_population(4);
  return make_effective(layered);
}

std::string genome(std::uint8_t bit) {
  return pack_bits(Bits(problem_info(zdt1()).layout.total_bits(), bit));
}

// A checkpoint of a zdt1 run after `generation` generations whose content fits its config.
v1::Checkpoint sample(unsigned generation) {
  v1::Checkpoint c;
  *c.mutable_config() = zdt1();
  c.set_config_hash(config_hash(c.config()));
  c.set_completed_generations(generation);
  for (unsigned g = 1; g <= generation; ++g) c.add_history()->set_generation(g);
  auto* e = c.add_archive();
  e->set_genome(genome(1));
  e->set_valid(true);
  e->add_objectives(0.1);
  e->add_objectives(-2.5e-300);  // doubles survive bit-exactly
  e->set_fitness(0.25);
  return c;
}

std::string error_of(const v1::Checkpoint& c) {
  try {
    decode_checkpoint(encode_checkpoint(c));
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, EncodeDecodeRoundTrip) {
  const v1::Checkpoint c = sample(4);
  const v1::Checkpoint back = decode_checkpoint(encode_checkpoint(c));
  EXPECT_EQ(back.SerializeAsString(), c.SerializeAsString());
}

TEST(Checkpoint, EveryFlippedByteIsDetected) {
  const std::string bytes = encode_checkpoint(sample(4));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string corrupt = bytes;
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x20);
    EXPECT_THROW(decode_checkpoint(corrupt), CheckpointError) << "byte " << i;
  }
}

TEST(Checkpoint, TruncationAndGarbageAreDetected) {
  const std::string bytes = encode_checkpoint(sample(4));
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    EXPECT_THROW(decode_checkpoint(bytes.substr(0, n)), CheckpointError) << n;
  }
  EXPECT_THROW(decode_checkpoint(std::string(100, 'x')), CheckpointError);
}

// Found by fuzzing (tests/fuzz, fuzz_checkpoint): a checkpoint whose checksum matches but whose
// content does not fit its config passed decoding and made the resumed run throw; now it is
// corrupt, so that the store falls back to the previous checkpoint.
TEST(Checkpoint, ContentThatDoesNotFitItsConfigIsCorrupt) {
  EXPECT_EQ(error_of(sample(2)), "");
  auto with = [](auto change) {
    v1::Checkpoint c = sample(2);
    change(c);
    return error_of(c);
  };
  // The fuzzer's first crash: an archive genome with a padding bit set (300 bits in 38 bytes).
  EXPECT_EQ(with([](v1::Checkpoint& c) { (*c.mutable_archive(0)->mutable_genome())[37] = 0x0F; }),
            "archive[0]: genome padding bit 300 is set; only the first 300 bits may be");
  EXPECT_NE(with([](v1::Checkpoint& c) {
              c.mutable_archive(0)->set_genome("\x01");
            }).find("archive[0]: genome has 1 bytes"),
            std::string::npos);
  EXPECT_EQ(with([](v1::Checkpoint& c) { c.mutable_archive(0)->add_objectives(1.0); }),
            "archive[0]: 3 objectives, the problem has 2");
  EXPECT_EQ(with([](v1::Checkpoint& c) { c.mutable_archive(0)->set_objectives(0, NAN); }),
            "archive[0]: objective 0 is nan");
  EXPECT_EQ(with([](v1::Checkpoint& c) { c.mutable_archive(0)->set_fitness(INFINITY); }),
            "archive[0]: fitness inf");
  EXPECT_EQ(with([](v1::Checkpoint& c) { c.clear_archive(); }),
            "archive: empty after a completed generation");
  EXPECT_EQ(with([](v1::Checkpoint& c) { c.add_history()->set_generation(3); }),
            "history: 3 rows for 2 completed generations");
  EXPECT_EQ(with([](v1::Checkpoint& c) {
              *c.add_cache() = c.archive(0);
              c.mutable_cache(0)->set_genome("");
            }).substr(0, 9),
            "cache[0]:");
  EXPECT_EQ(
      with([](v1::Checkpoint& c) { c.mutable_config()->set_bits_per_gene(0); }),
      "config: not one this build accepts: bits_per_gene = 0 is not allowed (allowed: 1 to 32)");
  EXPECT_EQ(with([](v1::Checkpoint& c) {
              auto* f = c.add_failures();
              f->set_generation(3);
              f->set_genome(genome(0));
            }),
            "failures[0]: generation 3 of 2 completed");
}

TEST(CheckpointStore, AnInconsistentNewestFallsBackToThePrevious) {
  TempDir dir;
  CheckpointStore store(dir.path(), 3);
  store.write(sample(1));
  v1::Checkpoint bad = sample(2);
  bad.mutable_archive(0)->clear_objectives();
  store.write(bad);
  const auto loaded = store.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 1u);
  ASSERT_EQ(loaded->warnings.size(), 1u);
  EXPECT_NE(loaded->warnings[0].find("archive[0]: 0 objectives"), std::string::npos)
      << loaded->warnings[0];
}

TEST(CheckpointStore, KeepsTheNewestAndLoadsIt) {
  TempDir dir;
  CheckpointStore store(dir.path(), 3);
  EXPECT_FALSE(store.load_newest().has_value());
  for (unsigned g = 1; g <= 5; ++g) store.write(sample(g));
  const auto files = store.files();
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files.front().filename(), "gen-000005.ckpt");
  const auto loaded = store.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 5u);
  EXPECT_TRUE(loaded->warnings.empty());
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().extension(), ".ckpt") << "left a temporary file: " << entry.path();
  }
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

// As the run writes them (run_driver.cpp): the cache's records first, with the checksum the cache
// kept of them, then the other fields. Each file must pass decode_checkpoint's own checksum,
// computed over the whole payload at once, and give the state back; after the cache is trimmed
// (its records made again) too.
TEST(CheckpointStore, ARunsCheckpointsWrittenFromItsCachesChecksumDecode) {
  TempDir dir;
  CheckpointStore store(dir.path(), 10);
  const RunConfig config = zdt1();
  const std::string hash = config_hash(config);
  RunState s;
  const auto write_and_check = [&](unsigned generation) {
    s.completed = generation;
    v1::HistoryRow row;
    row.set_generation(generation);
    s.history.push_back(row);
    for (std::uint8_t bit = 0; bit < 2; ++bit) {
      v1::Evaluation e;
      Bits bits(problem_info(config).layout.total_bits(), bit);
      bits[generation] = 1 - bit;  // a genome of its own each generation
      e.set_genome(pack_bits(bits));
      e.set_valid(true);
      e.add_objectives(0.1 * generation);
      e.add_objectives(1.0 / generation);
      s.cache.insert(e);
      if (bit == 0) s.archive = {e};
    }
    const CheckpointPayload payload = checkpoint_payload(config, hash, s);
    store.write(generation, payload.parts(), *payload.cache_checksum);
    v1::Checkpoint back;
    ASSERT_NO_THROW(back = decode_checkpoint(file_bytes(store.files().front())))
        << "generation " << generation;
    EXPECT_EQ(back.SerializeAsString(), to_checkpoint(config, hash, s).SerializeAsString());
  };
  for (unsigned g = 1; g <= 3; ++g) write_and_check(g);
  s.cache.erase_last();
  for (unsigned g = 4; g <= 5; ++g) write_and_check(g);
}

TEST(CheckpointStore, CorruptNewestFallsBackToThePreviousWithAWarning) {
  TempDir dir;
  CheckpointStore store(dir.path(), 3);
  store.write(sample(1));
  store.write(sample(2));
  {
    std::fstream f(dir.path() / "gen-000002.ckpt", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(60);
    f.put('\x55');
  }
  const auto loaded = store.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 1u);
  ASSERT_EQ(loaded->warnings.size(), 1u);
  EXPECT_NE(loaded->warnings[0].find("gen-000002.ckpt"), std::string::npos);
}

// A run resumed from an older checkpoint than its newest files (those corrupt) writes on from
// there. Its writes must keep the good files: counted among the newest `keep`, the corrupt later
// ones had them deleted, with keep 1 the file just written, with keep 2 the only good one when
// an interrupted generation rewrote it. They are set aside instead.
TEST(CheckpointStore, WritingAfterAFallbackNeverDeletesTheGoodCheckpoints) {
  TempDir dir;
  {
    CheckpointStore store(dir.path(), 3);
    for (unsigned g = 8; g <= 10; ++g) store.write(sample(g));
  }
  std::ofstream(dir.path() / "gen-000010.ckpt", std::ios::trunc) << "garbage";
  std::ofstream(dir.path() / "gen-000009.ckpt", std::ios::trunc) << "garbage";

  // keep 2: generation 9 is interrupted and its checkpoint rewrites generation 8's.
  CheckpointStore two(dir.path(), 2);
  auto loaded = two.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 8u);
  EXPECT_EQ(loaded->warnings.size(), 2u);
  two.write(sample(8));
  loaded = two.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 8u);
  EXPECT_TRUE(loaded->warnings.empty()) << "the corrupt later files are still read";
  EXPECT_EQ(two.files(), std::vector<fs::path>{dir.path() / "gen-000008.ckpt"});
  EXPECT_TRUE(fs::exists(dir.path() / "gen-000010.ckpt.superseded"));
  EXPECT_TRUE(fs::exists(dir.path() / "gen-000009.ckpt.superseded"));

  // keep 1 (lowered on resume): the run goes on to generation 9, then 10.
  CheckpointStore one(dir.path(), 1);
  one.write(sample(9));
  EXPECT_EQ(one.files(), std::vector<fs::path>{dir.path() / "gen-000009.ckpt"});
  one.write(sample(10));
  EXPECT_EQ(one.files(), std::vector<fs::path>{dir.path() / "gen-000010.ckpt"});
  loaded = one.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 10u);
}

TEST(CheckpointStore, AllCorruptIsAnErrorNotAFreshStart) {
  TempDir dir;
  CheckpointStore store(dir.path(), 3);
  store.write(sample(1));
  std::ofstream(dir.path() / "gen-000001.ckpt", std::ios::trunc) << "garbage";
  EXPECT_THROW(store.load_newest(), CheckpointError);
}

TEST(Checkpoint, AnotherFormatVersionIsNamedAsSuch) {
  std::string bytes = encode_checkpoint(sample(2));
  bytes[6] = '2';  // "LJCKPT2\n"
  try {
    decode_checkpoint(bytes);
    ADD_FAILURE() << "a version 2 file decoded";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint format version 2"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("reads version 1"), std::string::npos) << e.what();
  }
}

TEST(CheckpointStore, AWrongVersionNewestFallsBackNamingTheFileAndTheVersion) {
  TempDir dir;
  CheckpointStore store(dir.path(), 3);
  store.write(sample(1));
  store.write(sample(2));
  std::string bytes = file_bytes(dir.path() / "gen-000002.ckpt");
  bytes[6] = '9';
  std::ofstream(dir.path() / "gen-000002.ckpt", std::ios::binary | std::ios::trunc) << bytes;
  const auto loaded = store.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 1u);
  ASSERT_EQ(loaded->warnings.size(), 1u);
  EXPECT_NE(loaded->warnings[0].find("gen-000002.ckpt: checkpoint format version 9"),
            std::string::npos)
      << loaded->warnings[0];
}

TEST(CheckpointStore, AMissingNewestFileLeavesThePreviousAndAMissingDirectoryNone) {
  TempDir dir;
  CheckpointStore store(dir.path() / "checkpoints", 3);
  EXPECT_FALSE(store.load_newest().has_value());  // nothing written yet: a fresh start
  store.write(sample(1));
  store.write(sample(2));
  fs::remove(dir.path() / "checkpoints" / "gen-000002.ckpt");
  const auto loaded = store.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.completed_generations(), 1u);
  EXPECT_TRUE(loaded->warnings.empty());
}

// The names are zero-padded to six digits; generations may go to a million, whose name is longer.
// Sorted as text, gen-1000000 would come before gen-999999, and keeping the newest would delete
// the checkpoint just written.
TEST(CheckpointStore, AGenerationPastAMillionIsStillTheNewest) {
  TempDir dir;
  CheckpointStore store(dir.path(), 1);
  v1::Checkpoint c = sample(1);
  c.set_completed_generations(999999);
  store.write(c);
  c.set_completed_generations(1000000);
  store.write(c);
  const auto files = store.files();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files.front().filename(), "gen-1000000.ckpt");
}

// A directory that cannot be listed (here: a file where it should be; in the field, no file
// descriptors left) is an error, not "no checkpoint", which would start a resumed run again.
TEST(CheckpointStore, ADirectoryThatCannotBeListedIsAnErrorNotAFreshStart) {
  TempDir dir;
  { std::ofstream(dir.path() / "checkpoints") << "not a directory"; }
  CheckpointStore store(dir.path() / "checkpoints", 3);
  try {
    store.files();
    ADD_FAILURE() << "listed a file as a directory";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot list"), std::string::npos) << e.what();
  }
  EXPECT_THROW(store.load_newest(), CheckpointError);
}

// Protobuf reads back at most INT_MAX bytes: a larger checkpoint is refused before anything is
// written or rotated, naming what to lower. (The parts alias one buffer: no 2 GiB is allocated.)
TEST(CheckpointStore, ACheckpointTooLargeToReadBackIsRefusedBeforeItIsWritten) {
  TempDir dir;
  CheckpointStore store(dir.path(), 1);
  store.write(sample(1));
  const std::string block(1 << 20, 'x');
  const std::vector<std::string_view> parts(2049, std::string_view(block));  // 2049 MiB
  CheckpointChecksum checksum;
  checksum.update(parts.front());
  try {
    store.write(2, parts, checksum);
    ADD_FAILURE() << "wrote a checkpoint over 2 GiB";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("max_cached_evaluations"), std::string::npos) << e.what();
  }
  const auto files = store.files();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files.front().filename(), "gen-000001.ckpt");
}

// RLIMIT_FSIZE stands for a full disk: the write fails (EFBIG; SIGXFSZ ignored, as a full disk
// raises no signal), the error names the file and the cause, the good checkpoint of the same
// generation is byte for byte what it was, and no partial temporary file is left.
TEST(CheckpointStore, AWriteThatFailsLeavesTheGoodCheckpointAndNoTemporaryFile) {
  TempDir dir;
  CheckpointStore store(dir.path(), 3);
  store.write(sample(1));
  const fs::path good = dir.path() / "gen-000001.ckpt";
  const std::string before = file_bytes(good);
  v1::Checkpoint bigger = sample(1);
  for (int i = 0; i < 200; ++i) *bigger.add_cache() = bigger.archive(0);
  ASSERT_GT(encode_checkpoint(bigger).size(), before.size() + 1000);

  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = static_cast<rlim_t>(before.size() + 100);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    store.write(bigger);
  } catch (const CheckpointError& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::signal(SIGXFSZ, old_handler);

  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
  EXPECT_NE(error.find(".gen-000001.ckpt.tmp"), std::string::npos) << error;
  EXPECT_NE(error.find(std::strerror(EFBIG)), std::string::npos) << error;
  EXPECT_EQ(file_bytes(good), before);
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().extension(), ".ckpt") << "left behind: " << entry.path();
  const auto loaded = store.load_newest();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.cache_size(), 0);
}

TEST(AtomicWrite, ReplacesContentWhole) {
  TempDir dir;
  const auto path = dir.path() / "file.csv";
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  std::ifstream in(path);
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "second");
}

}  // namespace
}  // namespace longjump
