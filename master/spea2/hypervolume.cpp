// Exact 2-D and 3-D hypervolume (see hypervolume.hpp).
#include "master/spea2/hypervolume.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace longjump::spea2 {
namespace {

using Point2 = std::pair<double, double>;

// Area dominated by `sorted` (ascending by x, then y) up to (rx, ry). Walking by ascending x, a
// point adds the horizontal band between its y and the lowest y seen so far; a point that is not
// below that (dominated or a duplicate) adds nothing.
double area_2d(const std::vector<Point2>& sorted, double rx, double ry) {
  double area = 0.0;
  double lowest_y = ry;
  for (const auto& [x, y] : sorted) {
    if (y < lowest_y) {
      area += (rx - x) * (lowest_y - y);
      lowest_y = y;
    }
  }
  return area;
}

}  // namespace

double hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& reference) {
  const std::size_t dim = reference.size();
  if (dim != 2 && dim != 3) {
    throw std::invalid_argument("hypervolume: reference has " + std::to_string(dim) +
                                " objectives; only 2 or 3 are supported");
  }
  for (std::size_t m = 0; m < dim; ++m) {
    if (!std::isfinite(reference[m])) {
      throw std::invalid_argument("hypervolume: reference[" + std::to_string(m) + "] is " +
                                  std::to_string(reference[m]) + "; it must be finite");
    }
  }

  std::vector<const std::vector<double>*> inside;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (p.size() != dim) {
      throw std::invalid_argument("hypervolume: point " + std::to_string(i) + " has " +
                                  std::to_string(p.size()) + " objectives, the reference has " +
                                  std::to_string(dim) + "; they must match");
    }
    bool strictly_better = true;
    for (std::size_t m = 0; m < dim; ++m) {
      if (!std::isfinite(p[m])) {
        throw std::invalid_argument("hypervolume: objective " + std::to_string(m) + " of point " +
                                    std::to_string(i) + " is " + std::to_string(p[m]) +
                                    "; only finite values are allowed");
      }
      if (!(p[m] < reference[m])) strictly_better = false;
    }
    if (strictly_better) inside.push_back(&p);
  }

  if (dim == 2) {
    std::vector<Point2> pts;
    pts.reserve(inside.size());
    for (const auto* p : inside) pts.emplace_back((*p)[0], (*p)[1]);
    std::sort(pts.begin(), pts.end());
    return area_2d(pts, reference[0], reference[1]);
  }

  // 3-D: between two consecutive distinct third objectives the cross-section is the 2-D front of
  // every point at or below the lower one, so the volume is a sum of area * slab height.
  std::sort(inside.begin(), inside.end(),
            [](const auto* a, const auto* b) { return (*a)[2] < (*b)[2]; });
  std::vector<Point2> slice;  // kept sorted by (x, y) through ordered insertion
  slice.reserve(inside.size());
  double volume = 0.0;
  std::size_t next = 0;
  while (next < inside.size()) {
    const double z = (*inside[next])[2];
    for (; next < inside.size() && (*inside[next])[2] == z; ++next) {
      const Point2 q{(*inside[next])[0], (*inside[next])[1]};
      slice.insert(std::upper_bound(slice.begin(), slice.end(), q), q);
    }
    const double z_top = next < inside.size() ? (*inside[next])[2] : reference[2];
    volume += area_2d(slice, reference[0], reference[1]) * (z_top - z);
  }
  return volume;
}

}  // namespace longjump::spea2
