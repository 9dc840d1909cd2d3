// `dodeca allocate`: JSON contract (docs/cli.md), independent recomputation of the radius from the
// printed matrix, both back-ends, exit codes and exact messages for bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

using dodeca::testing::read_file;
using dodeca::testing::run_cli;

Eigen::MatrixXd matrix(const nlohmann::json& j) {
  Eigen::MatrixXd m(j.size(), j[0].size());
  for (std::size_t r = 0; r < j.size(); ++r)
    for (std::size_t c = 0; c < j[r].size(); ++c) m(r, c) = j[r][c].get<double>();
  return m;
}

TEST(AllocateCli, SphereJsonContractAndIndependentRadius) {
  const auto r = run_cli("allocate omni-12 --method sphere --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"method", "allocation_matrix", "projector", "hover_input", "radius", "authority",
                        "max_avg_power", "solver"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"thrust_3d", "torque_3d", "fx", "fy", "fz", "tx", "ty", "tz"})
    EXPECT_TRUE(j["authority"].contains(k)) << k;
  for (const char* k : {"name", "status", "seconds"}) EXPECT_TRUE(j["solver"].contains(k)) << k;
  const Eigen::MatrixXd C = matrix(j["allocation_matrix"]);
  ASSERT_EQ(C.rows(), 12);
  ASSERT_EQ(C.cols(), 6);
  EXPECT_EQ(matrix(j["projector"]).rows(), 6);
  // Radius from the printed C and u^h: min_j min(1 − u_j, u_j) / ‖C_j‖ (u in [0, 1], prototype).
  double radius = 1e300;
  for (int i = 0; i < 12; ++i) {
    const double u = j["hover_input"][i].get<double>();
    radius = std::min(radius, std::min(1.0 - u, u) / C.row(i).norm());
  }
  EXPECT_NEAR(j["radius"].get<double>(), radius, 1e-9 * radius);
  EXPECT_EQ(j["solver"]["name"], "lawson");  // the default back-end
  EXPECT_EQ(j["solver"]["status"], "optimal");
}

TEST(AllocateCli, LawsonIpoptAndCsdpAgree) {
  // The default certified Lawson bracket, Ipopt's QCQP and CSDP's SOCP on the same problems.
  for (const char* method : {"sphere", "ellipse --s 2"}) {
    const auto l = run_cli(std::string("allocate omni-12 --method ") + method + " --json");
    const auto i = run_cli(std::string("allocate omni-12 --method ") + method + " --solver ipopt --json");
    const auto c = run_cli(std::string("allocate omni-12 --method ") + method + " --solver csdp --json");
    ASSERT_EQ(l.exit_code, 0) << l.err;
    ASSERT_EQ(i.exit_code, 0) << i.err;
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const double rl = nlohmann::json::parse(l.out)["radius"], ri = nlohmann::json::parse(i.out)["radius"],
                 rc = nlohmann::json::parse(c.out)["radius"];
    EXPECT_NEAR(rl, ri, 1e-7 * ri) << method;
    EXPECT_NEAR(rl, rc, 1e-6 * rc) << method;
    EXPECT_EQ(nlohmann::json::parse(i.out)["solver"]["name"], "ipopt");
    // The global authority is exact (not a bracket) at this size.
    EXPECT_TRUE(nlohmann::json::parse(l.out)["global_authority"]["exact"].get<bool>());
  }
}

TEST(AllocateCli, CsdpAgreesWithIpopt) {
  const auto a = run_cli("allocate omni-12 --method ellipse --s 2 --json");
  const auto b = run_cli("allocate omni-12 --method ellipse --s 2 --solver csdp --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const double ra = nlohmann::json::parse(a.out)["radius"], rb = nlohmann::json::parse(b.out)["radius"];
  EXPECT_NEAR(ra, rb, 1e-6 * ra);
  EXPECT_EQ(nlohmann::json::parse(b.out)["solver"]["name"], "csdp");
}

TEST(AllocateCli, PinvAndPowerRun) {
  const auto p = run_cli("allocate tetra-deca --method pinv --json");
  const auto w = run_cli("allocate tetra-deca --method power --json");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  ASSERT_EQ(w.exit_code, 0) << w.err;
  // Program III.4 never has a larger maximum average power than M_tt⁺.
  EXPECT_LE(nlohmann::json::parse(w.out)["max_avg_power"].get<double>(),
            nlohmann::json::parse(p.out)["max_avg_power"].get<double>() * (1 + 1e-9));
}

TEST(AllocateCli, BadInputExitCodesAndMessages) {
  auto r = run_cli("allocate omni-12 --method ellipse --s 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--s: 0 is out of range (allowed 1e-06 to 1000000)"), std::string::npos) << r.err;
  r = run_cli("allocate omni-12 --method power --sigma 1,1,1,1,1,-1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Sigma: must be positive semidefinite, smallest eigenvalue -1"), std::string::npos) << r.err;
  r = run_cli("allocate omni-12 --method magic");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--method: unknown method 'magic' (expected pinv, sphere, ellipse or power)"), std::string::npos)
      << r.err;
  r = run_cli("allocate omni-12 --solver gurobi");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--solver: unknown solver 'gurobi' (expected lawson, ipopt or csdp)"), std::string::npos) << r.err;
  r = run_cli("allocate omni-12 --hover-input 0.5,0.5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("hover_input: expected 12 entries (one per module), got 2"), std::string::npos) << r.err;
}

TEST(AllocateCli, NonHoverableIsInfeasibleExit3) {
  // A rotor of 5 N cannot lift a 1.7 kg module: u^h = M_tt⁺ t^h exceeds u_max = 1.
  const auto r = run_cli("allocate quadrotor --set thrust_coefficient_n=5");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("is on or outside the input box [0, 1]"), std::string::npos) << r.err;
}

TEST(AllocateCli, SolverLimitExit4WithStatus) {
  const auto r = run_cli("allocate omni-12 --method sphere --solver ipopt --max-iter 1");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("Maximum_Iterations_Exceeded"), std::string::npos) << r.err;
}

TEST(AllocateCli, SweepAndFailures) {
  const auto dir = std::filesystem::temp_directory_path() / ("dodeca_sweep_" + std::to_string(::getpid()));
  const auto r = run_cli("allocate omni-12 --method sphere --sweep " + dir.string() + " --sweep-points 3 --failures --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["failures"].size(), 12u + 66u);  // singles and pairs (n = 12 ≥ 8)
  for (const char* f : {"fig8_authority.csv", "fig8_authority.svg", "fig8_authority.png", "fig9_power.csv",
                        "fig10_sets.json", "fig10_reachable.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::filesystem::remove_all(dir);
}

TEST(AllocateCli, FlatReachableSetsOfA4DofVehicleAreSkippedNotFailed) {
  // The quadrotor's thrusts are all vertical: its reachable sets project flat on the thrust
  // space, qhull reports that as a SolverError, and the sweep marks the set invalid (exit 0)
  // instead of the CLI ending with an internal error.
  const auto dir = std::filesystem::temp_directory_path() / ("dodeca_flat_sweep_" + std::to_string(::getpid()));
  const auto r = run_cli("allocate quadrotor --sweep " + dir.string() + " --sweep-points 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const auto sets = nlohmann::json::parse(read_file(dir / "fig10_sets.json"));
  bool any_flat = false;
  for (const auto& s : sets["sets"]) any_flat = any_flat || !s["valid"].get<bool>();
  EXPECT_TRUE(any_flat) << sets.dump();
  std::filesystem::remove_all(dir);
}

}  // namespace
