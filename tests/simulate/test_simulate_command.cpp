// `longjump-worker simulate` as a user runs it: a real process writing real files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

class Simulate : public testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "ljsimulate-XXXXXX").string();
    dir_ = mkdtemp(pattern.data());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the worker binary with `args`; returns the exit code, stderr in `err_`.
  int run(const std::string& args) {
    const std::string command = std::string(LONGJUMP_BIN_DIR) + "/longjump-worker simulate " +
                                args + " > " + (dir_ / "stdout").string() + " 2> " +
                                (dir_ / "stderr").string();
    const int status = std::system(command.c_str());
    err_ = read(dir_ / "stderr");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
  std::string err_;
};

TEST_F(Simulate, ZeroActivationWritesOpenSimStorageAndObjectives) {
  const fs::path out = dir_ / "zero";
  ASSERT_EQ(run("--sand none --zero --out " + out.string()), 0) << err_;
  for (const char* name : {"motion.sto", "activations.sto", "joint_forces.sto"}) {
    const std::string sto = read(out / name);
    std::istringstream lines(sto);
    std::string line;
    std::getline(lines, line);
    EXPECT_FALSE(line.empty()) << name;
    std::getline(lines, line);
    EXPECT_EQ(line, "version=1") << name;
    std::getline(lines, line);
    const int rows = std::stoi(line.substr(line.find('=') + 1));
    std::getline(lines, line);
    const int columns = std::stoi(line.substr(line.find('=') + 1));
    std::getline(lines, line);
    EXPECT_EQ(line.rfind("inDegrees=", 0), 0u) << name;
    std::getline(lines, line);
    EXPECT_EQ(line, "endheader") << name;
    std::getline(lines, line);
    EXPECT_EQ(line.rfind("time\t", 0), 0u) << name;
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t') + 1, columns) << name;
    // A tool picks a column by its label: no two may share one.
    std::set<std::string> labels;
    std::istringstream fields(line);
    for (std::string label; std::getline(fields, label, '\t');) {
      EXPECT_TRUE(labels.insert(label).second) << name << ": two columns " << label;
    }
    int data_rows = 0;
    while (std::getline(lines, line)) {
      ++data_rows;
      EXPECT_EQ(std::count(line.begin(), line.end(), '\t') + 1, columns) << name;
    }
    EXPECT_EQ(data_rows, rows) << name;
    EXPECT_GT(rows, 200) << name;  // every 5 ms over 2 s
  }
  const auto j = nlohmann::json::parse(read(out / "objectives.json"));
  EXPECT_EQ(j["status"], "OK");
  EXPECT_GT(j["first_contact"]["time_s"].get<double>(), 0.70);
  EXPECT_LT(j["first_contact"]["time_s"].get<double>(), 0.85);
  EXPECT_EQ(j["objectives"]["effort"].get<double>(), 0.0);
  EXPECT_GT(j["objectives"]["distance_m"].get<double>(), 5.0);
  EXPECT_EQ(j["counters"]["steps"].get<int>(), 20000);  // 2 s at 0.1 ms (no sand: no rest)
}

TEST_F(Simulate, GenomeFileGivesTheSameAsItsConstant) {
  // 19 muscles x 7 points x 10 bits, all ones: every control value 1023/1023 = 1.
  // 1330 bits: 332 hex digits of ones, then binary 11 and six zero padding bits.
  std::ofstream(dir_ / "ones.hex") << std::string(1330 / 4, 'f') << "c0\n";
  ASSERT_EQ(run("--sand none --genome " + (dir_ / "ones.hex").string() + " --out " +
                (dir_ / "g").string()),
            0)
      << err_;
  ASSERT_EQ(run("--sand none --constant 1 --out " + (dir_ / "c").string()), 0) << err_;
  const auto g = nlohmann::json::parse(read(dir_ / "g" / "objectives.json"));
  const auto c = nlohmann::json::parse(read(dir_ / "c" / "objectives.json"));
  EXPECT_EQ(g["objectives"], c["objectives"]);
  EXPECT_NEAR(g["objectives"]["effort"].get<double>(), 19.0, 1e-9);
}

TEST_F(Simulate, TheLandingInTheSandIsTheSameInAnotherProcess) {
  // Two worker processes, the whole coupled evaluation each: bit-identical objectives.
  ASSERT_EQ(run("--preset paper-case2 --zero --out " + (dir_ / "a").string()), 0) << err_;
  ASSERT_EQ(run("--preset paper-case2 --zero --out " + (dir_ / "b").string()), 0) << err_;
  const auto a = nlohmann::json::parse(read(dir_ / "a" / "objectives.json"));
  const auto b = nlohmann::json::parse(read(dir_ / "b" / "objectives.json"));
  EXPECT_EQ(a["status"], "OK");
  EXPECT_EQ(a["objectives"], b["objectives"]);
  EXPECT_EQ(a["counters"]["contacts"], b["counters"]["contacts"]);
  EXPECT_GT(a["counters"]["particle_steps"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir_ / "a" / "sand" / "frame_00000.csv"));
  // The landing mark is the nearest break: no later than the first contact.
  EXPECT_LE(a["landing_mark_x_m"].get<double>(), a["first_contact"]["x_m"].get<double>());
}

TEST_F(Simulate, DivergenceIsReportedAsFailedNotACrash) {
  std::ofstream(dir_ / "drift.textproto")
      << "simulation { body_dt_s: 0.01 max_joint_separation_m: 1e-12 }\n";
  EXPECT_EQ(run("--sand none --constant 1 --config " + (dir_ / "drift.textproto").string() +
                " --out " + (dir_ / "f").string()),
            1);
  const auto j = nlohmann::json::parse(read(dir_ / "f" / "objectives.json"));
  EXPECT_EQ(j["status"], "FAILED");
  const std::string error = j["error"].get<std::string>();
  EXPECT_NE(error.find("max_joint_separation_m"), std::string::npos);
  // The reason on stderr too, where a user running simulate by hand looks first.
  EXPECT_NE(err_.find("evaluation FAILED: " + error), std::string::npos) << err_;
}

TEST_F(Simulate, BadInputIsRefusedBeforeAnythingIsWritten) {
  const fs::path out = dir_ / "bad";
  EXPECT_EQ(run("--sand none --zero --constant 0.5 --out " + out.string()), 2);
  EXPECT_NE(err_.find("exactly one of"), std::string::npos) << err_;
  EXPECT_EQ(run("--sand none --constant 1.5 --out " + out.string()), 2);
  EXPECT_NE(err_.find("--constant"), std::string::npos) << err_;
  EXPECT_EQ(run("--sand wet --zero --out " + out.string()), 2);
  EXPECT_NE(err_.find("sand.mode"), std::string::npos) << err_;
  std::ofstream(dir_ / "short.hex") << "abcd\n";
  EXPECT_EQ(run("--sand none --genome " + (dir_ / "short.hex").string() + " --out " + out.string()),
            2);
  EXPECT_NE(err_.find("genome"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
