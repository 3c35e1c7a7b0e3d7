#include "master/run_state.hpp"

#include <algorithm>
#include <stdexcept>

namespace longjump {
namespace {

// Checkpoint.cache is field 6, length-delimited (wire type 2): the tag byte (6 << 3) | 2.
constexpr char kCacheTag = (6 << 3) | 2;
static_assert(v1::Checkpoint::kCacheFieldNumber == 6);

void append_varint(std::string& out, std::size_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<char>((value & 0x7F) | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<char>(value));
}

std::string serialised(const google::protobuf::MessageLite& m) {
  std::string bytes;
  if (!m.SerializeToString(&bytes)) throw std::runtime_error("cannot serialise checkpoint");
  return bytes;
}

// Appends e's record to `out`, and the record's bytes to `checksum`, which has digested `out`.
void append_record(std::string& out, CheckpointChecksum& checksum, const v1::Evaluation& e) {
  const std::string bytes = serialised(e);
  const std::size_t from = out.size();
  out.push_back(kCacheTag);
  append_varint(out, bytes.size());
  out += bytes;
  checksum.update(std::string_view(out).substr(from));
}

}  // namespace

const v1::Evaluation* EvaluationCache::find(const std::string& genome) const {
  const auto it = entries_.find(genome);
  return it == entries_.end() ? nullptr : &it->second.evaluation;
}

void EvaluationCache::insert(const v1::Evaluation& e) {
  const auto [it, inserted] = entries_.insert_or_assign(e.genome(), Entry{e, next_sequence_++});
  if (!inserted) stale_ = true;  // its old record is in the middle of records_
  if (!stale_) append_record(records_, records_checksum_, it->second.evaluation);
}

std::vector<const EvaluationCache::Entry*> EvaluationCache::in_stored_order() const {
  std::vector<const Entry*> order;
  order.reserve(entries_.size());
  for (const auto& [_, entry] : entries_) order.push_back(&entry);
  std::sort(order.begin(), order.end(),
            [](const Entry* a, const Entry* b) { return a->sequence < b->sequence; });
  return order;
}

std::string_view EvaluationCache::checkpoint_records() const {
  refresh_records();
  return records_;
}

const CheckpointChecksum& EvaluationCache::records_checksum() const {
  refresh_records();
  return records_checksum_;
}

void EvaluationCache::refresh_records() const {
  if (!stale_) return;
  records_.clear();
  records_checksum_.reset();
  for (const Entry* e : in_stored_order())
    append_record(records_, records_checksum_, e->evaluation);
  stale_ = false;
}

v1::Checkpoint to_checkpoint(const RunConfig& config, const std::string& hash, const RunState& s) {
  v1::Checkpoint c;
  *c.mutable_config() = config;
  c.set_config_hash(hash);
  c.set_completed_generations(s.completed);
  for (const auto& e : s.archive) *c.add_archive() = e;
  for (const auto& h : s.history) *c.add_history() = h;
  s.cache.for_each([&](const v1::Evaluation& e) { *c.add_cache() = e; });
  for (const auto& [_, e] : s.in_progress) *c.add_in_progress() = e;
  for (const auto& f : s.failures) *c.add_failures() = f;
  return c;
}

RunState from_checkpoint(const v1::Checkpoint& c) {
  RunState s;
  s.completed = c.completed_generations();
  s.archive.assign(c.archive().begin(), c.archive().end());
  s.history.assign(c.history().begin(), c.history().end());
  for (const auto& e : c.cache()) s.cache.insert(e);
  for (const auto& e : c.in_progress()) s.in_progress[e.genome()] = e;
  s.failures.assign(c.failures().begin(), c.failures().end());
  return s;
}

std::string CheckpointPayload::joined() const {
  std::string all;
  for (const std::string_view part : parts()) all += part;
  return all;
}

// A message's fields may come in any order (protobuf's parsers merge what they read), so the
// cache's records (field 6) lead, then fields 1-5 and 7-8, each group serialised on its own.
CheckpointPayload checkpoint_payload(const RunConfig& config, const std::string& hash,
                                     const RunState& s) {
  v1::Checkpoint head;
  *head.mutable_config() = config;
  head.set_config_hash(hash);
  head.set_completed_generations(s.completed);
  for (const auto& e : s.archive) *head.add_archive() = e;
  for (const auto& h : s.history) *head.add_history() = h;
  v1::Checkpoint tail;
  for (const auto& [_, e] : s.in_progress) *tail.add_in_progress() = e;
  for (const auto& f : s.failures) *tail.add_failures() = f;
  return {s.cache.checkpoint_records(), &s.cache.records_checksum(), serialised(head),
          serialised(tail)};
}

}  // namespace longjump
