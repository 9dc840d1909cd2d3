#pragma once
// Synthetic vehicles of any size for tests and benchmarks (header-only, shared by tests/ and
// bench/ so that a benchmark measures the same vehicles the tests check).

#include <algorithm>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::testing {

/// The n lattice sites (i + j + k even) nearest the origin, ties broken lexicographically: a
/// compact, connected, roughly spherical cluster. Searches |i|, |j|, |k| ≤ reach.
inline std::vector<LatticePoint> nearest_lattice_sites(int n, int reach = 8) {
  std::vector<LatticePoint> pts;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k)
        if (((i + j + k) % 2 + 2) % 2 == 0) pts.push_back({i, j, k});
  std::sort(pts.begin(), pts.end(), [](const LatticePoint& a, const LatticePoint& b) {
    const auto d = [](const LatticePoint& p) { return p[0] * p[0] + p[1] * p[1] + p[2] * p[2]; };
    return d(a) != d(b) ? d(a) < d(b) : a < b;
  });
  pts.resize(std::min(pts.size(), static_cast<std::size_t>(std::max(n, 0))));
  return pts;
}

/// The rotor directions tilted less than 45° (up and the 41.8° group): cycling through them gives
/// a 6DOF vehicle.
inline std::vector<Vector3> low_tilt_rotor_directions() {
  std::vector<Vector3> dirs;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_deg < 45.0) dirs.push_back(d.eta);
  return dirs;
}

/// An a × b × c block of modules: an a × b rhombus per layer (lattice basis (1,−1,0), (1,0,−1)),
/// c layers along (1,1,0), rotors up, alternating spins.
inline Configuration lattice_block(int a, int b, int c) {
  std::vector<ModuleSpec> m;
  for (int w = 0; w < c; ++w)
    for (int v = 0; v < b; ++v)
      for (int u = 0; u < a; ++u)
        m.push_back({{u + v + w, -u + w, -v}, 0, (u + v + w) % 2 == 0 ? Spin::kCW : Spin::kCCW});
  return Configuration::create("block", m, ModuleParams{});
}

}  // namespace dodeca::testing
