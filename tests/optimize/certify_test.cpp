// The certified branch and bound: against exhaustive enumeration (a different method), the search
// (never above a certified optimum), its bound (never below a scored value), proven infeasibility,
// time limits, threads and bad options.

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/optimize/certify_checkpoint.hpp"
#include "dodeca/status.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/search.hpp"
#include "../support/input_error.hpp"
#include "optimize/all_animals_bound.hpp"
#include "certify_cases.hpp"

namespace dodeca::optimize {
namespace {

// Both routes score the optimum with the same certified Lawson bracket (1e-10).
constexpr double kSameOptimum = 1e-8;
/// How far above the value the bound of a complete 6-module candidate may lie. Each direction's
/// LP ends at a facet normal of the attainable parallelotope, and the facet nearest to t^h is
/// among them, so the bound is the value up to the rounding margin and the LP tolerance
/// (measured: 1e-9 to 1.8e-8 above).
constexpr double kCloseBound = 1.0 + 1e-6;

/// Up and the first 41.8°-tilted direction: keeps the 4-module runs at 161 × 4⁴ × 2⁴ candidates.
std::vector<int> two_rotors() {
  int tilted = -1;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1 && tilted < 0) tilted = d.index;
  return {geometry::up_direction(), tilted};
}

using test_cases::four_modules_4dof;

/// The all-animals bound certify uses at 6DOF torque: the smaller of the directions' and the row's.
double all_animals(int n) {
  return std::min(detail::all_animals_bound(n, Objective::kTorque, {}, upward_rotors()),
                  detail::all_animals_rows_bound(n, Objective::kTorque, {}, upward_rotors()));
}

TEST(Certify, FourModuleOptimumEqualsEnumeration) {
  // Every 4-module animal with the 10 upward rotors and both spins: the branch and bound proves
  // the optimum that exhaustive enumeration finds by scoring all 161 × 20⁴ candidates.
  const CertifyResult r = certify(four_modules_4dof());
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  EXPECT_TRUE(r.rotation_reduced);
  EXPECT_LE(r.gap, kCertifyRelativeGap);
  EXPECT_GE(r.bound, r.score.value);
  EnumerationOptions e;
  e.modules = 4;
  e.constraints.dof = 4;
  e.max_candidates = 100'000'000;
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  EXPECT_NEAR(r.score.value, en.score.value, kSameOptimum * en.score.value);
  // It explored far fewer candidates than the enumeration scored.
  EXPECT_LT(r.leaves, en.candidates / 10);
}

TEST(Certify, RestrictedRotorsNotRotationInvariantStillExact) {
  // Two allowed directions do not map to themselves under the 120° turn: no orbit reduction,
  // and the optimum still equals the enumeration's.
  CertifyOptions o = four_modules_4dof();
  o.constraints.allowed_rotors = two_rotors();
  const CertifyResult r = certify(o);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  EnumerationOptions e;
  e.modules = 4;
  e.constraints = o.constraints;
  const EnumerationResult en = enumerate(e);
  EXPECT_EQ(r.rotation_reduced, en.rotation_reduced);
  ASSERT_TRUE(en.found);
  EXPECT_NEAR(r.score.value, en.score.value, kSameOptimum * en.score.value);
}

TEST(Certify, SearchNeverExceedsTheCertifiedOptimum) {
  const CertifyResult c = certify(four_modules_4dof());
  ASSERT_EQ(c.status, SolveStatus::kOptimal);
  for (unsigned long long seed : {1ULL, 2ULL, 3ULL}) {
    SearchOptions s;
    s.modules = 4;
    s.constraints.dof = 4;
    s.iterations = 3000;
    s.threads = 1;
    s.seed = seed;
    const SearchResult r = search(s);
    ASSERT_TRUE(r.score.feasible) << seed;
    EXPECT_LE(r.score.value, c.bound * (1.0 + kSameOptimum)) << seed;
  }
}

// The built-in omni-6 is the proven 6-module 6DOF optimum (a certificate of half a minute, too
// long to repeat here): no search, from it or from random starts, may score above it.
TEST(Certify, NothingBeatsTheBuiltInSixModuleOptimum) {
  const std::vector<ModuleSpec> omni6 = builtin("omni-6").modules();
  const Score best = score(omni6, {}, Objective::kTorque, {}, {});
  ASSERT_TRUE(best.feasible) << best.reason;
  for (unsigned long long seed : {0ULL, 1ULL, 2ULL, 3ULL}) {
    SearchOptions s;
    s.modules = 6;
    s.iterations = 20000;
    s.threads = 1;
    s.seed = seed;
    if (seed == 0) s.start = omni6;  // seed 0: annealing from the optimum itself
    const SearchResult r = search(s);
    ASSERT_TRUE(r.score.feasible) << seed;
    EXPECT_LE(r.score.value, best.value * (1.0 + kSameOptimum)) << seed;
  }
}

// examples/proved-optimum-7.json and -8.json are the 7- and 8-module 6DOF optima that certify
// proved with the allocation rows (1.5 and 15 minutes: bench/HISTORY.md): no search, from them or
// from random starts, may score above them, and each is above the 6-module optimum's value.
TEST(Certify, NothingBeatsTheProvedSevenAndEightModuleOptima) {
  const Score six = score(builtin("omni-6").modules(), {}, Objective::kTorque, {}, {});
  for (int n : {7, 8}) {
    const std::string path = std::string(DODECA_SOURCE_DIR) + "/examples/proved-optimum-" + std::to_string(n) + ".json";
    const std::vector<ModuleSpec> proved = load_config_file(path).modules();
    ASSERT_EQ(static_cast<int>(proved.size()), n);
    const Score best = score(proved, {}, Objective::kTorque, {}, {});
    ASSERT_TRUE(best.feasible) << best.reason;
    EXPECT_GT(best.value, six.value);
    for (unsigned long long seed : {0ULL, 1ULL, 2ULL}) {
      SearchOptions s;
      s.modules = n;
      s.iterations = 10000;
      s.threads = 1;
      s.seed = seed;
      if (seed == 0) s.start = proved;
      const SearchResult r = search(s);
      ASSERT_TRUE(r.score.feasible) << n << " " << seed;
      EXPECT_LE(r.score.value, best.value * (1.0 + kSameOptimum)) << n << " " << seed;
    }
  }
}

TEST(Certify, TwoThreadsProveTheSameOptimum) {
  CertifyOptions o = four_modules_4dof();
  const CertifyResult one = certify(o);
  o.threads = 2;
  const CertifyResult two = certify(o);
  ASSERT_EQ(one.status, SolveStatus::kOptimal);
  ASSERT_EQ(two.status, SolveStatus::kOptimal);
  EXPECT_NEAR(one.score.value, two.score.value, kSameOptimum * one.score.value);
}

TEST(Certify, StartIsTheFirstIncumbent) {
  CertifyOptions o = four_modules_4dof();
  const CertifyResult first = certify(o);
  ASSERT_TRUE(first.found);
  o.start = first.best;
  const CertifyResult again = certify(o);
  EXPECT_TRUE(again.start_used);
  EXPECT_EQ(again.status, SolveStatus::kOptimal);
  EXPECT_NEAR(again.score.value, first.score.value, kSameOptimum * first.score.value);
  // A known optimum from the start cuts more of the tree.
  EXPECT_LE(again.nodes, first.nodes);
}

TEST(Certify, ProvesInfeasibility) {
  // 4 modules have rank ≤ 4: no 5DOF candidate exists, and the bound proves it over every animal.
  CertifyOptions o = four_modules_4dof();
  o.constraints.dof = 5;
  o.constraints.allowed_rotors = two_rotors();
  const CertifyResult r = certify(o);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("no candidate of 4 modules"), std::string::npos) << r.message;
}

TEST(Certify, UnattainableHoverIsProvenBeforeBranching) {
  // Only the downward rotor allowed: no input can lift the vehicle, which the root LPs prove for
  // every animal (their unbounded rays, checked outside Clp), so nothing is branched on.
  CertifyOptions o = four_modules_4dof();
  o.constraints.allowed_rotors = {geometry::down_direction()};
  const CertifyResult r = certify(o);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
  EXPECT_EQ(r.nodes, 0);
  EXPECT_EQ(r.leaves, 0);
  EXPECT_EQ(r.animals_pruned, r.animals);
}

TEST(Certify, TimeLimitReportsAProvenBoundAboveTheIncumbent) {
  // 6 modules cannot be certified in half a second: status limit, and whatever bound is reported
  // is no smaller than the incumbent (the start, a feasible search result).
  SearchOptions s;
  s.modules = 6;
  s.iterations = 2000;
  s.threads = 1;
  const SearchResult sr = search(s);
  ASSERT_TRUE(sr.score.feasible);
  CertifyOptions o;
  o.modules = 6;
  o.time_limit = 0.5;
  o.start = sr.best;
  const CertifyResult r = certify(o);
  EXPECT_EQ(r.status, SolveStatus::kLimit);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.score.value, sr.score.value * (1.0 - kSameOptimum));
  EXPECT_GE(r.bound, r.score.value);
  EXPECT_LT(r.seconds, 0.5 + 30.0);  // one LP or one candidate past the limit, under load
  // The bound history ends with the reported bound; every point's bound holds its incumbent.
  ASSERT_FALSE(r.bound_history.empty());
  const auto& last = r.bound_history.back();
  EXPECT_TRUE(last.has_incumbent);
  // Stopped in the first pass, the animals it did not reach are covered by the all-animals bound.
  EXPECT_TRUE(std::isfinite(r.bound));
  ASSERT_TRUE(last.has_bound);
  EXPECT_NEAR(last.bound, r.bound, 1e-12 * r.bound);
  if (r.bound_over_all_animals) {
    EXPECT_GE(r.bound, all_animals(6) * (1.0 - 1e-12));
  }
  EXPECT_EQ(last.incumbent, r.score.value);
  EXPECT_LT(last.fraction_done, 1.0);
  for (const auto& h : r.bound_history)
    if (h.has_bound && h.has_incumbent) {
      EXPECT_GE(h.bound, h.incumbent);
    }
}

TEST(Certify, BeyondTheEnumeratedSizesTheStartAndTheAllAnimalsBound) {
  // Twelve modules: no animal is enumerated; the start (the best known vehicle) is the incumbent
  // and the bound, proven for every animal, lies above it. Status limit, never optimal.
  const std::vector<ModuleSpec> omni12 = builtin("omni-12").modules();
  CertifyOptions o;
  o.modules = 12;
  o.start = omni12;
  const CertifyResult r = certify(o);
  EXPECT_EQ(r.status, SolveStatus::kLimit) << r.message;
  EXPECT_NE(r.message.find("all-animals bound"), std::string::npos) << r.message;
  ASSERT_TRUE(r.found && r.start_used);
  EXPECT_EQ(r.best, omni12);
  EXPECT_TRUE(r.bound_over_all_animals);
  EXPECT_EQ(r.animals, 0);
  EXPECT_DOUBLE_EQ(r.bound, all_animals(12));
  EXPECT_GT(r.bound, r.score.value);
  EXPECT_NEAR(r.gap, (r.bound - r.score.value) / r.bound, 1e-12);
  ASSERT_FALSE(r.bound_history.empty());
  EXPECT_DOUBLE_EQ(r.bound_history.back().bound, r.bound);
  // Without a start: a bound and nothing found, still status limit.
  o.start.reset();
  const CertifyResult bare = certify(o);
  EXPECT_EQ(bare.status, SolveStatus::kLimit);
  EXPECT_FALSE(bare.found);
  EXPECT_DOUBLE_EQ(bare.bound, r.bound);
}

TEST(Certify, BoundHistoryOfAProofIsItsFinalPoint) {
  CertifyOptions o = four_modules_4dof();  // as ProvesInfeasibility: proven within one interval
  o.constraints.dof = 5;
  o.constraints.allowed_rotors = two_rotors();
  const CertifyResult r = certify(o);
  ASSERT_EQ(r.status, SolveStatus::kInfeasible);
  ASSERT_EQ(r.bound_history.size(), 1u);
  EXPECT_FALSE(r.bound_history.back().has_incumbent);
  EXPECT_EQ(r.bound_history.back().fraction_done, 1.0);
}

TEST(Certify, BoundOfACandidateIsNeverBelowItsValue) {
  // Random rotor choices on fixed 6-module animals: wherever the candidate is scored feasible,
  // the attainable-set bound (the quantity that prunes) is at least its Program III.3 value;
  // at n = rank = 6 the allocation is unique and the bound equals the value.
  const auto animals = lattice_animals(6, true);
  std::mt19937 rng(7);
  const auto& up = upward_rotors();
  int feasible = 0;
  for (int trial = 0; trial < 4000 && feasible < 40; ++trial) {
    const auto& pts = animals[rng() % animals.size()];
    std::vector<ModuleSpec> m(6);
    for (std::size_t i = 0; i < 6; ++i) {
      m[i].lattice = pts[i];
      m[i].rotor = up[rng() % up.size()];
      m[i].spin = rng() % 2 ? Spin::kCW : Spin::kCCW;
    }
    Constraints k;
    k.wake = false;
    const Score sc = score(m, {}, Objective::kTorque, k);
    if (!sc.feasible) continue;
    ++feasible;
    const double b = candidate_bound(m, {}, Objective::kTorque);
    EXPECT_GE(b, sc.value * (1.0 - kSameOptimum)) << trial;
    EXPECT_LE(b, sc.value * kCloseBound) << trial;
  }
  EXPECT_GE(feasible, 20);
}

TEST(Certify, AllocationRowsProveTheSameOptimumAsTheDirectionsAlone) {
  // 6DOF torque on six modules, the rotors up or 41.8° tilted: with the rows at the roots and (here from
  // six modules) at every node whose rotors are fixed, the branch and bound proves the optimum the
  // directions alone prove, and the rows did cut nodes off.
  CertifyOptions o;
  o.modules = 6;
  o.constraints.allowed_rotors = {geometry::up_direction()};
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1) o.constraints.allowed_rotors.push_back(d.index);
  o.allocation_rows = false;
  const CertifyResult plain = certify(o);
  o.allocation_rows = true;
  o.spin_node_rows_from = 6;
  const CertifyResult rows = certify(o);
  ASSERT_EQ(plain.status, SolveStatus::kOptimal) << plain.message;
  ASSERT_EQ(rows.status, SolveStatus::kOptimal) << rows.message;
  EXPECT_EQ(plain.allocation_rows, 0);
  EXPECT_GT(rows.allocation_rows, 0);
  EXPECT_GT(rows.allocation_row_cuts, 0);
  EXPECT_NEAR(rows.score.value, plain.score.value, kSameOptimum * plain.score.value);
  EXPECT_LE(rows.leaves, plain.leaves);
}

TEST(Certify, BadOptionsAreNamed) {
  CertifyOptions o;
  o.objective = Objective::kPower;
  try {
    (void)certify(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objective"), std::string::npos) << e.what();
  }
  o = CertifyOptions{};
  o.modules = 0;
  EXPECT_THROW((void)certify(o), InputError);
  o = CertifyOptions{};
  o.threads = 0;
  EXPECT_THROW((void)certify(o), InputError);
}


std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "dodeca_certify_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(CertifyCheckpoint, FileRoundTripsAndBadFilesAreNamed) {
  CertifyCheckpoint c;
  c.fingerprint = certify_fingerprint(four_modules_4dof(), ModuleParams{});
  c.best = {{{0, 0, 0}, 3, Spin::kCCW}, {{1, 0, 0}, 0, Spin::kCW}};
  c.done_bound = 1.25;
  c.done = {{{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {0, 1, 0}}};
  c.seconds = 12.5;
  c.nodes = 77;
  const auto path = scratch("round_trip.json").string();
  save_checkpoint(c, path);
  const CertifyCheckpoint back = load_checkpoint(path);
  EXPECT_EQ(back.fingerprint, c.fingerprint);
  EXPECT_EQ(back.best, c.best);
  EXPECT_EQ(back.done, c.done);
  EXPECT_EQ(back.done_bound, c.done_bound);
  EXPECT_EQ(back.seconds, c.seconds);
  EXPECT_EQ(back.nodes, c.nodes);
  auto error_of = [](const nlohmann::json& j) {
    return test_support::input_error_of([&j] { (void)checkpoint_from_json(j, "--resume f.json"); });
  };
  EXPECT_EQ(error_of({{"modules", 4}}),
            "--resume f.json: not a certify checkpoint (written by `dodeca optimize --method certify --checkpoint`)");
  nlohmann::json j = to_json(c);
  j.erase("done");
  EXPECT_EQ(error_of(j), "--resume f.json: missing key 'done'");
  j = to_json(c);
  j["done"][0][1] = {1, 0};
  EXPECT_EQ(error_of(j), "--resume f.json: done: expected [i, j, k]");
}

TEST(CertifyCheckpoint, ResumingHalfTheAnimalsProvesTheSameOptimum) {
  // A whole run writes its last checkpoint (every animal done). Resumed from the first half of its
  // finished animals (the best root bounds, the optimum's among them) and its incumbent, a run
  // explores only the other half and proves the same optimum with fewer nodes.
  CertifyOptions o = four_modules_4dof();
  o.checkpoint = scratch("whole.json").string();
  const CertifyResult whole = certify(o);
  ASSERT_EQ(whole.status, SolveStatus::kOptimal) << whole.message;
  ASSERT_TRUE(whole.checkpoint_written);
  CertifyCheckpoint half = load_checkpoint(o.checkpoint);
  ASSERT_EQ(static_cast<long long>(half.done.size()), whole.animals);
  EXPECT_EQ(half.best, whole.best);
  half.done.resize(half.done.size() / 2);
  o.checkpoint = scratch("half.json").string();
  o.resume = half;
  const CertifyResult resumed = certify(o);
  ASSERT_EQ(resumed.status, SolveStatus::kOptimal) << resumed.message;
  EXPECT_EQ(resumed.animals_resumed, static_cast<long long>(half.done.size()));
  EXPECT_NEAR(resumed.score.value, whole.score.value, kSameOptimum * whole.score.value);
  EXPECT_LT(resumed.nodes, whole.nodes);
  EXPECT_EQ(static_cast<long long>(load_checkpoint(o.checkpoint).done.size()), whole.animals);
  // Without its incumbent the same checkpoint proves nothing: the optimum was in the finished half,
  // so the run ends with a lesser candidate and says that the bound is the checkpoint's.
  half.best.clear();
  o.resume = half;
  o.checkpoint.clear();
  const CertifyResult blind = certify(o);
  EXPECT_EQ(blind.status, SolveStatus::kFeasible) << blind.message;
  EXPECT_LT(blind.score.value, whole.score.value);
  EXPECT_GE(blind.bound, whole.score.value);
}

TEST(CertifyCheckpoint, AnInterruptedRunKeepsItsStateAndAnotherRunRefusesIt) {
  CertifyOptions o = four_modules_4dof();
  o.checkpoint = scratch("interrupted.json").string();
  std::filesystem::remove(o.checkpoint);
  // Cancelled at the first progress report of the second pass: status interrupted, the checkpoint
  // written, and resuming it completes the proof.
  ProgressCallback cancel_in_pass_two = [&o](const Progress& p) {
    if (p.fraction_done > 0.0) o.cancel.request();
  };
  o.threads = 1;
  const CertifyResult first = certify(o, ModuleParams{}, cancel_in_pass_two);
  ASSERT_TRUE(std::filesystem::exists(o.checkpoint));
  CertifyOptions again = four_modules_4dof();
  again.resume = load_checkpoint(o.checkpoint);
  const CertifyResult done = certify(again);
  EXPECT_EQ(done.status, SolveStatus::kOptimal) << done.message << " (first run: " << first.message << ")";
  EXPECT_EQ(done.animals_resumed, static_cast<long long>(again.resume->done.size()));
  if (first.status == SolveStatus::kInterrupted) {
    EXPECT_LT(done.animals_resumed, done.animals);
  }
  // Another vehicle's proof: the fingerprint differs, named in the message.
  CertifyOptions other = four_modules_4dof();
  other.constraints.dof = 6;
  other.resume = again.resume;
  try {
    (void)certify(other);
    ADD_FAILURE() << "resumed another certification";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume: the checkpoint is of another certification"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dodeca::optimize
