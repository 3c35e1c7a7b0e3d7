// Loading, layering, validating and hashing RunConfig (docs/design.md §3).
//
// A run's config is built in layers: a preset, then a config file, then command-line flags; each
// later layer overrides the fields it sets (a repeated field it sets replaces the earlier list).
// `make_effective` then checks every field and fills every default, so the effective config is
// complete, explicit and the only thing written, hashed and checkpointed.
//
// Errors are ConfigError with one message naming the field, the value and what is allowed. The
// range texts are built from the same constants the checks use.
//
// Must never: read files or the environment (callers pass text in), log, or exit.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/number_text.hpp"
#include "longjump/v1/config.pb.h"

namespace longjump {

using v1::RunConfig;

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws the ConfigError every bad field gets: "FIELD = VALUE is not allowed (allowed: ...)".
[[noreturn]] void fail_field(const std::string& field, const std::string& value,
                             const std::string& allowed);
/// Checks shared by the model builders; each throws via fail_field naming the field.
void require_positive(const std::string& field, double value);      // finite and > 0
void require_non_negative(const std::string& field, double value);  // finite and >= 0
void require_finite(const std::string& field, double value);

/// Parses protobuf text format. `source` names the text in errors (a file name, "preset quick").
/// Throws ConfigError with line and column for syntax errors and unknown fields.
RunConfig parse_textproto(std::string_view text, std::string_view source);

/// The effective config as text format, fields in declaration order.
std::string to_textproto(const RunConfig& config);

/// Overrides in `base` the fields that `layer` sets, at every depth. A repeated field present in
/// `layer` replaces the whole list in `base`.
void overlay(RunConfig& base, const RunConfig& layer);

/// The preset names compiled into the binaries (deploy/configs/*.textproto), sorted.
std::vector<std::string> preset_names();

/// The parsed preset, its base_preset chain resolved. Throws ConfigError listing the known
/// presets when `name` is not one.
RunConfig load_preset(std::string_view name);

/// Resolves `config.base_preset` (recursively): the base preset overlaid with `config`.
RunConfig expand_base_preset(RunConfig config, int depth = 0);

/// The preset as written, base_preset unresolved.
RunConfig load_preset_text_only(std::string_view name);

/// The preset a run starts from when none is named: the problem's own preset for a benchmark
/// problem given by a flag or file ("zdt1" for ZDT1), otherwise the built-in default paper-case1.
std::string default_preset_for(const RunConfig& file_and_flags);

/// Validates every field and fills every default. Throws ConfigError on the first bad field.
RunConfig make_effective(const RunConfig& layered);

/// Identifies an effective config on the wire and in checkpoints: the BLAKE2b-256 (hex) of its
/// deterministic serialisation with the fields that do not change results cleared.
std::string config_hash(const RunConfig& effective);

/// Human-readable list of the fields whose difference would change a run's results (everything
/// but `service`, `benchmark_delay_ms` and `generations`, which may change on resume). Empty when
/// the configs agree.
std::string result_differences(const RunConfig& stored, const RunConfig& requested);

/// RunConfig.max_cached_evaluations when unset (config.proto says why it stays unset).
inline constexpr std::uint64_t kDefaultMaxCachedEvaluations = 50000;
/// The evaluation cache's bound: the field, or kDefaultMaxCachedEvaluations when unset.
std::uint64_t max_cached_evaluations(const RunConfig& effective);

/// The per-bit mutation probability, with "1/L" resolved against the genome length.
double mutation_rate_value(const RunConfig& effective, std::size_t genome_bits);

/// Lower-case name of a problem as used by flags and presets ("zdt1", "longjump").
std::string problem_name(v1::Problem problem);

/// Inverse of problem_name. Throws ConfigError listing the allowed names.
v1::Problem parse_problem_name(std::string_view name);

/// Parses "distance,effort[,joint_load]". Throws ConfigError naming the bad item.
std::vector<v1::Objective> parse_objective_list(std::string_view list);

/// Parses "floating|full|none". Throws ConfigError listing the allowed values.
v1::SandMode parse_sand_mode(std::string_view mode);

}  // namespace longjump
