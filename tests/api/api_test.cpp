// The capability entry points shared by the CLI, the Python module and the HTTP server: each
// result checked against an independent route (the lower-level libraries, an analytic identity)
// and the JSON contract's keys.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/api/allocate.hpp"
#include "dodeca/api/config_source.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/api/structure.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/status.hpp"
#include "../support/input_error.hpp"

namespace dodeca::api {
namespace {

using dodeca::test_support::input_error_of;

TEST(ApiJson, NonFiniteNumbersBecomeNull) {
  EXPECT_TRUE(num(std::nan("")).is_null());
  EXPECT_TRUE(num(INFINITY).is_null());
  EXPECT_EQ(num(2.5).get<double>(), 2.5);
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, std::nan(""), 6;
  const auto j = matrix_json(m);
  ASSERT_EQ(j.size(), 2u);
  ASSERT_EQ(j[1].size(), 3u);
  EXPECT_EQ(j[0][2].get<double>(), 3.0);  // row-major
  EXPECT_TRUE(j[1][1].is_null());
}

TEST(ConfigSource, OverridesApplyInOrderWithThePresetFirst) {
  const Configuration c = load({"quadrotor", {"tube.wall_m=0.0015", "mass_kg=2.1", "preset=prototype"}});
  EXPECT_DOUBLE_EQ(c.params().mass_kg, 2.1);  // preset=... applied before, not after
  EXPECT_DOUBLE_EQ(c.params().tube.wall_m, 0.0015);
  EXPECT_EQ(c.modules(), builtin("quadrotor").modules());
}

TEST(ConfigSource, BadOverridesNameTheOverride) {
  const Configuration q = builtin("quadrotor");
  EXPECT_EQ(input_error_of([&] { (void)apply_overrides(q, {"mass_kg"}); }),
            "--set mass_kg: expected KEY=VALUE (e.g. mass_kg=2.1)");
  EXPECT_EQ(input_error_of([&] { (void)apply_overrides(q, {"mass=2"}); }),
            "--set mass=2: unknown module parameter 'mass'");
  EXPECT_EQ(input_error_of([&] { (void)apply_overrides(q, {"tube.length=2"}); }),
            "--set tube.length=2: unknown module parameter 'tube.length'");
  // A number that overflows a double is not JSON nlohmann can hold: it is read as text, and the
  // parameter's type check names it.
  EXPECT_EQ(input_error_of([&] { (void)apply_overrides(q, {"mass_kg=1e999"}); }),
            "--set.mass_kg: expected a number, got string");
}

TEST(ApiInfo, MatchesTheVehicleModel) {
  const Configuration c = builtin("tetra-quad");
  const InfoReport r = info(c);
  const auto j = to_json(r);
  EXPECT_EQ(j["dof"].get<int>(), degrees_of_freedom(actuation_matrix(c)));
  EXPECT_EQ(j["modules"].get<int>(), 4);
  EXPECT_EQ(j["module_list"].size(), 4u);
  const ActuationMatrix M = actuation_matrix(c);
  for (int r2 = 0; r2 < 6; ++r2)
    for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(j["actuation_matrix"][r2][k].get<double>(), M(r2, k));
  EXPECT_TRUE(j["hover_feasible"].get<bool>());
  EXPECT_NEAR(j["mass_kg"].get<double>(), 4 * c.params().mass_kg, 1e-12);
}

TEST(ApiAllocate, SphereBeatsPinvAndStaysInsideTheGlobalSet) {
  // Program III.2 maximises the sphere radius over proper C, and C = M_tt⁺ is proper (Fact III.2),
  // so the sphere method's radius is at least pinv's; every ball of a proper C lies in T.
  const Configuration c = builtin("hexarotor-6dof");
  AllocateRequest q;
  q.method = "pinv";
  const AllocateReport pinv = allocate(c, q);
  q.method = "sphere";
  const AllocateReport sphere = allocate(c, q);
  EXPECT_GE(sphere.summary.radius, pinv.summary.radius * (1.0 - 1e-9));
  EXPECT_NEAR((pinv.summary.result.C - dynamics::pseudo_inverse(actuation_matrix(c))).cwiseAbs().maxCoeff(), 0.0,
              1e-12);
  const auto j = to_json(sphere);
  ASSERT_TRUE(j["authority_ratio"].is_object());
  for (const auto& [axis, ratio] : j["authority_ratio"].items())
    if (!ratio.is_null()) {
      EXPECT_LE(ratio.get<double>(), 1.0 + 1e-6) << axis;
    }
  EXPECT_EQ(j["allocation_matrix"].size(), 6u);
  EXPECT_EQ(j["allocation_matrix"][0].size(), 6u);
}

TEST(ApiAllocate, GlobalAuthorityCanBeSkipped) {
  AllocateRequest q;
  q.method = "pinv";
  q.global_authority = false;
  const AllocateReport r = allocate(builtin("quadrotor"), q);
  EXPECT_FALSE(r.global.has_value());
  EXPECT_TRUE(to_json(r)["global_authority"].is_null());
}

TEST(ApiAllocate, BadOptionsNameTheOption) {
  AllocateRequest q;
  q.method = "circle";
  EXPECT_NE(input_error_of([&] { (void)allocate(builtin("quadrotor"), q); }).find("--method"), std::string::npos);
  EXPECT_NE(input_error_of([] { (void)sigma_from_list({1, 2, 3}); }).find("--sigma: expected 6 variances"),
            std::string::npos);
}

TEST(ApiStructure, WorstCaseFieldsOfSigma1HaveDisplacementNormSigma1) {
  // σ1's worst force f is the top eigenvector of M^tr K⁺ M^trᵀ (eq. 28): the translations it
  // causes are σ1 f, whose norm is σ1 (‖f‖ = 1).
  StructureRequest q;
  q.load_case = "sigma1";
  q.relative = false;
  const StructureReport r = structure(builtin("tetra-quad"), q);
  const double norm = r.load_case.fields.displacement.norm();
  EXPECT_NEAR(norm, r.result.sigma1, 1e-6 * r.result.sigma1);
  const auto j = to_json(r);
  EXPECT_EQ(j["load_case"]["name"].get<std::string>(), "sigma1");
  EXPECT_TRUE(j["sigma1_rel_quadrotor"].is_null());
  EXPECT_EQ(j["joints"].get<int>(), r.analysis->num_joints());
}

TEST(ApiStructure, QuadrotorRatioIsOneAndLoadCasesValidate) {
  const StructureReport r = structure(builtin("quadrotor"));
  EXPECT_NEAR(r.sigma1_rel_quadrotor, 1.0, 1e-12);
  EXPECT_NEAR(r.sigma2_rel_quadrotor, 1.0, 1e-12);
  // Worst case of σ2: the worst member's axial load under its unit forces is −σ2 (compression).
  EXPECT_NEAR(r.load_case.fields.axial_load(r.result.worst_member), -r.result.sigma2, 1e-9 * r.result.sigma2);
  StructureRequest bad;
  bad.load_case = "gust";
  EXPECT_NE(input_error_of([&] { (void)structure(builtin("quadrotor"), bad); }).find("--load-case"), std::string::npos);
}

TEST(ApiSimulate, SeriesIsDecimatedFromFirstToLastSample) {
  SimulateRequest q;
  q.duration = 2.0;
  const SimulateReport r = simulate(builtin("quadrotor"), q);
  const auto s = series_json(r, 50);
  ASSERT_EQ(s["t"].size(), 50u);
  EXPECT_DOUBLE_EQ(s["t"][0].get<double>(), r.result.samples.front().t);
  EXPECT_DOUBLE_EQ(s["t"][49].get<double>(), r.result.samples.back().t);
  EXPECT_EQ(s["inputs"][0].size(), 4u);
  EXPECT_EQ(to_json(r)["scenario"].get<std::string>(), "hover");
  SimulateRequest bad = q;
  bad.duration = -1.0;
  EXPECT_EQ(input_error_of([&] { (void)simulate(builtin("quadrotor"), bad); }),
            "--duration: -1 is out of range (allowed 0.001 to 86400 s)");
}

TEST(ApiSimulate, AttitudeQuaternionIsTheZyxRotation) {
  sim::SimSample s;
  s.rpy_deg = Vector3(10.0, -20.0, 35.0);
  const Eigen::Vector4d q = attitude_quaternion(s);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  // Independent route: the rotation matrix from the quaternion, back to ZYX angles.
  const Matrix3 R = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
  const Vector3 rpy = sim::euler_rpy(R) * 180.0 / 3.14159265358979323846;
  EXPECT_NEAR((rpy - s.rpy_deg).norm(), 0.0, 1e-12);
}

TEST(ApiExport, EveryFormatHasADownloadName) {
  const Configuration c = builtin("tetra-quad");
  for (const std::string& f : export_formats()) {
    const ExportReport r = export_config(c, {f, "pinv"});
    EXPECT_FALSE(r.text.empty()) << f;
    EXPECT_EQ(r.filename.rfind("tetra-quad.", 0), 0u) << r.filename;
    EXPECT_EQ(to_json(r, "x")["bytes"].get<std::size_t>(), r.text.size());
  }
  EXPECT_NE(input_error_of([&] { (void)export_config(c, {"stl", "pinv"}); }).find("--format: unknown format 'stl'"),
            std::string::npos);
}

OptimizeRequest small_search() {
  OptimizeRequest q;
  q.modules = 4;
  q.dof = 4;
  q.threads = 1;
  q.iterations = 300;
  q.time_limit = 600.0;  // the iteration budget ends the run
  return q;
}

TEST(ApiOptimize, ResultIsRecheckedOutsideTheSearch) {
  const OptimizeReport r = optimize(small_search());
  ASSERT_FALSE(r.best.empty());
  ASSERT_TRUE(r.config.has_value());
  EXPECT_TRUE(r.recheck.agrees);
  EXPECT_EQ(r.recheck.verification.dof, 4);
  const auto j = to_json(r);
  for (const char* key : {"objective", "value", "status", "bound", "gap", "seconds", "config", "recheck", "evaluations"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["bound"].is_null());  // the search proves no bound
  // The written configuration reads back to the same modules.
  EXPECT_EQ(config_from_json(j["config"]).modules(), r.config->modules());
}

TEST(ApiOptimize, CancelReturnsTheBestSoFarAsInterrupted) {
  OptimizeRequest q = small_search();
  q.iterations = 100000000;  // would run for hours: only the cancellation ends it
  std::atomic<bool> asked{false};
  const OptimizeReport r = optimize(q, [&](const optimize::Progress& p) {
    if (p.has_incumbent && !asked.exchange(true)) q.cancel.request();
  });
  EXPECT_TRUE(asked.load());
  EXPECT_EQ(r.status, SolveStatus::kInterrupted);
  ASSERT_FALSE(r.best.empty());
  EXPECT_TRUE(r.recheck.verification.valid);
  EXPECT_EQ(to_json(r)["status"].get<std::string>(), "interrupted");
}

TEST(ApiOptimize, BadRequestsNameTheOption) {
  OptimizeRequest q = small_search();
  q.method = "annealing";
  EXPECT_NE(input_error_of([&] { (void)optimize(q); }).find("--method: expected search, mip or certify"), std::string::npos);
  q = small_search();
  q.start = builtin("tetra-deca").modules();
  EXPECT_EQ(input_error_of([&] { (void)optimize(q); }), "start: has 10 modules, --modules is 4");
  EXPECT_NE(input_error_of([] { (void)parse_min_authority("tq=1"); }).find("unknown axis 'tq'"), std::string::npos);
  EXPECT_EQ(parse_min_authority("tz=2.5").value, 2.5);
}

TEST(ApiOptimize, StartIsUsedBySearch) {
  // With a start and 1 iteration the chain cannot wander far: the result keeps most modules.
  OptimizeRequest q = small_search();
  q.start = builtin("quadrotor").modules();
  q.iterations = 1;
  const OptimizeReport r = optimize(q);
  ASSERT_FALSE(r.best.empty());
  EXPECT_TRUE(r.recheck.agrees);
  EXPECT_GE(r.score.value, optimize::score(*q.start, q.params, optimize::Objective::kTorque,
                                           [] { optimize::Constraints k; k.dof = 4; return k; }())
                               .value *
                               (1.0 - 1e-6));
}


TEST(ApiOptimize, ProgressJsonHasTheCliLineFields) {
  optimize::Progress p;
  p.phase = "search";
  p.seconds = 1.5;
  p.nodes = 42;
  nlohmann::json j = progress_json(p);
  EXPECT_TRUE(j["incumbent"].is_null());
  EXPECT_TRUE(j["bound"].is_null());
  EXPECT_TRUE(j["gap"].is_null());
  EXPECT_EQ(j["evaluations"].get<long long>(), 42);
  EXPECT_FALSE(j.contains("nodes"));
  p.phase = "mip";
  p.has_incumbent = p.has_bound = true;
  p.incumbent = 2.0;
  p.bound = 2.5;
  p.gap = 0.25;
  j = progress_json(p);
  EXPECT_EQ(j["phase"].get<std::string>(), "mip");
  EXPECT_EQ(j["incumbent"].get<double>(), 2.0);
  EXPECT_EQ(j["bound"].get<double>(), 2.5);
  EXPECT_EQ(j["gap"].get<double>(), 0.25);
  EXPECT_EQ(j["nodes"].get<long long>(), 42);
}

TEST(ApiErrors, SolverErrorCarriesTheSolverStatus) {
  AllocateRequest q;
  q.solver = "ipopt";
  q.max_iterations = 2;  // Ipopt cannot converge on omni-12 in two iterations
  try {
    (void)allocate(builtin("omni-12"), q);
    ADD_FAILURE() << "no SolverError";
  } catch (const SolverError& e) {
    EXPECT_EQ(e.status(), SolveStatus::kLimit);
    EXPECT_EQ(e.solver_status(), "Maximum_Iterations_Exceeded");
    EXPECT_NE(std::string(e.what()).find(e.solver_status()), std::string::npos) << e.what();
  }
}

TEST(ApiExport, WriteExportWritesTheTextOrNamesTheFile) {
  const ExportReport r = export_config(builtin("quadrotor"), {"px4-params", "pinv"});
  const auto path = std::filesystem::temp_directory_path() / "dodeca_api_export_test.params";
  write_export(r, path.string());
  std::ifstream in(path);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, r.text);
  std::filesystem::remove(path);
  EXPECT_EQ(input_error_of([&] { write_export(r, "/nonexistent-dir/x.params"); }),
            "-o: cannot write '/nonexistent-dir/x.params'");
}

}  // namespace
}  // namespace dodeca::api
