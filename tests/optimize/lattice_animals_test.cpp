// Redelmeier's enumeration of lattice animals (lattice_animals.hpp) against the published counts
// and against an independent enumeration: growing every animal by one point and keeping the
// canonical forms in a set.

#include <gtest/gtest.h>

#include <array>
#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/optimize/lattice_animals.hpp"

namespace dodeca::optimize {
namespace {

/// The reference: all animals of n points up to translation, grown level by level from one point.
std::set<std::vector<LatticePoint>> grown_animals(int n) {
  std::set<std::vector<LatticePoint>> level{{{0, 0, 0}}};
  for (int k = 1; k < n; ++k) {
    std::set<std::vector<LatticePoint>> next;
    for (const auto& a : level) {
      const std::set<LatticePoint> occupied(a.begin(), a.end());
      for (const auto& q : a)
        for (const auto& d : geometry::neighbour_offsets()) {
          const LatticePoint s = geometry::operator+(q, d);
          if (occupied.count(s)) continue;
          std::vector<LatticePoint> b = a;
          b.push_back(s);
          next.insert(canonical_translation(std::move(b)));
        }
    }
    level.swap(next);
  }
  return level;
}

TEST(LatticeAnimals, FixedCountsAreThePublishedOnes) {
  // Fixed site animals of the face-centred cubic lattice, OEIS A007196.
  const std::array<long long, 7> published{1, 6, 50, 475, 4881, 52835, 593382};
  for (int n = 1; n <= 7; ++n) {
    const long long count = for_each_lattice_animal(n, false, [](const auto&) { return true; });
    EXPECT_EQ(count, published[static_cast<std::size_t>(n - 1)]) << n;
  }
}

TEST(LatticeAnimals, TheSameAnimalsAsGrowingOnePointAtATime) {
  for (int n = 1; n <= 6; ++n) {
    const std::set<std::vector<LatticePoint>> reference = grown_animals(n);
    std::set<std::vector<LatticePoint>> seen;
    for_each_lattice_animal(n, false, [&](const std::vector<LatticePoint>& a) {
      EXPECT_EQ(canonical_translation(a), a) << n;         // handed over in canonical form
      EXPECT_TRUE(seen.insert(a).second) << n;             // exactly once
      return true;
    });
    EXPECT_EQ(seen, reference) << n;
    // Modulo the group: the least member of every orbit of the reference, once each.
    std::set<std::vector<LatticePoint>> orbits;
    for (const auto& a : reference) orbits.insert(canonical_rotation(a));
    const auto reduced = lattice_animals(n, true);
    EXPECT_EQ(std::set<std::vector<LatticePoint>>(reduced.begin(), reduced.end()), orbits) << n;
    EXPECT_EQ(reduced.size(), orbits.size()) << n;
  }
}

TEST(LatticeAnimals, StreamingStopsWhenAskedAndRefusesWhatItCannotList) {
  int calls = 0;
  const long long visited = for_each_lattice_animal(6, true, [&](const auto&) { return ++calls < 10; });
  EXPECT_EQ(visited, 10);
  EXPECT_EQ(calls, 10);
  // Twelve points stream without a list (memory O(n)): the first thousand arrive at once.
  calls = 0;
  for_each_lattice_animal(12, true, [&](const std::vector<LatticePoint>& a) {
    EXPECT_EQ(a.size(), 12u);
    return ++calls < 1000;
  });
  EXPECT_EQ(calls, 1000);
  EXPECT_THROW((void)for_each_lattice_animal(0, false, [](const auto&) { return true; }), InputError);
  EXPECT_THROW((void)lattice_animals(kMaxListedAnimalSize + 1, false), InputError);
}

}  // namespace
}  // namespace dodeca::optimize
