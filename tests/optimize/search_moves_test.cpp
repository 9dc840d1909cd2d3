// The moves and the polish of the annealing search: every move keeps a valid lattice animal,
// branch shifts move the smaller side, the polish ends at a local optimum, and a chain keeps the
// polished optimum of its coolings.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "optimize/annealing/chain.hpp"
#include "optimize/annealing/polish.hpp"

namespace dodeca::optimize {
namespace {

std::vector<ModuleSpec> random_vehicle(int n, unsigned long long seed) {
  std::vector<ModuleSpec> m;
  const auto pts = random_animal(n, seed);
  for (std::size_t i = 0; i < pts.size(); ++i)
    m.push_back({pts[i], upward_rotors()[i % upward_rotors().size()], i % 2 ? Spin::kCW : Spin::kCCW});
  return m;
}

std::vector<LatticePoint> points(const std::vector<ModuleSpec>& m) {
  std::vector<LatticePoint> p;
  for (const auto& x : m) p.push_back(x.lattice);
  return p;
}

TEST(SearchMoves, EveryMoveKeepsAConnectedSetOfDistinctSites) {
  annealing::Rng rng(11);
  const auto& allowed = upward_rotors();
  int applied = 0, refits = 0;
  for (unsigned long long seed = 1; seed <= 20; ++seed) {
    const auto cur = random_vehicle(9, seed);
    for (int i = 0; i < 200; ++i) {
      const auto mv = annealing::propose(cur, allowed, rng);
      if (!mv) continue;
      ++applied;
      const auto pts = points(mv->candidate);
      ASSERT_EQ(pts.size(), cur.size());
      EXPECT_EQ(std::set<LatticePoint>(pts.begin(), pts.end()).size(), pts.size());
      EXPECT_TRUE(is_connected(pts));
      for (const auto& x : mv->candidate) {
        EXPECT_NE(std::find(allowed.begin(), allowed.end(), x.rotor), allowed.end());
      }
      if (mv->refit >= 0) {
        ++refits;  // a relocation: only the refitted module moved
        for (std::size_t k = 0; k < cur.size(); ++k) {
          if (static_cast<int>(k) != mv->refit) {
            EXPECT_EQ(mv->candidate[k].lattice, cur[k].lattice);
          }
        }
      }
    }
  }
  EXPECT_GT(applied, 2000);
  EXPECT_GT(refits, 0);
}

TEST(SearchMoves, BranchOfIsTheSmallerSideAndShiftsKeepValidity) {
  int shifted = 0;
  for (unsigned long long seed = 1; seed <= 10; ++seed) {
    const auto c = random_vehicle(8, seed);
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j : annealing::neighbours_of(c, i)) {
        EXPECT_TRUE(geometry::are_neighbours(c[i].lattice, c[j].lattice));
        const auto moved = annealing::branch_of(c, i, j);
        std::size_t count = 0;
        for (char f : moved) count += f != 0;
        EXPECT_LE(2 * count, c.size());
        for (const auto& d : geometry::neighbour_offsets()) {
          // Independently: the moved modules translated by d, the rest in place; valid iff the
          // sites stay distinct and connected. shift must succeed exactly then.
          std::vector<LatticePoint> want;
          for (std::size_t k = 0; k < c.size(); ++k)
            want.push_back(moved[k] ? geometry::operator+(c[k].lattice, d) : c[k].lattice);
          const bool valid = std::set<LatticePoint>(want.begin(), want.end()).size() == want.size() && is_connected(want);
          auto s = c;
          ASSERT_EQ(annealing::shift(s, moved, d), valid);
          if (!valid) continue;
          ++shifted;
          EXPECT_EQ(points(s), want);
        }
      }
  }
  EXPECT_GT(shifted, 100);
}

TEST(SearchMoves, RelocationSitesAreTheFreeSitesNextToTheRest) {
  // Against a brute force over a box around the vehicle: every free site (not the module's own)
  // adjacent to another module, each once, in lexicographic order.
  for (unsigned long long seed = 1; seed <= 10; ++seed) {
    const auto c = random_vehicle(9, seed);
    for (std::size_t skip = 0; skip < c.size(); ++skip) {
      std::vector<LatticePoint> want;
      for (int x = -12; x <= 12; ++x)
        for (int y = -12; y <= 12; ++y)
          for (int z = -12; z <= 12; ++z) {
            const LatticePoint q{x, y, z};
            bool occupied = false, adjacent = false;
            for (std::size_t k = 0; k < c.size(); ++k) {
              occupied = occupied || c[k].lattice == q;
              adjacent = adjacent || (k != skip && geometry::are_neighbours(c[k].lattice, q));
            }
            if (!occupied && adjacent) want.push_back(q);  // std::array's order: lexicographic
          }
      EXPECT_EQ(annealing::relocation_sites(c, skip), want) << "seed " << seed << ", module " << skip;
    }
  }
}

TEST(SearchMoves, NormalisedTranslatesTheFirstModuleToTheOrigin) {
  auto m = random_vehicle(5, 3);
  for (auto& x : m) x.lattice = geometry::operator+(x.lattice, LatticePoint{2, -1, 1});
  const auto n = annealing::normalised(m);
  EXPECT_EQ(n.front().lattice, (LatticePoint{0, 0, 0}));
  for (std::size_t i = 0; i < m.size(); ++i)
    EXPECT_EQ(geometry::operator-(n[i].lattice, n.front().lattice), geometry::operator-(m[i].lattice, m.front().lattice));
}

TEST(SearchPolish, EndsAtALocalOptimumOfRotorAndSpinChanges) {
  // From a feasible 6DOF configuration, the polish never worsens the merit and afterwards no
  // single rotor or spin change improves it beyond the polish's relative gain 1e-9.
  SearchOptions o;
  o.modules = 6;
  o.iterations = 20000;
  SearchOptions s = o;
  s.iterations = 3000;
  s.restarts = 2;
  s.explore_starts = 1;
  const SearchResult r = search(s);
  ASSERT_FALSE(r.best.empty()) << r.message;
  annealing::SearchContext ctx(o, ModuleParams{}, {});
  std::vector<ModuleSpec> cur = r.best;
  Score cur_s = score(cur, ModuleParams{}, o.objective, o.constraints, ctx.loose);
  const double before = cur_s.merit;
  double ttb = 0.0;
  annealing::polish(ctx, cur, cur_s, ttb);
  EXPECT_GE(cur_s.merit, before);
  for (std::size_t i = 0; i < cur.size(); ++i)
    for (int a : ctx.allowed)
      for (Spin sp : {Spin::kCW, Spin::kCCW}) {
        auto m = cur;
        m[i].rotor = a;
        m[i].spin = sp;
        const Score sc = score(m, ModuleParams{}, o.objective, o.constraints, ctx.loose);
        if (sc.feasible) {
          EXPECT_LE(sc.merit, cur_s.merit + 1e-6 * std::abs(cur_s.merit)) << i << " " << a;
        }
      }
}

TEST(SearchPolish, AChainKeepsThePolishedOptimumOfItsCoolings) {
  // One chain, two restarts of a cooling of 1200 iterations, for twelve seeds: with polish_coolings
  // every chain's best is a local optimum of every polish move (a further polish changes
  // nothing); without it, some chain ends short of one (the polish finds a better neighbour),
  // which shows the check can tell the two apart.
  auto options = [](bool polish_coolings, unsigned long long seed) {
    SearchOptions o;
    o.modules = 8;
    o.iterations = 2400;
    o.restarts = 2;
    o.explore_starts = 1;
    o.seed = seed;
    o.polish_coolings = polish_coolings;
    return o;
  };
  auto chain_best = [](const SearchOptions& o) {
    annealing::SearchContext ctx(o, ModuleParams{}, {});
    annealing::ChainResult res;
    annealing::Chain(ctx, 0, res, annealing::chain_seed(o.seed, 0, 0)).run();
    return res;
  };
  auto polish_gain = [](SearchOptions o, const annealing::ChainResult& res) {
    o.iterations = 1000000;  // the check's polish budget: a full climb, never cut
    annealing::SearchContext ctx(o, ModuleParams{}, {});
    std::vector<ModuleSpec> cur = res.best;
    Score cur_s = res.score;
    double ttb = 0.0;
    EXPECT_TRUE(annealing::polish(ctx, cur, cur_s, ttb));
    return cur_s.merit - res.score.merit;
  };
  int unpolished_short = 0;
  for (unsigned long long seed = 1; seed <= 12; ++seed) {
    const SearchOptions with = options(true, seed), without = options(false, seed);
    const annealing::ChainResult a = chain_best(with);
    const annealing::ChainResult b = chain_best(without);
    ASSERT_TRUE(a.found && b.found) << "seed " << seed;
    EXPECT_EQ(polish_gain(with, a), 0.0) << "seed " << seed;
    if (polish_gain(without, b) > 0.0) ++unpolished_short;
  }
  EXPECT_GT(unpolished_short, 0) << unpolished_short << " of 12 unpolished chains short of a local optimum";
}

}  // namespace
}  // namespace dodeca::optimize
