// Connectivity of a candidate's lattice points (Definition II.10), the test the search runs on
// every candidate.
#include <cstdint>
#include <vector>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/optimize/scoring.hpp"

namespace dodeca::optimize {

namespace {

/// Connectivity of the points point(0..n−1) but `skip`: a bitmask search for n ≤ 64 (no
/// allocation), `connected_components` above.
template <class PointOf>
bool connected_points(int n, const PointOf& point, int skip) {
  constexpr int kMaskBits = 64;
  if (n > kMaskBits) {
    std::vector<LatticePoint> rest;
    for (int i = 0; i < n; ++i)
      if (i != skip) rest.push_back(point(i));
    return rest.empty() || connected_components(rest).size() == 1;
  }
  std::uint64_t todo = n == kMaskBits ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  if (skip >= 0 && skip < n) todo &= ~(std::uint64_t{1} << skip);
  if (todo == 0) return true;
  std::uint64_t frontier = todo & (~todo + 1);  // lowest remaining point
  todo &= ~frontier;
  while (frontier != 0) {
    const int i = __builtin_ctzll(frontier);
    frontier &= frontier - 1;
    for (std::uint64_t rest = todo; rest != 0; rest &= rest - 1) {
      const int j = __builtin_ctzll(rest);
      if (geometry::are_neighbours(point(i), point(j))) {
        todo &= ~(std::uint64_t{1} << j);
        frontier |= std::uint64_t{1} << j;
      }
    }
  }
  return todo == 0;
}

}  // namespace

bool is_connected(const std::vector<LatticePoint>& points, int skip) {
  return connected_points(static_cast<int>(points.size()),
                          [&](int i) -> const LatticePoint& { return points[static_cast<std::size_t>(i)]; }, skip);
}

bool is_connected(const std::vector<ModuleSpec>& modules, int skip) {
  return connected_points(static_cast<int>(modules.size()),
                          [&](int i) -> const LatticePoint& { return modules[static_cast<std::size_t>(i)].lattice; },
                          skip);
}

}  // namespace dodeca::optimize
