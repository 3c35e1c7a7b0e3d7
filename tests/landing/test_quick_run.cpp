// The README's main job, shortened: `longjump-master --preset quick` on local workers optimises the
// real coupled long jump and writes archive.csv with the long-jump columns.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// `longjump-master --preset quick FLAGS --local-workers 2` into a temporary directory, which it
// removes when it goes; the run must exit 0.
struct QuickRun {
  explicit QuickRun(const std::string& flags) {
    std::string pattern = (fs::temp_directory_path() / "ljquick-XXXXXX").string();
    dir = mkdtemp(pattern.data());
    out = dir / "run";
    command = std::string(LONGJUMP_BIN_DIR) + "/longjump-master --preset quick " + flags +
              " --local-workers 2 --log-level warn --out " + out.string() + " > " +
              (dir / "log").string() + " 2>&1";
    status = std::system(command.c_str());
  }
  ~QuickRun() { fs::remove_all(dir); }
  bool succeeded() const { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }
  // The best-ranked archive row's distance; the header must be the long jump's.
  double first_distance_m() const {
    std::istringstream archive(read_file(out / "archive.csv"));
    std::string header, row;
    std::getline(archive, header);
    EXPECT_EQ(header, "rank,distance_m,effort,fitness,genome");
    if (!std::getline(archive, row)) ADD_FAILURE() << "archive.csv has no row";
    return row.empty() ? 0.0 : std::stod(row.substr(row.find(',') + 1));
  }

  fs::path dir, out;
  std::string command;
  int status = -1;
};

TEST(QuickPreset, OptimisesTheLongJumpOnLocalWorkers) {
  const QuickRun run("--population 2 --generations 2");
  ASSERT_TRUE(run.succeeded()) << run.command;
  const double distance = run.first_distance_m();
  EXPECT_GT(distance, 3.0);
  EXPECT_LT(distance, 10.0);
  const std::string text = read_file(run.out / "config.textproto");
  EXPECT_NE(text.find("problem: LONGJUMP"), std::string::npos);
  EXPECT_EQ(text.find("base_preset"), std::string::npos);  // resolved, not carried
}

// The same job in the resistive-force pit (`--sand rft`): the whole quick preset (24 evaluations,
// seconds), and its report re-simulates each selected solution in another process to the
// archive's objectives bit for bit.
TEST(QuickPreset, OptimisesTheLongJumpInTheResistiveForcePit) {
  const QuickRun run("--sand rft");
  ASSERT_TRUE(run.succeeded()) << run.command;
  const double distance = run.first_distance_m();
  EXPECT_GT(distance, 3.0);
  EXPECT_LT(distance, 10.0);
  EXPECT_NE(read_file(run.out / "config.textproto").find("mode: RFT"), std::string::npos);
  const std::string report = read_file(run.out / "report.html");
  std::size_t equal = 0;
  for (std::size_t at = 0; (at = report.find("the objectives equal the archive's bit for bit",
                                             at)) != std::string::npos;
       ++at)
    ++equal;
  EXPECT_GE(equal, 1u);
  EXPECT_EQ(report.find("objectives differ from the archive's"), std::string::npos);
}

}  // namespace
