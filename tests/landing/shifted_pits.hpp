// The zero-activation jump landed on pits shifted by fractions of a disk, and how two such sets
// are compared. A landing in coarse sand is chaotic at the scale of a disk: J1 moves by a few
// millimetres with where the heel meets the disks, J3 (a hip or knee load as the limp body falls)
// by a standard deviation of 5-15 %, the resting place by 0.05-0.2 m. So a numerical choice (the
// disk size, the contacts' stiffness) is judged on the means over several pits, each compared
// within three standard errors of the difference (from both sets' own scatter).
#pragma once

#include <string>
#include <vector>

#include "common/config.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/outcome.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim::testing_pits {

/// One landing, with the body's trace (no sand frames but the first and last).
struct Landed {
  Outcome out;
  FlightTrace body;
  double rest_x_m = 0;  // the centre of mass at the end
};

/// `controls` landed on `shifts` pits, pit k shifted by k / shifts of `shift_unit_m` (the
/// landing's chaos is at the scale of a disk: a fraction of a diameter makes another pit).
std::vector<Landed> land_on_shifted_pits(const BodyModel& body, const SandModel& sand,
                                         const Controls& controls, int shifts, double shift_unit_m);

/// The mean diameter of the settled block's disks.
double mean_disk_diameter_m(const SandModel& sand);

/// Each pit's J1, J3 and resting place of the centre of mass, and their means; `errors` holds a
/// line for each pit whose evaluation failed (none expected).
struct Landings {
  std::vector<Outcome> runs;
  std::vector<double> J1_m, J3_N, rest_x_m;
  double mean_J1_m = 0, mean_J3_N = 0, mean_rest_x_m = 0;
  double mean_particle_steps = 0;  // what a landing costs
  std::vector<std::string> errors;
};

/// The landings' figures and means, printing one line per pit, starting with `label`.
Landings summarise(const std::vector<Landed>& landed, const char* label);

/// The zero-activation jump of `config` (an effective config) on `shifts` pits, pit k shifted by
/// k / shifts of the disks' nominal mean diameter (min + max radius). Prints one line per pit.
Landings land_on_shifted_pits(const RunConfig& config, int shifts, const char* label);

/// The standard error of the difference of two means of samples of the same size.
double standard_error_of_difference(const std::vector<double>& a, double mean_a,
                                    const std::vector<double>& b, double mean_b);

}  // namespace longjump::sim::testing_pits
