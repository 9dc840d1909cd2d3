// `dodeca structure`: JSON contract (docs/cli.md), Table I ratios through the CLI, files written,
// exit codes and exact messages for a disconnected frame, a degenerate section and a mechanism.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

using dodeca::testing::run_cli;
namespace fs = std::filesystem;

TEST(StructureCli, JsonContractAndTableIRatio) {
  const auto r = run_cli("structure tetra-quad --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"joints", "members", "sigma1", "sigma2", "sigma1_rel_quadrotor", "sigma2_rel_quadrotor",
                        "worst_member", "units", "companions", "solver", "load_case"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["members"].get<int>(), 120);
  EXPECT_EQ(j["units"]["sigma1"], "m/N");
  // Table I (tolerance: see tests/structure/indicators_test.cpp).
  EXPECT_NEAR(j["sigma1_rel_quadrotor"].get<double>(), 0.265, 0.01);
  EXPECT_NEAR(j["sigma2_rel_quadrotor"].get<double>(), 0.764, 0.01);
  // The ratio is consistent with the quadrotor's own output.
  const auto q = nlohmann::json::parse(run_cli("structure quadrotor --json --no-relative").out);
  EXPECT_NEAR(j["sigma1"].get<double>() / q["sigma1"].get<double>(), j["sigma1_rel_quadrotor"].get<double>(), 1e-9);
  EXPECT_TRUE(q["sigma1_rel_quadrotor"].is_null());
  // Worst member: its axial load under the worst unit load is −σ2.
  EXPECT_NEAR(j["worst_member"]["axial_load_per_unit_force"].get<double>(), -j["sigma2"].get<double>(), 1e-12);
  EXPECT_NEAR(j["load_case"]["max_compression_n"].get<double>(), j["sigma2"].get<double>(), 1e-9);
}

TEST(StructureCli, WritesRenderVtuAndFrame3dd) {
  const fs::path dir = fs::temp_directory_path() / "dodeca_structure_cli";
  fs::create_directories(dir);
  const fs::path png = dir / "hover.png", vtu = dir / "hover.vtu", f3 = dir / "hover.3dd";
  for (const auto& p : {png, vtu, f3}) fs::remove(p);
  const auto r = run_cli("structure quadrotor --load-case hover --render " + png.string() + " --vtu " + vtu.string() +
                         " --frame3dd " + f3.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("min buckling safety"), std::string::npos);
  for (const auto& p : {png, vtu, f3}) EXPECT_GT(fs::file_size(p), 1000u) << p;
  EXPECT_NE(dodeca::testing::read_file(vtu).find("NumberOfPoints=\"72\" NumberOfCells=\"120\""), std::string::npos);
}

TEST(StructureCli, BadInputsGiveExitCodesAndMessages) {
  auto r = run_cli("structure " + std::string(DODECA_SOURCE_DIR) + "/tests/data/bad/disconnected.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("disconnected"), std::string::npos) << r.err;
  r = run_cli("structure quadrotor --set tube.wall_m=0.006");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("tube.wall_m"), std::string::npos) << r.err;
  // E → 0 with G kept: only torsion resists, the frame is a mechanism (exit 3).
  r = run_cli("structure quadrotor --set tube.youngs_modulus_pa=1e-9");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("structure: the frame is a mechanism: the stiffness matrix with the 6 rigid-body DOFs of "
                       "joint "),
            std::string::npos)
      << r.err;
  r = run_cli("structure quadrotor --load-case foo");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
