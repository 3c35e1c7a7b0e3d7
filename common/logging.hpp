// Logging setup shared by the binaries: spdlog to stderr, one line per event, with the process
// role in every line. Progress lines of the master go to stdout separately (they are the
// product's output, not diagnostics).
#pragma once

#include <string>

namespace longjump {

/// level: trace, debug, info, warn, error. Throws std::invalid_argument on another name.
void setup_logging(const std::string& role, const std::string& level);

}  // namespace longjump
