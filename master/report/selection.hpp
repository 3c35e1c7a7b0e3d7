// Which archive members the report shows in full (docs/design.md §4, README "The report"): the
// longest jump, the least effort, the knee point and, with J3, the lowest joint load.
//
// The knee point is the member of the front farthest from the straight line between the two
// extremes, the longest jump and the least effort, in the (J1, J2) plane normalised so that the
// longest jump sits at (0, 1) and the least effort at (1, 0) (each objective scaled by its range
// over the front, 0 at its best): the member that gives up the least distance for the effort it
// saves. (Scaling an axis multiplies every distance from that line by one constant, so the
// choice does not depend on the objectives' units; the normalised distance is what is compared
// with 0.) Only members on the ideal point's side of the line count (a straight or concave front
// has no knee), and J3 is left out: the knee is that of the paper's trade-off.
//
// Pure: objective vectors in, indices out.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/problem_info.hpp"

namespace longjump::report {

/// Index of the knee point of `minimised` (vectors as SPEA2 minimises them) between objectives
/// `a` and `b`; nullopt if fewer than three members or no member lies strictly on the ideal
/// point's side of the line between the two extremes.
std::optional<std::size_t> knee_point(const std::vector<std::vector<double>>& minimised,
                                      std::size_t a, std::size_t b);

struct Selection {
  std::vector<std::string> names;  // "longest-jump", "knee", ...: directory names, first is its own
  std::vector<std::string> titles;  // "longest jump", "knee point", ...
  std::size_t member = 0;           // index into the front given to select_solutions
};

/// The selected members of a longjump front (objective vectors in archive.csv's units and
/// order), in the order longest jump, least effort, knee point, lowest joint load; a member
/// chosen twice is one Selection with both names. Empty for benchmark problems or an empty front.
std::vector<Selection> select_solutions(const RunConfig& config, const ProblemInfo& info,
                                        const std::vector<std::vector<double>>& front);

}  // namespace longjump::report
