// The mixed-integer model (Sections V.A-V.E, Program V.1) against exhaustive enumeration on
// restricted small cases: the same optimum value, and the MIP's configuration re-checked.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "dodeca/config/builtins.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/mip.hpp"
#include "dodeca/optimize/search.hpp"
#include "dodeca/structure/indicators.hpp"
#include "dodeca/structure/load_cases.hpp"
#include "dodeca/tolerances.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

// The MIP's incumbent is re-scored exactly outside the model with the same Lawson bracket as
// the enumeration, so equal optima agree to its tolerance.
constexpr double kSameOptimum = 1e-8;
/// The budget of the tests is Cbc's node count, not the clock, so that they pass on any machine:
/// the time limit is out of reach, the node limit is far above the measured node counts (≤ 100).
constexpr double kNoWallClock = 1e6;
constexpr long long kProofNodes = 5000;
// The model's r at an incumbent inside the cones (to the cut tolerance 1e-7 relative to
// u_max − u_min) against the exact value: r scales with the margins, so the same relative order.
constexpr double kModelVsExact = 1e-6;

/// The lattice points of a configuration's modules, in module order.
std::vector<LatticePoint> positions_of(const Configuration& c) {
  std::vector<LatticePoint> pos;
  for (const auto& m : c.modules()) pos.push_back(m.lattice);
  return pos;
}

void expect_same_optimum(const EnumerationOptions& e, const MipOptions& m, bool must_find) {
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  const MipResult mr = solve_mip(m, ModuleParams{}, [](const Progress& p) {
    std::printf("  mip %.1f s incumbent %g bound %g nodes %lld\n", p.seconds, p.incumbent, p.bound, p.nodes);
  });
  std::printf("enumeration %g (%lld feasible)  mip %s %g bound %g nodes %lld cuts %d\n", en.score.value, en.feasible,
              to_string(mr.status), mr.score.value, mr.bound, mr.nodes, mr.cuts_added);
  std::printf("sites %d rows %d cols %d cone violation %g model %g rejected %d %.2f s msg %s\n", mr.sites, mr.rows, mr.columns, mr.cone_violation, mr.model_value, mr.rejected,
              mr.seconds, mr.message.c_str());
  ASSERT_TRUE(mr.found) << mr.message;
  // The incumbent lies inside every cone (outer approximation exact at the incumbent), so the
  // model's r equals the exact Program III.3 value of the same configuration.
  EXPECT_LE(mr.cone_violation, m.cone_violation);
  EXPECT_NEAR(mr.model_value, mr.score.value, kModelVsExact * mr.score.value);
  // The incumbent, re-scored exactly, never beats the enumerated optimum; where the model's
  // branch and bound completes it finds it.
  EXPECT_LE(mr.score.value, en.score.value * (1.0 + kSameOptimum));
  if (must_find) {
    EXPECT_EQ(mr.status, SolveStatus::kOptimal) << mr.message;
    EXPECT_NEAR(mr.score.value, en.score.value, kSameOptimum * en.score.value);
    EXPECT_NEAR(mr.bound, en.score.value, kModelVsExact * en.score.value);
  }
  // The bound is a valid upper bound on the enumerated optimum.
  EXPECT_GE(mr.bound, en.score.value * (1.0 - kSameOptimum));
  const Verification v = verify(mr.best, ModuleParams{}, Objective::kTorque, m.constraints);
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.dof, m.constraints.dof);
  EXPECT_NEAR(v.value, mr.score.value, 1e-6 * mr.score.value);
}

TEST(Mip, QuadrotorPositionsSpinsOnly4Dof) {
  // 4DOF fixes H = diag(0,0,1,1,1,1), which forces vertical rotors; positions fixed to the
  // rhombus, so the model chooses spins (uniform hover needs balanced yaw).
  const Configuration quad = builtin("quadrotor");
  const std::vector<LatticePoint> pos = positions_of(quad);
  EnumerationOptions e;
  e.modules = 4;
  e.positions = pos;
  e.constraints.dof = 4;
  e.constraints.hover = HoverMode::kUniform;
  e.constraints.allowed_rotors = {geometry::up_direction()};
  MipOptions m;
  m.modules = 4;
  m.sites = pos;
  m.fixed_positions = true;
  m.constraints = e.constraints;
  m.time_limit = kNoWallClock;
  m.node_limit = kProofNodes;
  expect_same_optimum(e, m, true);
}

/// Restricted n = 6: the hexarotor ring, rotors among the three 41.8° directions, no wake,
/// uniform hover input; the enumeration and the MIP (perspective cones or big-M only).
std::pair<EnumerationOptions, MipOptions> ring_of_six(bool perspective, long long node_limit) {
  const std::vector<LatticePoint> ring{{0, 0, 0}, {1, -1, 0}, {2, -1, -1}, {2, 0, -2}, {1, 1, -2}, {0, 1, -1}};
  std::vector<int> tilted;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1) tilted.push_back(d.index);
  EnumerationOptions e;
  e.modules = 6;
  e.positions = ring;
  e.constraints.dof = 6;
  e.constraints.wake = false;
  e.constraints.hover = HoverMode::kUniform;
  e.constraints.allowed_rotors = tilted;
  MipOptions m;
  m.modules = 6;
  m.sites = ring;
  m.fixed_positions = true;
  m.constraints = e.constraints;
  m.perspective = perspective;
  m.time_limit = kNoWallClock;
  m.node_limit = node_limit;
  return {e, m};
}

TEST(Mip, RingOfSixTiltedRotors6Dof) {
  // With the perspective option cones Cbc proves this case optimal in well under a second.
  const auto [e, m] = ring_of_six(true, kProofNodes);
  expect_same_optimum(e, m, true);
}

TEST(Mip, RingOfSixBigMOnlyKeepsAValidBound) {
  // The same case without the perspective cones (big-M |q| <= M_d b only): the relaxation is
  // weak (bound ~22 % above the optimum at the root), but every incumbent and bound stays valid
  // when Cbc stops early (here at a node limit).
  const auto [e, m] = ring_of_six(false, 200);
  expect_same_optimum(e, m, false);
}

TEST(Mip, FourModulesChosenAmongSevenSites4Dof) {
  // Free positions in a small site set: the root and its six neighbours in the same layer (a
  // hexagon). The MIP chooses 3 of the 6 neighbours, vertical rotors (4DOF) and spins with the
  // flow, wake and symmetry rows active; the enumeration runs over every 4-subset containing the
  // root (all connected through it) and every spin assignment.
  const std::vector<LatticePoint> sites = mip_test::hexagon();
  ASSERT_EQ(sites.size(), 7u);
  Constraints k;
  k.dof = 4;
  k.hover = HoverMode::kUniform;
  k.allowed_rotors = {geometry::up_direction()};
  long long feasible = 0;
  const double best = mip_test::hexagon_optimum(k, &feasible);
  ASSERT_GT(best, 0.0);
  MipOptions m;
  m.modules = 4;
  m.sites = sites;
  m.constraints = k;
  m.time_limit = kNoWallClock;
  m.node_limit = kProofNodes;
  const MipResult mr = solve_mip(m);
  std::printf("enumeration %g (%lld feasible)  mip %s %g bound %g nodes %lld %.2f s\n", best, feasible,
              to_string(mr.status), mr.score.value, mr.bound, mr.nodes, mr.seconds);
  ASSERT_TRUE(mr.found) << mr.message;
  EXPECT_EQ(mr.status, SolveStatus::kOptimal) << mr.message;
  EXPECT_NEAR(mr.score.value, best, kSameOptimum * best);
  EXPECT_LE(mr.cone_violation, m.cone_violation);
  EXPECT_NEAR(mr.model_value, mr.score.value, kModelVsExact * mr.score.value);
  const Verification v = verify(mr.best, ModuleParams{}, Objective::kTorque, k);
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.dof, 4);
  EXPECT_NEAR(v.value, mr.score.value, 1e-6 * mr.score.value);
}

TEST(Mip, WarmStartIsPlacedAndKept) {
  // The enumerated optimum of the ring case, translated, as the start: it is re-placed with a
  // module at the root, its model value (LP with its binaries fixed, cut into the cones) equals
  // its exact value, and Cbc keeps it and proves it optimal.
  auto [e, m] = ring_of_six(true, kProofNodes);
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  std::vector<ModuleSpec> start = en.best;
  for (auto& x : start) x.lattice = LatticePoint{x.lattice[0] - 2, x.lattice[1] + 1, x.lattice[2] + 1};
  m.start = start;
  const MipResult r = solve_mip(m);
  std::printf("%s | %s %g bound %g\n", r.start_message.c_str(), to_string(r.status), r.score.value, r.bound);
  EXPECT_TRUE(r.start_used) << r.start_message;
  EXPECT_NEAR(r.start_model_value, en.score.value, kModelVsExact * en.score.value);
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.score.value, en.score.value, kSameOptimum * en.score.value);
  // A suboptimal start (spins flipped, positions rotated by 120° about z): its model value is
  // its own exact value, and Cbc still ends at the optimum.
  std::vector<ModuleSpec> other = en.best;
  for (auto& x : other) {
    x.lattice = geometry::rotate_120_about_z(x.lattice);
    x.spin = x.spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
  }
  const Score os = score(other, ModuleParams{}, Objective::kTorque, e.constraints);
  if (os.feasible) {
    m.start = other;
    const MipResult r2 = solve_mip(m);
    std::printf("%s | exact %g | %s %g\n", r2.start_message.c_str(), os.value, to_string(r2.status), r2.score.value);
    EXPECT_TRUE(r2.start_used) << r2.start_message;
    EXPECT_NEAR(r2.start_model_value, os.value, kModelVsExact * os.value);
    EXPECT_NEAR(r2.score.value, en.score.value, kSameOptimum * en.score.value);
  }
  // A start that cannot be placed (outside the site set) is skipped with the reason.
  const int tilted = e.constraints.allowed_rotors[0];
  m.start = std::vector<ModuleSpec>{{{0, 0, 0}, tilted, Spin::kCW}, {{4, 0, 0}, tilted, Spin::kCW}};
  const MipResult bad = solve_mip(m);
  EXPECT_FALSE(bad.start_used);
  EXPECT_EQ(bad.start_message, "start: no module can be the root with all modules inside the 6 sites");
}

TEST(Mip, SymmetricStartHoversUniformly) {
  // C3v-symmetric samples: the returned configuration is invariant under the permutations of
  // the cubic coordinates (as a set of positions), has a uniform hover input (scored with
  // HoverMode::kUniform: feasible), 6DOF, no wake violation, and its value is unchanged by the
  // 120° rotation about z (rotated positions and rotors).
  MipOptions m;
  m.modules = 6;
  m.constraints.dof = 6;
  std::string note;
  const auto st = symmetric_start(m, ModuleParams{}, 1.0, 7, &note);
  ASSERT_TRUE(st.has_value()) << note;
  EXPECT_EQ(st->size(), 6u);
  std::set<LatticePoint> pts;
  for (const auto& x : *st) pts.insert(x.lattice);
  for (const auto& p : pts) {
    EXPECT_TRUE(pts.count(LatticePoint{p[1], p[0], p[2]})) << "mirror image missing";
    EXPECT_TRUE(pts.count(geometry::rotate_120_about_z(p))) << "rotated image missing";
  }
  Constraints k = m.constraints;
  k.hover = HoverMode::kUniform;
  const Score s = score(*st, ModuleParams{}, Objective::kTorque, k);
  ASSERT_TRUE(s.feasible) << s.reason;
  EXPECT_EQ(s.dof, 6);
  EXPECT_NE(note.find("symmetric start: best of"), std::string::npos) << note;
  // n not a multiple of the orbit size 6: no symmetric start.
  m.modules = 8;
  EXPECT_FALSE(symmetric_start(m, ModuleParams{}, 0.1, 7, &note).has_value());
  EXPECT_EQ(note, "no symmetric start: n = 8 is not a multiple of 6");
}

TEST(Mip, InfeasibleAndBadOptions) {
  MipOptions m;
  m.modules = 3;
  m.constraints.dof = 6;
  const MipResult r = solve_mip(m);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_EQ(r.message, "6DOF needs at least 6 modules (rank M_tt <= n), got 3");
  m.objective = Objective::kSigma1;
  try {
    (void)solve_mip(m);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--method mip: objective 'sigma1' is not in the mixed-integer model (only torque, Program V.1); use --method search");
  }
}

// ---- Structural constraint, eqs. (40)-(44) ----

/// Eigenvalues of a symmetric matrix, ascending.
VectorX eigenvalues(const MatrixX& K) { return Eigen::SelfAdjointEigenSolver<MatrixX>(K, Eigen::EigenvaluesOnly).eigenvalues(); }

TEST(MipStructure, ExtendedJointListStiffnessAndHoverLoadMatchTheStructureLibrary) {
  // The ring-of-six optimum (tilted rotors, uniform hover input): placed in the 7-site hexagon's
  // extended joint list J_V, Σ_x k_x restricted to the occupied joints has the spectrum of the
  // structure library's K of the configuration (same frame up to joint permutation), the hover
  // load c is self-equilibrated, has the norm of module_joint_loads' P, and ‖K⁺c‖ by a dense SVD
  // pseudo-inverse on J_V equals uniform_hover_deflection (sparse Cholesky on the library frame).
  const auto [e, m] = ring_of_six(true, kProofNodes);
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  const ModuleParams params;
  // Sites: the ring plus an unoccupied extra site (so J_V has joints outside the configuration).
  std::vector<LatticePoint> sites = *m.sites;
  sites.push_back({1, 0, -1});
  const ExtendedJointList ext = extended_joint_list(sites, params);
  std::vector<std::optional<ModuleSpec>> placement(sites.size());
  std::vector<int> occupied;
  double sum_z = 0.0;
  for (const auto& x : en.best) {
    const auto s = static_cast<std::size_t>(std::find(sites.begin(), sites.end(), x.lattice) - sites.begin());
    ASSERT_LT(s, sites.size());
    placement[s] = x;
    occupied.push_back(static_cast<int>(s));
    sum_z += geometry::rotor_directions()[static_cast<std::size_t>(x.rotor)].eta.z();
  }
  const double ubar = 6 * params.mass_kg * kGravity / (params.thrust_coefficient_n * sum_z);
  const MatrixX K = MatrixX(placed_stiffness(ext, occupied));
  const VectorX c = hover_load(ext, placement, params, ubar);
  // Occupied joints of J_V.
  std::vector<int> used;
  for (int s : occupied)
    for (int j : ext.site_joints[static_cast<std::size_t>(s)]) used.push_back(j);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  const Configuration config = Configuration::create("ring", en.best, params);
  const auto fa = structure::make_frame_analysis(config);
  ASSERT_TRUE(fa->ok());
  ASSERT_EQ(static_cast<int>(used.size()), fa->num_joints());
  const auto nu = static_cast<Eigen::Index>(6 * used.size());
  MatrixX Ku(nu, nu);
  VectorX cu(nu);
  for (std::size_t a = 0; a < used.size(); ++a) {
    cu.segment<6>(static_cast<Eigen::Index>(6 * a)) = c.segment<6>(6 * used[a]);
    for (std::size_t b = 0; b < used.size(); ++b)
      Ku.block<6, 6>(static_cast<Eigen::Index>(6 * a), static_cast<Eigen::Index>(6 * b)) = K.block<6, 6>(6 * used[a], 6 * used[b]);
  }
  // K vanishes outside the occupied joints, c too.
  EXPECT_NEAR(K.squaredNorm(), Ku.squaredNorm(), 1e-12 * K.squaredNorm());
  EXPECT_NEAR(c.squaredNorm(), cu.squaredNorm(), 1e-12 * c.squaredNorm());
  const VectorX ev = eigenvalues(Ku), ev_lib = eigenvalues(MatrixX(fa->stiffness()));
  EXPECT_LE((ev - ev_lib).cwiseAbs().maxCoeff(), 1e-9 * ev_lib.cwiseAbs().maxCoeff());
  // Equilibrium of c (net force and net moment about the origin, metres).
  Vector3 force = Vector3::Zero(), moment = Vector3::Zero();
  for (std::size_t j = 0; j < ext.joints_m.size(); ++j) {
    const Vector3 f = c.segment<3>(static_cast<Eigen::Index>(6 * j));
    force += f;
    moment += ext.joints_m[j].cross(f) + c.segment<3>(static_cast<Eigen::Index>(6 * j + 3));
  }
  const double scale = params.mass_kg * kGravity;
  EXPECT_LT(force.norm(), 1e-9 * scale);
  EXPECT_LT(moment.norm(), 1e-9 * scale * params.inradius_m);
  EXPECT_GT(c.norm(), 0.1 * scale);  // not trivially zero: tilted rotors load the frame
  // Same load as the structure library's (up to permutation).
  const VectorX P = structure::module_joint_loads(config, fa->frame(), VectorX::Constant(6, ubar));
  EXPECT_NEAR(c.norm(), P.norm(), 1e-12 * P.norm());
  // ‖K⁺c‖ by a dense pseudo-inverse (SVD, rank threshold tol::kRankRelative) on J_V.
  Eigen::BDCSVD<MatrixX> svd(Ku, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(tol::kRankRelative);
  EXPECT_EQ(svd.rank(), nu - 6);  // free-floating: null(K) = the 6 rigid modes
  const double dense = svd.solve(cu).norm();
  const double lib = uniform_hover_deflection(en.best, params);
  std::printf("ring optimum: hover deflection %.6e m (dense on J_V %.6e), |c| %.4g N, joints %zu of %zu\n", lib, dense,
              c.norm(), used.size(), ext.joints_m.size());
  EXPECT_NEAR(dense, lib, 1e-8 * lib);
}

/// Every feasible configuration (uniform hover input) with the given fixed positions, rotors among
/// `rotors`, all spins: its exact value and hover deflection by the structure library.
struct Candidate {
  double value;
  double deflection;
};
std::vector<Candidate> fixed_position_candidates(const std::vector<LatticePoint>& pos, const std::vector<int>& rotors,
                                                 const Constraints& k) {
  std::vector<Candidate> all;
  const auto n = pos.size();
  long long combos = 1;
  for (std::size_t i = 0; i < n; ++i) combos *= static_cast<long long>(2 * rotors.size());
  for (long long code = 0; code < combos; ++code) {
    std::vector<ModuleSpec> mods;
    long long c = code;
    for (std::size_t i = 0; i < n; ++i) {
      const auto opt = static_cast<std::size_t>(c % static_cast<long long>(2 * rotors.size()));
      c /= static_cast<long long>(2 * rotors.size());
      mods.push_back({pos[i], rotors[opt / 2], opt % 2 ? Spin::kCCW : Spin::kCW});
    }
    const Score sc = score(mods, ModuleParams{}, Objective::kTorque, k);
    if (sc.feasible) all.push_back({sc.value, uniform_hover_deflection(mods, ModuleParams{})});
  }
  return all;
}

TEST(MipStructure, RingOfSixMatchesEnumerationWithTheDeflectionBound) {
  // The restricted n = 6 case (hexarotor ring, the three 41.8° rotors, 6DOF, uniform hover): the
  // positions are fixed, so K is too, but the hover load depends on rotors and spins. λ is put
  // halfway between the least deflection of the unconstrained optima and the next smaller one:
  // the MIP's optimum must be the best enumerated configuration with ‖K⁺c‖ ≤ λ.
  auto [e, m] = ring_of_six(true, kProofNodes);
  const std::vector<Candidate> all = fixed_position_candidates(*m.sites, e.constraints.allowed_rotors, e.constraints);
  ASSERT_FALSE(all.empty());
  double best = 0.0;
  for (const auto& c : all) best = std::max(best, c.value);
  double d_opt = std::numeric_limits<double>::infinity(), d_min = d_opt;
  for (const auto& c : all) {
    d_min = std::min(d_min, c.deflection);
    if (c.value >= best * (1.0 - kSameOptimum)) d_opt = std::min(d_opt, c.deflection);
  }
  double d_below = 0.0;
  for (const auto& c : all)
    if (c.deflection < d_opt * (1.0 - 1e-3)) d_below = std::max(d_below, c.deflection);
  ASSERT_GT(d_below, 0.0) << "the unconstrained optimum is the stiffest configuration";
  const double lambda = 0.5 * (d_below + d_opt);
  double best_ok = 0.0;
  for (const auto& c : all)
    if (c.deflection <= lambda) best_ok = std::max(best_ok, c.value);
  std::printf("%zu feasible; optimum %.6g (deflection %.6e m); lambda %.6e: best %.6g; least deflection %.6e\n",
              all.size(), best, d_opt, lambda, best_ok, d_min);
  m.max_hover_deflection = lambda;
  const MipResult r = solve_mip(m);
  std::printf("mip %s %.6g bound %.6g nodes %lld cuts %d rows %d cols %d %.2f s; deflection %.8e (model %.8e) %s\n",
              to_string(r.status), r.score.value, r.bound, r.nodes, r.cuts_added, r.rows, r.columns, r.seconds,
              r.hover_deflection, r.model_hover_deflection, r.message.c_str());
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.score.value, best_ok, kSameOptimum * best_ok);
  EXPECT_LT(best_ok, best * (1.0 - kSameOptimum));  // the constraint is active
  ASSERT_TRUE(r.has_hover_deflection);
  EXPECT_LE(r.hover_deflection, lambda * (1.0 + 1e-6));
  EXPECT_NEAR(r.model_hover_deflection, r.hover_deflection, 1e-6 * r.hover_deflection);
  EXPECT_NEAR(r.hover_deflection, uniform_hover_deflection(r.best, ModuleParams{}), 1e-12 * r.hover_deflection);
}

TEST(MipStructure, RhombusBelowEveryDeflectionIsInfeasible) {
  // The 4-module rhombus, 4DOF, vertical rotors (only spins vary): with λ below the least hover
  // deflection of every feasible configuration the model is infeasible; with λ just above it
  // the MIP proves the optimum, whose deflection is that least one.
  const Configuration quad = builtin("quadrotor");
  const std::vector<LatticePoint> pos = positions_of(quad);
  Constraints k;
  k.dof = 4;
  k.hover = HoverMode::kUniform;
  k.allowed_rotors = {geometry::up_direction()};
  const std::vector<Candidate> all = fixed_position_candidates(pos, k.allowed_rotors, k);
  ASSERT_FALSE(all.empty());
  double d_min = std::numeric_limits<double>::infinity(), v_stiff = 0.0;
  for (const auto& c : all)
    if (c.deflection < d_min * (1.0 - 1e-9) || (c.deflection <= d_min * (1.0 + 1e-9) && c.value > v_stiff)) {
      d_min = std::min(d_min, c.deflection);
      v_stiff = c.value;
    }
  MipOptions m;
  m.modules = 4;
  m.sites = pos;
  m.fixed_positions = true;
  m.constraints = k;
  m.time_limit = kNoWallClock;
  m.node_limit = kProofNodes;
  m.max_hover_deflection = 0.5 * d_min;
  const MipResult none = solve_mip(m);
  std::printf("%zu feasible, least deflection %.6e m; lambda %.3e: %s %.2f s nodes %lld rows %d cols %d\n", all.size(),
              d_min, m.max_hover_deflection, to_string(none.status), none.seconds, none.nodes, none.rows, none.columns);
  EXPECT_EQ(none.status, SolveStatus::kInfeasible) << none.message;
  EXPECT_FALSE(none.found);
  m.max_hover_deflection = d_min * (1.0 + 1e-3);
  const MipResult r = solve_mip(m);
  std::printf("lambda %.6e: %s %.6g %.2f s nodes %lld deflection %.8e model %.8e\n", m.max_hover_deflection,
              to_string(r.status), r.score.value, r.seconds, r.nodes, r.hover_deflection, r.model_hover_deflection);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.hover_deflection, d_min, 1e-9 * d_min);
  EXPECT_NEAR(r.model_hover_deflection, r.hover_deflection, 1e-6 * r.hover_deflection);
  EXPECT_NEAR(r.score.value, v_stiff, kSameOptimum * v_stiff);
  // Warm starts: the optimum is kept as a start under the same λ, and skipped (with its
  // deflection in the message) when λ is below its deflection.
  m.start = r.best;
  const MipResult kept = solve_mip(m);
  EXPECT_TRUE(kept.start_used) << kept.start_message;
  EXPECT_EQ(kept.status, SolveStatus::kOptimal) << kept.message;
  m.max_hover_deflection = 0.5 * d_min;
  const MipResult skipped = solve_mip(m);
  EXPECT_FALSE(skipped.start_used);
  std::ostringstream why;
  why << "start: its hover deflection " << d_min << " m exceeds max_hover_deflection " << 0.5 * d_min << " m";
  EXPECT_EQ(skipped.start_message, why.str());
  EXPECT_EQ(skipped.status, SolveStatus::kInfeasible) << skipped.message;
}

TEST(MipStructure, FourOfFiveFreeSitesBelowEveryDeflectionIsInfeasible) {
  // Free positions (the big-M copies of ŵ, K = Σ χ_x k_x varies with the placement): the rhombus
  // sites plus one more in-layer neighbour of the root, 4 modules, 4DOF, vertical rotors. The
  // enumeration over the 4 placements containing the root and all spins gives every feasible
  // configuration's deflection; with λ below all of them Cbc proves the model infeasible (every
  // integral node is cut by the exact tangent at K⁺c).
  const Configuration quad = builtin("quadrotor");
  std::vector<LatticePoint> sites = positions_of(quad);
  sites.push_back({-1, 1, 0});
  Constraints k;
  k.dof = 4;
  k.hover = HoverMode::kUniform;
  k.allowed_rotors = {geometry::up_direction()};
  const auto root = static_cast<std::size_t>(std::find(sites.begin(), sites.end(), LatticePoint{0, 0, 0}) - sites.begin());
  ASSERT_LT(root, sites.size());
  double d_min = std::numeric_limits<double>::infinity();
  std::size_t feasible = 0;
  for (std::size_t skip = 0; skip < sites.size(); ++skip) {
    if (skip == root) continue;
    std::vector<LatticePoint> pos;
    for (std::size_t i = 0; i < sites.size(); ++i)
      if (i != skip) pos.push_back(sites[i]);
    for (const auto& c : fixed_position_candidates(pos, k.allowed_rotors, k)) {
      d_min = std::min(d_min, c.deflection);
      ++feasible;
    }
  }
  ASSERT_GT(feasible, 0u);
  MipOptions m;
  m.modules = 4;
  m.sites = sites;
  m.constraints = k;
  m.time_limit = kNoWallClock;
  m.node_limit = kProofNodes;
  m.max_hover_deflection = 0.5 * d_min;
  const MipResult r = solve_mip(m);
  std::printf("%zu feasible, least deflection %.6e m; lambda %.3e: %s %.2f s nodes %lld cuts %d rows %d cols %d\n",
              feasible, d_min, m.max_hover_deflection, to_string(r.status), r.seconds, r.nodes, r.cuts_added, r.rows,
              r.columns);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
  EXPECT_FALSE(r.found);
}

TEST(MipStructure, BadDeflectionBound) {
  MipOptions m;
  m.modules = 4;
  m.constraints.dof = 4;
  for (double bad : {-1e-3, std::nan("")}) {
    m.max_hover_deflection = bad;
    try {
      (void)solve_mip(m);
      ADD_FAILURE() << "expected InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("max_hover_deflection: must be finite and >= 0 (metres, 0 = off), got ", 0), 0u)
          << e.what();
    }
  }
  m.max_hover_deflection = -0.5;
  EXPECT_EQ(m.validate(), "max_hover_deflection: must be finite and >= 0 (metres, 0 = off), got -0.5");
}

}  // namespace
}  // namespace dodeca::optimize

namespace dodeca::optimize {
namespace {

TEST(MipCertified, SearchNeverExceedsACertifiedOptimum) {
  // 4 modules, 4DOF (vertical rotors), wake exclusion, uniform hover input, sites G_1: Cbc proves
  // the optimum within a node budget (status optimal, gap <= 1e-6, re-checked). The search under
  // the same restriction, free to use any lattice site, must not exceed it (its optimum, the
  // rhombus, lies in G_1).
  MipOptions m;
  m.modules = 4;
  m.constraints.dof = 4;
  m.constraints.hover = HoverMode::kUniform;
  m.constraints.allowed_rotors = {geometry::up_direction()};
  m.graph_radius = 1;
  m.time_limit = kNoWallClock;
  m.node_limit = kProofNodes;
  const MipResult mr = solve_mip(m);
  ASSERT_EQ(mr.status, SolveStatus::kOptimal) << mr.message;
  EXPECT_LE(mr.gap, 1e-6);
  const Verification v = verify(mr.best, ModuleParams{}, Objective::kTorque, m.constraints);
  EXPECT_TRUE(v.valid);
  EXPECT_NEAR(v.value, mr.score.value, 1e-6 * mr.score.value);
  for (unsigned long long seed : {1ULL, 2ULL, 3ULL}) {
    SearchOptions s;
    s.modules = 4;
    s.constraints = m.constraints;
    s.threads = 1;
    s.iterations = 2000;
    s.seed = seed;
    const SearchResult r = search(s);
    ASSERT_FALSE(r.best.empty()) << r.message;
    EXPECT_LE(r.score.value, mr.bound * (1.0 + kSameOptimum)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace dodeca::optimize
