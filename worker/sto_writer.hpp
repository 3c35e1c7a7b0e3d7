// OpenSim storage (.sto) files: a header (name, version, nRows, nColumns, inDegrees, endheader),
// a tab-separated row of column labels starting with `time`, then one row per sample. OpenSim's
// GUI and its Python API read them as they are. OpenSim's motion (.mot) files have the same
// header and data ("Motion (.mot) Files" and "Storage (.sto) Files" in OpenSim's documentation):
// `motion.mot` is written here too.
//
// Must never: reorder or drop rows (the caller's samples are the file's rows).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace longjump {

struct StoTable {
  std::string name;                 // first header line
  bool in_degrees = false;          // angles in degrees
  std::vector<std::string> labels;  // without `time`
  std::vector<double> time_s;
  std::vector<std::vector<double>> rows;  // rows[i].size() == labels.size()
};

std::string format_sto(const StoTable& table);
void write_sto(const std::filesystem::path& path, const StoTable& table);

}  // namespace longjump
