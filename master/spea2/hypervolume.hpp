// Exact hypervolume of a set of points (all objectives minimised) with respect to a reference
// point: the Lebesgue measure of the region dominated by the set and bounded by the reference.
//
// Two objectives: a sweep over the points sorted by the first objective, O(n log n).
// Three objectives: slicing along the third objective, each slab a 2-D sweep, O(n^2 log n),
// exact and fast enough for archives of a few hundred points.
// Points that do not strictly dominate the reference in every objective contribute nothing.
//
// Must never: touch sockets, files or global state.
#pragma once

#include <vector>

namespace longjump::spea2 {

/// Throws std::invalid_argument when a point's dimension differs from the reference's, the
/// dimension is not 2 or 3, or a coordinate (of a point or the reference) is not finite.
/// An empty set has hypervolume 0.
double hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& reference);

}  // namespace longjump::spea2
