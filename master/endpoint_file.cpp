#include "master/endpoint_file.hpp"

#include <unistd.h>

#include <array>
#include <system_error>

#include "master/checkpoint_store.hpp"

namespace longjump {

std::string connectable_endpoint(const std::string& bound) {
  for (const std::string wildcard : {"tcp://0.0.0.0:", "tcp://*:", "tcp://[::]:"}) {
    if (!bound.starts_with(wildcard)) continue;
    std::array<char, 256> host{};
    if (gethostname(host.data(), host.size() - 1) != 0 || host[0] == '\0') return bound;
    return "tcp://" + std::string(host.data()) + ":" + bound.substr(wildcard.size());
  }
  return bound;
}

EndpointFile::EndpointFile(std::filesystem::path path, const std::string& bound)
    : path_(std::move(path)) {
  if (!path_.empty()) write_file_atomically(path_, connectable_endpoint(bound) + "\n");
}

EndpointFile::~EndpointFile() {
  std::error_code ec;
  if (!path_.empty()) std::filesystem::remove(path_, ec);
}

}  // namespace longjump
