// One canonical animal per orbit of the symmetry group of Program V.1 (enumerate.hpp), against
// a brute-force orbit count.

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "dodeca/geometry/lattice_symmetry.hpp"
#include "dodeca/optimize/enumerate.hpp"

namespace dodeca::optimize {
namespace {

/// The orbit of an animal: the translation-canonical forms of its images under every map of `group`.
std::set<std::vector<LatticePoint>> orbit(const std::vector<LatticePoint>& a,
                                          const std::vector<geometry::LatticeSymmetry>& group) {
  std::set<std::vector<LatticePoint>> o;
  for (const auto& g : group) {
    std::vector<LatticePoint> b;
    for (const auto& p : a) b.push_back(g.apply(p));
    o.insert(canonical_translation(b));
  }
  return o;
}

TEST(AnimalOrbits, OneCanonicalAnimalPerOrbitUpToSeven) {
  const auto& group = geometry::vertical_symmetries();
  for (int n = 1; n <= 7; ++n) {
    const auto fixed = lattice_animals(n, false);
    // Brute force: label every fixed animal by its orbit's least member, count the labels, and
    // count by Burnside's lemma (mean number of animals each map fixes) as a second route.
    std::set<std::vector<LatticePoint>> labels;
    std::size_t fixed_points = 0;
    for (const auto& a : fixed) {
      const auto o = orbit(a, group);
      labels.insert(*o.begin());
      for (const auto& g : group) {
        std::vector<LatticePoint> b;
        for (const auto& p : a) b.push_back(g.apply(p));
        fixed_points += canonical_translation(b) == a;
      }
    }
    ASSERT_EQ(fixed_points % group.size(), 0u) << n;
    EXPECT_EQ(labels.size(), fixed_points / group.size()) << n;
    // The enumeration's representatives: one per orbit, every orbit covered.
    const auto reduced = lattice_animals(n, true);
    EXPECT_EQ(reduced.size(), labels.size()) << n;
    std::set<std::vector<LatticePoint>> seen;
    for (const auto& r : reduced) {
      const auto o = orbit(r, group);
      EXPECT_EQ(*o.begin(), r) << n;  // the representative is its orbit's least member
      EXPECT_TRUE(seen.insert(*o.begin()).second) << n;
    }
  }
}

}  // namespace
}  // namespace dodeca::optimize
