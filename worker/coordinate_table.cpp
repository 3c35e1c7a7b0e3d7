#include "worker/coordinate_table.hpp"

#include <array>
#include <numbers>
#include <string_view>
#include <utility>

namespace longjump {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The presets' joints and the names of the matching coordinates in OpenSim's gait2392 (legs) and
// Rajagopal et al. 2016 full-body (arms) models. Both sides are lumped: no _r / _l suffix. The
// signs are docs/model.md's, not necessarily a given .osim model's (README.md says which).
constexpr std::array<std::pair<std::string_view, std::string_view>, 7> kJointCoordinates{{
    {"shoulder", "arm_flex"},
    {"elbow", "elbow_flex"},
    {"wrist", "wrist_flex"},
    {"hip", "hip_flexion"},
    {"knee", "knee_angle"},
    {"ankle", "ankle_angle"},
    {"toe", "mtp_angle"},
}};

}  // namespace

std::string opensim_joint_coordinate(const std::string& joint_name) {
  for (const auto& [joint, coordinate] : kJointCoordinates) {
    if (joint == joint_name) return std::string(coordinate);
  }
  return joint_name + "_angle";
}

std::string opensim_root_prefix(const std::string& segment_name) {
  // OpenSim's root is the pelvis (pelvis_tx, ...); here it is trunk and head in one link.
  return segment_name == "upper_body" ? "trunk" : segment_name;
}

StoTable coordinate_table(const sim::BodyModel& model, const sim::FlightTrace& trace) {
  // A segment that is no joint's child moves freely: its three coordinates are the tree's root.
  std::vector<bool> attached(model.segments.size(), false);
  for (const auto& j : model.joints) attached[static_cast<std::size_t>(j.child)] = true;
  std::vector<std::size_t> free_segments;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    if (!attached[i]) free_segments.push_back(i);
  }

  StoTable t{"coordinates", true, {}, trace.time_s, {}};
  for (const std::size_t i : free_segments) {
    const std::string prefix = opensim_root_prefix(model.segments[i].name);
    for (const char* c : {"_tx", "_ty", "_tilt"}) t.labels.push_back(prefix + c);
  }
  for (const auto& j : model.joints) t.labels.push_back(opensim_joint_coordinate(j.name));

  for (const auto& q : trace.q) {
    std::vector<double> row;
    row.reserve(t.labels.size());
    for (const std::size_t i : free_segments) {
      row.push_back(q[3 * i]);
      row.push_back(q[3 * i + 1]);
      row.push_back(q[3 * i + 2] * kRadToDeg);  // phi is 0 in the rest posture
    }
    for (const auto& j : model.joints) {
      const double distal = q[3 * static_cast<std::size_t>(j.child) + 2];
      const double proximal =
          j.parent == sim::kWorld ? 0.0 : q[3 * static_cast<std::size_t>(j.parent) + 2];
      row.push_back((distal - proximal) * kRadToDeg);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace longjump
