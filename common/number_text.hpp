// How every message and output file writes a double: the shortest text that reads back to the
// same value (0.04, not 0.040000000000000001; 1e-05), and "nan", "inf" or "-inf" for the rest.
// The one definition for the config's errors, the simulation's and the CSV outputs.
//
// Header-only and free of protobuf: the simulation library (worker/sim) uses it too.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace longjump {

inline std::string shortest_number_text(double value) {
  if (std::isnan(value)) return "nan";  // to_chars may write "-nan"
  char buffer[32];                      // 24 is the longest a double needs
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::string("nan");
}

}  // namespace longjump
