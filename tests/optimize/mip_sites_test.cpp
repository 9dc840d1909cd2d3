// Candidate sites and rotor options of the mixed-integer model (Section V.A, Definition V.2,
// Fact V.1).

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "optimize/mip/sites.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

TEST(MipSites, GraphSitesFollowTheFccCoordinationSequence) {
  // |G_k| = 1 + Σ_{i ≤ k} (10 i² + 2) (the fcc lattice's coordination sequence 12, 42, 92, OEIS
  // A005901): 1, 13, 55, 147. Every point is within k hops of the root (Definition V.2).
  const std::array<std::size_t, 4> expected{1, 13, 55, 147};
  for (int k = 0; k < 4; ++k) {
    const auto V = graph_sites(k);
    EXPECT_EQ(V.size(), expected[static_cast<std::size_t>(k)]) << k;
    EXPECT_TRUE(std::is_sorted(V.begin(), V.end()));
    EXPECT_TRUE(std::binary_search(V.begin(), V.end(), LatticePoint{0, 0, 0}));
  }
  // G_1 \ {0} is the neighbour set.
  const auto V1 = graph_sites(1);
  for (const auto& d : geometry::neighbour_offsets()) EXPECT_TRUE(std::binary_search(V1.begin(), V1.end(), d));
}

TEST(MipSites, DefaultRadiusIsHalfTheModulesAndLayersRestrict) {
  MipOptions o;
  o.modules = 5;  // Fact V.1: G_{⌊5/2⌋} = G_2
  EXPECT_EQ(mip::candidate_sites(o).points.size(), graph_sites(2).size());
  o.constraints.max_layers = 1;  // one layer: only the root's
  const mip::SiteSet one = mip::candidate_sites(o);
  for (const auto& p : one.points) EXPECT_EQ(geometry::layer_of(p), 0);
  std::size_t in_layer = 0;
  for (const auto& p : graph_sites(2)) in_layer += geometry::layer_of(p) == 0;
  EXPECT_EQ(one.points.size(), in_layer);
  EXPECT_EQ(one.points[static_cast<std::size_t>(one.root)], (LatticePoint{0, 0, 0}));
  o.constraints.max_layers = 0;
  o.max_sites = 20;
  try {
    (void)mip::candidate_sites(o);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--method mip: 55 sites exceed max_sites = 20 (lower the graph radius)");
  }
}

TEST(MipSites, AStartOutsideTheGraphExtendsItInvariantly) {
  // A straight chain of 4 along one offset does not fit G_1 for any root; the sites are extended
  // by its positions around its central module and their 120° rotations.
  const LatticePoint d = geometry::neighbour_offsets()[0];
  std::vector<ModuleSpec> chain;
  for (int i = 0; i < 4; ++i) chain.push_back({{i * d[0], i * d[1], i * d[2]}, geometry::up_direction(), Spin::kCW});
  MipOptions o;
  o.modules = 4;
  o.graph_radius = 1;
  EXPECT_FALSE(mip::start_fits(chain, graph_sites(1)));
  EXPECT_TRUE(mip::start_fits(chain, graph_sites(2)));
  o.start = chain;
  const mip::SiteSet s = mip::candidate_sites(o);
  EXPECT_TRUE(mip::start_fits(chain, s.points));
  const std::set<LatticePoint> V(s.points.begin(), s.points.end());
  for (const auto& p : s.points) EXPECT_TRUE(V.count(geometry::rotate_120_about_z(p)));
  const std::size_t added = s.points.size() - graph_sites(1).size();
  EXPECT_GT(added, 0u);
  EXPECT_EQ(s.note, "sites G_k extended by " + std::to_string(added) + " points of the start; ");
  // Given sites are never extended.
  o.sites = graph_sites(1);
  EXPECT_EQ(mip::candidate_sites(o).points.size(), graph_sites(1).size());
  EXPECT_TRUE(mip::candidate_sites(o).note.empty());
}

TEST(MipSites, RotorsFor4DofAreVertical) {
  Constraints c;
  EXPECT_EQ(mip::candidate_rotors(c), upward_rotors());
  c.dof = 4;
  EXPECT_EQ(mip::candidate_rotors(c), std::vector<int>{geometry::up_direction()});
  int tilted = -1;
  for (const auto& r : geometry::rotor_directions())
    if (r.tilt_group == 1 && tilted < 0) tilted = r.index;
  c.allowed_rotors = {tilted};
  EXPECT_TRUE(mip::candidate_rotors(c).empty());
}

}  // namespace
}  // namespace dodeca::optimize
