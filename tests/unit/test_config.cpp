#include <gtest/gtest.h>

#include <string>

#include "common/config.hpp"
#include "common/problem_info.hpp"
#include "common/wire_limits.hpp"

namespace longjump {
namespace {

RunConfig effective_preset(const std::string& name) {
  return make_effective(load_preset(name));
}

// The message of the ConfigError thrown by make_effective for `text` layered on a preset.
std::string error_for(const std::string& text, const std::string& preset = "zdt1") {
  RunConfig c = load_preset(preset);
  overlay(c, parse_textproto(text, "test"));
  try {
    make_effective(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, EveryPresetIsValid) {
  const auto names = preset_names();
  for (const char* expected :
       {"paper-case1", "paper-case2", "quick", "zdt1", "zdt2", "zdt3", "zdt4", "zdt6", "dtlz2"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& name : names) EXPECT_NO_THROW(effective_preset(name)) << name;
}

// common/wire_limits.hpp: whatever a config allows must fit one ConfigReply and one Task.
TEST(Config, EveryPresetFitsTheWireWithRoomToSpare) {
  for (const auto& name : preset_names()) {
    const RunConfig c = effective_preset(name);
    EXPECT_LE(c.ByteSizeLong() * 8, kMaxConfigBytes) << name;
    EXPECT_LE(problem_info(c).layout.total_bits() * 8, kMaxGenomeBits) << name;
  }
}

TEST(Config, AGenomeLongerThanATaskCarriesIsRefused) {
  // 19 muscles x 1201 control points (1 ms apart over 1.2 s): 228190 bits at 10 bits a gene fit,
  // 730208 at 32 do not.
  EXPECT_EQ(error_for("simulation { control_spacing_s: 0.001 }", "paper-case1"), "");
  const std::string error =
      error_for("simulation { control_spacing_s: 0.001 } bits_per_gene: 32", "paper-case1");
  EXPECT_NE(error.find("genome = 730208 bits (22819 genes x 32 bits_per_gene) is not allowed"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find(std::to_string(kMaxGenomeBits)), std::string::npos) << error;
}

TEST(Config, AConfigLargerThanAConfigReplyCarriesIsRefused) {
  const std::string error = error_for(
      "body { segments { source: \"" + std::string(kMaxConfigBytes, 'x') + "\" } }", "paper-case1");
  EXPECT_NE(error.find("bytes serialised is not allowed (allowed: at most 65536 bytes"),
            std::string::npos)
      << error.substr(0, 300);
}

TEST(Config, TextLongerThanTheLimitIsRefusedBeforeItIsParsed) {
  try {
    parse_textproto(std::string(kMaxConfigTextBytes + 1, ' '), "big.textproto");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("big.textproto: 1048577 bytes is not allowed"),
              std::string::npos)
        << e.what();
  }
}

TEST(Config, PaperPresetsHoldThePaperSettings) {
  const RunConfig c = effective_preset("paper-case1");
  EXPECT_EQ(c.problem(), v1::LONGJUMP);
  EXPECT_EQ(c.population(), 30u);
  EXPECT_EQ(c.archive_size(), 30u);
  EXPECT_EQ(c.generations(), 200u);
  EXPECT_EQ(c.bits_per_gene(), 10u);
  EXPECT_DOUBLE_EQ(mutation_rate_value(c, 1330), 0.02);
  EXPECT_EQ(problem_info(c).layout.total_bits(), 1330u);  // 19 muscles x 7 points x 10 bits
  EXPECT_EQ(effective_preset("paper-case2").objectives_size(), 3);
}

TEST(Config, LaterLayersOverrideAndReplaceLists) {
  RunConfig c = load_preset("zdt1");
  overlay(c, parse_textproto("population: 12 hypervolume_reference: [2, 3]", "file"));
  overlay(c, parse_textproto("seed: 99", "flags"));
  const RunConfig e = make_effective(c);
  EXPECT_EQ(e.population(), 12u);
  EXPECT_EQ(e.archive_size(), 12u);  // defaults to the population
  EXPECT_EQ(e.generations(), 200u);  // from the preset
  EXPECT_EQ(e.seed(), 99u);
  ASSERT_EQ(e.hypervolume_reference_size(), 2);
  EXPECT_EQ(e.hypervolume_reference(0), 2.0);
}

TEST(Config, NestedListsAreReplacedNotAppended) {
  RunConfig c = load_preset("paper-case1");
  const int segments = c.body().segments_size();
  overlay(c, load_preset("paper-case1"));  // an effective config file laid over its preset
  EXPECT_EQ(c.body().segments_size(), segments);
  overlay(c, parse_textproto("body { gravity_mps2: 1.62 }", "moon"));
  EXPECT_EQ(c.body().segments_size(), segments);  // untouched lists stay
  EXPECT_EQ(c.body().gravity_mps2(), 1.62);
  overlay(c, parse_textproto("body { takeoff_velocity_mps: [9, 3] }", "faster"));
  EXPECT_EQ(c.body().takeoff_velocity_mps_size(), 2);
  EXPECT_EQ(c.body().takeoff_velocity_mps(0), 9.0);
}

TEST(Config, MutationRateOneOverL) {
  const RunConfig c = effective_preset("zdt1");
  EXPECT_DOUBLE_EQ(mutation_rate_value(c, 300), 1.0 / 300.0);
}

TEST(Config, BadValuesNameFieldValueAndRange) {
  const std::string population = error_for("population: 0");
  EXPECT_NE(population.find("population = 0"), std::string::npos) << population;
  EXPECT_NE(population.find("1 to 100000"), std::string::npos) << population;

  const std::string mutation = error_for("mutation_rate: \"1.5\"");
  EXPECT_NE(mutation.find("mutation_rate = \"1.5\""), std::string::npos) << mutation;
  EXPECT_NE(mutation.find("1/L"), std::string::npos) << mutation;
  EXPECT_NE(error_for("mutation_rate: \"0.1x\"").find("mutation_rate"), std::string::npos);
  EXPECT_NE(error_for("crossover_rate: -0.1").find("crossover_rate = -0.1"), std::string::npos);
  EXPECT_NE(error_for("bits_per_gene: 33").find("bits_per_gene = 33"), std::string::npos);
  EXPECT_NE(error_for("generations: 0").find("generations = 0"), std::string::npos);
  EXPECT_NE(error_for("archive_size: 0").find("archive_size = 0"), std::string::npos);
  EXPECT_NE(error_for("density_k: 60").find("density_k = 60"), std::string::npos);
  EXPECT_NE(error_for("hypervolume_reference: [1]").find("hypervolume_reference"),
            std::string::npos);
  EXPECT_NE(error_for("objectives: [DISTANCE]").find("objectives"), std::string::npos);
  EXPECT_NE(error_for("sand { mode: FULL }").find("sand"), std::string::npos);
  EXPECT_NE(error_for("service { heartbeat_interval_s: 0 }").find("service.heartbeat_interval_s"),
            std::string::npos);
}

// proto3's enums are open: the parser takes `mode: 7`, which the code would read as another case
// (a window that never follows the body) and `problem: 99` as a benchmark with no variables.
// Every enum, at any depth, is refused unless it is a declared value, naming its field.
TEST(Config, AnEnumNumberThatNamesNoValueIsRefusedNamingTheFieldAndTheValues) {
  const std::string mode = error_for("sand { mode: 7 }", "paper-case1");
  EXPECT_NE(mode.find("sand.mode = 7 is not allowed (allowed: one of FLOATING, FULL, NONE, RFT)"),
            std::string::npos)
      << mode;
  const std::string problem = error_for("problem: 99");
  EXPECT_NE(problem.find("problem = 99"), std::string::npos) << problem;
  EXPECT_NE(problem.find("LONGJUMP, ZDT1"), std::string::npos) << problem;
  const std::string objective = error_for("objectives: [DISTANCE, 9]", "paper-case1");
  EXPECT_NE(objective.find("objectives[1] = 9"), std::string::npos) << objective;
  EXPECT_EQ(error_for("sand { mode: 4 }", "paper-case1"), "") << "4 is RFT, a declared value";
}

TEST(Config, LongjumpObjectivesMustBeThePapersCases) {
  RunConfig c = load_preset("paper-case1");
  overlay(c, parse_textproto("objectives: [EFFORT, DISTANCE]", "file"));
  EXPECT_THROW(make_effective(c), ConfigError);
  EXPECT_THROW(parse_objective_list("distance,speed"), ConfigError);
  EXPECT_EQ(parse_objective_list("distance,effort,joint_load").size(), 3u);
}

TEST(Config, SyntaxErrorsAndUnknownFieldsNameTheLine) {
  try {
    parse_textproto("population: 3\nno_such_field: 4\n", "my.textproto");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("my.textproto"), std::string::npos) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_field"), std::string::npos) << what;
  }
}

TEST(Config, UnknownNamesListTheAllowedOnes) {
  try {
    parse_problem_name("nope");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("zdt1"), std::string::npos);
  }
  EXPECT_EQ(parse_problem_name("ZDT3"), v1::ZDT3);
  EXPECT_THROW(load_preset("nope"), ConfigError);
  EXPECT_THROW(parse_sand_mode("wet"), ConfigError);
}

TEST(Config, DefaultPresetFollowsTheProblem) {
  EXPECT_EQ(default_preset_for(parse_textproto("problem: DTLZ2", "f")), "dtlz2");
  EXPECT_EQ(default_preset_for(RunConfig{}), "paper-case1");
}

TEST(Config, HashIgnoresServiceSettingsButNotResults) {
  const RunConfig a = effective_preset("zdt1");
  RunConfig b = a;
  b.mutable_service()->set_task_lease_s(5);
  b.set_benchmark_delay_ms(20);
  EXPECT_EQ(config_hash(a), config_hash(b));
  RunConfig c = a;
  c.set_seed(a.seed() + 1);
  EXPECT_NE(config_hash(a), config_hash(c));
  EXPECT_EQ(config_hash(a).size(), 64u);
}

// master/scheduler.hpp "Stragglers": 0 turns backups off; a factor below 1 would back up a task
// before a typical one is done.
TEST(Config, BackupAfterIsZeroOrOneTo1000AndNotHashed) {
  for (const std::string bad : {"-1", "0.5", "1000.5", "nan", "inf"}) {
    const std::string why = error_for("service { backup_after: " + bad + " }");
    EXPECT_NE(why.find("service.backup_after = "), std::string::npos) << bad << ": " << why;
    EXPECT_NE(why.find("0 (no backups) or 1 to 1000"), std::string::npos) << why;
  }
  for (const std::string good : {"0", "1", "2.5", "1000"})
    EXPECT_EQ(error_for("service { backup_after: " + good + " }"), "") << good;
  const RunConfig a = effective_preset("zdt1");
  EXPECT_EQ(a.service().backup_after(), 2.0);
  RunConfig b = a;
  b.mutable_service()->set_backup_after(0);
  EXPECT_EQ(config_hash(a), config_hash(b));  // how tasks are served, not what they compute
}

// The delay paces a benchmark run; with a wall-clock limit it decides which evaluations fail, so
// then it is part of what the hash and a resume compare. An explicit default is the implicit one.
TEST(Config, BenchmarkDelayIsHashedOnlyUnderAWallClockLimitAndDefaultsHashAsUnset) {
  const RunConfig a = effective_preset("zdt1");
  RunConfig slower = a;
  slower.set_benchmark_delay_ms(100);
  EXPECT_EQ(config_hash(a), config_hash(slower));
  EXPECT_EQ(result_differences(a, slower), "");
  RunConfig limited = a;
  limited.set_max_evaluation_wall_time_s(0.05);
  RunConfig limited_slower = limited;
  limited_slower.set_benchmark_delay_ms(100);
  EXPECT_NE(config_hash(limited), config_hash(limited_slower));
  EXPECT_NE(result_differences(limited, limited_slower).find("benchmark_delay_ms"),
            std::string::npos);

  RunConfig layered = load_preset("zdt1");
  layered.set_max_evaluation_wall_time_s(0);
  layered.set_max_cached_evaluations(kDefaultMaxCachedEvaluations);
  const RunConfig explicit_defaults = make_effective(layered);
  EXPECT_FALSE(explicit_defaults.has_max_evaluation_wall_time_s());
  EXPECT_FALSE(explicit_defaults.has_max_cached_evaluations());
  EXPECT_EQ(config_hash(explicit_defaults), config_hash(a));
}

TEST(Config, MaxCachedEvaluationsIsCheckedLeftUnsetByDefaultAndHashed) {
  const std::string why = error_for("max_cached_evaluations: 100000001");
  EXPECT_NE(why.find("max_cached_evaluations = 100000001"), std::string::npos) << why;
  EXPECT_NE(why.find("0 to 100000000"), std::string::npos) << why;
  EXPECT_EQ(error_for("max_cached_evaluations: 0"), "");
  const RunConfig a = effective_preset("zdt1");
  EXPECT_FALSE(a.has_max_cached_evaluations());
  EXPECT_EQ(max_cached_evaluations(a), kDefaultMaxCachedEvaluations);
  RunConfig b = a;
  b.set_max_cached_evaluations(25);
  EXPECT_EQ(max_cached_evaluations(b), 25u);
  EXPECT_NE(config_hash(a), config_hash(b));  // history.csv's counts depend on it
}

TEST(Config, MaxEvaluationWallTimeIsCheckedLeftUnsetByDefaultAndHashed) {
  for (const std::string bad : {"-1", "86401", "nan", "inf"}) {
    const std::string why = error_for("max_evaluation_wall_time_s: " + bad);
    EXPECT_NE(why.find("max_evaluation_wall_time_s = "), std::string::npos) << bad << ": " << why;
    EXPECT_NE(why.find("0 to 86400"), std::string::npos) << why;
  }
  EXPECT_EQ(error_for("max_evaluation_wall_time_s: 0"), "");
  EXPECT_EQ(error_for("max_evaluation_wall_time_s: 2.5", "paper-case1"), "");
  // Unset stays unset, so that the hash of a config written before the field is unchanged.
  const RunConfig a = effective_preset("zdt1");
  EXPECT_FALSE(a.has_max_evaluation_wall_time_s());
  RunConfig b = a;
  b.set_max_evaluation_wall_time_s(30);
  // It can change which evaluations fail: another hash, and a resume with another value is
  // refused naming it.
  EXPECT_NE(config_hash(a), config_hash(b));
  EXPECT_NE(result_differences(a, b).find("max_evaluation_wall_time_s"), std::string::npos);
}

TEST(Config, ResultDifferencesNameTheFields) {
  const RunConfig a = effective_preset("zdt1");
  RunConfig b = a;
  b.set_generations(500);
  b.mutable_service()->set_heartbeat_liveness(7);
  EXPECT_EQ(result_differences(a, b), "");
  b.set_seed(77);
  b.set_population(40);
  const std::string diff = result_differences(a, b);
  EXPECT_NE(diff.find("seed"), std::string::npos) << diff;
  EXPECT_NE(diff.find("population"), std::string::npos) << diff;
}

TEST(Config, TextRoundTripIsExact) {
  const RunConfig a = effective_preset("dtlz2");
  const RunConfig b = parse_textproto(to_textproto(a), "round trip");
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  EXPECT_EQ(config_hash(a), config_hash(make_effective(b)));
}

// The landing may run on past the controls (issue 8): the genome keeps the paper's 7 knots per
// muscle over 1.2 s whatever duration_s is, and a control span longer than the simulation, or
// a negative rest speed, is refused naming the field.
TEST(Config, ControlSpanIsApartFromTheSimulatedDuration) {
  RunConfig c = load_preset("paper-case1");
  c.mutable_simulation()->set_duration_s(3.0);
  EXPECT_EQ(problem_info(make_effective(c)).layout.genes, 19u * 7u);
  EXPECT_NE(error_for("simulation { duration_s: 1.0 control_duration_s: 1.2 }", "paper-case1")
                .find("simulation.control_duration_s = 1.2"),
            std::string::npos);
  EXPECT_NE(error_for("simulation { rest_speed_mps: -1 }", "paper-case1")
                .find("simulation.rest_speed_mps"),
            std::string::npos);
}

TEST(ProblemInfo, ColumnsAndSenses) {
  const ProblemInfo lj = problem_info(effective_preset("paper-case2"));
  EXPECT_EQ(lj.objective_columns,
            (std::vector<std::string>{"distance_m", "effort", "joint_load_N"}));
  EXPECT_EQ(to_minimised(lj, {6.5, 0.2, 3000}), (std::vector<double>{-6.5, 0.2, 3000}));
  const ProblemInfo dtlz = problem_info(effective_preset("dtlz2"));
  EXPECT_EQ(dtlz.objective_columns.size(), 3u);
  EXPECT_EQ(dtlz.layout.genes, 12u);
}

}  // namespace
}  // namespace longjump
