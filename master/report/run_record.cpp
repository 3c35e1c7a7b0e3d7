#include "master/report/run_record.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "master/checkpoint_store.hpp"
#include "master/outputs.hpp"

namespace longjump::report {
namespace {

namespace fs = std::filesystem;

// "nan" and "inf" as archive.csv writes them (shortest_number_text), else the shortest round-trip
// text.
double parse_double(const std::string& text, const std::string& where) {
  if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw ReportError(where + ": \"" + text + "\" is not a number");
  return v;
}

std::uint64_t parse_count(const std::string& text, const std::string& where) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw ReportError(where + ": \"" + text + "\" is not a whole number");
  return v;
}

// The rows of DIR/name after its header, which must be `header`.
std::vector<std::vector<std::string>> csv_rows(const fs::path& dir, const std::string& name,
                                               const std::string& header) {
  auto rows = parse_csv(read_text(dir / name));
  std::string found;
  if (!rows.empty()) {
    for (std::size_t i = 0; i < rows.front().size(); ++i) found += (i ? "," : "") + rows[0][i];
  }
  if (found != header) {
    throw ReportError((dir / name).string() + ": header is \"" + found + "\", expected \"" +
                      header + "\"");
  }
  rows.erase(rows.begin());
  return rows;
}

std::string header_of(const std::vector<std::string>& first, const ProblemInfo& info,
                      const std::vector<std::string>& last) {
  std::string h;
  for (const auto& c : first) h += (h.empty() ? "" : ",") + c;
  for (const auto& c : info.objective_columns) h += "," + c;
  for (const auto& c : last) h += "," + c;
  return h;
}

std::vector<ArchiveRow> read_archive(const fs::path& dir, const ProblemInfo& info) {
  const std::size_t n = info.objective_columns.size();
  std::vector<ArchiveRow> archive;
  int line = 1;
  for (const auto& row :
       csv_rows(dir, "archive.csv", header_of({"rank"}, info, {"fitness", "genome"}))) {
    const std::string where = (dir / "archive.csv").string() + " line " + std::to_string(++line);
    if (row.size() != n + 3)
      throw ReportError(where + ": " + std::to_string(row.size()) + " fields, expected " +
                        std::to_string(n + 3));
    ArchiveRow r;
    r.rank = static_cast<unsigned>(parse_count(row[0], where));
    for (std::size_t o = 0; o < n; ++o) r.objectives.push_back(parse_double(row[1 + o], where));
    r.fitness = parse_double(row[n + 1], where);
    r.genome_hex = row[n + 2];
    archive.push_back(std::move(r));
  }
  return archive;
}

std::vector<v1::HistoryRow> read_history(const fs::path& dir) {
  std::vector<v1::HistoryRow> history;
  int line = 1;
  for (const auto& row :
       csv_rows(dir, "history.csv",
                "generation,evaluations,cache_hits,failed,hypervolume,archive_size,elapsed_s,"
                "backups")) {
    const std::string where = (dir / "history.csv").string() + " line " + std::to_string(++line);
    if (row.size() != 8) throw ReportError(where + ": expected 8 fields");
    v1::HistoryRow h;
    h.set_generation(static_cast<std::uint32_t>(parse_count(row[0], where)));
    h.set_evaluations(parse_count(row[1], where));
    h.set_cache_hits(parse_count(row[2], where));
    h.set_failed(parse_count(row[3], where));
    h.set_hypervolume(parse_double(row[4], where));
    h.set_archive_size(static_cast<std::uint32_t>(parse_count(row[5], where)));
    h.set_elapsed_s(parse_double(row[6], where));
    h.set_backups(parse_count(row[7], where));
    history.push_back(h);
  }
  return history;
}

}  // namespace

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportError("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool ArchiveRow::valid() const {
  for (const double v : objectives)
    if (!std::isfinite(v)) return false;
  return !objectives.empty();
}

RunRecord read_run(const fs::path& dir, const std::string& known_checkpoint_hash) {
  if (!fs::exists(dir / "config.textproto") || !fs::exists(dir / "archive.csv")) {
    throw ReportError(dir.string() +
                      " holds no run (no config.textproto and archive.csv; a run writes them "
                      "after its first generation)");
  }
  RunRecord run;
  run.dir = dir;
  try {
    run.config =
        parse_textproto(read_text(dir / "config.textproto"), (dir / "config.textproto").string());
  } catch (const ConfigError& e) {
    throw ReportError(e.what());
  }
  run.info = problem_info(run.config);
  run.config_hash = config_hash(run.config);
  run.archive = read_archive(dir, run.info);
  run.history = read_history(dir);

  FailureTally tally;
  if (fs::exists(dir / "failures.csv")) {
    for (const auto& row :
         csv_rows(dir, "failures.csv", "generation,task,attempt,worker,reason,genome")) {
      if (row.size() != 6)
        throw ReportError((dir / "failures.csv").string() + ": a row has " +
                          std::to_string(row.size()) + " fields, expected 6");
      tally.add(row[4]);
    }
  } else {
    run.warnings.push_back("no failures.csv");
  }
  run.failure_count = tally.total();
  run.failures_by_class = tally.totals();

  if (!known_checkpoint_hash.empty() && known_checkpoint_hash == run.config_hash) {
    run.checkpoint_hash = known_checkpoint_hash;
  } else {
    try {
      if (const auto loaded = CheckpointStore(dir / "checkpoints", 1).load_newest()) {
        run.checkpoint_hash = loaded->checkpoint.config_hash();
        if (run.checkpoint_hash != run.config_hash) {
          const std::string differences =
              result_differences(loaded->checkpoint.config(), run.config);
          run.checkpoint_results_differ = !differences.empty();
          if (run.checkpoint_results_differ) {
            run.warnings.push_back("the newest checkpoint was run under config hash " +
                                   run.checkpoint_hash +
                                   ", not config.textproto's, and differs in " + differences);
          }
        }
      } else {
        run.warnings.push_back("no checkpoint in " + (dir / "checkpoints").string());
      }
    } catch (const CheckpointError& e) {
      run.warnings.push_back(std::string("checkpoints: ") + e.what());
    }
  }

  if (fs::exists(dir / "service.json")) {
    try {
      const auto j = nlohmann::json::parse(read_text(dir / "service.json"));
      ServiceFacts s;
      s.local_workers = j.at("local_workers").get<unsigned>();
      s.workers_connected = j.at("workers_connected").get<std::uint64_t>();
      s.workers_joined = j.at("workers_joined").get<std::uint64_t>();
      s.workers_lost = j.at("workers_lost").get<std::uint64_t>();
      s.tasks_redispatched = j.at("tasks_redispatched").get<std::uint64_t>();
      run.service = s;
    } catch (const nlohmann::json::exception& e) {
      run.warnings.push_back(std::string("service.json: ") + e.what());
    }
  } else {
    run.warnings.push_back("no service.json (a run of an older longjump-master)");
  }
  return run;
}

void write_service_facts(const fs::path& dir, const ServiceFacts& facts) {
  nlohmann::ordered_json j;
  j["local_workers"] = facts.local_workers;
  j["workers_connected"] = facts.workers_connected;
  j["workers_joined"] = facts.workers_joined;
  j["workers_lost"] = facts.workers_lost;
  j["tasks_redispatched"] = facts.tasks_redispatched;
  write_file_atomically(dir / "service.json", j.dump(2) + "\n");
}

}  // namespace longjump::report
