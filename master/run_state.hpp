// What a run carries from one generation to the next, which is exactly what a checkpoint holds
// (proto/longjump/v1/checkpoint.proto), and its conversion to and from a checkpoint.
//
// The evaluation cache grows by a population each generation, and every checkpoint holds all of
// it. Converting the whole cache into a Checkpoint message and serialising it each generation made
// the checkpoint quadratic in the run's length: with microsecond evaluations it took more than half
// of the master's CPU (bench/RESULTS.md, "Dispatch"). So the cache keeps the bytes protobuf
// writes for its entries as Checkpoint.cache records, each made once when the entry is stored
// and appended to the others, with the checkpoint checksum of the records so far
// (checkpoint_checksum.hpp). checkpoint_payload puts the records first and the other fields
// after them: a message that parses as to_checkpoint's (tests/unit/test_run_state.cpp), whose
// checksum goes on from the records' own rather than reading the whole cache again.
//
// Must never: do I/O, or give a payload that parses other than to_checkpoint's message.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/config.hpp"
#include "longjump/v1/checkpoint.pb.h"
#include "master/checkpoint_checksum.hpp"

namespace longjump {

/// Genome -> its evaluation. Checkpoint.cache lists the entries in the order they were stored
/// (generation, then task: deterministic), so that the records of a generation are appended to
/// the bytes of the ones before.
class EvaluationCache {
 public:
  /// nullptr if the genome was never evaluated (or was trimmed).
  const v1::Evaluation* find(const std::string& genome) const;
  bool contains(const std::string& genome) const { return entries_.count(genome) != 0; }
  /// Stores (or replaces) the evaluation of e.genome().
  void insert(const v1::Evaluation& e);
  std::size_t size() const { return entries_.size(); }
  /// Removes every entry for which drop(genome) is true.
  template <typename Drop>
  void erase_if(Drop drop) {
    if (std::erase_if(entries_, [&](const auto& entry) { return drop(entry.first); }) > 0)
      stale_ = true;
  }
  /// Removes the entry of the largest genome.
  void erase_last() {
    entries_.erase(std::prev(entries_.end()));
    stale_ = true;
  }
  /// Calls f(evaluation) in the order the entries were stored.
  template <typename F>
  void for_each(F f) const {
    for (const Entry* e : in_stored_order()) f(e->evaluation);
  }
  /// Every entry's Checkpoint.cache record (tag, length, serialised evaluation), in the order
  /// stored: valid until the cache changes.
  std::string_view checkpoint_records() const;
  /// The checkpoint checksum of checkpoint_records()' bytes: valid until the cache changes.
  const CheckpointChecksum& records_checksum() const;

 private:
  struct Entry {
    v1::Evaluation evaluation;
    std::uint64_t sequence = 0;  // when it was stored
  };
  std::vector<const Entry*> in_stored_order() const;
  void refresh_records() const;  // makes records_ again after a removal or replacement

  std::map<std::string, Entry> entries_;
  std::uint64_t next_sequence_ = 0;
  // The records of the entries in stored order; after a removal or a replacement (rare: the
  // cache is trimmed only past sand's max_cached_evaluations) made again from the entries.
  mutable std::string records_;
  mutable CheckpointChecksum records_checksum_;  // of records_
  mutable bool stale_ = false;
};

struct RunState {
  unsigned completed = 0;
  std::vector<v1::Evaluation> archive;
  std::vector<v1::HistoryRow> history;
  EvaluationCache cache;
  std::map<std::string, v1::Evaluation> in_progress;  // results of an interrupted generation
  std::vector<v1::Failure> failures;                  // by generation, then task
};

v1::Checkpoint to_checkpoint(const RunConfig& config, const std::string& hash, const RunState& s);
RunState from_checkpoint(const v1::Checkpoint& c);
/// A serialised Checkpoint that parses as to_checkpoint(config, hash, s), in three parts: the
/// cache's records with their checksum (views of the cache's own, valid until it changes), then
/// fields 1-5, then fields 7-8.
struct CheckpointPayload {
  std::string_view cache;
  const CheckpointChecksum* cache_checksum = nullptr;
  std::string head;
  std::string tail;
  /// The parts in the file's order: cache, head, tail.
  std::array<std::string_view, 3> parts() const { return {cache, head, tail}; }
  std::string joined() const;  // the parts joined: the file's payload
};
CheckpointPayload checkpoint_payload(const RunConfig& config, const std::string& hash,
                                     const RunState& s);

}  // namespace longjump
