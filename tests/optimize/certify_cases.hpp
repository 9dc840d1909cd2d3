#pragma once
// Shared certification cases and random animals of the certify and bound tests.

#include <random>
#include <set>
#include <vector>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/optimize/certify.hpp"

namespace dodeca::optimize::test_cases {

/// Every 4-module vehicle, 4DOF, torque: proven within seconds (equal to the enumeration).
inline CertifyOptions four_modules_4dof() {
  CertifyOptions o;
  o.modules = 4;
  o.constraints.dof = 4;
  return o;
}

/// A random connected animal of n points, grown one neighbour at a time.
inline std::vector<LatticePoint> random_animal(int n, std::mt19937& rng) {
  std::vector<LatticePoint> pts{{0, 0, 0}};
  std::set<LatticePoint> used(pts.begin(), pts.end());
  while (static_cast<int>(pts.size()) < n) {
    const LatticePoint q = geometry::operator+(pts[rng() % pts.size()], geometry::neighbour_offsets()[rng() % 12]);
    if (used.insert(q).second) pts.push_back(q);
  }
  return pts;
}

/// A random candidate of n modules: a random animal, each module an upward rotor and a spin drawn
/// at random.
inline std::vector<ModuleSpec> random_modules(int n, std::mt19937& rng) {
  const auto& up = upward_rotors();
  std::vector<ModuleSpec> m;
  for (const auto& p : random_animal(n, rng)) m.push_back({p, up[rng() % up.size()], rng() % 2 ? Spin::kCW : Spin::kCCW});
  return m;
}

}  // namespace dodeca::optimize::test_cases
