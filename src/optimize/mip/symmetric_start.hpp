#pragma once
/// @file Helpers of symmetric_start (the C3v-symmetric warm start of mip.hpp). Internal (see model.hpp).

#include <array>
#include <vector>

#include "dodeca/optimize/mip.hpp"

namespace dodeca::optimize::mip {

/// Orbit size of the point group C3v of the lattice about z.
inline constexpr int kOrbitSize = 6;

/// The 6 elements of C3v as permutations of the cubic coordinates (cyclic ones: rotations about
/// z = [111]; transpositions: mirror planes containing z), and which are mirrors.
[[nodiscard]] const std::array<std::array<int, 3>, kOrbitSize>& c3v_permutations();
[[nodiscard]] const std::array<bool, kOrbitSize>& c3v_mirrors();

/// For each allowed rotor whose 6 images under C3v are allowed directions of H: its images, in
/// the order of c3v_permutations().
[[nodiscard]] std::vector<std::array<int, kOrbitSize>> rotor_orbits(const std::vector<int>& allowed);

/// Representatives (i < j < k, |coordinates| ≤ box) of the site orbits of size 6 near the axis,
/// within ±(max_layers − 1) layers when max_layers > 0.
[[nodiscard]] std::vector<LatticePoint> site_orbit_representatives(int box, int max_layers);

}  // namespace dodeca::optimize::mip
