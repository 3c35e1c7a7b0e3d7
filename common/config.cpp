#include "common/config.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/message_differencer.h>
#include <sodium.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "common/genome.hpp"
#include "common/presets.hpp"
#include "common/problem_info.hpp"
#include "common/wire_limits.hpp"

namespace longjump {
namespace {

namespace pb = google::protobuf;

class CollectFirstError : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (first_.empty()) {
      first_ = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) +
               ": " + message;
    }
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

[[noreturn]] void fail(const std::string& field, const std::string& value,
                       const std::string& allowed) {
  fail_field(field, value, allowed);
}

std::string format_double(double v) {
  return shortest_number_text(v);
}

template <typename T>
void check_range(const std::string& field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    if constexpr (std::is_floating_point_v<T>) {
      fail(
          field, format_double(static_cast<double>(value)),
          format_double(static_cast<double>(lo)) + " to " + format_double(static_cast<double>(hi)));
    } else {
      fail(field, std::to_string(value), std::to_string(lo) + " to " + std::to_string(hi));
    }
  }
}

bool is_benchmark(v1::Problem p) {
  return p != v1::LONGJUMP && p != v1::PROBLEM_UNSPECIFIED;
}

std::size_t benchmark_objective_count(v1::Problem p) {
  return p == v1::DTLZ2 ? 3 : 2;
}

const std::map<std::string, v1::Problem>& problem_names() {
  static const std::map<std::string, v1::Problem> names = {
      {"longjump", v1::LONGJUMP}, {"zdt1", v1::ZDT1}, {"zdt2", v1::ZDT2},  {"zdt3", v1::ZDT3},
      {"zdt4", v1::ZDT4},         {"zdt6", v1::ZDT6}, {"dtlz2", v1::DTLZ2}};
  return names;
}

std::string joined_problem_names() {
  std::string all;
  for (const auto& [name, _] : problem_names()) all += (all.empty() ? "" : ", ") + name;
  return all;
}

std::string objective_name(v1::Objective o) {
  switch (o) {
    case v1::DISTANCE:
      return "distance";
    case v1::EFFORT:
      return "effort";
    case v1::JOINT_LOAD:
      return "joint_load";
    default:
      return "unspecified";
  }
}

std::string objective_list_text(const RunConfig& c) {
  std::string text;
  for (int i = 0; i < c.objectives_size(); ++i) {
    text += (i ? "," : "") + objective_name(c.objectives(i));
  }
  return text;
}

constexpr std::uint32_t kMaxPopulation = 100000;
constexpr std::uint32_t kMaxGenerations = 1000000;
constexpr std::uint32_t kMaxBitsPerGene = 32;
constexpr std::uint32_t kMaxBenchmarkDelayMs = 3600000;

void fill_service_defaults(v1::ServiceConfig& s) {
  if (!s.has_heartbeat_interval_s()) s.set_heartbeat_interval_s(1.0);
  if (!s.has_heartbeat_liveness()) s.set_heartbeat_liveness(3);
  if (!s.has_task_lease_s()) s.set_task_lease_s(600.0);
  if (!s.has_tasks_per_slot()) s.set_tasks_per_slot(2);
  if (!s.has_quarantine_after()) s.set_quarantine_after(3);
  if (!s.has_checkpoints_kept()) s.set_checkpoints_kept(3);
  if (!s.has_backup_after()) s.set_backup_after(2.0);
  check_range("service.heartbeat_interval_s", s.heartbeat_interval_s(), kMinHeartbeatInterval_s,
              kMaxHeartbeatInterval_s);
  check_range<std::uint32_t>("service.heartbeat_liveness", s.heartbeat_liveness(), 1,
                             kMaxHeartbeatLiveness);
  check_range("service.task_lease_s", s.task_lease_s(), 0.01, 86400.0);
  check_range<std::uint32_t>("service.tasks_per_slot", s.tasks_per_slot(), 1, 64);
  check_range<std::uint32_t>("service.quarantine_after", s.quarantine_after(), 1, 1000000);
  check_range<std::uint32_t>("service.checkpoints_kept", s.checkpoints_kept(), 1, 1000);
  // Below 1 a backup would go out before a typical task is done.
  if (s.backup_after() != 0 && !(s.backup_after() >= 1.0 && s.backup_after() <= 1000.0))
    fail("service.backup_after", format_double(s.backup_after()), "0 (no backups) or 1 to 1000");
}

// Defaults of the parts of a longjump config that have them. The body itself (segments, joints,
// muscles) has none: it comes from a preset, where every number carries its source.
void fill_longjump_defaults(RunConfig& c) {
  auto* body = c.mutable_body();
  if (body->segments_size() == 0 || body->muscles_size() == 0) {
    fail("body", "without segments or muscles",
         "a full musculoskeletal model, as in the paper-case1 preset");
  }
  if (!body->has_gravity_mps2()) body->set_gravity_mps2(9.81);
  if (!body->has_joint_limit_damping_ratio()) body->set_joint_limit_damping_ratio(1.0);
  check_range("body.joint_limit_damping_ratio", body->joint_limit_damping_ratio(), 0.0, 10.0);
  if (body->takeoff_velocity_mps_size() == 0) {
    body->add_takeoff_velocity_mps(8.53);
    body->add_takeoff_velocity_mps(3.52);
  }
  if (!body->has_takeoff_root_angle_deg()) body->set_takeoff_root_angle_deg(0.0);
  auto* mm = body->mutable_muscle_model();
  if (!mm->has_specific_tension_n_per_cm2()) mm->set_specific_tension_n_per_cm2(61.0);
  if (!mm->has_fl_width()) mm->set_fl_width(0.45);
  if (!mm->has_fv_hill_a()) mm->set_fv_hill_a(0.25);
  if (!mm->has_v_max_lopt_per_s()) mm->set_v_max_lopt_per_s(10.0);
  if (!mm->has_eccentric_plateau()) mm->set_eccentric_plateau(1.5);
  if (!mm->has_eccentric_slope_ratio()) mm->set_eccentric_slope_ratio(2.0);
  if (!mm->has_activation_dynamics()) mm->set_activation_dynamics(false);
  if (!mm->has_activation_time_constant_s()) mm->set_activation_time_constant_s(0.01);
  if (!mm->has_deactivation_time_constant_s()) mm->set_deactivation_time_constant_s(0.04);
  auto* sim = c.mutable_simulation();
  if (!sim->has_duration_s()) sim->set_duration_s(2.0);
  if (!sim->has_body_dt_s()) sim->set_body_dt_s(1e-4);
  if (!sim->has_baumgarte_alpha_per_s()) sim->set_baumgarte_alpha_per_s(10.0);
  if (!sim->has_baumgarte_beta_per_s()) sim->set_baumgarte_beta_per_s(10.0);
  if (!sim->has_max_joint_separation_m()) sim->set_max_joint_separation_m(1e-3);
  if (!sim->has_control_spacing_s()) sim->set_control_spacing_s(0.2);
  if (!sim->has_trace_interval_s()) sim->set_trace_interval_s(0.005);
  if (!sim->has_sand_frame_interval_s()) sim->set_sand_frame_interval_s(0.02);
  if (!sim->has_joint_load_filter_s()) sim->set_joint_load_filter_s(0.03);
  check_range("simulation.joint_load_filter_s", sim->joint_load_filter_s(), 0.0, 0.1);
  check_range("simulation.duration_s", sim->duration_s(), 1e-3, 60.0);
  if (!sim->has_control_duration_s()) sim->set_control_duration_s(std::min(1.2, sim->duration_s()));
  check_range("simulation.control_duration_s", sim->control_duration_s(), 1e-3, sim->duration_s());
  check_range("simulation.control_spacing_s", sim->control_spacing_s(), 1e-3,
              sim->control_duration_s());
  if (!sim->has_rest_speed_mps()) sim->set_rest_speed_mps(0.05);
  if (!sim->has_max_joint_overrange_deg()) sim->set_max_joint_overrange_deg(45.0);
  check_range("simulation.max_joint_overrange_deg", sim->max_joint_overrange_deg(), 0.0, 360.0);
  check_range("simulation.rest_speed_mps", sim->rest_speed_mps(), 0.0, 10.0);

  auto* sand = c.mutable_sand();
  if (!sand->has_mode()) sand->set_mode(v1::FLOATING);
  if (sand->mode() == v1::SAND_MODE_UNSPECIFIED)
    fail("sand.mode", "unspecified", "FLOATING, FULL, NONE, RFT");
  if (!sand->has_min_radius_m()) sand->set_min_radius_m(0.008);
  if (!sand->has_max_radius_m()) sand->set_max_radius_m(0.012);
  if (!sand->has_particle_density_kg_m3()) sand->set_particle_density_kg_m3(2100);
  if (!sand->has_out_of_plane_depth_m()) sand->set_out_of_plane_depth_m(0.02);
  if (!sand->has_normal_stiffness_n_per_m()) sand->set_normal_stiffness_n_per_m(1.6e5);
  if (!sand->has_unloading_stiffness_ratio()) sand->set_unloading_stiffness_ratio(6.25);
  if (!sand->has_tangential_stiffness_ratio()) sand->set_tangential_stiffness_ratio(2.0 / 7.0);
  if (!sand->has_restitution()) sand->set_restitution(0.4);
  if (!sand->has_friction()) sand->set_friction(0.5);
  if (!sand->has_rolling_friction()) sand->set_rolling_friction(0.35);
  if (!sand->has_pour_friction()) sand->set_pour_friction(0.5);
  if (!sand->has_steps_per_contact()) sand->set_steps_per_contact(10);
  if (!sand->has_pit_depth_m()) sand->set_pit_depth_m(0.3);
  if (!sand->has_pit_start_m()) sand->set_pit_start_m(2.5);
  if (!sand->has_pit_length_m()) sand->set_pit_length_m(9.0);
  if (!sand->has_window_length_m()) sand->set_window_length_m(3.5);
  if (!sand->has_window_lead_m()) sand->set_window_lead_m(1.2);
  if (!sand->has_window_rear_margin_m()) sand->set_window_rear_margin_m(0.3);
  if (!sand->has_bed_seed()) sand->set_bed_seed(1);
  if (!sand->has_settle_time_limit_s()) sand->set_settle_time_limit_s(4.0);
  if (!sand->has_settle_speed_mps()) sand->set_settle_speed_mps(0.005);
  if (!sand->has_body_stiffness_n_per_m()) sand->set_body_stiffness_n_per_m(1e6);
  if (!sand->has_body_restitution()) sand->set_body_restitution(0.2);
  if (!sand->has_body_friction()) sand->set_body_friction(0.6);
  if (!sand->has_body_width_m()) sand->set_body_width_m(0.3);
  if (!sand->has_coupling_margin_m()) sand->set_coupling_margin_m(0.05);
  if (!sand->has_escape_distance_m()) sand->set_escape_distance_m(30.0);
  if (!sand->has_plane_strain_correction()) sand->set_plane_strain_correction(true);
}

// A config travels in one ConfigReply and its genomes in Tasks: both must fit the wire's limits
// (common/wire_limits.hpp), or no worker could ever be sent them.
void check_wire_sizes(const RunConfig& c) {
  const GenomeLayout layout = problem_info(c).layout;
  if (layout.total_bits() > kMaxGenomeBits) {
    fail("genome",
         std::to_string(layout.total_bits()) + " bits (" + std::to_string(layout.genes) +
             " genes x " + std::to_string(layout.bits_per_gene) + " bits_per_gene)",
         "at most " + std::to_string(kMaxGenomeBits) +
             " bits: fewer muscles or control points (simulation.control_spacing_s), or fewer "
             "bits_per_gene");
  }
  if (c.ByteSizeLong() > kMaxConfigBytes) {
    fail("config", std::to_string(c.ByteSizeLong()) + " bytes serialised",
         "at most " + std::to_string(kMaxConfigBytes) + " bytes, the most one ConfigReply carries");
  }
}

// Parses a mutation rate "1/L" or a decimal in [0, 1]; returns NaN for "1/L".
double parse_mutation_rate(const std::string& text) {
  if (text == "1/L") return std::nan("");
  double value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !(value >= 0.0 && value <= 1.0)) {
    fail("mutation_rate", "\"" + text + "\"", "a number from 0 to 1, or 1/L");
  }
  return value;
}

}  // namespace

void fail_field(const std::string& field, const std::string& value, const std::string& allowed) {
  throw ConfigError(field + " = " + value + " is not allowed (allowed: " + allowed + ")");
}

void require_positive(const std::string& field, double v) {
  if (!(v > 0) || !std::isfinite(v))
    fail_field(field, shortest_number_text(v), "a finite number > 0");
}

void require_non_negative(const std::string& field, double v) {
  if (!(v >= 0) || !std::isfinite(v))
    fail_field(field, shortest_number_text(v), "a finite number >= 0");
}

void require_finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail_field(field, shortest_number_text(v), "a finite number");
}

RunConfig parse_textproto(std::string_view text, std::string_view source) {
  if (text.size() > kMaxConfigTextBytes) {
    throw ConfigError(std::string(source) + ": " + std::to_string(text.size()) +
                      " bytes is not allowed (allowed: a config of at most " +
                      std::to_string(kMaxConfigTextBytes) + " bytes)");
  }
  RunConfig config;
  pb::TextFormat::Parser parser;
  CollectFirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(std::string(text), &config)) {
    throw ConfigError(std::string(source) + ": " + errors.first());
  }
  return config;
}

std::string to_textproto(const RunConfig& config) {
  std::string text;
  pb::TextFormat::Printer printer;
  printer.PrintToString(config, &text);
  return text;
}

namespace {

// MergeFrom overrides set scalars and merges set messages recursively, which is what a layer
// means, but it appends repeated fields: a layer that sets a list (objectives, or the body's
// segments) means to replace it. So first clear, at every depth, the lists the layer sets.
void clear_replaced_lists(pb::Message& base, const pb::Message& layer) {
  const pb::Reflection* reflection = layer.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  reflection->ListFields(layer, &fields);
  for (const pb::FieldDescriptor* field : fields) {
    if (field->is_repeated()) {
      base.GetReflection()->ClearField(&base, field);
    } else if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE &&
               base.GetReflection()->HasField(base, field)) {
      clear_replaced_lists(*base.GetReflection()->MutableMessage(&base, field),
                           reflection->GetMessage(layer, field));
    }
  }
}

}  // namespace

void overlay(RunConfig& base, const RunConfig& layer) {
  clear_replaced_lists(base, layer);
  base.MergeFrom(layer);
}

RunConfig expand_base_preset(RunConfig config, int depth) {
  if (!config.has_base_preset()) return config;
  if (depth > 8)
    fail("base_preset", config.base_preset(), "a chain of at most 8 presets without a cycle");
  RunConfig base = expand_base_preset(load_preset_text_only(config.base_preset()), depth + 1);
  config.clear_base_preset();
  overlay(base, config);
  return base;
}

RunConfig load_preset_text_only(std::string_view name) {
  for (const auto& preset : embedded_presets()) {
    if (preset.name == name) return parse_textproto(preset.text, "preset " + std::string(name));
  }
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  fail("base_preset", "\"" + std::string(name) + "\"", known);
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& preset : embedded_presets()) names.emplace_back(preset.name);
  std::sort(names.begin(), names.end());
  return names;
}

RunConfig load_preset(std::string_view name) {
  for (const auto& preset : embedded_presets()) {
    if (preset.name != name) continue;
    RunConfig config = parse_textproto(preset.text, "preset " + std::string(name));
    return expand_base_preset(std::move(config), 0);
  }
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  fail("preset", "\"" + std::string(name) + "\"", known);
}

std::string default_preset_for(const RunConfig& file_and_flags) {
  if (file_and_flags.has_problem() && is_benchmark(file_and_flags.problem())) {
    return problem_name(file_and_flags.problem());
  }
  return "paper-case1";
}

namespace {

// proto3 enums are open: the text parser and the wire take any number (`sand { mode: 7 }`), which
// the code would read as some other case. Every enum in the config, at any depth, must be one of
// its declared values.
void check_known_enums(const pb::Message& message, const std::string& path) {
  const pb::Reflection* reflection = message.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const pb::FieldDescriptor* field : fields) {
    const std::string name = path.empty() ? field->name() : path + "." + field->name();
    const int count = field->is_repeated() ? reflection->FieldSize(message, field) : 1;
    for (int i = 0; i < count; ++i) {
      const std::string at = field->is_repeated() ? name + "[" + std::to_string(i) + "]" : name;
      if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
        check_known_enums(field->is_repeated() ? reflection->GetRepeatedMessage(message, field, i)
                                               : reflection->GetMessage(message, field),
                          at);
      } else if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_ENUM) {
        const int value = field->is_repeated() ? reflection->GetRepeatedEnumValue(message, field, i)
                                               : reflection->GetEnumValue(message, field);
        const pb::EnumDescriptor* type = field->enum_type();
        if (type->FindValueByNumber(value) == nullptr) {
          std::string names;
          for (int k = 0; k < type->value_count(); ++k) {
            if (type->value(k)->number() == 0) continue;  // *_UNSPECIFIED
            names += (names.empty() ? "" : ", ") + type->value(k)->name();
          }
          fail_field(at, std::to_string(value), "one of " + names);
        }
      }
    }
  }
}

}  // namespace

RunConfig make_effective(const RunConfig& layered) {
  RunConfig c = layered;
  check_known_enums(c, "");
  if (!c.has_problem() || c.problem() == v1::PROBLEM_UNSPECIFIED) {
    fail("problem", "unset", joined_problem_names());
  }
  const bool benchmark = is_benchmark(c.problem());
  const std::string problem = problem_name(c.problem());

  if (benchmark) {
    if (c.objectives_size() > 0) {
      fail("objectives", objective_list_text(c),
           "none for problem " + problem +
               ", whose objectives are fixed; objectives apply to "
               "problem longjump");
    }
    if (c.has_sand()) fail("sand", "set", "no sand section for problem " + problem);
    if (c.has_body() || c.has_simulation()) {
      fail(c.has_body() ? "body" : "simulation", "set", "none for problem " + problem);
    }
  } else {
    if (c.objectives_size() == 0) {
      c.add_objectives(v1::DISTANCE);
      c.add_objectives(v1::EFFORT);
    }
    const bool two = c.objectives_size() == 2 && c.objectives(0) == v1::DISTANCE &&
                     c.objectives(1) == v1::EFFORT;
    const bool three = c.objectives_size() == 3 && c.objectives(0) == v1::DISTANCE &&
                       c.objectives(1) == v1::EFFORT && c.objectives(2) == v1::JOINT_LOAD;
    if (!two && !three) {
      fail("objectives", objective_list_text(c), "distance,effort or distance,effort,joint_load");
    }
    if (c.has_benchmark_delay_ms() && c.benchmark_delay_ms() != 0) {
      fail("benchmark_delay_ms", std::to_string(c.benchmark_delay_ms()),
           "0 for problem longjump (the delay stands in for a simulation)");
    }
    fill_longjump_defaults(c);
  }

  if (!c.has_population()) c.set_population(30);
  check_range<std::uint32_t>("population", c.population(), 1, kMaxPopulation);
  if (!c.has_archive_size()) c.set_archive_size(c.population());
  check_range<std::uint32_t>("archive_size", c.archive_size(), 1, kMaxPopulation);
  if (!c.has_generations()) c.set_generations(200);
  check_range<std::uint32_t>("generations", c.generations(), 1, kMaxGenerations);
  if (!c.has_seed()) c.set_seed(1);
  if (!c.has_crossover_rate()) c.set_crossover_rate(1.0);
  check_range("crossover_rate", c.crossover_rate(), 0.0, 1.0);
  if (!c.has_mutation_rate()) c.set_mutation_rate("0.02");
  parse_mutation_rate(c.mutation_rate());
  if (!c.has_bits_per_gene()) c.set_bits_per_gene(10);
  check_range<std::uint32_t>("bits_per_gene", c.bits_per_gene(), 1, kMaxBitsPerGene);
  if (!c.has_benchmark_delay_ms()) c.set_benchmark_delay_ms(0);
  check_range<std::uint32_t>("benchmark_delay_ms", c.benchmark_delay_ms(), 0, kMaxBenchmarkDelayMs);
  // Left unset when not given, and cleared when given at the value unset stands for, so that the
  // hash of every config written before the fields existed stays what it was (old checkpoints
  // resume) and an explicit default hashes as the implicit one.
  if (c.has_max_evaluation_wall_time_s()) {
    check_range("max_evaluation_wall_time_s", c.max_evaluation_wall_time_s(), 0.0, 86400.0);
    if (c.max_evaluation_wall_time_s() == 0) c.clear_max_evaluation_wall_time_s();
  }
  if (c.has_max_cached_evaluations()) {
    check_range<std::uint64_t>("max_cached_evaluations", c.max_cached_evaluations(), 0, 100000000);
    if (c.max_cached_evaluations() == kDefaultMaxCachedEvaluations)
      c.clear_max_cached_evaluations();
  }
  if (!c.has_density_k()) c.set_density_k(0);
  check_range<std::uint32_t>("density_k", c.density_k(), 0, c.population() + c.archive_size() - 1);

  const std::size_t n_objectives = benchmark ? benchmark_objective_count(c.problem())
                                             : static_cast<std::size_t>(c.objectives_size());
  if (c.hypervolume_reference_size() == 0 && benchmark) {
    for (std::size_t i = 0; i < n_objectives; ++i) c.add_hypervolume_reference(1.1);
  }
  if (c.hypervolume_reference_size() != 0 &&
      static_cast<std::size_t>(c.hypervolume_reference_size()) != n_objectives) {
    fail("hypervolume_reference", std::to_string(c.hypervolume_reference_size()) + " values",
         std::to_string(n_objectives) + " values, one per objective of problem " + problem);
  }
  for (int i = 0; i < c.hypervolume_reference_size(); ++i) {
    if (!std::isfinite(c.hypervolume_reference(i))) {
      fail("hypervolume_reference[" + std::to_string(i) + "]",
           format_double(c.hypervolume_reference(i)), "a finite number");
    }
  }
  fill_service_defaults(*c.mutable_service());
  check_wire_sizes(c);
  return c;
}

namespace {

// benchmark_delay_ms only paces a benchmark problem, unless a wall-clock limit is set: then a
// delay at or past the limit fails every evaluation, so it changes results.
void clear_pacing(RunConfig& c) {
  c.clear_service();
  if (!(c.max_evaluation_wall_time_s() > 0)) c.clear_benchmark_delay_ms();
}

}  // namespace

std::string config_hash(const RunConfig& effective) {
  RunConfig canonical = effective;
  clear_pacing(canonical);
  std::string bytes;
  {
    pb::io::StringOutputStream stream(&bytes);
    pb::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    canonical.SerializeToCodedStream(&coded);
  }
  unsigned char digest[32];
  crypto_generichash(digest, sizeof digest, reinterpret_cast<const unsigned char*>(bytes.data()),
                     bytes.size(), nullptr, 0);
  return to_hex(std::string_view(reinterpret_cast<const char*>(digest), sizeof digest));
}

std::string result_differences(const RunConfig& stored, const RunConfig& requested) {
  // The fields that may change on resume are cleared rather than ignored, so the report lists
  // only real differences.
  const auto comparable = [](RunConfig c) {
    clear_pacing(c);
    c.clear_generations();
    return c;
  };
  pb::util::MessageDifferencer differ;
  std::string report;
  differ.ReportDifferencesToString(&report);
  differ.Compare(comparable(stored), comparable(requested));
  return report;
}

std::uint64_t max_cached_evaluations(const RunConfig& effective) {
  return effective.has_max_cached_evaluations() ? effective.max_cached_evaluations()
                                                : kDefaultMaxCachedEvaluations;
}

double mutation_rate_value(const RunConfig& effective, std::size_t genome_bits) {
  const double rate = parse_mutation_rate(effective.mutation_rate());
  return std::isnan(rate) ? 1.0 / static_cast<double>(genome_bits) : rate;
}

std::string problem_name(v1::Problem problem) {
  for (const auto& [name, p] : problem_names()) {
    if (p == problem) return name;
  }
  return "unspecified";
}

v1::Problem parse_problem_name(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  const auto it = problem_names().find(lower);
  if (it == problem_names().end())
    fail("problem", "\"" + std::string(name) + "\"", joined_problem_names());
  return it->second;
}

std::vector<v1::Objective> parse_objective_list(std::string_view list) {
  std::vector<v1::Objective> objectives;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = list.substr(start, comma - start);
    if (item == "distance")
      objectives.push_back(v1::DISTANCE);
    else if (item == "effort")
      objectives.push_back(v1::EFFORT);
    else if (item == "joint_load")
      objectives.push_back(v1::JOINT_LOAD);
    else
      fail("objectives", "\"" + std::string(list) + "\" (item \"" + std::string(item) + "\")",
           "a comma-separated list of distance, effort, joint_load");
    start = comma + 1;
  }
  return objectives;
}

v1::SandMode parse_sand_mode(std::string_view mode) {
  if (mode == "floating") return v1::FLOATING;
  if (mode == "full") return v1::FULL;
  if (mode == "none") return v1::NONE;
  if (mode == "rft") return v1::RFT;
  fail("sand.mode", "\"" + std::string(mode) + "\"", "floating, full, none, rft");
}

}  // namespace longjump
