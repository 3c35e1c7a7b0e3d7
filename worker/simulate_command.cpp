#include "worker/simulate_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "worker/coordinate_table.hpp"
#include "worker/evaluator.hpp"
#include "worker/landing_figure.hpp"
#include "worker/model_config.hpp"
#include "worker/objective_values.hpp"
#include "worker/sand_vtk_writer.hpp"
#include "worker/sim/jump.hpp"
#include "worker/sto_writer.hpp"

namespace longjump {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

sim::Controls controls_for(const SimulateOptions& options, const RunConfig& effective,
                           const sim::BodyModel& model) {
  const int chosen = (options.zero ? 1 : 0) + (options.constant ? 1 : 0) +
                     (options.genome_hex_file.empty() ? 0 : 1);
  if (chosen != 1)
    throw ConfigError("simulate needs exactly one of --genome HEXFILE, --zero, --constant A");
  if (options.zero) return sim::constant_controls(model, 0.0);
  if (options.constant) {
    if (!(*options.constant >= 0.0 && *options.constant <= 1.0)) {
      throw ConfigError("--constant = " + std::to_string(*options.constant) +
                        " is not allowed (allowed: 0 to 1)");
    }
    return sim::constant_controls(model, *options.constant);
  }
  std::ifstream in(options.genome_hex_file);
  if (!in) throw ConfigError("--genome " + options.genome_hex_file + ": cannot be read");
  std::string hex, token;
  while (in >> token) hex += token;  // whitespace and line breaks are allowed
  const GenomeLayout layout = problem_info(effective).layout;
  try {
    const Bits bits = unpack_bits(from_hex(hex), layout.total_bits());
    return sim::controls_from_genes(model, decode_unit_genes(bits, layout));
  } catch (const std::invalid_argument& e) {
    throw ConfigError("--genome " + options.genome_hex_file + ": " + e.what());
  }
}

StoTable motion_table(const sim::BodyModel& model, const sim::FlightTrace& trace) {
  StoTable t{"motion", true, {}, trace.time_s, {}};
  for (const auto& s : model.segments) {
    for (const char* c : {"_x", "_y", "_angle"}) t.labels.push_back(s.name + c);
  }
  // `_joint_angle`, not `_angle`: the toe joint's angle would share the toe segment's label.
  for (const auto& j : model.joints) t.labels.push_back(j.name + "_joint_angle");
  t.labels.insert(t.labels.end(), {"com_x", "com_y"});
  for (std::size_t r = 0; r < trace.time_s.size(); ++r) {
    std::vector<double> row;
    for (std::size_t i = 0; i < model.segments.size(); ++i) {
      row.push_back(trace.q[r][3 * i]);
      row.push_back(trace.q[r][3 * i + 1]);
      row.push_back((model.segments[i].rest_direction_rad + trace.q[r][3 * i + 2]) * kRadToDeg);
    }
    for (const double a : trace.joint_angle_rad[r]) row.push_back(a * kRadToDeg);
    row.push_back(trace.com_m[r].x);
    row.push_back(trace.com_m[r].y);
    t.rows.push_back(std::move(row));
  }
  return t;
}

StoTable activation_table(const sim::BodyModel& model, const sim::FlightTrace& trace) {
  StoTable t{"activations", false, {}, trace.time_s, trace.activation};
  for (const auto& m : model.muscles) t.labels.push_back(m.name);
  return t;
}

StoTable joint_force_table(const sim::BodyModel& model, const sim::FlightTrace& trace) {
  StoTable t{"joint_forces", false, {}, trace.time_s, {}};
  for (const auto& j : model.joints) {
    for (const char* c : {"_fx", "_fy", "_axial"}) t.labels.push_back(j.name + c);
  }
  for (std::size_t r = 0; r < trace.time_s.size(); ++r) {
    std::vector<double> row;
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      // The force on the child (distal) segment from the parent: -lambda.
      row.push_back(-trace.reaction_N[r][2 * j]);
      row.push_back(-trace.reaction_N[r][2 * j + 1]);
      row.push_back(trace.axial_N[r][j]);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void write_sand_frame(const std::filesystem::path& path, const sim::SandSnapshot& s) {
  std::ofstream file(path);
  file << "# t_s = " << s.t_s << "\nx_m,y_m,radius_m,vx_mps,vy_mps\n";
  file.precision(9);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    file << s.x[i] << ',' << s.y[i] << ',' << s.radius[i] << ',' << s.vx[i] << ',' << s.vy[i]
         << '\n';
  }
}

}  // namespace

int run_simulate(const SimulateOptions& options) {
  if (options.out_dir.empty()) throw ConfigError("simulate needs --out DIR");
  const ResolvedConfig resolved = resolve_config(options.config);
  const RunConfig& effective = resolved.effective;
  if (effective.problem() != v1::LONGJUMP) {
    throw ConfigError("simulate: problem = " + problem_name(effective.problem()) +
                      " is not allowed (allowed: longjump)");
  }
  validate_problem(effective);
  const sim::BodyModel model = build_body_model(effective);
  const sim::Controls controls = controls_for(options, effective, model);

  sim::LandingTrace trace;
  // The bed is settled before the clock starts: wall_s is the evaluation's, as a worker spends it
  // (a worker settles once per config).
  std::optional<sim::SandModel> sand;
  if (effective.sand().mode() != v1::NONE) {
    sand.emplace(build_sand_model(effective));
    trace.frame_interval_s = effective.simulation().sand_frame_interval_s();
  }
  const auto start = std::chrono::steady_clock::now();
  const sim::Outcome r = sim::simulate_jump(model, sand ? &*sand : nullptr, controls, &trace);
  const std::vector<int> wanted(effective.objectives().begin(), effective.objectives().end());
  const ObjectiveValues values = objective_values(r, wanted);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::filesystem::create_directories(options.out_dir);
  write_sto(options.out_dir / "motion.sto", motion_table(model, trace.body));
  write_sto(options.out_dir / "activations.sto", activation_table(model, trace.body));
  write_sto(options.out_dir / "joint_forces.sto", joint_force_table(model, trace.body));
  write_sto(options.out_dir / "motion.mot", coordinate_table(model, trace.body));
  std::ofstream(options.out_dir / "landing.svg") << landing_svg(model, trace, r);
  // The sequence alone, without the panels of sand by speed (a tenth of the size): what the run's
  // report inlines, next to its own animation of the sand.
  LandingFigureOptions sequence_only;
  sequence_only.max_frames = 0;
  std::ofstream(options.out_dir / "landing_sequence.svg")
      << landing_svg(model, trace, r, sequence_only);
  if (!trace.frames.empty() || !trace.marks.empty()) {
    std::filesystem::create_directories(options.out_dir / "sand");
    char name[64];
    std::vector<PvdEntry> collection;
    for (std::size_t f = 0; f < trace.frames.size(); ++f) {
      std::snprintf(name, sizeof name, "frame_%05zu.csv", f);
      write_sand_frame(options.out_dir / "sand" / name, trace.frames[f]);
      std::snprintf(name, sizeof name, "frame_%05zu.vtp", f);
      write_vtp(options.out_dir / "sand" / name, trace.frames[f]);
      collection.push_back({trace.frames[f].t_s, std::string("sand/") + name});
    }
    if (!collection.empty()) write_pvd(options.out_dir / "sand.pvd", collection);
    for (std::size_t m = 0; m < trace.marks.size(); ++m) {
      std::snprintf(name, sizeof name, "mark_%05zu.csv", m);
      write_sand_frame(options.out_dir / "sand" / name, trace.marks[m]);
    }
  }

  // Status and reason as the optimiser would record them (objective_values); the
  // objectives by name even when it failed, for whoever is looking into why.
  nlohmann::ordered_json j;
  j["status"] = values.ok() ? "OK" : "FAILED";
  j["error"] = values.error;
  nlohmann::ordered_json objectives = nlohmann::ordered_json::object();
  const ProblemInfo info = problem_info(effective);
  for (std::size_t i = 0; i < wanted.size(); ++i)
    objectives[info.objective_columns[i]] = objective_value(r, wanted[i]);
  j["objectives"] = objectives;
  j["first_contact"] = {{"touched_down", r.touched},
                        {"time_s", r.first_contact_time_s},
                        {"x_m", r.first_contact_x_m}};
  j["landing_mark_x_m"] = r.distance_m;
  j["end"] = {{"time_s", r.end_time_s}, {"at_rest", r.at_rest}};
  j["max_joint_separation_m"] = r.max_joint_separation_m;
  j["counters"] = {{"steps", r.steps},
                   {"particle_steps", r.particle_steps},
                   {"contacts", r.contacts},
                   {"wall_s", wall_s}};
  std::ofstream(options.out_dir / "objectives.json") << j.dump(2) << "\n";

  std::printf(
      "%s: first contact at t = %.4f s, x = %.4f m; distance %.4f m; effort %.6g; "
      "%llu steps in %.3f s\nresults: %s (motion.sto, motion.mot, activations.sto, "
      "joint_forces.sto, landing.svg, landing_sequence.svg, objectives.json%s)\n",
      values.ok() ? "OK" : ("FAILED (" + values.error + ")").c_str(), r.first_contact_time_s,
      r.first_contact_x_m, r.distance_m, r.effort, static_cast<unsigned long long>(r.steps), wall_s,
      options.out_dir.c_str(), trace.frames.empty() ? "" : ", sand/, sand.pvd");
  std::fflush(stdout);
  if (!values.ok())
    std::fprintf(stderr, "longjump-worker simulate: evaluation FAILED: %s\n", values.error.c_str());
  return values.ok() ? 0 : 1;
}

}  // namespace longjump
