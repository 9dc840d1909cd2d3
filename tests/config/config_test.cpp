// Configurations (Definitions II.9–II.10), the file format (docs/configuration.md) and the built-ins (docs/configuration.md, built-ins).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"
#include "../support/input_error.hpp"

namespace dodeca {
namespace {

using dodeca::test_support::input_error_of;

TEST(Configuration, CentredWithOffset) {
  const auto c = builtin("tetra-quad");
  Vector3 sum = Vector3::Zero();
  for (int i = 0; i < c.size(); ++i) {
    sum += c.position(i);
    // p_i − z is a lattice point (Definition II.9).
    EXPECT_LT((c.position(i) - c.offset() - geometry::lattice_to_body(c.modules()[i].lattice)).norm(), 1e-12);
  }
  EXPECT_LT(sum.norm(), 1e-12);
}

TEST(Configuration, ValidationMessagesNameTheModule) {
  const ModuleParams p;
  EXPECT_EQ(input_error_of([&] { (void)Configuration::create("x", {}, p); }),
            "modules: the configuration has no modules");
  EXPECT_EQ(input_error_of([&] { (void)Configuration::create("x", {{{0, 0, 0}, 0, Spin::kCW}, {{1, 0, 0}, 0, Spin::kCW}}, p); }),
            "modules[1].lattice: [1, 0, 0] has odd parity (i + j + k must be even, Fact II.4)");
  EXPECT_EQ(input_error_of([&] { (void)Configuration::create("x", {{{0, 0, 0}, 0, Spin::kCW}, {{0, 0, 0}, 0, Spin::kCW}}, p); }),
            "modules[1].lattice: [0, 0, 0] is already occupied by modules[0] (positions must be distinct, Definition "
            "II.10)");
  EXPECT_EQ(input_error_of([&] {
              (void)Configuration::create(
                  "x", {{{0, 0, 0}, 0, Spin::kCW}, {{2, -2, 0}, 0, Spin::kCW}, {{1, -1, 0}, 0, Spin::kCW}, {{6, -6, 0}, 0, Spin::kCW}},
                  p);
            }),
            "modules: the configuration is disconnected (Definition II.10): 2 components: {0, 1, 2}; {3}");
  EXPECT_EQ(input_error_of([&] { (void)Configuration::create("x", {{{0, 0, 0}, 25, Spin::kCW}}, p); }),
            "modules[0].rotor: direction index 25 is not in H (0..19)");
}

TEST(ConfigIo, RoundTripIsExactForEveryBuiltin) {
  for (const auto& b : builtin_list()) {
    const Configuration c = builtin(b.name);
    const nlohmann::json j = config_to_json(c);
    const Configuration d = config_from_json(nlohmann::json::parse(j.dump()));
    EXPECT_EQ(config_to_json(d), j) << b.name;
    ASSERT_EQ(d.size(), c.size());
    for (int i = 0; i < c.size(); ++i) {
      EXPECT_EQ(d.modules()[i].lattice, c.modules()[i].lattice);
      EXPECT_EQ(d.modules()[i].rotor, c.modules()[i].rotor);
      EXPECT_EQ(d.modules()[i].spin, c.modules()[i].spin);
    }
    for (int i = 0; i < c.size(); ++i) EXPECT_EQ(d.position(i), c.position(i)) << b.name;  // bit-exact
  }
}

TEST(ConfigIo, RotorFormsOfDesignExample) {
  // docs/configuration.md example: the three rotor forms.
  const auto j = nlohmann::json::parse(R"({
    "format": "dodeca-config", "version": 1, "name": "tetra-quad",
    "module": { "preset": "prototype" },
    "modules": [
      { "lattice": [0, 0, 0], "rotor": "up", "spin": "cw" },
      { "lattice": [1, 1, 0], "rotor": [0.6606, 0.0900, 0.7454], "spin": "ccw" },
      { "lattice": [1, 0, 1], "rotor": {"tilt_deg": 41.81, "azimuth_deg": 7.76}, "spin": "cw" }
    ]})");
  const Configuration c = config_from_json(j);
  EXPECT_EQ(c.size(), 3);
  EXPECT_EQ(c.modules()[1].rotor, c.modules()[2].rotor);
  EXPECT_NEAR(geometry::rotor_directions()[c.modules()[1].rotor].tilt_deg, 41.8103, 1e-4);
  EXPECT_EQ(c.num_layers(), 2);
}

TEST(ConfigIo, ModuleOverridesApply) {
  const auto j = nlohmann::json::parse(R"({"format": "dodeca-config", "version": 1,
    "module": {"mass_kg": 2.5, "inradius_m": 0.25, "u_max": 0.9, "tube": {"wall_m": 0.0015},
               "inertia_kgm2": [0.01, 0.02, 0.03]},
    "modules": [{"lattice": [0, 0, 0], "rotor": "down", "spin": "ccw"}]})");
  const Configuration c = config_from_json(j);
  EXPECT_EQ(c.params().mass_kg, 2.5);
  EXPECT_EQ(c.params().inradius_m, 0.25);
  EXPECT_EQ(c.params().u_max, 0.9);
  EXPECT_EQ(c.params().tube.wall_m, 0.0015);
  EXPECT_EQ(c.params().tube.outer_diameter_m, 0.010);  // untouched default
  EXPECT_EQ(c.params().inertia_kgm2(2, 2), 0.03);
  EXPECT_EQ(c.rotor(0).z(), -1.0);
}

// The catalogue of bad inputs: tests/data/bad/*.json, expected messages in expected.tsv
// (file <TAB> exit code <TAB> exact message). Every file must have an entry.
TEST(ConfigIo, BadInputCatalogue) {
  const std::filesystem::path dir = std::filesystem::path(DODECA_TEST_DATA) / "bad";
  std::map<std::string, std::string> expected;
  std::ifstream tsv(dir / "expected.tsv");
  ASSERT_TRUE(tsv) << "missing expected.tsv";
  std::string line;
  while (std::getline(tsv, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    ASSERT_NE(t2, std::string::npos) << line;
    EXPECT_EQ(line.substr(t1 + 1, t2 - t1 - 1), "2") << "config errors are bad input (exit 2): " << line;
    expected[line.substr(0, t1)] = line.substr(t2 + 1);
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    ++files;
    const std::string name = e.path().filename().string();
    ASSERT_TRUE(expected.count(name)) << "no expected message for " << name;
    const std::string msg = input_error_of([&] { (void)load_config_file(e.path().string()); });
    // Messages start with the file path; compare the rest exactly.
    const std::string prefix = e.path().string() + ": ";
    ASSERT_EQ(msg.rfind(prefix, 0), 0u) << msg;
    EXPECT_EQ(msg.substr(prefix.size()), expected[name]) << name;
  }
  EXPECT_GE(files, 20);
  EXPECT_EQ(static_cast<std::size_t>(files), expected.size());
}

TEST(ConfigIo, LoadConfigNamesTheProblem) {
  EXPECT_EQ(input_error_of([] { (void)load_config("no-such-thing"); }),
            "CONFIG 'no-such-thing': neither a built-in configuration nor an existing file (built-ins: quadrotor, "
            "hexarotor, hexarotor-6dof, tetra-quad, tetra-deca, tetra-hexadeca, array-4x4, omni-12, omni-6)");
  EXPECT_EQ(input_error_of([] { (void)builtin("octo"); }),
            "configuration: unknown built-in 'octo' (built-ins: quadrotor, hexarotor, hexarotor-6dof, tetra-quad, "
            "tetra-deca, tetra-hexadeca, array-4x4, omni-12, omni-6)");
}

}  // namespace
}  // namespace dodeca

namespace dodeca {
namespace {

// free_sites against brute force: every lattice point of a box around the configuration is
// tried with with_module, and exactly the points that give a valid configuration are free sites.
class FreeSites : public ::testing::TestWithParam<std::string> {};

TEST_P(FreeSites, AreExactlyThePointsWhereOneMoreModuleIsValid) {
  const Configuration c = builtin(GetParam());
  const std::vector<LatticePoint> sites = free_sites(c);
  const std::set<LatticePoint> free_set(sites.begin(), sites.end());
  EXPECT_EQ(free_set.size(), sites.size()) << "listed twice";
  EXPECT_TRUE(std::is_sorted(sites.begin(), sites.end()));
  LatticePoint lo{1000, 1000, 1000}, hi{-1000, -1000, -1000};
  for (const auto& m : c.modules())
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], m.lattice[k] - 2);
      hi[k] = std::max(hi[k], m.lattice[k] + 2);
    }
  int valid = 0;
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        if ((i + j + k) % 2 != 0) continue;
        bool ok = true;
        try {
          (void)c.with_module({{i, j, k}, 0, Spin::kCW});
        } catch (const InputError&) {
          ok = false;
        }
        valid += ok;
        EXPECT_EQ(ok, free_set.count({i, j, k}) == 1) << "[" << i << ", " << j << ", " << k << "]";
      }
  EXPECT_EQ(valid, static_cast<int>(sites.size()));
}

INSTANTIATE_TEST_SUITE_P(Builtins, FreeSites, ::testing::Values("quadrotor", "tetra-quad", "hexarotor", "omni-12"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& ch : s) ch = ch == '-' ? '_' : ch;
                           return s;
                         });

TEST(FreeSites, OneModuleHasItsTwelveNeighbours) {
  const Configuration c = Configuration::create("one", {{{0, 0, 0}, 0, Spin::kCW}}, ModuleParams{});
  const auto sites = free_sites(c);
  ASSERT_EQ(sites.size(), geometry::neighbour_offsets().size());
  for (const auto& d : geometry::neighbour_offsets())
    EXPECT_NE(std::find(sites.begin(), sites.end(), LatticePoint{d[0], d[1], d[2]}), sites.end());
}

TEST(Configuration, WithModuleAppendsAndNamesTheNewModuleOnError) {
  const Configuration q = builtin("quadrotor");
  const ModuleSpec extra{free_sites(q).front(), 5, Spin::kCCW};
  const Configuration c = q.with_module(extra);
  ASSERT_EQ(c.size(), q.size() + 1);
  EXPECT_EQ(c.modules().back().lattice, extra.lattice);
  EXPECT_EQ(c.modules().back().rotor, 5);
  EXPECT_EQ(c.without_module(q.size()).modules(), q.modules());
  const std::string occupied = input_error_of([&] { (void)q.with_module({q.modules()[1].lattice, 0, Spin::kCW}); });
  EXPECT_NE(occupied.find("modules[4].lattice"), std::string::npos) << occupied;
  EXPECT_NE(occupied.find("already occupied by modules[1]"), std::string::npos) << occupied;
  const std::string odd = input_error_of([&] { (void)q.with_module({{1, 0, 0}, 0, Spin::kCW}); });
  EXPECT_NE(odd.find("modules[4].lattice: [1, 0, 0] has odd parity"), std::string::npos) << odd;
}


TEST(ConfigIo, ModuleSpecParsesEveryRotorFormLikeAFileEntry) {
  // The three rotor forms of one direction give one index, as they do inside a file.
  const auto& d = geometry::rotor_directions()[7];
  const nlohmann::json forms[] = {{d.eta.x(), d.eta.y(), d.eta.z()},
                                  {{"tilt_deg", d.tilt_deg}, {"azimuth_deg", d.azimuth_deg}}};
  for (const auto& rotor : forms) {
    const ModuleSpec s = module_spec_from_json({{"lattice", {1, 1, 0}}, {"rotor", rotor}, {"spin", "ccw"}}, "m");
    EXPECT_EQ(s.rotor, 7) << rotor.dump();
    EXPECT_EQ(s.lattice, (LatticePoint{1, 1, 0}));
    EXPECT_EQ(s.spin, Spin::kCCW);
  }
  EXPECT_EQ(module_spec_from_json({{"lattice", {0, 0, 0}}, {"rotor", "up"}, {"spin", "cw"}}, "m").rotor,
            geometry::up_direction());
  EXPECT_EQ(input_error_of([] { (void)module_spec_from_json({{"lattice", {0, 0, 0}}, {"rotor", "sideways"}, {"spin", "cw"}},
                                                      "modules[4]"); }),
            "modules[4].rotor: unknown rotor name 'sideways' (use \"up\", \"down\", [x, y, z] or {\"tilt_deg\", "
            "\"azimuth_deg\"})");
  EXPECT_EQ(input_error_of([] { (void)module_spec_from_json({{"lattice", {0, 0, 0}}, {"rotor", "up"}}, "modules[4]"); }),
            "modules[4].spin: missing field");
}

TEST(ConfigIo, TextParsesLikeAFileAndNamesBadJson) {
  const Configuration c = builtin("tetra-quad");
  EXPECT_EQ(config_from_text(config_to_json(c).dump()).modules(), c.modules());
  const std::string bad = input_error_of([] { (void)config_from_text("{\"format\": "); });
  EXPECT_EQ(bad.rfind("not valid JSON: ", 0), 0u) << bad;
  // A file with the same text reports the same error behind its path.
  const auto path = std::filesystem::temp_directory_path() / "dodeca_config_text_test.json";
  std::ofstream(path) << "{\"format\": ";
  EXPECT_EQ(input_error_of([&] { (void)load_config_file(path.string()); }), path.string() + ": " + bad);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dodeca

namespace dodeca {
namespace {

// The annotated example of docs/configuration.md is a real file: with its comments removed it
// reads to the built-in hexarotor-6dof (same sites, rotors and spins), with the overridden wall.
TEST(ConfigDocs, AnnotatedExampleReadsAsDocumented) {
  std::ifstream in(std::string(DODECA_SOURCE_DIR) + "/docs/configuration.md");
  ASSERT_TRUE(in) << "docs/configuration.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto a = doc.find("```jsonc\n");
  ASSERT_NE(a, std::string::npos);
  const auto b = doc.find("```", a + 9);
  std::string text;
  std::istringstream lines(doc.substr(a + 9, b - a - 9));
  for (std::string line; std::getline(lines, line);) text += line.substr(0, line.find("//")) + "\n";
  const Configuration c = config_from_json(nlohmann::json::parse(text));
  const Configuration ref = builtin("hexarotor-6dof");
  EXPECT_EQ(c.name(), "tilted-hexa");
  EXPECT_EQ(c.modules(), ref.modules());
  EXPECT_DOUBLE_EQ(c.params().tube.wall_m, 0.0015);
  EXPECT_DOUBLE_EQ(c.params().mass_kg, ref.params().mass_kg);
}

}  // namespace
}  // namespace dodeca
