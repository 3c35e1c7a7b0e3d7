// A reader of OpenSim storage (.sto) and motion (.mot) files, written from OpenSim's documentation
// ("Storage (.sto) Files", "Motion (.mot) Files"), not from our writer: a name line, header lines
// (`key=value` among them: version, nRows, nColumns, inDegrees) up to `endheader`, a line of
// tab-separated column labels, then tab-separated rows of numbers. The tests read `simulate`'s
// files back with it; the report reads a re-simulated solution's traces.
//
// Must never: repair a file (a row of the wrong length is kept as it is, for the test to see).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace longjump {

struct StorageFile {
  std::string name;
  std::map<std::string, std::string> header;  // the key=value lines
  std::vector<std::string> labels;            // the first is `time`
  std::vector<std::vector<double>> rows;

  /// The header value `key` as an integer; throws std::runtime_error if absent or not one.
  long header_int(const std::string& key) const;
  /// The column labelled `label`; throws std::runtime_error if there is none or a row is short.
  std::vector<double> column(const std::string& label) const;
};

/// Throws std::runtime_error naming the line on a missing `endheader` or a value that is no
/// number.
StorageFile read_storage(const std::filesystem::path& path);

}  // namespace longjump
