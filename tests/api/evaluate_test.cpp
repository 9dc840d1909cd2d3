// The live-panel evaluation: each part checked against the library route it summarises (the
// allocate entry point with Ipopt for Program III.2, wake_violations for the feasible rotors,
// with_module for the free sites) and against invariance under lattice translation.

#include <gtest/gtest.h>

#include <algorithm>

#include "dodeca/api/allocate.hpp"
#include "dodeca/api/evaluate.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

using geometry::operator+;

TEST(ApiEvaluate, ModelIsTheInfoObjectAndSphereMatchesIpopt) {
  for (const char* name : {"hexarotor-6dof", "tetra-quad", "array-4x4"}) {
    const Configuration c = builtin(name);
    const EvaluateReport r = evaluate(c);
    const auto j = to_json(r);
    EXPECT_TRUE(j["valid"].get<bool>());
    EXPECT_TRUE(j["error"].is_null());
    EXPECT_EQ(j["info"], to_json(info(c))) << name;
    ASSERT_TRUE(r.authority.available) << name;
    // Program III.2 by Ipopt through the allocate entry point: the Lawson bracket contains it.
    AllocateRequest q;
    q.method = "sphere";
    q.global_authority = false;
    const double ipopt = allocate(c, q).summary.radius;
    // Ipopt stops within its tolerance 1e-10 (relative) of the optimum.
    EXPECT_TRUE(r.authority.sphere_converged) << name;
    EXPECT_LE(r.authority.sphere_radius, ipopt * (1.0 + 1e-8)) << name;
    EXPECT_GE(r.authority.sphere_upper, ipopt * (1.0 - 1e-8)) << name;
    EXPECT_LE(r.authority.sphere_upper - r.authority.sphere_radius, kEvaluateSphereTolerance * r.authority.sphere_upper);
    // C = M_tt⁺ is proper, so the optimum is at least its radius.
    EXPECT_GE(r.authority.sphere_radius, r.authority.pinv_radius * (1.0 - 1e-9)) << name;
    q.method = "pinv";
    EXPECT_EQ(j["authority"]["pinv"]["tz"], authority_json(allocate(c, q).summary.authority)["tz"]);
  }
}

TEST(ApiEvaluate, InvalidConfigurationGivesTheParserMessageAndPath) {
  nlohmann::json cfg = config_to_json(builtin("quadrotor"));
  cfg["modules"][1]["lattice"] = {1, 0, 0};  // odd parity
  std::string expected;
  try {
    (void)config_from_json(cfg);
  } catch (const InputError& e) {
    expected = e.what();
  }
  const EvaluateReport r = evaluate(cfg);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.error, expected);
  EXPECT_EQ(r.error_path, "modules[1].lattice");
  const auto j = to_json(r);
  EXPECT_EQ(j["error"]["message"].get<std::string>(), expected);
  EXPECT_FALSE(j.contains("info"));

  cfg = config_to_json(builtin("quadrotor"));
  cfg["modules"][3]["lattice"] = {6, 6, 0};  // disconnected
  EXPECT_EQ(evaluate(cfg).error_path, "modules");
  cfg = config_to_json(builtin("quadrotor"));
  cfg["module"]["tube"]["wall_m"] = "thick";
  EXPECT_EQ(evaluate(cfg).error_path, "module.tube.wall_m");
}

TEST(ApiEvaluate, JsonPathOfMessages) {
  EXPECT_EQ(json_path_of("modules[3].rotor: no direction of H within 0.5 deg"), "modules[3].rotor");
  EXPECT_EQ(json_path_of("version: expected 1, got 2"), "version");
  EXPECT_EQ(json_path_of("configuration: expected an object"), "configuration");
  EXPECT_EQ(json_path_of("the file is empty"), "");
  EXPECT_EQ(json_path_of("modules[x]: bad"), "");
}

TEST(ApiEvaluate, FeasibleRotorsAreThoseWithoutWakeConflict) {
  // Independent route: add the module and ask wake_violations for a pair involving it.
  const auto& H = geometry::rotor_directions();
  for (const char* name : {"tetra-quad", "hexarotor", "tetra-deca"}) {
    const Configuration c = builtin(name);
    const EvaluateReport r = evaluate(c);
    ASSERT_FALSE(r.sites.empty());
    int feasible = 0, infeasible = 0;
    for (const FreeSite& s : r.sites) {
      for (const auto& d : H) {
        std::vector<ModuleSpec> m = c.modules();
        m.push_back({s.lattice, d.index, Spin::kCW});
        const int added = c.size();
        const auto pairs = optimize::wake_violations(m, c.params(), optimize::kWakeDiscRadius);
        const bool conflict = std::any_of(pairs.begin(), pairs.end(),
                                          [&](const auto& p) { return p[0] == added || p[1] == added; });
        const bool listed = std::binary_search(s.rotors.begin(), s.rotors.end(), d.index);
        EXPECT_EQ(listed, !conflict) << name << " site " << s.lattice[0] << "," << s.lattice[1] << "," << s.lattice[2]
                                     << " rotor " << d.index;
        (listed ? feasible : infeasible) += 1;
      }
      for (int y : s.in_wake_of) EXPECT_TRUE(optimize::in_wake(geometry::lattice_to_body(s.lattice) * c.params().inradius_m,
                                                               geometry::lattice_to_body(c.modules()[static_cast<std::size_t>(y)].lattice) *
                                                                   c.params().inradius_m,
                                                               c.rotor(y), optimize::kWakeDiscRadius));
    }
    // Both outcomes occur, so the comparison above is not vacuous (an upward rotor puts every
    // module below it in its wake).
    EXPECT_GT(feasible, 0) << name;
    EXPECT_GT(infeasible, 0) << name;
  }
}

TEST(ApiEvaluate, ModuleRotorsAreThoseWithoutWakeConflictForThatModule) {
  // Independent route: give module i rotor d and ask wake_violations for a pair involving i.
  const Configuration c = builtin("tetra-deca");
  const EvaluateReport r = evaluate(c);
  ASSERT_EQ(r.module_rotors.size(), static_cast<std::size_t>(c.size()));
  for (int i = 0; i < c.size(); ++i)
    for (const auto& d : geometry::rotor_directions()) {
      std::vector<ModuleSpec> m = c.modules();
      m[static_cast<std::size_t>(i)].rotor = d.index;
      const auto pairs = optimize::wake_violations(m, c.params(), optimize::kWakeDiscRadius);
      const bool conflict = std::any_of(pairs.begin(), pairs.end(), [&](const auto& p) { return p[0] == i || p[1] == i; });
      const auto& list = r.module_rotors[static_cast<std::size_t>(i)];
      EXPECT_EQ(std::binary_search(list.begin(), list.end(), d.index), !conflict) << "module " << i << " rotor " << d.index;
    }
}

TEST(ApiEvaluate, FreeSitesAreExactlyTheValidAdditions) {
  const Configuration c = builtin("tetra-quad");
  const EvaluateReport r = evaluate(c);
  // Every neighbour of a module that is not occupied is a site, and with_module accepts it.
  std::vector<LatticePoint> expected;
  for (const auto& m : c.modules())
    for (const auto& o : geometry::neighbour_offsets()) {
      const LatticePoint q = m.lattice + o;
      const bool occupied = std::any_of(c.modules().begin(), c.modules().end(), [&](const auto& x) { return x.lattice == q; });
      if (!occupied && std::find(expected.begin(), expected.end(), q) == expected.end()) expected.push_back(q);
    }
  ASSERT_EQ(r.sites.size(), expected.size());
  for (const FreeSite& s : r.sites) {
    EXPECT_NE(std::find(expected.begin(), expected.end(), s.lattice), expected.end());
    const Configuration bigger = c.with_module({s.lattice, geometry::up_direction(), Spin::kCW});
    EXPECT_EQ(bigger.size(), c.size() + 1);
    // The site's layer uses the same origin as the modules' layers.
    const int lowest = std::min(0, s.layer);
    EXPECT_EQ(bigger.layer(c.size()), s.layer - lowest);
  }
}

TEST(ApiEvaluate, InvariantUnderLatticeTranslation) {
  // Positions are centred, so a translated vehicle has the same panel: same sites (shifted),
  // same rotors, same positions in metres, same authority.
  const Configuration c = builtin("tetra-quad");
  const LatticePoint d{2, -2, 4};
  const EvaluateReport a = evaluate(c), b = evaluate(c.translated(d));
  ASSERT_EQ(a.sites.size(), b.sites.size());
  for (std::size_t k = 0; k < a.sites.size(); ++k) {
    const auto it = std::find_if(b.sites.begin(), b.sites.end(), [&](const FreeSite& s) { return s.lattice == a.sites[k].lattice + d; });
    ASSERT_NE(it, b.sites.end());
    EXPECT_EQ(it->rotors, a.sites[k].rotors);
    EXPECT_EQ(it->in_wake_of, a.sites[k].in_wake_of);
    EXPECT_EQ(it->layer, a.sites[k].layer);
    EXPECT_LT((it->position_m - a.sites[k].position_m).norm(), 1e-12);
  }
  EXPECT_EQ(a.wake, b.wake);
  EXPECT_NEAR(a.authority.sphere_radius, b.authority.sphere_radius, 1e-9 * a.authority.sphere_radius);
}

TEST(ApiEvaluate, WakeConflictsAndOverlapsAreTheLibraryLists) {
  // The lists are the libraries' own, the overlaps at the panel's coarser polygon within its
  // stated accuracy of the default one.
  const Configuration c = builtin("tetra-deca");
  const EvaluateReport r = evaluate(c);
  EXPECT_EQ(r.wake, optimize::wake_violations(c.modules(), c.params(), optimize::kWakeDiscRadius));
  render::OverlapOptions oo;
  oo.segments = kEvaluateOverlapSegments;
  const auto ov = render::rotor_overlaps(c, oo);
  ASSERT_EQ(r.overlaps.size(), ov.size());
  ASSERT_FALSE(ov.empty());  // the tetrahedra stack rotors above one another (fig. 17)
  const auto fine = render::rotor_overlaps(c);
  ASSERT_EQ(fine.size(), ov.size());
  for (std::size_t k = 0; k < ov.size(); ++k)  // 64 segments: the stated 1.6e-3 relative, twice for margin
    EXPECT_NEAR(r.overlaps[k].fraction, fine[k].fraction, 3.2e-3 * fine[k].fraction + 1e-6);
  const auto j = to_json(r);
  EXPECT_EQ(j["wake_conflicts"].size(), r.wake.size());
  EXPECT_EQ(j["rotor_overlaps"].size(), r.overlaps.size());
}

TEST(ApiEvaluate, NoHoverMeansNoAuthorityWithTheReason) {
  nlohmann::json cfg = config_to_json(builtin("quadrotor"));
  for (auto& m : cfg["modules"]) m["rotor"] = "down";
  const EvaluateReport r = evaluate(cfg);
  ASSERT_TRUE(r.valid);
  EXPECT_FALSE(r.info->summary.hover.feasible);
  EXPECT_FALSE(r.authority.available);
  EXPECT_FALSE(r.authority.message.empty());
  const auto j = to_json(r);
  EXPECT_TRUE(j["authority"]["pinv"].is_null());
  EXPECT_FALSE(j["info"]["hover_feasible"].get<bool>());
}

TEST(ApiEvaluate, BadRequestNamesTheField) {
  EvaluateRequest q;
  q.overlap_segments = 3;
  try {
    (void)evaluate(builtin("quadrotor"), q);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "overlap_segments: expected 8..4096, got 3");
  }
}

}  // namespace
}  // namespace dodeca::api
