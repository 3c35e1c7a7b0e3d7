#include "master/checkpoint_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include "master/checkpoint_checksum.hpp"
#include "master/checkpoint_content.hpp"

namespace longjump {
namespace {

constexpr std::string_view kMagic = "LJCKPT1\n";
constexpr std::size_t kHeaderBytes = 8 + 8 + 32;
constexpr std::string_view kPrefix = "gen-";
constexpr std::string_view kSuffix = ".ckpt";

// The magic, the payload's length and its checksum: what precedes the payload in the file.
// `checksum` has digested the payload's first `digested` parts; the others are added to a copy.
std::string frame_header(std::span<const std::string_view> payload_parts,
                         CheckpointChecksum checksum, std::size_t digested) {
  std::string bytes(kMagic);
  std::uint64_t length = 0;
  for (const std::string_view part : payload_parts) length += part.size();
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((length >> (8 * i)) & 0xFF));
  for (std::size_t k = digested; k < payload_parts.size(); ++k) checksum.update(payload_parts[k]);
  const auto digest = checksum.digest();
  bytes.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  return bytes;
}

[[noreturn]] void fail_errno(const std::string& what, const std::filesystem::path& path) {
  throw CheckpointError(what + " " + path.string() + ": " + std::strerror(errno));
}

void fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) fail_errno("cannot open", path);
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail_errno("cannot fsync", path);
  }
  ::close(fd);
}

std::string generation_file_name(unsigned generation) {
  std::ostringstream name;
  name << kPrefix;
  name.width(6);
  name.fill('0');
  name << generation << kSuffix;
  return name.str();
}

// The checkpoint's payload: the message's bytes, which the frame's header checksums.
std::string serialise(const v1::Checkpoint& checkpoint) {
  std::string payload;
  if (!checkpoint.SerializeToString(&payload)) throw CheckpointError("cannot serialise checkpoint");
  return payload;
}

}  // namespace

std::string encode_checkpoint(const v1::Checkpoint& checkpoint) {
  return frame_checkpoint_payload(serialise(checkpoint));
}

std::string frame_checkpoint_payload(std::string_view payload) {
  std::string bytes = frame_header(std::span<const std::string_view>(&payload, 1), {}, 0);
  bytes += payload;
  return bytes;
}

v1::Checkpoint decode_checkpoint(std::string_view bytes) {
  if (bytes.size() < kHeaderBytes) {
    throw CheckpointError("truncated: " + std::to_string(bytes.size()) +
                          " bytes, shorter than the 48-byte header");
  }
  if (bytes.substr(0, kMagic.size()) != kMagic) {
    // "LJCKPT" and another version: a file of another build, not damage.
    const std::string_view family = kMagic.substr(0, kMagic.size() - 2);
    if (bytes.substr(0, family.size()) == family && bytes[kMagic.size() - 1] == '\n') {
      throw CheckpointError("checkpoint format version " +
                            std::string(bytes.substr(family.size(), 1)) +
                            ", which this build does not read (it reads version " +
                            std::string(kMagic.substr(family.size(), 1)) + ")");
    }
    throw CheckpointError("not a longjump checkpoint (bad magic)");
  }
  std::uint64_t length = 0;
  for (int i = 0; i < 8; ++i) {
    length |= std::uint64_t{static_cast<unsigned char>(bytes[8 + static_cast<std::size_t>(i)])}
              << (8 * i);
  }
  const std::string_view payload = bytes.substr(kHeaderBytes);
  if (payload.size() != length) {
    throw CheckpointError("length mismatch: header says " + std::to_string(length) +
                          " payload bytes, file has " + std::to_string(payload.size()));
  }
  CheckpointChecksum checksum;
  checksum.update(payload);
  const auto digest = checksum.digest();
  if (std::memcmp(digest.data(), bytes.data() + 16, digest.size()) != 0) {
    throw CheckpointError("checksum mismatch: the file is corrupt");
  }
  // Protobuf reads at most INT_MAX bytes from one array.
  if (payload.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw CheckpointError("payload of " + std::to_string(payload.size()) +
                          " bytes is larger than protobuf reads (2 GiB)");
  }
  v1::Checkpoint checkpoint;
  if (!checkpoint.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    throw CheckpointError("checksum matches but the payload is not a Checkpoint message");
  }
  // completed_generations may be 0: a run interrupted in its first generation keeps the results
  // it already has in `in_progress`.
  check_checkpoint_content(checkpoint);
  return checkpoint;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  write_file_atomically(path, std::span<const std::string_view>(&bytes, 1));
}

void write_file_atomically(const std::filesystem::path& path,
                           std::span<const std::string_view> parts) {
  const auto dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const auto tmp = dir / ("." + path.filename().string() + ".tmp");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_errno("cannot create", tmp);
  // A failed write (a full disk, a file size limit) removes its partial temporary file: it would
  // hold the space a later attempt needs. `path` itself is never touched until the rename.
  const auto give_up = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = saved;
    fail_errno(what, tmp);
  };
  for (const std::string_view bytes : parts) {
    std::size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
      if (n < 0) {
        if (errno == EINTR) continue;
        give_up("cannot write");
      }
      written += static_cast<std::size_t>(n);
    }
  }
  if (::fsync(fd) != 0) give_up("cannot fsync");
  // NFS may report a failed write only at close.
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    fail_errno("cannot close", tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    fail_errno("cannot rename into", path);
  }
  fsync_path(dir, O_RDONLY | O_DIRECTORY);
}

CheckpointStore::CheckpointStore(std::filesystem::path directory, unsigned keep)
    : directory_(std::move(directory)), keep_(std::max(1u, keep)) {}

std::vector<std::filesystem::path> CheckpointStore::files() const {
  std::vector<std::filesystem::path> paths;
  for (auto& [generation, path] : numbered_files()) paths.push_back(std::move(path));
  return paths;
}

std::vector<std::pair<unsigned long long, std::filesystem::path>> CheckpointStore::numbered_files()
    const {
  std::vector<std::pair<unsigned long long, std::filesystem::path>> found;
  std::error_code ec;
  std::filesystem::directory_iterator it(directory_, ec);
  // No directory is no checkpoint (a new run); any other failure (no file descriptors left, no
  // permission) must not pass for one, or a resume would start the run again.
  if (ec == std::errc::no_such_file_or_directory) return {};
  if (ec) throw CheckpointError("cannot list " + directory_.string() + ": " + ec.message());
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= kPrefix.size() + kSuffix.size() || !name.starts_with(kPrefix) ||
        !name.ends_with(kSuffix)) {
      continue;
    }
    // By the generation's number, not the name: from generation 1000000 the names are longer.
    const std::string_view digits = std::string_view(name).substr(
        kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
    unsigned long long generation = 0;
    const auto [end, error] =
        std::from_chars(digits.data(), digits.data() + digits.size(), generation);
    if (error == std::errc() && end == digits.data() + digits.size())
      found.emplace_back(generation, it->path());
  }
  if (ec) throw CheckpointError("cannot list " + directory_.string() + ": " + ec.message());
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  return found;
}

void CheckpointStore::write(const v1::Checkpoint& checkpoint) {
  const std::string payload = serialise(checkpoint);
  const std::string_view part = payload;
  CheckpointChecksum checksum;
  checksum.update(part);
  write(checkpoint.completed_generations(), std::span<const std::string_view>(&part, 1), checksum);
}

void CheckpointStore::write(unsigned completed_generations,
                            std::span<const std::string_view> payload_parts,
                            const CheckpointChecksum& first_part_checksum) {
  // What decode_checkpoint can read back (protobuf parses at most INT_MAX bytes): a larger file
  // would be written, rotate the readable ones away, and be refused only at the resume.
  std::size_t payload_bytes = 0;
  for (const std::string_view part : payload_parts) payload_bytes += part.size();
  if (payload_bytes > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw CheckpointError("the checkpoint of generation " + std::to_string(completed_generations) +
                          " would hold " + std::to_string(payload_bytes) +
                          " bytes, more than protobuf reads back (2 GiB): keep fewer cached "
                          "evaluations (max_cached_evaluations)");
  }
  std::filesystem::create_directories(directory_);
  const std::string header =
      frame_header(payload_parts, first_part_checksum, payload_parts.empty() ? 0 : 1);
  std::vector<std::string_view> parts{header};
  parts.insert(parts.end(), payload_parts.begin(), payload_parts.end());
  write_file_atomically(directory_ / generation_file_name(completed_generations), parts);
  // The file just written is good, and it and the keep - 1 before it stay. Files of later
  // generations are what a resume from an older checkpoint skipped as corrupt: counted among
  // the newest `keep`, they would have the good ones deleted (with keep 1, the one just
  // written). They are set aside as NAME.superseded, which no load reads, and kept for a person
  // to look at.
  std::size_t kept = 0;
  for (const auto& [generation, path] : numbered_files()) {
    std::error_code ec;
    if (generation > completed_generations) {
      std::filesystem::rename(path, path.string() + ".superseded", ec);
    } else if (++kept > keep_) {
      std::filesystem::remove(path, ec);
    }
  }
}

std::optional<LoadedCheckpoint> CheckpointStore::load_newest() const {
  const auto all = files();
  if (all.empty()) return std::nullopt;
  LoadedCheckpoint loaded;
  for (const auto& path : all) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    try {
      if (!in) throw CheckpointError("unreadable");
      loaded.checkpoint = decode_checkpoint(content.str());
      loaded.path = path;
      return loaded;
    } catch (const CheckpointError& e) {
      loaded.warnings.push_back(path.string() + ": " + e.what());
    }
  }
  std::string all_errors;
  for (const auto& w : loaded.warnings) all_errors += "\n  " + w;
  throw CheckpointError("no usable checkpoint in " + directory_.string() + ":" + all_errors);
}

}  // namespace longjump
