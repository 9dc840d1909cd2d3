#pragma once
// Random valid configurations for tests that compare an export or an engine with the model on
// vehicles that are in no file of the repository (header-only, seeded: reproducible).

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::testing {

/// A connected animal of `n` modules grown from the origin one free neighbour at a time; rotors up
/// (60 %) or at one of the directions tilted at most 45°, spins balanced (as many CW as CCW, in a
/// random order). Always valid (connected, distinct sites); it may or may not hover.
inline Configuration random_configuration(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  const auto& dirs = geometry::rotor_directions();
  std::vector<int> upright, tilted;
  for (int k = 0; k < static_cast<int>(dirs.size()); ++k) {
    if (dirs[static_cast<std::size_t>(k)].tilt_deg < 1.0) upright.push_back(k);
    else if (dirs[static_cast<std::size_t>(k)].tilt_deg < 45.0) tilted.push_back(k);
  }
  std::vector<ModuleSpec> m;
  auto rotor = [&] {
    const bool up = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.6;
    const auto& pool = up ? upright : tilted;
    return pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
  };
  m.push_back({{0, 0, 0}, rotor(), Spin::kCW});
  const auto& offsets = geometry::neighbour_offsets();
  while (static_cast<int>(m.size()) < n) {
    const LatticePoint& base = m[std::uniform_int_distribution<std::size_t>(0, m.size() - 1)(rng)].lattice;
    const LatticePoint& d = offsets[std::uniform_int_distribution<std::size_t>(0, offsets.size() - 1)(rng)];
    const LatticePoint p{base[0] + d[0], base[1] + d[1], base[2] + d[2]};
    bool taken = false;
    for (const ModuleSpec& s : m) taken = taken || s.lattice == p;
    if (!taken) m.push_back({p, rotor(), Spin::kCW});
  }
  std::vector<Spin> spins;
  for (int i = 0; i < n; ++i) spins.push_back(i % 2 == 0 ? Spin::kCW : Spin::kCCW);
  std::shuffle(spins.begin(), spins.end(), rng);
  for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)].spin = spins[static_cast<std::size_t>(i)];
  return Configuration::create("random-" + std::to_string(seed), m, ModuleParams{});
}

/// The 20 random configurations the export and engine tests use: seeds 1..20, 2 to 17 modules.
inline std::vector<Configuration> random_test_configurations() {
  std::vector<Configuration> out;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) out.push_back(random_configuration(seed, 2 + static_cast<int>((seed * 7) % 16)));
  return out;
}

}  // namespace dodeca::testing
