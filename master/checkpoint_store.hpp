// Checkpoints on disk: one file per completed generation in DIR/checkpoints/, written atomically
// (temporary file, fsync, rename, fsync of the directory) with a BLAKE2b-256 checksum, the newest
// `keep` kept (docs/design.md §8).
//
// File format: "LJCKPT1\n" (8 bytes), payload length (8 bytes, little-endian), BLAKE2b-256 of the
// payload (32 bytes), payload (a serialised longjump.v1.Checkpoint; a run writes its cache field
// before the others, which protobuf's parsers take in any order: run_state.hpp).
//
// Loading takes the newest file that decodes; a corrupt newer one is reported as a warning and
// skipped. decode_checkpoint takes bytes and throws CheckpointError with the reason, for a file
// whose bytes are damaged and for one whose content does not fit its own config
// (checkpoint_content.hpp): it is fuzzed by tests/fuzz (checkpoint_input.cpp).
//
// Must never: overwrite a good checkpoint with a partial one, or delete the only good one.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "longjump/v1/checkpoint.pb.h"
#include "master/checkpoint_checksum.hpp"

namespace longjump {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string encode_checkpoint(const v1::Checkpoint& checkpoint);
/// The file's bytes around a serialised Checkpoint: magic, length, checksum (what
/// encode_checkpoint writes; tests/fuzz frames fuzzed payloads with it to reach past the checksum).
std::string frame_checkpoint_payload(std::string_view payload);
v1::Checkpoint decode_checkpoint(std::string_view bytes);

/// Writes `bytes` to `path` atomically: a crash leaves either the old file or the new one.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);
/// The same for the concatenation of `parts`.
void write_file_atomically(const std::filesystem::path& path,
                           std::span<const std::string_view> parts);

struct LoadedCheckpoint {
  v1::Checkpoint checkpoint;
  std::filesystem::path path;
  std::vector<std::string> warnings;  // corrupt newer files that were skipped
};

class CheckpointStore {
 public:
  CheckpointStore(std::filesystem::path directory, unsigned keep);

  /// Writes the checkpoint of `checkpoint.completed_generations()`, replacing one of the same
  /// generation, then removes all but it and the `keep - 1` files before it; files of later
  /// generations (skipped as corrupt by the resume that led here) are renamed NAME.superseded.
  void write(const v1::Checkpoint& checkpoint);
  /// The same, from the serialised Checkpoint of that generation given as parts to be joined
  /// (run_state.hpp's checkpoint_payload: the run's cache is written from its own bytes).
  /// `first_part_checksum` has digested exactly payload_parts[0] (the cache keeps it as its
  /// records grow), so only the other parts are read for the file's checksum.
  void write(unsigned completed_generations, std::span<const std::string_view> payload_parts,
             const CheckpointChecksum& first_part_checksum);

  /// The newest checkpoint that decodes. nullopt if there are no checkpoint files at all; throws
  /// CheckpointError (listing every file and why it failed) if there are files but none is good.
  std::optional<LoadedCheckpoint> load_newest() const;

  /// Checkpoint files, newest first.
  std::vector<std::filesystem::path> files() const;

 private:
  /// (generation, file), newest first.
  std::vector<std::pair<unsigned long long, std::filesystem::path>> numbered_files() const;

  std::filesystem::path directory_;
  unsigned keep_;
};

}  // namespace longjump
