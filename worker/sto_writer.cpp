#include "worker/sto_writer.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>

namespace longjump {
namespace {

void append_number(std::string& out, double v) {
  char buffer[32];
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 10);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

}  // namespace

std::string format_sto(const StoTable& table) {
  std::string out = table.name + "\nversion=1\nnRows=" + std::to_string(table.rows.size()) +
                    "\nnColumns=" + std::to_string(table.labels.size() + 1) +
                    "\ninDegrees=" + (table.in_degrees ? "yes" : "no") + "\nendheader\ntime";
  for (const auto& label : table.labels) out += "\t" + label;
  out += "\n";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r].size() != table.labels.size()) {
      throw std::invalid_argument("row " + std::to_string(r) + " of " + table.name + " has " +
                                  std::to_string(table.rows[r].size()) + " values for " +
                                  std::to_string(table.labels.size()) + " columns");
    }
    append_number(out, table.time_s[r]);
    for (const double v : table.rows[r]) {
      out += '\t';
      append_number(out, v);
    }
    out += '\n';
  }
  return out;
}

void write_sto(const std::filesystem::path& path, const StoTable& table) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << format_sto(table);
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace longjump
