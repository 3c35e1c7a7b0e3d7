// The body's generalised coordinates with OpenSim's names, for `motion.mot`: the motion as
// OpenSim's tools expect it (a tree model's coordinates rather than motion.sto's per-segment
// positions), written by write_sto in OpenSim's motion format.
//
// Columns: for each free segment (one no joint moves, the root `upper_body`) its centre of mass
// <root>_tx, <root>_ty (m) and its tilt <root>_tilt (deg, 0 in the rest posture); then one per
// joint, distal minus proximal segment angle (deg, docs/model.md "Conventions"), named as OpenSim's
// gait2392 and full-body models name theirs (hip -> hip_flexion, knee -> knee_angle, ...).
// README.md lists them with their signs.
//
// Must never: change the sign or the zero of a coordinate (docs/model.md's conventions are the
// file's), or depend on anything but the model and its trace.
#pragma once

#include <string>

#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sto_writer.hpp"

namespace longjump {

/// OpenSim's name for the coordinate of joint `joint_name`; `<joint_name>_angle` for a joint that
/// the lumped body's presets do not have.
std::string opensim_joint_coordinate(const std::string& joint_name);
/// The prefix of a free segment's coordinates (`trunk` for `upper_body`, else the segment's name).
std::string opensim_root_prefix(const std::string& segment_name);

/// One row per trace sample; angles in degrees (the table is marked in_degrees).
StoTable coordinate_table(const sim::BodyModel& model, const sim::FlightTrace& trace);

}  // namespace longjump
