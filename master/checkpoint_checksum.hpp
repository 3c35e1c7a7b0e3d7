// The checkpoint file's checksum (BLAKE2b-256 of its payload, checkpoint_store.hpp), computed as
// the bytes arrive. The run's evaluation cache only grows at its end, and a checkpoint's payload
// begins with it (run_state.hpp): the cache keeps the checksum of its own bytes as it appends
// them, and a checkpoint goes on from a copy of it with the few fields that follow. Hashing the
// whole payload again each generation took a fifth of the master's CPU with microsecond
// evaluations (bench/RESULTS.md, "Dispatch").
//
// Must never: give another digest than BLAKE2b-256 of the bytes given, in order.
#pragma once

#include <sodium.h>

#include <array>
#include <string_view>

namespace longjump {

class CheckpointChecksum {
 public:
  using Digest = std::array<unsigned char, 32>;

  CheckpointChecksum();
  /// Appends `bytes` to what has been digested.
  void update(std::string_view bytes);
  /// The digest of everything given so far; the state is not consumed, so more may follow.
  Digest digest() const;
  /// Back to nothing digested.
  void reset();

 private:
  crypto_generichash_state state_;  // a plain structure: copying it copies the digest so far
};

}  // namespace longjump
