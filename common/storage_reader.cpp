#include "common/storage_reader.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>

namespace longjump {
namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab - start));
    if (tab == std::string::npos) return fields;
    start = tab + 1;
  }
}

double parse_number(const std::string& text, const std::string& where) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw std::runtime_error(where + ": \"" + text + "\" is not a number");
  return v;
}

}  // namespace

long StorageFile::header_int(const std::string& key) const {
  const auto it = header.find(key);
  if (it == header.end()) throw std::runtime_error("no header line " + key + "=");
  long v = 0;
  const std::string& text = it->second;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    throw std::runtime_error(key + "=" + text + " is not an integer");
  return v;
}

std::vector<double> StorageFile::column(const std::string& label) const {
  const auto at = std::find(labels.begin(), labels.end(), label);
  if (at == labels.end()) throw std::runtime_error("no column " + label);
  const auto c = static_cast<std::size_t>(at - labels.begin());
  std::vector<double> values;
  for (const auto& row : rows) {
    if (c >= row.size()) throw std::runtime_error("a row has no value for column " + label);
    values.push_back(row[c]);
  }
  return values;
}

StorageFile read_storage(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  StorageFile file;
  std::string line;
  std::getline(in, file.name);
  bool ended = false;
  while (!ended && std::getline(in, line)) {
    if (line == "endheader") {
      ended = true;
    } else if (const std::size_t eq = line.find('='); eq != std::string::npos) {
      file.header[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  if (!ended) throw std::runtime_error(path.string() + ": no endheader line");
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + ": no column labels");
  file.labels = split_tabs(line);
  for (int n = 1; std::getline(in, line); ++n) {
    std::vector<double> row;
    for (const std::string& field : split_tabs(line)) {
      row.push_back(parse_number(field, path.string() + " data row " + std::to_string(n)));
    }
    file.rows.push_back(std::move(row));
  }
  return file;
}

}  // namespace longjump
