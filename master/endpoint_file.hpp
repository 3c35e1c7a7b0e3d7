// --endpoint-file FILE: the endpoint a run's workers can connect to, in a file, for workers that
// find their master through a shared file system (deploy/slurm/task.sh). It is written once the
// master holds the output directory's lock, so a master refused on a live run's directory never
// touches the live run's file, and removed when the run ends, however it ends but a kill. A
// killed master's file is left behind: the next master to take the lock replaces it.
//
// Must never: be written before the lock is held.
#pragma once

#include <filesystem>
#include <string>

namespace longjump {

/// The endpoint a worker on another machine can connect to: a wildcard address (tcp://0.0.0.0,
/// tcp://*, tcp://[::]) becomes this machine's name; anything else is returned as it is.
std::string connectable_endpoint(const std::string& bound);

class EndpointFile {
 public:
  /// Writes `connectable_endpoint(bound)` and a line break to `path` (atomically); an empty
  /// path writes nothing.
  EndpointFile(std::filesystem::path path, const std::string& bound);
  ~EndpointFile();  // removes it
  EndpointFile(const EndpointFile&) = delete;
  EndpointFile& operator=(const EndpointFile&) = delete;

 private:
  std::filesystem::path path_;
};

}  // namespace longjump
