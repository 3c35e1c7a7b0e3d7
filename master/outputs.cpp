#include "master/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/genome.hpp"
#include "common/number_text.hpp"
#include "master/checkpoint_store.hpp"

namespace longjump {

std::string archive_csv(const ProblemInfo& info, const std::vector<v1::Evaluation>& archive) {
  std::vector<std::size_t> order(archive.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<std::vector<double>> key(archive.size());
  for (std::size_t i = 0; i < archive.size(); ++i) {
    key[i] = to_minimised(info, {archive[i].objectives().begin(), archive[i].objectives().end()});
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (archive[a].valid() != archive[b].valid()) return archive[a].valid();
    if (key[a] != key[b]) return key[a] < key[b];
    return archive[a].genome() < archive[b].genome();
  });
  std::string csv = "rank";
  for (const auto& column : info.objective_columns) csv += "," + column;
  csv += ",fitness,genome\n";
  std::size_t rank = 0;
  for (const std::size_t i : order) {
    const auto& member = archive[i];
    csv += std::to_string(++rank);
    for (std::size_t o = 0; o < info.objective_columns.size(); ++o) {
      const bool has = member.valid() && static_cast<int>(o) < member.objectives_size();
      csv += "," + (has ? shortest_number_text(member.objectives(static_cast<int>(o))) : "nan");
    }
    csv += "," + shortest_number_text(member.fitness()) + "," + to_hex(member.genome()) + "\n";
  }
  return csv;
}

std::string history_csv(const std::vector<v1::HistoryRow>& history) {
  std::string csv =
      "generation,evaluations,cache_hits,failed,hypervolume,archive_size,elapsed_s,backups\n";
  for (const auto& row : history) {
    csv += std::to_string(row.generation()) + "," + std::to_string(row.evaluations()) + "," +
           std::to_string(row.cache_hits()) + "," + std::to_string(row.failed()) + "," +
           shortest_number_text(row.hypervolume()) + "," + std::to_string(row.archive_size()) +
           "," + shortest_number_text(std::round(row.elapsed_s() * 1000.0) / 1000.0) + "," +
           std::to_string(row.backups()) + "\n";
  }
  return csv;
}

std::string csv_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::vector<std::string>> parse_csv(std::string_view csv) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    const char c = csv[i];
    if (quoted) {
      if (c == '"' && i + 1 < csv.size() && csv[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',' || c == '\n') {
      row.push_back(std::move(field));
      field.clear();
      if (c == '\n') {
        rows.push_back(std::move(row));
        row.clear();
      }
    } else {
      field += c;
    }
  }
  if (!field.empty() || !row.empty()) {
    row.push_back(std::move(field));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string failures_csv(const std::vector<v1::Failure>& failures) {
  std::string csv = "generation,task,attempt,worker,reason,genome\n";
  for (const auto& f : failures) {
    csv += std::to_string(f.generation()) + "," + std::to_string(f.task()) + "," +
           std::to_string(f.attempt()) + "," + csv_quoted(f.worker()) + "," +
           csv_quoted(f.reason()) + "," + to_hex(f.genome()) + "\n";
  }
  return csv;
}

void write_outputs(const std::filesystem::path& out_dir, const ProblemInfo& info,
                   const std::vector<v1::Evaluation>& archive,
                   const std::vector<v1::HistoryRow>& history,
                   const std::vector<v1::Failure>& failures) {
  write_file_atomically(out_dir / "archive.csv", archive_csv(info, archive));
  write_file_atomically(out_dir / "history.csv", history_csv(history));
  write_file_atomically(out_dir / "failures.csv", failures_csv(failures));
}

}  // namespace longjump
