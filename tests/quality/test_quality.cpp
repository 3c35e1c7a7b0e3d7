// Quality of the whole service on the benchmark problems (the acceptance figures): the
// paper's SPEA2 settings with mutation 1/L (population 30, 200 generations), median final
// hypervolume over seeds 1-5, reference point 1.1 per objective. Each run is a real
// longjump-master with local worker processes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

double final_hypervolume(const fs::path& history) {
  std::ifstream in(history);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  std::stringstream row(last);
  std::string cell;
  for (int column = 0; column < 5; ++column) std::getline(row, cell, ',');  // 5th: hypervolume
  return std::stod(cell);
}

double median_hypervolume(const std::string& preset) {
  std::string pattern = (fs::temp_directory_path() / ("ljquality-" + preset + "-XXXXXX")).string();
  const fs::path dir = mkdtemp(pattern.data());
  std::vector<double> values;
  for (int seed = 1; seed <= 5; ++seed) {
    const fs::path out = dir / ("seed" + std::to_string(seed));
    const std::string command = std::string(LONGJUMP_BIN_DIR) + "/longjump-master --preset " +
                                preset + " --seed " + std::to_string(seed) + " --out " +
                                out.string() + " --local-workers 2 --log-level warn > " +
                                (dir / "log").string() + " 2>&1";
    const int status = std::system(command.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
    values.push_back(final_hypervolume(out / "history.csv"));
  }
  fs::remove_all(dir);
  std::sort(values.begin(), values.end());
  std::string all;
  for (const double v : values) all += std::to_string(v) + " ";
  testing::Test::RecordProperty("hypervolumes", all);
  std::printf("%s hypervolumes (sorted): %s\n", preset.c_str(), all.c_str());
  return values[2];
}

TEST(Quality, Zdt1) {
  EXPECT_GE(median_hypervolume("zdt1"), 0.78);
}
TEST(Quality, Zdt2) {
  EXPECT_GE(median_hypervolume("zdt2"), 0.40);
}
TEST(Quality, Zdt3) {
  EXPECT_GE(median_hypervolume("zdt3"), 1.18);
}
TEST(Quality, Zdt6) {
  EXPECT_GE(median_hypervolume("zdt6"), 0.48);
}
TEST(Quality, Dtlz2) {
  EXPECT_GE(median_hypervolume("dtlz2"), 0.66);
}

}  // namespace
