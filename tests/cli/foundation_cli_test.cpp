// End-to-end tests of `dodeca list` and `dodeca info` (docs/cli.md) and the bad-input catalogue.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace dodeca {
namespace {

using testing::run_cli;

TEST(CliInfo, DoneWhenTableOfIssue) {
  struct Row {
    const char* name;
    int dof, layers;
  };
  for (const Row& r : {Row{"quadrotor", 4, 1}, Row{"hexarotor", 4, 1}, Row{"hexarotor-6dof", 6, 1},
                       Row{"tetra-quad", 4, 2}, Row{"tetra-deca", 4, 3}, Row{"tetra-hexadeca", 4, 4},
                       Row{"array-4x4", 4, 1}, Row{"omni-12", 6, 2},
                       Row{"omni-6", 6, 2}}) {
    const auto res = run_cli(std::string("info ") + r.name + " --json");
    ASSERT_EQ(res.exit_code, 0) << r.name << ": " << res.err;
    const auto j = nlohmann::json::parse(res.out);
    EXPECT_EQ(j["dof"], r.dof) << r.name;
    EXPECT_EQ(j["layers"], r.layers) << r.name;
    EXPECT_EQ(j["hover_feasible"], true) << r.name;
    EXPECT_EQ(j["valid"], true);
    for (const char* key : {"name", "modules", "mass_kg", "inertia_kgm2", "center_of_mass", "actuation_matrix",
                            "rotor_tilts_deg"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["actuation_matrix"].size(), 6u);
    EXPECT_EQ(j["actuation_matrix"][0].size(), j["modules"].get<std::size_t>());
    EXPECT_EQ(j["inertia_kgm2"].size(), 3u);
  }
}

TEST(CliInfo, HumanOutputAndOverrides) {
  const auto res = run_cli("info quadrotor --set mass_kg=2.0");
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.out.find("mass 8.000 kg"), std::string::npos) << res.out;
  const auto bad = run_cli("info quadrotor --set weight=2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--set weight=2: unknown module parameter 'weight'"), std::string::npos) << bad.err;
}

TEST(CliInfo, ConfigOutputIsAValidFile) {
  const auto res = run_cli("info omni-12 --config");
  ASSERT_EQ(res.exit_code, 0);
  const auto path = std::filesystem::temp_directory_path() / "dodeca_omni12_roundtrip.json";
  std::ofstream(path) << res.out;
  const auto again = run_cli("info " + path.string() + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto direct = run_cli("info omni-12 --json");
  auto a = nlohmann::json::parse(again.out), b = nlohmann::json::parse(direct.out);
  EXPECT_EQ(a["actuation_matrix"], b["actuation_matrix"]);
  std::filesystem::remove(path);
}

TEST(CliList, ListsEveryBuiltin) {
  const auto res = run_cli("list --json");
  ASSERT_EQ(res.exit_code, 0);
  const auto j = nlohmann::json::parse(res.out);
  EXPECT_EQ(j["configurations"].size(), 9u);
}

TEST(CliErrors, BadInputCatalogueExitsTwoWithTheMessage) {
  const std::filesystem::path dir = std::filesystem::path(DODECA_TEST_DATA) / "bad";
  std::ifstream tsv(dir / "expected.tsv");
  std::string line;
  int n = 0;
  while (std::getline(tsv, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    const std::string file = line.substr(0, t1), code = line.substr(t1 + 1, t2 - t1 - 1), msg = line.substr(t2 + 1);
    const auto res = run_cli("info " + (dir / file).string());
    EXPECT_EQ(std::to_string(res.exit_code), code) << file;
    EXPECT_EQ(res.err, "dodeca: error: " + (dir / file).string() + ": " + msg + "\n") << file;
    EXPECT_TRUE(res.out.empty()) << file;
    ++n;
  }
  EXPECT_GE(n, 20);
}

TEST(CliErrors, UnknownConfigAndVerb) {
  const auto res = run_cli("info nonexistent-vehicle");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("CONFIG 'nonexistent-vehicle': neither a built-in"), std::string::npos);
  EXPECT_EQ(run_cli("frobnicate").exit_code, 2);
  EXPECT_EQ(run_cli("info").exit_code, 2);  // CONFIG is required
}

TEST(CliExamples, EveryExampleRuns) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(DODECA_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".json") continue;
    const auto res = run_cli("info " + e.path().string() + " --json");
    EXPECT_EQ(res.exit_code, 0) << e.path() << ": " << res.err;
    ++n;
  }
  EXPECT_GE(n, 3);
}

}  // namespace
}  // namespace dodeca
