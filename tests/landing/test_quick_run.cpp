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

TEST(QuickPreset, OptimisesTheLongJumpOnLocalWorkers) {
  std::string pattern = (fs::temp_directory_path() / "ljquick-XXXXXX").string();
  const fs::path dir = mkdtemp(pattern.data());
  const fs::path out = dir / "run";
  const std::string command = std::string(LONGJUMP_BIN_DIR) +
                              "/longjump-master --preset quick --population 2 --generations 2 "
                              "--local-workers 2 --log-level warn --out " +
                              out.string() + " > " + (dir / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  std::ifstream archive(out / "archive.csv");
  std::string header, row;
  std::getline(archive, header);
  EXPECT_EQ(header, "rank,distance_m,effort,fitness,genome");
  ASSERT_TRUE(std::getline(archive, row));
  const double distance = std::stod(row.substr(row.find(',') + 1));
  EXPECT_GT(distance, 3.0);
  EXPECT_LT(distance, 10.0);
  std::ifstream config(out / "config.textproto");
  std::ostringstream buffer;
  buffer << config.rdbuf();
  const std::string text = buffer.str();
  EXPECT_NE(text.find("problem: LONGJUMP"), std::string::npos);
  EXPECT_EQ(text.find("base_preset"), std::string::npos);  // resolved, not carried
  fs::remove_all(dir);
}

// The same job in the resistive-force pit (`--sand rft`): the whole quick preset (24 evaluations,
// seconds), and its report re-simulates each selected solution in another process to the
// archive's objectives bit for bit.
TEST(QuickPreset, OptimisesTheLongJumpInTheResistiveForcePit) {
  std::string pattern = (fs::temp_directory_path() / "ljquickrft-XXXXXX").string();
  const fs::path dir = mkdtemp(pattern.data());
  const fs::path out = dir / "run";
  const std::string command = std::string(LONGJUMP_BIN_DIR) +
                              "/longjump-master --preset quick --sand rft --local-workers 2 "
                              "--log-level warn --out " +
                              out.string() + " > " + (dir / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  std::ifstream archive(out / "archive.csv");
  std::string header, row;
  std::getline(archive, header);
  ASSERT_TRUE(std::getline(archive, row));
  const double distance = std::stod(row.substr(row.find(',') + 1));
  EXPECT_GT(distance, 3.0);
  EXPECT_LT(distance, 10.0);
  const auto read = [](const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  };
  EXPECT_NE(read(out / "config.textproto").find("mode: RFT"), std::string::npos);
  const std::string report = read(out / "report.html");
  std::size_t equal = 0;
  for (std::size_t at = 0; (at = report.find("the objectives equal the archive's bit for bit",
                                             at)) != std::string::npos;
       ++at)
    ++equal;
  EXPECT_GE(equal, 1u);
  EXPECT_EQ(report.find("objectives differ from the archive's"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
